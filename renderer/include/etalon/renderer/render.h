// Backward ray tracing of a scene (ch. 3): visible points, then shading with shadows (§3.3.3).
//
// Rendering is split in two so that a fixed view can be re-lit (a new sun position) without tracing the
// primary rays again: TraceVisible() finds what every receptor sees; Shade() lights those points.
// Both work on a window of the camera image (a region of interest) sampled every `step`-th receptor, so
// a reference costs only what the correlation needs (pyramid level k uses step 2^k).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "etalon/renderer/scene.h"

namespace etalon {

// Output pixel (i, j) covers the step×step block of camera receptors starting at (x0 + j·step, y0 + i·step);
// it is sampled at the block's centre (x0 + j·step + (step − 1)/2, …), which is where the centre of a
// 2^k×2^k average of the full-resolution image lies.
struct RenderWindow {
  int x0 = 0, y0 = 0;
  int width = 0, height = 0;  // in camera receptors
  int step = 1;

  static RenderWindow Full(const Camera& c) { return {0, 0, c.width(), c.height(), 1}; }
  int OutWidth() const { return (width + step - 1) / step; }
  int OutHeight() const { return (height + step - 1) / step; }
  Vec2 Receptor(int i, int j) const { return {x0 + j * step + 0.5 * (step - 1), y0 + i * step + 0.5 * (step - 1)}; }
};

struct RenderOptions {
  int threads = 0;  // 0: all cores
};

// What one sample ray sees.
struct SurfaceSample {
  Vec3 p{0.0};               // visible point (world); for a miss (id 0) the ray direction
  glm::vec3 n{0.f};          // unit normal facing the viewer
  std::int32_t prim = -1;    // primitive index (−1: ground or nothing)
  std::uint16_t id = 0;      // 0 nothing, 1 ground, 2 + i objects[i]
  std::uint8_t outward = 0;  // 1: n is prim's own outward normal (seen from outside it), or prim is a polygon
  float depth = 0;           // distance along the ray (inf when nothing is hit)
};

struct RenderStats {
  std::int64_t primaryRays = 0;
  std::int64_t shadowRays = 0;
  std::int64_t shadowRaysSkipped = 0;  // sun rays whose ground projection is outside every shadow shell (§5.3)
  std::int64_t objectTests = 0;        // receptor × object pairs traced (working receptors, §5.3)
};

struct VisibleSurfaces {
  RenderWindow window;
  int width = 0, height = 0;           // output size
  int samplesPerSide = 1;              // n×n stratified samples per output pixel
  std::vector<SurfaceSample> samples;  // (row, col, sample) order
  RenderStats stats;
  int AovSample() const { return (samplesPerSide * samplesPerSide) / 2; }  // the centre sample (odd n)
  const SurfaceSample& At(int i, int j, int s) const {
    return samples[(static_cast<size_t>(i) * width + j) * static_cast<size_t>(samplesPerSide * samplesPerSide) + s];
  }
};

struct ShadedImage {
  cv::Mat radiance;  // CV_32FC3, linear radiance, channels in R, G, B order
  cv::Mat shadow;  // CV_8U: 255 where the visible point receives no direct sunlight, 0 where it does or nothing is hit
  RenderStats stats;
};

struct RenderOutput {
  cv::Mat radiance;  // CV_32FC3 (R, G, B)
  cv::Mat id;        // CV_16U
  cv::Mat shadow;    // CV_8U
  cv::Mat depth;     // CV_32F, inf where nothing is hit
  cv::Mat normal;    // CV_32FC3 (x, y, z), 0 where nothing is hit
  RenderStats stats;
};

VisibleSurfaces TraceVisible(const Scene& scene, const RenderWindow& window, const RenderOptions& options = {});
ShadedImage Shade(const Scene& scene, const Lighting& lighting, const VisibleSurfaces& visible,
                  const RenderOptions& options = {});
RenderOutput Render(const Scene& scene, const RenderWindow& window, const RenderOptions& options = {});
inline RenderOutput Render(const Scene& scene) { return Render(scene, RenderWindow::Full(scene.camera)); }

// The display scale of RenderSettings::exposure = 0: a white Lambert surface facing the sun (plus the
// full sky) maps to 1.
double AutoExposure(const Lighting& lighting);

// First visible point along an arbitrary ray (for tools and tests): the sample it would produce.
SurfaceSample TraceRay(const Scene& scene, const Ray& ray);

}  // namespace etalon
