// The comparison at the heart of the primitive stress tests: random rays of five types through a placed
// test primitive, intersected by etalon (double) and by the long-double reference, every span end's error
// and every topological disagreement recorded in Stats against Bounds (docs/numerics.md).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "etalon/renderer/span.h"
#include "renderer/support/random.h"
#include "renderer/support/stress_case.h"
#include "renderer/support/stress_stats.h"

namespace etalon::stress {

// Runs one ray through both implementations and records the comparison; whereFn names the ray (seed,
// primitive, ray index) in the failures it records.
void CompareRay(const Case& cs, const Ray& ray, int type, Stats& st, const std::function<std::string()>& whereFn,
                const Bounds& bnd);

// Draws a ray in the model frame and maps it to the world. type: 0 from outside through the bounding ball,
// 1 from near/inside in any direction, 2 aimed at an edge, rim, vertex or apex with a tiny miss, 3 tangent
// (or in a face plane) tilted by a tiny angle, 4 from far away.
Ray DrawRay(const Case& cs, Rng& rng, int& type);

// Runs `nPrims` primitives made by `make` (then randomly placed), `raysPerPrim` rays each; primitive i is
// drawn from seedOf(i), which every recorded failure prints.
Stats RunCases(const char* name, const std::function<void(Case&, Rng&)>& make, int nPrims, int raysPerPrim,
               const Bounds& bnd, const std::function<std::uint64_t(int)>& seedOf);

// RunCases for the primitives of `kind` (MakeCase), seeded by KindSeed.
Stats RunKind(Kind kind, int nPrims, int raysPerPrim, const Bounds& bnd);

}  // namespace etalon::stress
