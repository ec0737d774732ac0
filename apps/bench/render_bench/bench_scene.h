// The render bench's scene: a seeded "plant" of parts (tanks, halls, machines, pipe racks: boxes, cylinders,
// cones, prisms, spheres, with unions and differences), written in the scene file format.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

namespace etalon::bench {

// The scene JSON: `objects` parts on a grid, a camera framing them at size × size pixels, sun and sky.
nlohmann::json MakeBenchScene(std::uint64_t seed, int size, int objects);

}  // namespace etalon::bench
