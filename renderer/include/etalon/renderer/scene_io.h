// Scene and conditions files (docs/file-formats.md): JSON → SceneDescription. Model files: model_io.h.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>

#include "etalon/core/json_reader.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/scene_description.h"

namespace etalon {

std::optional<SunSpec> ParseSun(const JsonReader& j);

// `extraKeys`: additional top-level keys the caller handles itself (e.g. "search", "psf").
SceneDescription ParseSceneDescription(const JsonReader& j, std::initializer_list<const char*> extraKeys = {},
                                       bool allowObjects = true);
SceneDescription LoadSceneDescription(const std::string& file);

}  // namespace etalon
