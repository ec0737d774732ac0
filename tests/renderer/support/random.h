// The stress tests' random numbers. std::mt19937_64 is specified bit-exactly; only the helpers below turn
// it into numbers, so a seed gives the same primitives and rays on every platform. (The project's
// etalon::Rng would do as well, but the stress suites' seeds and bounds were fixed with this one.)
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "renderer/support/ld_math.h"

namespace etalon::stress {

// The stress suites' fixed seed; each primitive, ray batch and scene derives its own from it.
inline constexpr std::uint64_t kSeed = 20240611;

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  LD U() { return static_cast<LD>(g() >> 11) * (1.0L / 9007199254740992.0L); }  // [0, 1)
  LD U(LD a, LD b) { return a + (b - a) * U(); }
  LD LogU(LD e0, LD e1) { return std::pow(10.0, static_cast<double>(U(e0, e1))); }  // generation needs no LD trig
  int I(int n) { return static_cast<int>(g() % static_cast<std::uint64_t>(n)); }
  LD Sign() { return (g() & 1) ? 1.0L : -1.0L; }
  L3 UnitVec() {
    for (;;) {
      const L3 v{U(-1, 1), U(-1, 1), U(-1, 1)};
      const LD n2 = Dot(v, v);
      if (n2 > 1e-4L && n2 <= 1) return v / std::sqrt(n2);
    }
  }
  L3 InBall() {
    for (;;) {
      const L3 v{U(-1, 1), U(-1, 1), U(-1, 1)};
      if (Dot(v, v) <= 1) return v;
    }
  }
  // A uniformly random rotation (a random unit quaternion).
  M3 Rotation() {
    LD q[4];
    LD n = 0;
    do {
      n = 0;
      for (LD& c : q) {
        c = U(-1, 1);
        n += c * c;
      }
    } while (n > 1 || n < 1e-4L);
    n = std::sqrt(n);
    for (LD& c : q) c /= n;
    const LD w = q[0], x = q[1], y = q[2], z = q[3];
    M3 r;
    r.m[0][0] = 1 - 2 * (y * y + z * z);
    r.m[0][1] = 2 * (x * y - w * z);
    r.m[0][2] = 2 * (x * z + w * y);
    r.m[1][0] = 2 * (x * y + w * z);
    r.m[1][1] = 1 - 2 * (x * x + z * z);
    r.m[1][2] = 2 * (y * z - w * x);
    r.m[2][0] = 2 * (x * z - w * y);
    r.m[2][1] = 2 * (y * z + w * x);
    r.m[2][2] = 1 - 2 * (x * x + y * y);
    return r;
  }
};

}  // namespace etalon::stress
