#include "etalon/renderer/camera.h"

#include <algorithm>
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
  if (spec.distortion && !spec.distortion->IsNone()) {
    ETALON_CHECK(spec.model == CameraModel::kPerspective, "lens distortion needs a perspective camera");
    const std::string problem = DistortionProblem(*spec.distortion, width_, height_, focal_px_);
    ETALON_CHECK(problem.empty(), "camera distortion: " + problem);
    lens_ = spec.distortion;
    extent_ = *IdealImageExtent(*lens_, width_, height_, focal_px_);
  }
  pinhole_ = spec.model == CameraModel::kPerspective && !lens_;
}

Vec3 Camera::DistortedDirection(double x, double y) const {
  const Vec2 p = lens_->Undistort(Vec2((x - cx_) / focal_px_, (y - cy_) / focal_px_)).ideal;
  return glm::normalize(forward_ + p.x * right_ - p.y * up_);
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
  if (!lens_) return Vec2(cx_ + focal_px_ * glm::dot(v, right_) / z, cy_ - focal_px_ * glm::dot(v, up_) / z);
  const Vec2 ideal(glm::dot(v, right_) / z, -glm::dot(v, up_) / z);
  if (glm::any(glm::lessThan(ideal, extent_.lo)) || glm::any(glm::greaterThan(ideal, extent_.hi))) return std::nullopt;
  const Vec2 q = lens_->Distort(ideal);
  return Vec2(cx_ + focal_px_ * q.x, cy_ + focal_px_ * q.y);
}

std::optional<PixelBounds> Camera::HullImageBounds(std::span<const Vec3> points) const {
  PixelBounds b;
  if (!lens_) {
    if (!CornerBoundedProjection()) return std::nullopt;
    for (const Vec3& p : points) {
      const auto px = Project(p);
      if (!px) return std::nullopt;
      b.lo = glm::min(b.lo, *px);
      b.hi = glm::max(b.hi, *px);
    }
    return b;
  }
  // With distortion, straight edges bend and the extremes need not lie at the corners. A pixel sees the
  // hull only through an ideal point inside both the box of the points' ideal images (the undistorted
  // projection, corner-bounded) and the image's ideal extent: the rectangle R of the two's intersection.
  // The lens map is one-to-one on the extent (the fold rule), so the image of R is bounded by the image of
  // R's border, sampled at about half a pixel (at least 8, at most 512 points a side); the box of the
  // samples' images is padded by the longest step between neighbours, beyond which an arc of the border
  // between two samples cannot stray (it would have to turn by more than 120° within a pixel).
  Vec2 lo(kInf), hi(-kInf);
  for (const Vec3& p : points) {
    const Vec3 v = p - position_;
    const double z = glm::dot(v, forward_);
    if (!(z > 0)) return std::nullopt;
    const Vec2 ideal(glm::dot(v, right_) / z, -glm::dot(v, up_) / z);
    lo = glm::min(lo, ideal);
    hi = glm::max(hi, ideal);
  }
  lo = glm::max(lo, extent_.lo);
  hi = glm::min(hi, extent_.hi);
  if (lo.x > hi.x || lo.y > hi.y) return b;  // outside every ray of the image
  auto pixel = [&](const Vec2& ideal) {
    const Vec2 q = lens_->Distort(ideal);
    return Vec2(cx_ + focal_px_ * q.x, cy_ + focal_px_ * q.y);
  };
  const Vec2 corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  double step = 0;
  for (int side = 0; side < 4; ++side) {
    const Vec2 a = corners[side], e = corners[(side + 1) % 4];
    const int n = std::clamp(static_cast<int>(std::ceil(2 * glm::length(pixel(e) - pixel(a)))), 8, 512);
    Vec2 prev = pixel(a);
    for (int k = 0; k <= n; ++k) {
      const Vec2 px = k == 0 ? prev : pixel(glm::mix(a, e, double(k) / n));
      b.lo = glm::min(b.lo, px);
      b.hi = glm::max(b.hi, px);
      step = std::max(step, glm::length(px - prev));
      prev = px;
    }
  }
  b.lo -= Vec2(step);
  b.hi += Vec2(step);
  return b;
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

std::string CameraDistortionProblem(const CameraSpec& spec) {
  if (!spec.distortion) return "";
  CameraSpec pinhole = spec;
  pinhole.distortion.reset();
  return DistortionProblem(*spec.distortion, spec.width, spec.height, Camera(pinhole).focal_px());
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
