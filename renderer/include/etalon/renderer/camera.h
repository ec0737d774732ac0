// The receptor model of §3.1/§5.1: a frame camera with I×J point receptors on a screen at focal distance f
// from the centre of projection. Pixel (0,0) is top-left, x right, y down, pixel centres at integer
// coordinates; the principal point is the image centre ((W−1)/2, (H−1)/2), which is the book's
// x_ij = −c′(j − J/2 − 1/2), y_ij = d′(I/2 − i + 1/2) written 0-based.
//
// Besides the frame (central-projection) camera, the book's other image geometries (§1.5, and the
// scanning systems of aerial survey): the parallel (orthographic) projection and its isometric view,
// the slit (push-broom) camera — one line of receptors, each image row taken from the next position of a
// moving platform — and the panoramic camera, whose columns sweep an azimuth angle about the image's up
// axis (a cylindrical image surface).
//
// The perspective camera may have lens distortion (camera.distortion, lens_distortion.h): a pixel is then a
// distorted image position, and its ray goes through the ideal (pinhole) position the lens model maps to it.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "etalon/core/math.h"
#include "etalon/renderer/bounds.h"
#include "etalon/renderer/lens_distortion.h"

namespace etalon {

enum class CameraModel : std::uint8_t { kPerspective, kOrthographic, kPushbroom, kPanoramic };

struct CameraSpec {
  CameraModel model = CameraModel::kPerspective;
  double viewWidth_m = 0;    // orthographic: the width of the view (the pixel size is viewWidth_m / width)
  double lineSpacing_m = 0;  // push-broom: platform travel between successive rows (along the image up)
  Vec3 position{0, 0, 10};
  Vec3 lookAt{0, 0, 0};
  Vec3 up{0, 0, 1};
  int width = 640;
  int height = 480;
  double focalLength_mm = 16;
  double pixelPitch_um = 5;
  std::optional<double> hfov_deg;            // when set, overrides focal length + pitch
  std::optional<LensDistortion> distortion;  // camera.distortion (perspective only); absent: none
};

// A rectangle of pixel positions, [lo, hi] (empty when lo > hi).
struct PixelBounds {
  Vec2 lo{kInf, kInf}, hi{-kInf, -kInf};
  bool IsEmpty() const { return lo.x > hi.x || lo.y > hi.y; }
};

class Camera {
 public:
  Camera() : Camera(CameraSpec{}) {}
  explicit Camera(const CameraSpec& spec);

  int width() const { return width_; }
  int height() const { return height_; }
  const Vec3& position() const { return position_; }
  const Vec3& forward() const { return forward_; }
  const Vec3& right() const { return right_; }
  const Vec3& up() const { return up_; }  // image "up" (−y direction)
  double focal_px() const { return focal_px_; }
  const CameraSpec& spec() const { return spec_; }

  CameraModel model() const { return spec_.model; }
  // True for the central projection through one point (screen shells and the view vector rely on it),
  // with or without lens distortion.
  bool IsPerspective() const { return spec_.model == CameraModel::kPerspective; }
  // True when the perspective camera has lens distortion (camera.distortion with a coefficient ≠ 0): a pixel
  // is then a distorted image position, its ray goes through the ideal (undistorted) one.
  bool Distorted() const { return lens_.has_value(); }
  // True when the image of a box in front of the camera lies within the rectangle of its corners' images:
  // x and y are linear or linear-fractional in the point (perspective, orthographic, push-broom), whose
  // extremes over a polytope are at its vertices. Not for the panoramic camera's azimuth, nor with lens
  // distortion, which bends straight edges (HullImageBounds bounds those images).
  bool CornerBoundedProjection() const { return spec_.model != CameraModel::kPanoramic && !lens_; }
  // True when every primary ray starts at position() (perspective and panoramic).
  bool SingleCentre() const { return IsPerspective() || spec_.model == CameraModel::kPanoramic; }

  // Unit direction of the ray through the (continuous) pixel position (x, y).
  Vec3 Direction(double x, double y) const {
    if (pinhole_) return glm::normalize(focal_px_ * forward_ + (x - cx_) * right_ - (y - cy_) * up_);
    return PrimaryRay(x, y).d;
  }
  Ray PrimaryRay(double x, double y) const {
    // The undistorted perspective camera first, with one test: the renderer's common case stays as fast.
    if (pinhole_) return Ray{position_, glm::normalize(focal_px_ * forward_ + (x - cx_) * right_ - (y - cy_) * up_)};
    switch (spec_.model) {
      case CameraModel::kPerspective:
        break;
      case CameraModel::kOrthographic:
        return Ray{position_ + ((x - cx_) * right_ - (y - cy_) * up_) * pixel_m_, forward_};
      case CameraModel::kPushbroom:
        return Ray{position_ - (y - cy_) * spec_.lineSpacing_m * up_,
                   glm::normalize(focal_px_ * forward_ + (x - cx_) * right_)};
      case CameraModel::kPanoramic: {
        const double phi = (x - cx_) / focal_px_;
        return Ray{position_,
                   glm::normalize(focal_px_ * (std::cos(phi) * forward_ + std::sin(phi) * right_) - (y - cy_) * up_)};
      }
    }
    return Ray{position_, DistortedDirection(x, y)};
  }

  // Pixel coordinates of a world point; nullopt when it is not in front of the camera (or, for a
  // panoramic camera, outside its sweep of ±π; with lens distortion, outside the image's ideal extent, where
  // the lens model means nothing and no pixel sees it).
  std::optional<Vec2> Project(const Vec3& pWorld) const;

  // A rectangle of pixel positions that holds every pixel whose primary ray meets the convex hull of
  // `points` (the box of its image, up to a conservative pad with distortion); empty when no pixel can see
  // it; nullopt when there is no such cheap bound (a point not in front of the camera, the panoramic camera).
  std::optional<PixelBounds> HullImageBounds(std::span<const Vec3> points) const;

  // Unit vector from a visible point towards the receptor that sees it (the V of (1.4.9)).
  Vec3 ViewVector(const Vec3& p) const;

  // The camera with the same pose, focal length and lens distortion but another image size (the principal
  // point moves to the new centre, the field of view scales with the size).
  Camera Resized(int width, int height) const;

 private:
  CameraSpec spec_;
  int width_, height_;
  Vec3 position_, forward_, right_, up_;
  double focal_px_, cx_, cy_;
  double pixel_m_ = 0;                  // orthographic pixel size
  bool pinhole_ = false;                // perspective without distortion
  std::optional<LensDistortion> lens_;  // set when the spec's distortion has a coefficient ≠ 0
  IdealExtent extent_{};                // with lens_: the ideal normalised coordinates of the image's rays

  // The ray direction through distorted pixel (x, y): through the ideal point the lens model inverts it to.
  Vec3 DistortedDirection(double x, double y) const;
};

// Why the spec's lens distortion is no lens over its image (DistortionProblem with the spec's size and focal
// length); "" when it is one or there is none.
std::string CameraDistortionProblem(const CameraSpec& spec);

// §5.1 auto-framing: the pixel pitch d = E / (m (I − 1)) that makes an object of bounding diameter E,
// seen at distance `range` along the principal ray, fill the fraction m of an I-pixel frame; returned as
// the horizontal field of view (degrees) of an I-pixel-wide camera.
double AutoFrameHfovDeg(double diameter, double range, int pixels, double fill = 0.9);

// §5.1 auto-framing of a camera spec: aims it at the centre of `target` (the object's box, with its
// shadow if wanted) and sets hfov so that the bounding sphere fills `fill` of the smaller image side.
CameraSpec AutoFrame(const CameraSpec& spec, const Bounds3& target, double fill = 0.9);

// §5.1 Nyquist rule: the largest ground sample distance (m per pixel) that resolves a detail of size
// `detail` on a surface tilted by `tilt_deg` from facing the camera: detail·cos(tilt)/2.
double NyquistSampleDistance(double detail, double tilt_deg);

}  // namespace etalon
