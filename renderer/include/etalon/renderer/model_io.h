// Model files (docs/file-formats.md "Model file"): JSON → Model, with its materials and textures.
#pragma once

#include <memory>
#include <string>

#include "etalon/core/json_reader.h"
#include "etalon/renderer/scene.h"

namespace etalon {

// Parses a model object (`{"name", "symmetry_deg", "material", "csg"}`).
Model ParseModel(const JsonReader& j);
Model LoadModel(const std::string& file);

// A material object; `base` supplies the keys that are absent (inheritance down the CSG tree). `texture`
// receives its "texture" (left as is when absent: inherited); null: a "texture" key is an error.
Material ParseMaterial(const JsonReader& j, const Material& base, std::shared_ptr<const Texture>* texture = nullptr);

// A "texture" object (texture.h, docs/textures.md). `ground`: the ground's (world X/Y, optional "georef");
// `base`: the albedo of the material it textures (the default of "albedo" and "outside_albedo"). Image
// files are resolved relative to the JSON file's directory and loaded here, once.
std::shared_ptr<const Texture> ParseTexture(const JsonReader& j, bool ground, const Rgb& base);

}  // namespace etalon
