// Vector types and small numeric helpers of the renderer.
//
// Geometry is double precision: scenes may sit 1e5 m from the origin while features are millimetres,
// and the ray kernels were measured to cost only ~15% more in double than in float (docs/benchmarks.md).
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <limits>

namespace etalon {

using Vec3 = glm::dvec3;
using Vec2 = glm::dvec2;
using Mat3 = glm::dmat3;
using Mat4 = glm::dmat4;
using Rgb = glm::dvec3;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline double Radians(double deg) { return deg * (kPi / 180.0); }
inline double Degrees(double rad) { return rad * (180.0 / kPi); }

inline bool IsFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

inline double MaxAbsComponent(const Vec3& v) {
  return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
}

// A unit vector perpendicular to `n` (n need not be unit).
inline Vec3 AnyPerpendicular(const Vec3& n) {
  Vec3 a = std::fabs(n.x) < 0.9 * glm::length(n) ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return glm::normalize(glm::cross(n, a));
}

// The rotation by `angle` radians about the unit vector `axis`, right-handed (Rodrigues' formula).
inline Mat3 RotationAbout(const Vec3& axis, double angle) {
  Mat3 k(0.0);  // the cross-product matrix of axis (glm is column-major: k[col][row])
  k[1][0] = -axis.z;
  k[2][0] = axis.y;
  k[0][1] = axis.z;
  k[2][1] = -axis.x;
  k[0][2] = -axis.y;
  k[1][2] = axis.x;
  return Mat3(1.0) + std::sin(angle) * k + (1 - std::cos(angle)) * k * k;
}

struct Ray {
  Vec3 o;  // origin
  Vec3 d;  // direction (not necessarily unit; t is measured in units of |d|)
  Vec3 At(double t) const { return o + t * d; }
};

}  // namespace etalon
