// Textures (§1.6, §6.1, §6.5.1; docs/textures.md): a pattern in texture space (u, w) carried onto a surface
// by a mapping, as the diffuse albedo of the surface point and/or a relief F(u, w) that perturbs its normal.
//
// A texture belongs to a material (Scene::MaterialTexture). Model textures live in the model's frame (the
// object's placement — azimuth rotation and translation — carries them along), the ground's in the world
// frame. A point p is looked up as
//   p (world) → model frame (inverse placement) → texture frame (inverse of the texture's transform)
//   → (u, w) by the mapping → pattern coordinates s = A (u, w) + b (size, origin, rotation, geo-reference)
//   → value (checker cell, bilinear image sample, fBm noise).
// Everything is a pure function of the point: deterministic whatever the thread count, loaded once per scene.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "etalon/core/math.h"
#include "etalon/renderer/material.h"
#include "etalon/renderer/primitive.h"

namespace etalon {

class Scene;
struct SurfaceSample;

// (u, w) from a point q of the texture frame (lengths in metres of the model/world frame).
enum class TextureMapping : std::uint8_t {
  kPlanar,       // u = x, w = y (projection along z)
  kCylindrical,  // the cylinder of radius R about z unrolled (§6.1, fig. 6.1.2): u = R φ, w = z
  kSpherical,    // longitude/latitude on the sphere of radius R: u = R φ, w = R λ (λ = latitude)
  kConical,      // the cone with apex at the origin, axis z, half-angle α, unrolled onto the plane:
                 // polar coordinates (ρ, φ sin α) with ρ the slant distance from the apex
};

enum class TextureWrap : std::uint8_t { kRepeat, kClamp, kNone };  // kNone: `outside` beyond the image

// A linear-RGB image for textures: CV_32FC3, row 0 at the top, pixel (c, r) centred at (c + ½, r + ½).
struct TextureImage {
  cv::Mat rgb;
  std::string file;
};

// Reads an image through image_io's ReadImage: 8/16-bit data sRGB-decoded to linear (unless `srgb` is
// false: then only scaled to [0, 1]); float data taken as linear. Grey and grey+alpha are expanded to RGB,
// alpha dropped. Throws InputError(file, "", problem) like ReadImage.
std::shared_ptr<const TextureImage> LoadTextureImage(const std::string& file, bool srgb = true);

// A 2-D field over pattern coordinates s (the cell/pixel/feature lattice is the unit grid).
struct TextureField {
  enum class Kind : std::uint8_t { kChecker, kImage, kNoise };
  Kind kind = Kind::kChecker;
  // (u, w) → s = A·(u, w) + b (rows of the 2×3 affine map).
  Vec3 row0{1, 0, 0}, row1{0, 1, 0};
  Rgb a1{0.2}, a2{0.8};  // checker: the two cells (a1 where ⌊s₀⌋ + ⌊s₁⌋ is even); noise: value 0 → a1, 1 → a2
  // Image: pixel coordinates s = (column, row), bilinear between pixel centres.
  std::shared_ptr<const TextureImage> image;
  TextureWrap wrap = TextureWrap::kRepeat;
  Rgb outside{0.3};  // kNone: the value beyond the image
  // Noise: gradient-noise fBm, Σ_k g^k n(2^k s + o_k) normalised to [0, 1].
  std::uint32_t seed = 1;
  int octaves = 4;
  double gain = 0.5;

  Vec2 PatternCoords(const Vec2& uw) const {
    return {row0.x * uw.x + row0.y * uw.y + row0.z, row1.x * uw.x + row1.y * uw.y + row1.z};
  }
  Rgb Value(const Vec2& uw) const;      // the field's colour at (u, w)
  double Scalar(const Vec2& uw) const;  // grey value: checker 0/1, image luminance, noise in [0, 1]
  // Sets row0/row1 from a cell size (u, w units per pattern unit), an origin and a rotation (the pattern's
  // axes turned by θ counter-clockwise in the (u, w) plane).
  void SetFrame(const Vec2& size, const Vec2& origin, double rotate_deg);
};

struct Texture {
  TextureMapping mapping = TextureMapping::kPlanar;
  Affine toTexture;                    // model frame (world for the ground) → texture frame
  Mat3 normalToTexture{1.0};           // (L⁻¹)ᵀ of toTexture.L: normals model → texture frame (then normalised)
  Mat3 normalFromTexture{1.0};         // Lᵀ: normals texture → model frame
  double radius = 1;                   // cylindrical, spherical
  double sinHalfAngle = 0.5;           // conical: sin α
  std::optional<TextureField> albedo;  // the diffuse albedo r_d (replaces the material's)
  std::optional<TextureField> bump;    // relief F(u, w) = bumpHeight · (Scalar − ½), metres along the normal
  double bumpHeight = 0;
  Rgb mean{0.5};  // the texture's mean albedo (the ground's reflected light uses it)
  // The texture object as parsed (compact JSON), its image file names resolved to absolute paths: what a
  // scene writer (scene_writer.h) writes back (the compiled frame and fields above cannot be).
  std::string source;

  // (u, w) of a texture-frame point, and the gradients ∇u, ∇w (texture frame) there.
  Vec2 Map(const Vec3& q) const;
  void MapGradients(const Vec3& q, Vec3& gu, Vec3& gw) const;

  // The albedo at a point of the model (world for the ground) frame.
  Rgb AlbedoAt(const Vec3& pm) const { return albedo->Value(Map(toTexture.Apply(pm))); }
  // The bump-mapped unit normal at pm for the unit normal n (both in the model frame), §1.6:
  // N′ = N + F_u (N × Q_w)/|N| + F_w (Q_u × N)/|N| with Q_u, Q_w the surface tangents along u and w.
  // Returns n where the mapping degenerates (∇u, ∇w and n nearly dependent).
  Vec3 BumpedNormal(const Vec3& pm, const Vec3& n) const;
  double Height(const Vec2& uw) const { return bumpHeight * (bump->Scalar(uw) - 0.5); }
};

// Sets toTexture and the normal matrices from the texture's own transform (texture frame → model frame).
void SetTextureTransform(Texture& t, const Affine& textureToModel);

// The texture of material `material` applied at the world point p with world unit normal n, for object
// `object` (−1: the ground, whose textures are in the world frame). Replaces m.albedo by the textured albedo
// and n by the bump-mapped normal; returns false (m and n untouched) when the material has no texture.
// The hook for any shading of a surface point (primary and secondary rays).
bool ApplyTexture(const Scene& scene, int material, int object, const Vec3& p, Material& m, Vec3& n);
// The same for a traced sample (id 1: the ground; 2 + i: objects[i]).
bool ApplyTexture(const Scene& scene, const SurfaceSample& s, Material& m, Vec3& n);

// Gradient noise in [−1, 1] (approximately), seeded; continuous with continuous first derivatives.
double GradientNoise(const Vec2& s, std::uint32_t seed);

}  // namespace etalon
