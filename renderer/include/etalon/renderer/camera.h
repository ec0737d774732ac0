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
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "etalon/core/math.h"
#include "etalon/renderer/bounds.h"

namespace etalon {

enum class CameraModel : std::uint8_t { kPerspective, kOrthographic, kPushbroom, kPanoramic };

// OpenCV's lens distortion model (the coefficients cv::calibrateCamera returns), in normalised image
// coordinates (x, y) = ((u − cx)/f, (v − cy)/f) of the ideal pinhole: r² = x² + y²,
//   x' = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²),
//   y' = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y.
struct LensDistortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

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
  // True for the central projection through one point (screen shells and the view vector rely on it).
  bool IsPerspective() const { return spec_.model == CameraModel::kPerspective; }
  // True when the image of a box in front of the camera lies within the rectangle of its corners' images:
  // x and y are linear or linear-fractional in the point (perspective, orthographic, push-broom), whose
  // extremes over a polytope are at its vertices. Not for the panoramic camera's azimuth.
  bool CornerBoundedProjection() const { return spec_.model != CameraModel::kPanoramic; }
  // True when every primary ray starts at position() (perspective and panoramic).
  bool SingleCentre() const { return IsPerspective() || spec_.model == CameraModel::kPanoramic; }

  // Unit direction of the ray through the (continuous) pixel position (x, y).
  Vec3 Direction(double x, double y) const {
    if (IsPerspective()) return glm::normalize(focal_px_ * forward_ + (x - cx_) * right_ - (y - cy_) * up_);
    return PrimaryRay(x, y).d;
  }
  Ray PrimaryRay(double x, double y) const {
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
    return Ray{position_, glm::normalize(focal_px_ * forward_ + (x - cx_) * right_ - (y - cy_) * up_)};
  }

  // Pixel coordinates of a world point; nullopt when it is not in front of the camera (or, for a
  // panoramic camera, outside its sweep of ±π).
  std::optional<Vec2> Project(const Vec3& pWorld) const;

  // Unit vector from a visible point towards the receptor that sees it (the V of (1.4.9)).
  Vec3 ViewVector(const Vec3& p) const;

  // The camera with the same pose and focal length but another image size (the principal point moves
  // to the new centre, the field of view scales with the size).
  Camera Resized(int width, int height) const;

 private:
  CameraSpec spec_;
  int width_, height_;
  Vec3 position_, forward_, right_, up_;
  double focal_px_, cx_, cy_;
  double pixel_m_ = 0;  // orthographic pixel size
};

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
