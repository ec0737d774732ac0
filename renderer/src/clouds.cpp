#include "etalon/renderer/clouds.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace etalon {

double Cloud::Texture(const Vec3& p) const {
  double sx = 0.0, sy = 0.0, sumC = 0.0, c = 1.0, f = frequency;
  for (int i = 0; i < terms; ++i) {
    // Phases (§6.5.2, after Gardner): the X series is perturbed by Y and Z, the Y series by X and Z (the
    // printed text repeats the X phase for Y — an OCR slip, see docs/optics.md).
    const double phx = 0.5 * kPi * std::sin(0.5 * f * p.y) + kPi * std::sin(0.5 * f * p.z);
    const double phy = 0.5 * kPi * std::sin(0.5 * f * p.x) + kPi * std::sin(0.5 * f * p.z);
    sx += c * std::sin(f * p.x + phx) + contrast;
    sy += c * std::sin(f * p.y + phy) + contrast;
    sumC += c;
    c *= 1.0 / std::sqrt(2.0);
    f *= 2.0;
  }
  const double top = terms * contrast + sumC;  // the largest value of each sum
  const double T = sx * sy / (top * top);
  return std::clamp(T, 0.0, 1.0);
}

double Cloud::Transparency(double T, double g) const {
  if (!(g > 0.0)) return 1.0;
  const double a = 1.0 - (T - thresholdCentre - (thresholdEdge - thresholdCentre) * (1.0 - g)) / range;
  return std::clamp(a, 0.0, 1.0);
}

double CloudG(const CloudEllipsoid& e, const Vec3& p) {
  const Vec3 q = (p - e.center) / e.radii;
  return 1.0 - glm::dot(q, q);
}

std::optional<CloudCrossing> CrossCloud(const CloudEllipsoid& e, const Vec3& o, const Vec3& d) {
  // In the ellipsoid's normalised frame the ellipsoid is the unit sphere: |q + t w|² = 1.
  const Vec3 q = (o - e.center) / e.radii, w = d / e.radii;
  const double A = glm::dot(w, w), B = glm::dot(q, w), C = glm::dot(q, q) - 1.0;
  const double disc = B * B - A * C;
  if (!(disc > 0.0) || !(A > 0.0)) return std::nullopt;
  const double s = std::sqrt(disc);
  // Roots without cancellation: t = (−B ∓ s)/A, or C/(−B ± s).
  const double qq = B > 0.0 ? -(B + s) : -(B - s);
  double t0 = qq / A, t1 = C / qq;
  if (t0 > t1) std::swap(t0, t1);
  if (!(t1 > 0.0)) return std::nullopt;  // behind the origin
  CloudCrossing c;
  c.tEntry = std::max(0.0, t0);
  c.tDeep = std::max(0.0, -B / A);
  const Vec3 deep = q + c.tDeep * w;
  c.g = 1.0 - glm::dot(deep, deep);
  if (!(c.g > 0.0)) return std::nullopt;
  return c;
}

CloudLayer::CloudLayer(const std::vector<Cloud>& clouds, const Lighting& lighting)
    : clouds_(clouds), lighting_(lighting), sunUp_(lighting.sun && lighting.sun->dirToSun.z > 0.0) {}

double CloudLayer::SunTransmittance(const Vec3& p, const Vec3& u, int skipCloud) const {
  double T = 1.0;
  for (size_t k = 0; k < clouds_.size(); ++k) {
    if (static_cast<int>(k) == skipCloud) continue;
    const Cloud& cl = clouds_[k];
    for (const CloudEllipsoid& e : cl.ellipsoids) {
      const auto c = CrossCloud(e, p, u);
      if (!c) continue;
      T *= cl.Transparency(cl.Texture(p + c->tDeep * u), c->g);
      if (T == 0.0) return 0.0;
    }
  }
  return T;
}

Rgb CloudLayer::Composite(const Vec3& o, const Vec3& d, double tMax, const Rgb& behind) const {
  struct Layer {
    double t;
    int order;
    double a;
    Rgb L;
  };
  Layer layers[kMaxCloudEllipsoids];
  int m = 0, order = 0;
  Rgb out = behind;
  for (size_t k = 0; k < clouds_.size(); ++k) {
    const Cloud& cl = clouds_[k];
    for (const CloudEllipsoid& e : cl.ellipsoids) {
      ++order;
      const auto c = CrossCloud(e, o, d);
      if (!c || !(c->tEntry < tMax)) continue;
      const double T = cl.Texture(o + c->tDeep * d);
      const double a = cl.Transparency(T, c->g);
      if (a >= 1.0) continue;
      // The cloud's radiance at its visible point X_B (the entry), outward normal n.
      const Vec3 xb = o + c->tEntry * d;
      const Vec3 n = glm::normalize((xb - e.center) / (e.radii * e.radii));
      Rgb Ld = lighting_.sky.radiance * (0.5 * (1.0 + n.z));
      Rgb white = lighting_.sky.radiance;
      if (sunUp_) {
        const Vec3& u = lighting_.sun->dirToSun;
        const Rgb E = lighting_.sun->irradiance / kPi;
        white += E;
        const double cosI = glm::dot(n, u);
        if (cosI > 0.0) Ld += E * (cosI * SunTransmittance(xb, u, static_cast<int>(k)));
      }
      const Layer layer{c->tEntry, order, a,
                        cl.albedo * ((1.0 - cl.textureShare) * Ld + (cl.textureShare * T) * white)};
      // Insertion by (entry, order): front to back, deterministic. (At most kMaxCloudEllipsoids in a scene.)
      int i = m++;
      while (i > 0 &&
             (layers[i - 1].t > layer.t || (layers[i - 1].t == layer.t && layers[i - 1].order > layer.order))) {
        layers[i] = layers[i - 1];
        --i;
      }
      layers[i] = layer;
    }
  }
  for (int i = m - 1; i >= 0; --i) out = layers[i].a * out + (1.0 - layers[i].a) * layers[i].L;
  return out;
}

}  // namespace etalon
