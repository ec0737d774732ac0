#include "etalon/renderer/camera_physics.h"

#include <algorithm>
#include <cmath>

#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/renderer/camera.h"
#include "etalon/renderer/render_window.h"

namespace etalon {

double OpticsGain(const CameraOptics& o) {
  const double e = kPi * o.transmittance / (4.0 * o.fNumber * o.fNumber);
  return o.exposure_s > 0.0 ? e * o.exposure_s : e;
}

double FieldFalloff(const CameraOptics& o, double dx, double dy, double f_px, double rCorner_px) {
  const double r2 = dx * dx + dy * dy;
  double g = 1.0;
  if (o.cos4) {
    const double q = 1.0 + r2 / (f_px * f_px);  // 1 / cos² w
    g = 1.0 / (q * q);
  }
  if (o.vignetting > 0.0 && rCorner_px > 0.0) g *= std::fmax(1.0 - o.vignetting * r2 / (rCorner_px * rCorner_px), 0.0);
  return g;
}

double CameraOpticsFactorAt(const Camera& camera, const CameraOptics& o, const Vec2& p) {
  const double cx = 0.5 * (camera.width() - 1), cy = 0.5 * (camera.height() - 1);
  return OpticsGain(o) * FieldFalloff(o, p.x - cx, p.y - cy, camera.focal_px(), std::hypot(cx, cy));
}

void ApplyCameraOptics(cv::Mat& radiance, const Camera& camera, const RenderWindow& window, const CameraOptics& o) {
  for (int i = 0; i < radiance.rows; ++i) {
    auto* row = radiance.ptr<cv::Vec3f>(i);
    for (int j = 0; j < radiance.cols; ++j)
      row[j] *= static_cast<float>(CameraOpticsFactorAt(camera, o, window.Receptor(i, j)));
  }
}

double ResponseCurve::Density(double x) const {
  if (!(x > 0.0)) return dFog;
  const double k = 4.0 * filmGamma / ((dMax - dFog) * std::log(10.0));
  const double z = std::clamp(-k * (std::log10(x) - lgHMid), -300.0, 300.0);
  return dFog + (dMax - dFog) / (1.0 + std::pow(10.0, z));
}

double ResponseCurve::Apply(double x) const {
  if (!(x > 0.0)) return 0.0;
  switch (kind) {
    case Kind::kLinear:
      return std::fmin(x, 1.0);
    case Kind::kSrgb:
      return SrgbEncode(std::fmin(x, 1.0));
    case Kind::kGamma:
      return std::pow(std::fmin(x, 1.0), 1.0 / gamma);
    case Kind::kFilm:
      return std::clamp((Density(x) - dFog) / (dMax - dFog), 0.0, 1.0);
  }
  return 0.0;
}

cv::Mat EncodeWithResponse(const cv::Mat& linear, double exposure, int bits, const ResponseCurve& curve) {
  ETALON_CHECK(linear.type() == CV_32FC3, "EncodeWithResponse expects CV_32FC3");
  ETALON_CHECK(bits == 8 || bits == 16, "bits must be 8 or 16");
  const double maxv = bits == 8 ? 255.0 : 65535.0;
  cv::Mat out(linear.size(), bits == 8 ? CV_8UC3 : CV_16UC3);
  for (int i = 0; i < linear.rows; ++i) {
    const float* src = linear.ptr<float>(i);
    for (int j = 0; j < linear.cols * 3; ++j) {
      const double x = static_cast<double>(src[j]) * exposure;
      const double q = std::round((std::isfinite(x) ? curve.Apply(x) : 0.0) * maxv);
      if (bits == 8)
        out.ptr<std::uint8_t>(i)[j] = static_cast<std::uint8_t>(q);
      else
        out.ptr<std::uint16_t>(i)[j] = static_cast<std::uint16_t>(q);
    }
  }
  return out;
}

double PsfChain::TotalSigma() const {
  return std::sqrt(opticsSigma_px * opticsSigma_px + atmosphereSigma_px * atmosphereSigma_px +
                   (sensorWidth_px * sensorWidth_px + motion_px * motion_px) / 12.0);
}

}  // namespace etalon
