// Work counters of a render (what was traced, what the shells of §5.3 saved).
#pragma once

#include <cstdint>

namespace etalon {

struct RenderStats {
  std::int64_t primaryRays = 0;
  std::int64_t shadowRays = 0;
  std::int64_t shadowRaysSkipped = 0;  // sun rays whose ground projection is outside every shadow shell (§5.3)
  std::int64_t objectTests = 0;        // receptor × object pairs traced (working receptors, §5.3)
};

}  // namespace etalon
