// Test support: scene descriptions from JSON written in a test, parsed as a scene file would be
// (ParseSceneDescription), and the JSON of a camera.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "etalon/core/json_interop.h"
#include "etalon/core/math.h"
#include "etalon/renderer/scene_io.h"

namespace etalon::test {

// The scene description of j, as if read from `file` (errors name it).
inline SceneDescription Describe(const nlohmann::json& j, const std::string& file = "test.json") {
  return ParseSceneDescription(ReadJson(j, file, ""));
}

// The scene description of the JSON text, as if read from `file`.
inline SceneDescription SceneFromText(const std::string& text, const std::string& file = "s.json") {
  return Describe(ParseJsonText(text, file), file);
}

// A scene file's "camera" object.
inline nlohmann::json CameraJson(const Vec3& pos, const Vec3& at, int w = 64, int h = 48, double hfov = 40,
                                 const Vec3& up = Vec3(0, 0, 1)) {
  return {{"position", {pos.x, pos.y, pos.z}},
          {"look_at", {at.x, at.y, at.z}},
          {"up", {up.x, up.y, up.z}},
          {"width", w},
          {"height", h},
          {"hfov_deg", hfov}};
}

}  // namespace etalon::test
