#include "etalon/renderer/camera.h"

#include <cmath>

#include "etalon/core/error.h"

namespace etalon {

Camera::Camera(const CameraSpec& spec) : spec_(spec), width_(spec.width), height_(spec.height) {
  ETALON_CHECK(width_ > 0 && height_ > 0, "camera size must be positive");
  position_ = spec.position;
  forward_ = glm::normalize(spec.lookAt - spec.position);
  Vec3 up = spec.up;
  // Looking along `up` (e.g. straight down with up = +Z): use north (+Y) as up, as the contract says.
  if (glm::length(glm::cross(forward_, up)) < 1e-9 * glm::length(up)) up = Vec3(0, 1, 0);
  if (glm::length(glm::cross(forward_, up)) < 1e-9) up = Vec3(1, 0, 0);
  right_ = glm::normalize(glm::cross(forward_, up));
  up_ = glm::cross(right_, forward_);
  if (spec.hfov_deg && spec.model == CameraModel::kPanoramic) {
    // Columns are linear in azimuth: the full width spans the sweep, φ = (x − cx)/f.
    focal_px_ = width_ / Radians(*spec.hfov_deg);
  } else if (spec.hfov_deg) {
    // The full width spans W pixels (edges at −0.5 and W − 0.5).
    focal_px_ = 0.5 * width_ / std::tan(0.5 * Radians(*spec.hfov_deg));
  } else {
    focal_px_ = spec.focalLength_mm * 1000.0 / spec.pixelPitch_um;
  }
  cx_ = 0.5 * (width_ - 1);
  cy_ = 0.5 * (height_ - 1);
  if (spec.model == CameraModel::kOrthographic) {
    ETALON_CHECK(spec.viewWidth_m > 0, "an orthographic camera needs a positive view width");
    pixel_m_ = spec.viewWidth_m / width_;
  }
  if (spec.model == CameraModel::kPushbroom)
    ETALON_CHECK(spec.lineSpacing_m > 0, "a push-broom camera needs a line spacing");
}

std::optional<Vec2> Camera::Project(const Vec3& pWorld) const {
  const Vec3 v = pWorld - position_;
  const double z = glm::dot(v, forward_);
  switch (spec_.model) {
    case CameraModel::kPerspective:
      break;
    case CameraModel::kOrthographic:
      if (!(z > 0)) return std::nullopt;
      return Vec2(cx_ + glm::dot(v, right_) / pixel_m_, cy_ - glm::dot(v, up_) / pixel_m_);
    case CameraModel::kPushbroom: {
      // The row whose scan plane (through its position, spanned by forward and right) holds the point.
      const double y = cy_ - glm::dot(v, up_) / spec_.lineSpacing_m;
      if (!(z > 0)) return std::nullopt;
      return Vec2(cx_ + focal_px_ * glm::dot(v, right_) / z, y);
    }
    case CameraModel::kPanoramic: {
      const double fx = z, rx = glm::dot(v, right_);
      const double h = std::hypot(fx, rx);
      if (!(h > 0)) return std::nullopt;
      const double phi = std::atan2(rx, fx);
      return Vec2(cx_ + focal_px_ * phi, cy_ - focal_px_ * glm::dot(v, up_) / h);
    }
  }
  if (!(z > 0)) return std::nullopt;
  return Vec2(cx_ + focal_px_ * glm::dot(v, right_) / z, cy_ - focal_px_ * glm::dot(v, up_) / z);
}

Vec3 Camera::ViewVector(const Vec3& p) const {
  switch (spec_.model) {
    case CameraModel::kPerspective:
    case CameraModel::kPanoramic:
      break;
    case CameraModel::kOrthographic:
      return -forward_;
    case CameraModel::kPushbroom: {
      const double row = glm::dot(p - position_, up_) / spec_.lineSpacing_m;  // = cy − y
      return glm::normalize(position_ + row * spec_.lineSpacing_m * up_ - p);
    }
  }
  return glm::normalize(position_ - p);
}

Camera Camera::Resized(int width, int height) const {
  CameraSpec s = spec_;
  s.width = width;
  s.height = height;
  if (s.hfov_deg && s.model == CameraModel::kPanoramic)
    s.hfov_deg = Degrees(width / focal_px_);
  else if (s.hfov_deg)
    s.hfov_deg = Degrees(2.0 * std::atan(0.5 * width / focal_px_));
  if (s.model == CameraModel::kOrthographic) s.viewWidth_m = pixel_m_ * width;  // the same pixel size
  return Camera(s);
}

double AutoFrameHfovDeg(double diameter, double range, int pixels, double fill) {
  // Pitch on the object d = E/(m(I−1)); the screen angle of one pixel at range R is d/R.
  const double pitchOnObject = diameter / (fill * (pixels - 1));
  return Degrees(2.0 * std::atan(0.5 * pixels * pitchOnObject / range));
}

CameraSpec AutoFrame(const CameraSpec& spec, const Bounds3& target, double fill) {
  CameraSpec s = spec;
  s.lookAt = target.Center();
  const double diameter = glm::length(target.Diagonal());
  const double range = glm::length(s.lookAt - s.position);
  const int side = std::min(s.width, s.height);
  const double fovSmall = AutoFrameHfovDeg(diameter, range, side, fill);
  // Convert the field of view across the smaller side into the horizontal one.
  const double tanHalf = std::tan(0.5 * Radians(fovSmall)) * s.width / side;
  s.hfov_deg = Degrees(2.0 * std::atan(tanHalf));
  return s;
}

double NyquistSampleDistance(double detail, double tilt_deg) { return 0.5 * detail * std::cos(Radians(tilt_deg)); }

}  // namespace etalon
