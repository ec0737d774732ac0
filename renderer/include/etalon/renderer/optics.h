// Geometric optics of mirror and refracting surfaces (§3.5, §3.6; docs/optics.md): the reflected and
// refracted directions, the Fresnel split of a dielectric interface, and Bouguer–Lambert absorption.
#pragma once

#include <cmath>
#include <optional>

#include "etalon/core/math.h"
#include "etalon/renderer/lighting.h"

namespace etalon {

// Mirror direction of the unit ray direction d at a surface with unit normal n (either orientation):
// r = d − 2 (d·n) n (§3.5, z = 2N(S·N) − S with S = −d).
inline Vec3 ReflectDir(const Vec3& d, const Vec3& n) { return d - 2.0 * glm::dot(d, n) * n; }

// Refracted direction (Snell's law in vector form) of the unit ray direction d crossing from a medium of
// index n1 into one of index n2, at a surface whose unit normal n faces the incoming ray (d·n ≤ 0):
// with η = n1/n2, c = −d·n, k = 1 − η²(1 − c²),
//   t = η d + (η c − √k) n,
// a unit vector coplanar with d and n, with n1 sin θ1 = n2 sin θ2. nullopt when k < 0: total internal
// reflection. (The book's (3.5.1) is garbled by the OCR; this is the standard form, derived in docs/optics.md.)
inline std::optional<Vec3> RefractDir(const Vec3& d, const Vec3& n, double n1, double n2) {
  const double eta = n1 / n2;
  const double c = std::min(1.0, std::max(0.0, -glm::dot(d, n)));
  const double k = 1.0 - eta * eta * (1.0 - c * c);
  if (k < 0.0) return std::nullopt;
  return glm::normalize(eta * d + (eta * c - std::sqrt(k)) * n);
}

// Fresnel reflectance (unpolarised) of the interface n1 → n2 at incidence cos θ1 = c: FresnelDielectric
// with the relative index n2/n1. 1 beyond the critical angle (total internal reflection); the transmitted
// fraction is 1 − R.
inline double FresnelReflectance(double c, double n1, double n2) { return FresnelDielectric(c, n2 / n1); }

// Bouguer–Lambert attenuation e^(−α r) of light crossing a path of length r in a medium of absorption
// coefficient α (1/length), per channel (§3.6).
inline Rgb BouguerLambert(const Rgb& alpha, double r) {
  return {std::exp(-alpha.r * r), std::exp(-alpha.g * r), std::exp(-alpha.b * r)};
}

}  // namespace etalon
