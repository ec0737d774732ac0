// Cumulus clouds (§6.5.2; docs/optics.md): bodies made of ellipsoids whose transparency rises towards
// their edge, modulated by Gardner's texture function. Clouds are not objects (no id, no depth): they are
// blended over whatever a ray sees behind them and they attenuate the sun's rays (soft cast shadows).
#pragma once

#include <optional>
#include <vector>

#include "etalon/core/limits.h"  // kMaxCloudEllipsoids: scene_io checks it
#include "etalon/core/math.h"
#include "etalon/renderer/lighting.h"

namespace etalon {

struct CloudEllipsoid {
  Vec3 center{0.0};
  Vec3 radii{1.0};  // semi-axes along x, y, z
};

struct Cloud {
  std::vector<CloudEllipsoid> ellipsoids;
  Rgb albedo{0.9};            // brightness coefficient of the cloud's surface (diffuse)
  double textureShare = 0.3;  // t: the share of the textured term t·T in the cloud's radiance
  // Gardner's texture T(X, Y, Z) = k Σᵢ [Cᵢ sin(f_Xᵢ X + φ_Xᵢ) + T₀] · Σᵢ [Cᵢ sin(f_Yᵢ Y + φ_Yᵢ) + T₀],
  // f_{i+1} = 2 fᵢ, C_{i+1} = Cᵢ/√2, C₁ = 1, k so that max T = 1.
  int terms = 4;                 // n
  double frequency = 0.5;        // f₁ (radians per scene length unit) for X and Y
  double contrast = 0.8;         // T₀ (must be ≥ Σ Cᵢ / n so that T ≥ 0)
  double thresholdCentre = 0.0;  // T₁
  double thresholdEdge = 0.5;    // T₂
  double range = 0.3;            // D

  // T at a point, in [0, 1].
  double Texture(const Vec3& p) const;
  // The transparency a = 1 − {T(P) − T₁ − (T₂ − T₁)[1 − g(P)]}/D clamped to [0, 1], g the normalised ellipsoid
  // function (1 at the centre, 0 on the surface) at the ray's deepest point P; 1 where g ≤ 0.
  double Transparency(double T, double g) const;
};

// The normalised ellipsoid function g(p) = 1 − |(p − c)/r|² (the book's Q(p)/Q(centre)).
double CloudG(const CloudEllipsoid& e, const Vec3& p);

// A ray's passage through one ellipsoid, for t ≥ 0 along the unit direction d from o.
struct CloudCrossing {
  double tEntry = 0;  // where the ray enters (0 when it starts inside)
  double tDeep = 0;   // the deepest point: the foot of the perpendicular from the centre in the ellipsoid's
                      // normalised frame (the book's P⊥ for a sphere), limited to t ≥ 0
  double g = 0;       // g at the deepest point (> 0: the ray crosses)
};
// nullopt when the ray misses the ellipsoid or it lies behind the origin.
std::optional<CloudCrossing> CrossCloud(const CloudEllipsoid& e, const Vec3& o, const Vec3& d);

// All the scene's clouds, lit by its sun and sky.
class CloudLayer {
 public:
  CloudLayer(const std::vector<Cloud>& clouds, const Lighting& lighting);

  // The fraction of the sun's light reaching p along the unit direction u through all clouds: the product
  // of the transparencies a of the ellipsoids crossed (`skipCloud`: a cloud not counted, −1: none).
  double SunTransmittance(const Vec3& p, const Vec3& u, int skipCloud = -1) const;

  // What a ray from o along the unit direction d sees when it meets, at distance tMax (∞: nothing), a
  // point of radiance `behind`: the clouds in front blended over it, front to back,
  //   L = a L_behind + (1 − a) L_cloud,
  // L_cloud = (1 − t) r [L_sky (1 + n_z)/2 + (E/π) max(0, n·u) · (sun transmittance of the other clouds)]
  //           + t T r (E/π + L_sky),
  // at the entry point with the ellipsoid's outward normal n (the book's E with s = 0, the texture term
  // referred to a white surface facing the sun).
  Rgb Composite(const Vec3& o, const Vec3& d, double tMax, const Rgb& behind) const;

 private:
  const std::vector<Cloud>& clouds_;
  const Lighting& lighting_;
  bool sunUp_ = false;
};

}  // namespace etalon
