// Lens distortion (camera.distortion, docs/optics.md "Lens distortion"): OpenCV's model, the coefficients
// cv::calibrateCamera returns, in the normalised image coordinates (x, y) = ((u − cx)/f, (v − cy)/f) of the
// ideal pinhole, x right and y down: with r² = x² + y²,
//   x' = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²),
//   y' = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y.
// (x, y) is where the ray would meet the image without the lens's distortion (ideal), (x', y') where it
// does (distorted, the pixel). Besides the map: its Jacobian, its inverse, and the rule that refuses
// coefficients that make no lens over the image: a map that folds (is not one-to-one) or stretches it
// beyond any real lens.
#pragma once

#include <optional>
#include <string>

#include "etalon/core/math.h"

namespace etalon {

// The inverse's tolerance: |D(ideal) − distorted| ≤ 1e-12 in each normalised coordinate (1e-9 px at a focal
// length of 1000 px), within at most kUndistortIterations Newton steps.
inline constexpr double kUndistortTolerance = 1e-12;
inline constexpr int kUndistortIterations = 50;
// The most a distortion may stretch or shrink the image locally (the eigenvalues of its Jacobian lie in
// [1/10, 10]): real lenses stay within a few tens of per cent; beyond a factor of 10 the coefficients are
// not a lens's (a mistyped exponent, another unit).
inline constexpr double kMaxDistortionScale = 10;

struct LensDistortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

  // The model's Jacobian ∂(x', y')/∂(x, y), which is symmetric (∂x'/∂y = ∂y'/∂x): the map is the gradient
  // of a potential, so where the Jacobian is positive definite on a convex region the map is one-to-one
  // there (a strictly convex potential has an injective gradient).
  struct Jacobian {
    double xx, xy, yy;
    double Det() const { return xx * yy - xy * xy; }
  };
  struct Inverse {
    Vec2 ideal;      // always finite: the best Newton iterate
    bool converged;  // within kUndistortTolerance
  };

  bool IsNone() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }

  // Ideal → distorted (normalised coordinates).
  Vec2 Distort(const Vec2& ideal) const {
    const double x = ideal.x, y = ideal.y, r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
  }
  Jacobian JacobianAt(const Vec2& ideal) const;
  // d(r·(1 + k1 r² + k2 r⁴ + k3 r⁶))/dr: how the radial part stretches the image along a radius.
  double RadialSlope(double r) const {
    const double r2 = r * r;
    return 1 + r2 * (3 * k1 + r2 * (5 * k2 + r2 * 7 * k3));
  }
  // Distorted → ideal: Newton's method from the distorted point, each step halved until it reduces the
  // residual (so it never diverges), stopped at kUndistortTolerance or kUndistortIterations.
  Inverse Undistort(const Vec2& distorted) const;
};

// The rectangle of ideal normalised coordinates that holds every ray of a width × height image of focal
// length focal_px pixels with the principal point at its centre: the bounding box of the inverse of 64
// points on each side of the image's border, grown on every side by the larger of the longest step between
// consecutive points and 1/32 of its larger side. nullopt when the inverse fails at a border point.
struct IdealExtent {
  Vec2 lo, hi;
};
std::optional<IdealExtent> IdealImageExtent(const LensDistortion& d, int width, int height, double focal_px);

// Why `d` is no lens over that image, phrased for the user ("" when it is one). Absurd is: the inverse fails
// at a point of the image's border or of a 33 × 33 grid over the image; or, over the image's ideal extent
// (IdealImageExtent), the radial slope is ≤ 0 for a radius up to the extent's corner (1025 radii), or, on a
// 129 × 129 grid, an eigenvalue of the Jacobian is ≤ 0 (it is not positive definite, its determinant may be
// ≤ 0: the map folds) or outside [1/kMaxDistortionScale, kMaxDistortionScale].
std::string DistortionProblem(const LensDistortion& d, int width, int height, double focal_px);

}  // namespace etalon
