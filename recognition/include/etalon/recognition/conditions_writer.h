// Conditions files from values: Conditions → JSON, the inverse of ParseConditions (conditions.h). The scene
// part is written by SceneDescriptionToJson (etalon/renderer/scene_writer.h, which says what is kept and
// how); "search", "psf", "camera_response" and "uncertainty" are written beside it, each key only when it differs from
// the parser's default. ParseConditions of the text gives back `c` field by field, doubles bit for bit. The scene's
// objects are the known fixed content (written as a scene's objects). An inconsistent SearchSpec::fullCircle is refused
// (ETALON_CHECK: it is derived from the range when read).
#pragma once

#include <string>

#include "etalon/recognition/conditions.h"
#include "etalon/renderer/scene_writer.h"

namespace etalon {

std::string ConditionsToJson(const Conditions& c, const SceneWriteOptions& options = {});

// Writes ConditionsToJson(c) to `path` through WriteFileAtomically; options.directory is the directory of
// `path`.
void WriteConditions(const std::string& path, const Conditions& c, SceneWriteOptions options = {});

}  // namespace etalon
