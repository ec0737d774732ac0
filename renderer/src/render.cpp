#include "etalon/renderer/render.h"

#include <cstdint>
#include <vector>

#include "etalon/core/colour.h"
#include "etalon/renderer/frame_pool.h"
#include "huge_pages.h"
#include "shader.h"
#include "shells.h"
#include "tiles.h"
#include "tracer.h"

namespace etalon {
namespace {

using detail::SampleGrid;

// A frame-sized output image: from the caller's pool, else fresh memory with huge pages advised
// (frame_pool.h).
cv::Mat FrameBuffer(FramePool* pool, int rows, int cols, int type) {
  if (pool) return pool->Allocate(rows, cols, type);
  cv::Mat m(rows, cols, type);
  detail::AdviseHugePages(m.data, m.total() * m.elemSize());
  return m;
}

// A worker's buffers in the fused Render: the tracer's, the shader's, and the samples of one tile.
struct FusedScratch {
  detail::Tracer::Scratch trace;
  detail::Shader::Scratch shade;
  std::vector<SurfaceSample> samples;
};

}  // namespace

double AutoExposure(const Lighting& lighting) {
  double e = 0.0;
  if (lighting.sun) e += Luminance(lighting.sun->irradiance);
  e += kPi * Luminance(lighting.sky.radiance);
  return e > 0.0 ? kPi / e : 1.0;
}

SurfaceSample TraceRay(const Scene& scene, const Ray& ray) {
  const std::vector<detail::PrimaryItem> items = detail::PrimaryItems(scene, false);  // any origin: whole objects
  std::vector<int> all(items.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  std::vector<detail::BoxEntry> scratch(all.size() + 1);
  RenderStats st;
  const detail::TraceContext ctx{scene, scene.primitives(), scene.joinGap(), items};
  SurfaceSample s;
  detail::TraceOne(ctx, ray, all.data(), static_cast<int>(all.size()), scratch.data(), st, s);
  return s;
}

VisibleSurfaces TraceVisible(const Scene& scene, const RenderWindow& window, const RenderOptions& options) {
  const detail::Tracer tracer(scene, window);
  VisibleSurfaces vs;
  vs.window = window;
  vs.width = window.OutWidth();
  vs.height = window.OutHeight();
  vs.samplesPerSide = tracer.SamplesPerSide();
  const SampleGrid grid{0, 0, vs.width, vs.samplesPerSide * vs.samplesPerSide};
  const size_t count =
      static_cast<size_t>(vs.width) * static_cast<size_t>(vs.height) * static_cast<size_t>(grid.perPixel);
  vs.samples.reserve(count);
  detail::AdviseHugePages(vs.samples.data(), count * sizeof(SurfaceSample));
  vs.samples.resize(count);
  detail::StatsTotal total;
  detail::ParallelTiles<detail::Tracer::Scratch>(
      vs.width, vs.height, options.threads, [&](detail::Tracer::Scratch& scratch, int x0, int y0, int x1, int y1) {
        RenderStats st;
        tracer.TraceTile(x0, y0, x1, y1, grid, vs.samples.data(), scratch, st);
        total.Add(st);
      });
  vs.stats = total.Get();
  return vs;
}

ShadedImage Shade(const Scene& scene, const Lighting& lighting, const VisibleSurfaces& vs,
                  const RenderOptions& options) {
  ShadedImage img = ShadeSurfaces(scene, lighting, vs, options);
  if (scene.optics) ApplyCameraOptics(img.radiance, scene.camera, vs.window, *scene.optics);
  return img;
}

ShadedImage ShadeSurfaces(const Scene& scene, const Lighting& lighting, const VisibleSurfaces& vs,
                          const RenderOptions& options) {
  const detail::Shader shader(scene, lighting);
  ShadedImage img;
  img.radiance = FrameBuffer(options.framePool, vs.height, vs.width, CV_32FC3);
  img.shadow = FrameBuffer(options.framePool, vs.height, vs.width, CV_8U);
  const SampleGrid grid{0, 0, vs.width, vs.samplesPerSide * vs.samplesPerSide};
  detail::StatsTotal total;
  detail::ParallelTiles<detail::Shader::Scratch>(
      vs.width, vs.height, options.threads, [&](detail::Shader::Scratch& scratch, int x0, int y0, int x1, int y1) {
        RenderStats st;
        shader.ShadeTile(x0, y0, x1, y1, grid, vs.samples.data(), vs.AovSample(), scratch, img.radiance, img.shadow,
                         st);
        total.Add(st);
      });
  img.stats = total.Get();
  return img;
}

RenderOutput Render(const Scene& scene, const RenderWindow& window, const RenderOptions& options) {
  // TraceVisible + Shade fused tile by tile: the same per-sample work and results, without a full-frame
  // buffer of samples (48 bytes per sample: the memory traffic and page faults of a frame).
  const detail::Tracer tracer(scene, window);
  const detail::Shader shader(scene, scene.lighting);
  const int W = window.OutWidth(), H = window.OutHeight();
  const int n = tracer.SamplesPerSide();
  const int perPixel = n * n, aov = perPixel / 2;
  RenderOutput out;
  out.radiance = FrameBuffer(options.framePool, H, W, CV_32FC3);
  out.shadow = FrameBuffer(options.framePool, H, W, CV_8U);
  out.id = FrameBuffer(options.framePool, H, W, CV_16U);
  out.depth = FrameBuffer(options.framePool, H, W, CV_32F);
  out.normal = FrameBuffer(options.framePool, H, W, CV_32FC3);
  detail::StatsTotal traced, shaded;
  detail::ParallelTiles<FusedScratch>(
      W, H, options.threads, [&](FusedScratch& scratch, int x0, int y0, int x1, int y1) {
        const SampleGrid grid{x0, y0, x1 - x0, perPixel};
        SurfaceSample* const samples =
            detail::Grow(scratch.samples, static_cast<size_t>((x1 - x0) * (y1 - y0) * perPixel));
        RenderStats st, sh;
        tracer.TraceTile(x0, y0, x1, y1, grid, samples, scratch.trace, st);
        shader.ShadeTile(x0, y0, x1, y1, grid, samples, aov, scratch.shade, out.radiance, out.shadow, sh);
        for (int i = y0; i < y1; ++i)
          for (int j = x0; j < x1; ++j) {
            const SurfaceSample& a = samples[grid.Index(i, j, aov)];
            out.id.at<std::uint16_t>(i, j) = a.id;
            out.depth.at<float>(i, j) = a.depth;
            out.normal.at<cv::Vec3f>(i, j) = a.id ? cv::Vec3f(a.n.x, a.n.y, a.n.z) : cv::Vec3f(0, 0, 0);
          }
        traced.Add(st);
        shaded.Add(sh);
      });
  out.stats = traced.Get();
  const RenderStats s = shaded.Get();
  out.stats.shadowRays = s.shadowRays;
  out.stats.shadowRaysSkipped = s.shadowRaysSkipped;
  if (scene.optics) ApplyCameraOptics(out.radiance, scene.camera, window, *scene.optics);
  return out;
}

}  // namespace etalon
