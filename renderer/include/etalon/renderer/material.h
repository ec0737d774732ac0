// Optical properties of a surface (§1.4): the brightness coefficients of (1.4.9).
#pragma once

#include <cstdint>

#include "etalon/core/math.h"

namespace etalon {

// Angular dependence of the specular lobe (§1.4, (1.4.13)): none (the constant peak coefficient r_s of
// (1.4.9)), or Fresnel's reflectance of a smooth dielectric of refractive index `ior`, exact for unpolarised
// light or Schlick's approximation, as ρ_s(θ) in r_s = ½ (n + 1) ρ_s / cos θ.
enum class Fresnel : std::uint8_t { kNone, kSchlick, kDielectric };

struct Material {
  Rgb albedo{0.7};                   // r_d, diffuse brightness coefficient (also r_a for sky light)
  double specular = 0.0;             // r_s, peak specular brightness coefficient (0: matte, the lobe is skipped)
  double shininess = 40.0;           // n of cos^n β, the specular lobe's sharpness (book: 10…200)
  double retro = 0.0;                // r_retro, peak retro-reflection coefficient
  double retroExponent = 10;         // p of the retro lobe
  double mirror = 0.0;               // ρ_m, reflectance of an ideal mirror component (§3.5; docs/optics.md)
  double transparency = 0.0;         // τ, the fraction of the surface that is a clear dielectric (§3.5)
  double ior = 1.5;                  // index of refraction of the body's medium
  Rgb absorption{0.0};               // Bouguer–Lambert coefficient α per channel, 1/(scene length unit) (§3.6)
  Fresnel fresnel = Fresnel::kNone;  // with Fresnel, `specular` scales ρ_s(θ) (1 = a smooth surface)

  bool HasSpecular() const { return specular > 0.0; }
  bool HasRetro() const { return retro > 0.0; }
  // The surface spawns secondary rays (the ray tree, renderer/src/ray_tree.h).
  bool IsOptical() const { return mirror > 0.0 || transparency > 0.0; }
};

}  // namespace etalon
