// Scene and conditions files from values (docs/file-formats.md "Writing a scene or conditions file"):
// SceneDescription → JSON, the inverse of ParseSceneDescription (scene_io.h).
//
// Round trip: ParseSceneDescription of the text gives back the description field by field, doubles bit for
// bit (they are written with round-trip precision), for any description the parser can produce and any
// description built from the same values in code. What the compiled values cannot say is kept beside them
// as given and written back:
//   - the sun's form (SunSpec::form): angles, a direction or a place + time (the time's text as given);
//   - a model loaded from a file (Model::file): written as its path, relative to SceneWriteOptions::directory
//     when one is given, else absolute; an inline model (Model::source): its JSON object as parsed;
//   - a ground texture (Texture::source): its JSON object as parsed;
//   image file names in kept JSON are rewritten like model paths. Extended light sources were expanded into
// points by the parser: the points are written, each with its share of I₀ (they read back as equal lights).
// A key whose value is the parser's default is left out (the camera's position, look_at, up and size and the
// ground's height and albedo are always written). Values a file cannot say are invariant violations
// (ETALON_CHECK): objects whose model has neither file nor source, a ground texture without source, an
// atmosphere whose ClearSkyOptions::groundAlbedo or forwardScatter is not the default. Fields the parser
// never sets for the value's kind (a camera's focal length beside hfov_deg, the gamma of an sRGB response, ...)
// are not written.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "etalon/renderer/scene_description.h"

namespace etalon {

struct SceneWriteOptions {
  // The directory the file is read from: model files and texture images are written relative to it. Empty:
  // absolute paths.
  std::string directory;
  // More top-level members, each a key and its value as JSON text: a conditions file's "search", "psf" and
  // "camera_response" (etalon/recognition/conditions_writer.h), or comments ("_comment", "_generator").
  std::vector<std::pair<std::string, std::string>> extraMembers;
};

// The description as pretty JSON (2-space indent, keys sorted, trailing newline). SceneDescription::file
// is not written (it names where a description was read from).
std::string SceneDescriptionToJson(const SceneDescription& d, const SceneWriteOptions& options = {});

// Writes SceneDescriptionToJson(d) to `path` through WriteFileAtomically; options.directory is the
// directory of `path`.
void WriteSceneDescription(const std::string& path, const SceneDescription& d, SceneWriteOptions options = {});

}  // namespace etalon
