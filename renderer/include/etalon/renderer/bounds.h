// Axis-aligned bounding box, the cheapest shell of §5.3 (faces found analytically per primitive).
#pragma once

#include <algorithm>

#include "etalon/core/math.h"

namespace etalon {

struct Bounds3 {
  Vec3 lo{kInf, kInf, kInf};
  Vec3 hi{-kInf, -kInf, -kInf};

  static Bounds3 Infinite() { return {Vec3(-kInf), Vec3(kInf)}; }
  bool IsEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  bool IsBounded() const { return IsFinite(lo) && IsFinite(hi); }
  void Extend(const Vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void Extend(const Bounds3& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  Vec3 Center() const { return 0.5 * (lo + hi); }
  Vec3 Diagonal() const { return hi - lo; }
  bool Contains(const Vec3& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  Vec3 Corner(int i) const { return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}; }
  Bounds3 Expanded(double pad) const { return {lo - Vec3(pad), hi + Vec3(pad)}; }
};

inline Bounds3 Intersect(const Bounds3& a, const Bounds3& b) { return {glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)}; }
inline Bounds3 Union(const Bounds3& a, const Bounds3& b) { return {glm::min(a.lo, b.lo), glm::max(a.hi, b.hi)}; }

// Precomputed reciprocal direction for the slab test.
struct RayInv {
  Vec3 o, invD;
  explicit RayInv(const Ray& r) : o(r.o), invD(1.0 / r.d.x, 1.0 / r.d.y, 1.0 / r.d.z) {}
};

// Slab test: clips [t0, t1] to the box; false when the ray misses it within that range.
// NaN-safe: 0*inf (a ray in a slab plane) compares false and leaves the bound unchanged.
inline bool ClipToBounds(const Bounds3& b, const RayInv& r, double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    double tn = (b.lo[a] - r.o[a]) * r.invD[a];
    double tf = (b.hi[a] - r.o[a]) * r.invD[a];
    if (tn > tf) std::swap(tn, tf);
    // Robust slab test (Ize 2013): widen far by 2 ulp-ish so rays grazing a face are not lost.
    tf *= 1.0 + 4.0 * std::numeric_limits<double>::epsilon();
    t0 = tn > t0 ? tn : t0;
    t1 = tf < t1 ? tf : t1;
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace etalon
