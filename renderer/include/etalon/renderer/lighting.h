// Light sources of a scene (§1.2, §1.3) and the brightness model (1.4.9).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "etalon/core/math.h"
#include "etalon/renderer/atmosphere.h"
#include "etalon/renderer/material.h"

namespace etalon {

// The sun: a parallel source (§1.3). `irradiance` is on a surface facing the sun, per colour channel.
struct SunLight {
  Vec3 dirToSun{0, 0, 1};  // unit vector towards the sun
  Rgb irradiance{1.0};
};

// The sky dome (§1.2.3, §1.3). Uniform (the book): radiance L_sky, horizontal irradiance E = π L_sky, and a
// patch tilted by γ from horizontal receives E (1 + cos γ)/2. With a `distribution` (a CIE standard sky)
// `radiance` is the uniform-equivalent radiance E_h/π: the sky towards ω is radiance·RadianceScale(ω) and
// a patch with normal n receives E_h·TiltFactor(n).
struct SkyLight {
  Rgb radiance{0.0};
  std::shared_ptr<const SkyDistribution> distribution;  // null: uniform
  bool IsOn() const { return radiance.r > 0 || radiance.g > 0 || radiance.b > 0; }
};

// Extinction and airlight along the line of sight (§1.7): a point at distance R is seen with radiance
// L e^(−βR) + L_air (1 − e^(−βR)) — the Bouguer–Lambert law plus the haze's own radiance, which tends to
// L_air (the horizon sky) for distant points.
struct Haze {
  Rgb beta{0.0};      // extinction coefficient per scene length unit, per channel
  Rgb airlight{0.0};  // L_air
  bool IsOn() const { return beta.r > 0 || beta.g > 0 || beta.b > 0; }
  Rgb Apply(const Rgb& L, double distance) const {
    Rgb out;
    for (int c = 0; c < 3; ++c) {
      const double t = std::exp(-beta[c] * distance);
      out[c] = L[c] * t + airlight[c] * (1.0 - t);
    }
    return out;
  }
};

// A point source with the indicatrix I(q) = I₀ q^m, q = cos ε the angle from its axis (§1.2.2);
// m = 0 is isotropic. Irradiance at distance r and incidence α: E = I(q) cos α / r² (1.2.12).
struct PointLight {
  Vec3 position{0.0};
  Rgb intensity{1.0};  // I₀ per channel
  Vec3 axis{0, 0, -1};
  double exponent = 0.0;  // m
  // Total flux 2π I₀/(m + 1) for a source radiating into the half-space around its axis (m > 0).
  Rgb Flux() const { return intensity * (2.0 * kPi / (exponent + 1.0)); }
  double Indicatrix(double q) const { return exponent == 0.0 ? 1.0 : (q > 0.0 ? std::pow(q, exponent) : 0.0); }
};

struct Lighting {
  std::optional<SunLight> sun;
  SkyLight sky;
  std::vector<PointLight> points;
  // Light reflected by the ground onto non-horizontal surfaces: the ground's radiance ρ_g E_gh / π (E_gh its
  // unshadowed horizontal irradiance); a patch tilted by γ receives π·groundRadiance·(1 − cos γ)/2.
  // 0: off.
  Rgb groundRadiance{0.0};
  Haze haze;
  bool HasGroundLight() const { return groundRadiance.r > 0 || groundRadiance.g > 0 || groundRadiance.b > 0; }
};

// Fresnel reflectance of a smooth dielectric (refractive index `ior`, from air) at incidence cos θ = c, for
// unpolarised light: ½ (r_s² + r_p²) with r_s = (c − n c_t)/(c + n c_t), r_p = (n c − c_t)/(n c + c_t),
// Snell's n sin θ_t = sin θ. 1 beyond total internal reflection (ior < 1).
inline double FresnelDielectric(double c, double ior) {
  c = std::clamp(c, 0.0, 1.0);
  const double st2 = (1.0 - c * c) / (ior * ior);
  if (st2 >= 1.0) return 1.0;
  const double ct = std::sqrt(1.0 - st2);
  const double rs = (c - ior * ct) / (c + ior * ct), rp = (ior * c - ct) / (ior * c + ct);
  return 0.5 * (rs * rs + rp * rp);
}
// Schlick's approximation F₀ + (1 − F₀)(1 − c)⁵, F₀ = ((n − 1)/(n + 1))².
inline double FresnelSchlick(double c, double ior) {
  const double f0 = (ior - 1.0) * (ior - 1.0) / ((ior + 1.0) * (ior + 1.0));
  const double x = 1.0 - std::clamp(c, 0.0, 1.0);
  return f0 + (1.0 - f0) * x * x * x * x * x;
}

// Radiance leaving a surface point towards the viewer under one source (the bracket of (1.4.9)):
// (E/π) [r_d + r_s (V·S)^n + r_retro (U·V)^p] (U·N), where U is the unit direction to the source,
// S = 2(N·U)N − U its mirror direction and V the unit direction to the viewer. `irradianceNormal` is the
// source's irradiance on a surface facing it.
inline Rgb DirectRadiance(const Material& m, const Vec3& n, const Vec3& v, const Vec3& u, const Rgb& irradianceNormal) {
  const double cosI = glm::dot(n, u);
  if (!(cosI > 0.0)) return Rgb(0.0);
  double lobe = 0.0;
  if (m.HasSpecular()) {
    const Vec3 s = 2.0 * cosI * n - u;
    const double cs = glm::dot(s, v);
    if (cs > 0.0) {
      if (m.fresnel == Fresnel::kNone) {
        lobe += m.specular * std::pow(cs, m.shininess);
      } else {
        // (1.4.13): r_s = ½ (n + 1) ρ_s(θ) / cos θ, so the lobe's share of the bracket times cos θ is
        // ½ (n + 1) ρ_s(θ) (V·S)^n; `lobe` is multiplied by cos θ below.
        const double rho =
            m.fresnel == Fresnel::kDielectric ? FresnelDielectric(cosI, m.ior) : FresnelSchlick(cosI, m.ior);
        lobe += m.specular * 0.5 * (m.shininess + 1.0) * rho * std::pow(cs, m.shininess) / cosI;
      }
    }
  }
  if (m.HasRetro()) {
    const double cr = glm::dot(u, v);
    if (cr > 0.0) lobe += m.retro * std::pow(cr, m.retroExponent);
  }
  return irradianceNormal * ((m.albedo + Rgb(lobe)) * (cosI / kPi));
}

// The sky term of (1.4.9): ½ r_a [1 + N·N_z] L_sky for the uniform sky, r_a L_sky TiltFactor(N) for a
// CIE sky.
inline Rgb SkyRadiance(const Material& m, const Vec3& n, const SkyLight& sky) {
  const double tilt = sky.distribution ? sky.distribution->TiltFactor(n) : 0.5 * (1.0 + n.z);
  return m.albedo * sky.radiance * tilt;
}

// The sky seen along a ray that hits nothing.
inline Rgb SkyBackground(const SkyLight& sky, const Vec3& dir) {
  return sky.distribution ? sky.radiance * sky.distribution->RadianceScale(glm::normalize(dir)) : sky.radiance;
}

// Ground-reflected light on a surface with normal n: r_a L_g (1 − N·N_z)/2 (zero on horizontal faces).
inline Rgb GroundReflectedRadiance(const Material& m, const Vec3& n, const Lighting& lighting) {
  return m.albedo * lighting.groundRadiance * (0.5 * (1.0 - n.z));
}

// The appendix's subroutine E2 (book, Appendix): the simplified brightness of a point with diffuse
// coefficient a and specular reflectance r under the sun and a uniform sky,
//   b = t·ez·r·cb^n [only if cb > 0.05] + a·et·½(1 + cg) + ed·ca·a·t,
// with ca = N·S (to the sun), cb = cosine between the view direction and the mirrored sun ray, cg = N·N_z,
// t = 1 lit, 0 in shadow; ed, ez, et are the relative ranges of diffuse, specular and shadow (sky) light,
// normalised so ed + ez + et = 1. A point facing away from the sun (ca ≤ 0) counts as shadowed.
inline double E2Brightness(double ca, double cb, int n, double cg, double a, double r, double ed, double ez, double et,
                           bool lit) {
  const double t = lit && ca > 0.0 ? 1.0 : 0.0;
  double b = a * et * 0.5 * (1.0 + cg) + ed * ca * a * t;
  if (cb > 0.05) {
    double c = 1.0;
    for (int k = 0; k < n; ++k) c *= cb;
    b += t * ez * r * c;
  }
  return b;
}

}  // namespace etalon
