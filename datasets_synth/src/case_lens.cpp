#include "case_lens.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "case_values.h"
#include "etalon/core/error.h"
#include "etalon/core/gaussian.h"
#include "etalon/renderer/camera.h"

namespace etalon::synth {
namespace {

LensDistortion DrawLensDistortion(Rng& lens) {
  LensDistortion d;
  d.k1 = Quantize(lens.Uniform(-0.25, 0.15), 6);
  d.k2 = Quantize(lens.Uniform(-0.05, 0.05), 6);
  d.p1 = Quantize(lens.Uniform(-0.002, 0.002), 6);
  d.p2 = Quantize(lens.Uniform(-0.002, 0.002), 6);
  return d;
}

}  // namespace

std::optional<LensDistortion> DrawCaseLens(const SynthOptions& o, const CameraSpec& camera, Rng& lens) {
  LensDistortion l = DrawLensDistortion(lens);
  const int W = camera.width + 2 * GaussianKernelRadius(o.psfSigmaMax);
  const int H = camera.height + 2 * GaussianKernelRadius(o.psfSigmaMax);
  const double f = Camera(camera).focal_px();
  for (int i = 0; i < 12 && !DistortionProblem(l, W, H, f).empty(); ++i)
    l = LensDistortion{Quantize(0.7 * l.k1, 6), Quantize(0.7 * l.k2, 6), Quantize(0.7 * l.p1, 6),
                       Quantize(0.7 * l.p2, 6), 0.0};
  if (!DistortionProblem(l, W, H, f).empty()) return std::nullopt;
  return l;
}

cv::Mat ThroughLens(const SceneDescription& d, const std::function<cv::Mat(SceneDescription)>& render) {
  const Camera camera(d.camera);
  const double f = camera.focal_px();
  const LensDistortion& lens = *d.camera.distortion;
  const int W = d.camera.width, H = d.camera.height;
  const std::optional<IdealExtent> ext = IdealImageExtent(lens, W, H, f);
  ETALON_CHECK(ext.has_value(), "ThroughLens: the lens has no inverse over the frame");
  const double hx = std::max(-ext->lo.x, ext->hi.x) * f + 2, hy = std::max(-ext->lo.y, ext->hi.y) * f + 2;
  // The same parity as the frame, so that both centres are the principal point.
  const int Wp = W + 2 * static_cast<int>(std::ceil(std::max(0.0, hx - 0.5 * (W - 1))));
  const int Hp = H + 2 * static_cast<int>(std::ceil(std::max(0.0, hy - 0.5 * (H - 1))));
  SceneDescription pinhole = d;
  pinhole.camera.distortion.reset();
  pinhole.camera.width = Wp;
  pinhole.camera.height = Hp;
  pinhole.camera.hfov_deg = Degrees(2.0 * std::atan(0.5 * Wp / f));
  const cv::Mat wide = render(pinhole);
  cv::Mat mapx(H, W, CV_32F), mapy(H, W, CV_32F);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const Vec2 ideal = lens.Undistort(Vec2((u - 0.5 * (W - 1)) / f, (v - 0.5 * (H - 1)) / f)).ideal;
      mapx.at<float>(v, u) = static_cast<float>(ideal.x * f + 0.5 * (Wp - 1));
      mapy.at<float>(v, u) = static_cast<float>(ideal.y * f + 0.5 * (Hp - 1));
    }
  cv::Mat out;
  cv::remap(wide, out, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace etalon::synth
