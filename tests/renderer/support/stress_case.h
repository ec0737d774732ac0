// One random test primitive of the primitive stress tests: etalon's (transformed) description and the
// reference's (model frame) one, plus samplers of edge points and surface points used to aim
// near-degenerate rays.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "etalon/renderer/primitive.h"
#include "renderer/support/ld_math.h"
#include "renderer/support/random.h"
#include "renderer/support/reference_primitive.h"

namespace etalon::stress {

struct Ellipse {  // c + cos φ · u + sin φ · v
  L3 c, u, v;
};

struct Case {
  Kind kind{};
  Primitive prim;
  RefPrim ref;
  LD R = 1;  // model-frame radius of a ball around `centre` containing the primitive
  L3 centre;
  std::vector<std::array<L3, 2>> segments;                      // edges
  std::vector<Ellipse> rims;                                    // curved edges
  std::vector<L3> points;                                       // vertices, apexes
  std::function<void(const RefPrim&, Rng&, L3&, L3&)> surface;  // a surface point and its outward normal (model frame)
  std::function<L3(Rng&)> target;  // optional: where random rays aim (default: the bounding ball)
  // Placement: world = L·model + T.
  M3 L, Linv;
  L3 T;
  double s = 1;     // world size: R·|det L|^(1/3)
  double tMag = 0;  // |T|
};

// Builds the model-frame primitive of `kind` (both descriptions), drawn from rng.
Case MakeCase(Kind kind, Rng& rng);

// A random placement, applied to etalon's primitive; the reference keeps the model frame.
void Place(Case& cs, Rng& rng);

// The seed of primitive i of the million-ray stress of `kind`.
std::uint64_t KindSeed(Kind kind, int i);

// The near-degenerate primitives (model frame; the tests place them randomly): a flat ellipsoid, a long thin
// cylinder, a needle cone, a frustum that is nearly a cylinder, a hyperboloid close to a cone, a sphere typed
// with tiny noisy coefficients.
inline constexpr int kDegenerateCount = 6;
const char* DegenerateName(int which);
void MakeDegenerate(int which, Case& cs, Rng& rng);
// The seed of primitive i of near-degenerate case `which`.
std::uint64_t DegenerateSeed(int which, int i);

// A random unit vector perpendicular to n.
L3 RandomPerp(Rng& rng, const L3& n);

}  // namespace etalon::stress
