// Float against double ray–primitive kernels (the precision decision of docs/benchmarks.md): the same
// clip-by-planes + quadratic kernel as Primitive::Intersect, templated on the scalar type, run on the same
// rays against the same (converted) primitives.
#pragma once

#include <nlohmann/json.hpp>

#include "etalon/renderer/scene.h"

namespace etalon::bench {

// Times both kernels on raysPerSide² primary rays of `scene` (one thread) and reports their agreement.
nlohmann::json KernelBenchmark(const Scene& scene, int raysPerSide, bool verbose);

}  // namespace etalon::bench
