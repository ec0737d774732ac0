// The pyramid tests' shooting conditions: a 256×192 camera 0.5 m from the origin, the sun at 210°/40°, a
// 0.2 diffuse sky and a ground of albedo 0.3 at z = 0.
#pragma once

#include "support/scene_json.h"

namespace etalon::test {

inline SceneDescription ReferenceConditions() {
  return SceneFromText(R"({ "camera": { "position": [0.05, -0.3, 0.4], "look_at": [0, 0, 0],
      "width": 256, "height": 192, "hfov_deg": 40 }, "sun": { "azimuth_deg": 210, "elevation_deg": 40 },
      "sky": { "diffuse_ratio": 0.2 }, "ground": { "height": 0, "albedo": 0.3 } })",
                       "c.json");
}

}  // namespace etalon::test
