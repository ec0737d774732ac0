#include "etalon/datasets_synth/capture_perturbation.h"

#include <fmt/format.h>

#include "case_values.h"
#include "etalon/core/error.h"

namespace etalon {

using synth::Quantize;
using synth::WrapDeg;

namespace {

// v turned by the rotation vector r (axis × angle, degrees).
Vec3 Rotated(const Vec3& v, const Vec3& r_deg) {
  const double angle = glm::length(r_deg);
  if (!(angle > 0)) return v;
  return RotationAbout(r_deg / angle, Radians(angle)) * v;
}

Vec3 Rounded(const Vec3& v, int decimals) {
  return Vec3(Quantize(v.x, decimals), Quantize(v.y, decimals), Quantize(v.z, decimals));
}

void CheckSize(double value, double max, const char* what) {
  if (!std::isfinite(value) || value < 0 || value > max)
    throw InputError("", "uncertainty", fmt::format("{} must be in [0, {}], got {}", what, max, value));
}

}  // namespace

void ValidateCaptureUncertainty(const CaptureUncertainty& u) {
  CheckSize(u.cameraPosition_m, 1.0, "the camera position sigma (m)");
  CheckSize(u.cameraAngle_deg, 10.0, "the camera angle sigma (degrees)");
  CheckSize(u.focalRel, 0.1, "the relative focal length sigma");
  CheckSize(u.sunAngle_deg, 10.0, "the sun angle sigma (degrees)");
}

CapturePerturbation DrawCapturePerturbation(const CaptureUncertainty& u, const Vec3& dirToSun, Rng& rng) {
  CapturePerturbation p;
  // Named draws: the order of evaluation of a constructor's arguments is unspecified.
  for (int i = 0; i < 3; ++i) p.cameraShift_m[i] = u.cameraPosition_m * rng.Normal();
  for (int i = 0; i < 3; ++i) p.cameraRotation_deg[i] = u.cameraAngle_deg * rng.Normal();
  p.focalFactor = 1.0 + u.focalRel * rng.Normal();
  const Vec3 s = glm::normalize(dirToSun);
  const Vec3 e1 = AnyPerpendicular(s), e2 = glm::cross(s, e1);
  const double a = u.sunAngle_deg * rng.Normal();
  const double b = u.sunAngle_deg * rng.Normal();
  p.sunRotation_deg = a * e1 + b * e2;
  return p;
}

CameraSpec PerturbedCamera(const CameraSpec& trueCamera, const CapturePerturbation& p) {
  ETALON_CHECK(trueCamera.model == CameraModel::kPerspective && trueCamera.hfov_deg.has_value(),
               "PerturbedCamera: a perspective camera given by hfov_deg");
  const Camera cam(trueCamera);
  CameraSpec c = trueCamera;
  c.position = Rounded(trueCamera.position + p.cameraShift_m, 5);
  c.lookAt = Rounded(c.position + Rotated(trueCamera.lookAt - trueCamera.position, p.cameraRotation_deg), 5);
  // The image's up as the camera uses it (perpendicular to the optical axis, whatever `up` says): turning the
  // spec's up instead would give an arbitrary roll to a camera that looks straight down.
  c.up = Rounded(Rotated(cam.up(), p.cameraRotation_deg), 6);
  const double f = cam.focal_px() * p.focalFactor;
  c.hfov_deg = Quantize(Degrees(2.0 * std::atan(0.5 * trueCamera.width / f)), 6);
  return c;
}

SunSpec PerturbedSun(const SunSpec& trueSun, const CapturePerturbation& p) {
  const SunSpec d = SunFromDirection(Rotated(trueSun.dirToSun, p.sunRotation_deg));
  return SunFromAngles(WrapDeg(Quantize(d.azimuth_deg, 4)), Quantize(d.elevation_deg, 4));
}

}  // namespace etalon
