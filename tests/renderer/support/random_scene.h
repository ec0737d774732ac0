// Random primitives, models and their CSG trees for the scene-level NaN/inf sweep: every kind, random
// affine placements (mirrors included), random materials.
#pragma once

#include <cstdint>
#include <random>

#include "etalon/renderer/primitive.h"
#include "etalon/renderer/scene.h"

namespace etalon::stress {

struct SceneRng {
  std::mt19937_64 g;
  explicit SceneRng(std::uint64_t s) : g(s) {}
  double U(double a = 0, double b = 1) {
    return a + (b - a) * static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0);
  }
  int I(int n) { return static_cast<int>(g() % static_cast<std::uint64_t>(n)); }
  Vec3 V(double r) { return {U(-r, r), U(-r, r), U(-r, r)}; }
  Vec3 Unit() {
    for (;;) {
      const Vec3 v = V(1);
      const double l = glm::length(v);
      if (l > 1e-3 && l <= 1) return v / l;
    }
  }
};

// A random primitive of any kind, randomly placed (degenerate draws are drawn again).
Primitive RandomPrimitive(SceneRng& r);

// A random model: a random material and a random CSG tree of depth ≤ 3 over random primitives.
Model RandomModel(SceneRng& r);

}  // namespace etalon::stress
