// JSON values shared by the model, material, texture and scene parsers (private to the renderer):
// transforms, albedos, sizes, 2-D points and plane lists, each with the file's JSON path in its errors.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "etalon/core/json_interop.h"
#include "etalon/core/json_reader.h"
#include "etalon/renderer/primitive.h"

namespace etalon::detail {

// Scale, rotate about X, then Y, then Z, then translate (the contract's order), as p' = L p + t.
Affine ParseTransform(const JsonReader& j);
// An albedo value in [0, 1] (grey or [r, g, b]).
Rgb AlbedoValue(const JsonReader& v);
// A size: one positive number (both axes) or [su, sw].
Vec2 SizeValue(const JsonReader& v);
// [x, y].
Vec2 Vec2Value(const JsonReader& v);
// A list of planes [a, b, c, d] (inside where a·x + b·y + c·z + d ≥ 0), each with a non-zero normal.
std::vector<std::array<double, 4>> ParsePlanes(const JsonReader& j);

// Calls `visit` on every texture image file name in `v` (the "image" of a texture and of its "bump"): `v`
// itself is the texture when `isTexture`, else every "texture" member nested in it (a model's materials).
void ForEachTextureImage(nlohmann::json& v, bool isTexture, const std::function<void(nlohmann::json& name)>& visit);
// The value j reads, with its texture image names resolved as the texture parser resolves them (against the
// directory of j's file) and made absolute: the source text that Model::source and Texture::source keep.
nlohmann::json SourceWithAbsoluteImages(const JsonReader& j, bool isTexture);

}  // namespace etalon::detail
