// Materials and textures of model and scene files (docs/file-formats.md "Materials", "Textures").
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "etalon/renderer/model_io.h"
#include "etalon/renderer/texture.h"
#include "json_values.h"

namespace etalon {
namespace {

using detail::AlbedoValue;
using detail::ParseTransform;
using detail::SizeValue;
using detail::Vec2Value;

std::shared_ptr<const TextureImage> TextureImageAt(const JsonReader& v, bool srgb) {
  const std::string name = v.String();
  if (name.empty()) v.Fail("the image file name is empty");
  std::filesystem::path path(name);
  if (path.is_relative()) path = std::filesystem::path(v.file()).parent_path() / path;
  try {
    return LoadTextureImage(path.string(), srgb);
  } catch (const InputError& e) {
    v.Fail(fmt::format("{}: {}", path.string(), e.problem()));
  }
}

// The pattern of a texture or of its bump: "type" and the keys of that type (docs/file-formats.md).
TextureField ParseTextureField(const JsonReader& j, bool ground, bool bump, const Rgb& base) {
  TextureField f;
  const std::string type = j["type"].String();
  if (type == "checker" && !bump)
    f.kind = TextureField::Kind::kChecker;
  else if (type == "image")
    f.kind = TextureField::Kind::kImage;
  else if (type == "noise")
    f.kind = TextureField::Kind::kNoise;
  else
    j["type"].Fail(fmt::format("must be {}, got \"{}\"",
                               bump ? "\"noise\" or \"image\"" : "\"checker\", \"image\" or \"noise\"", type));
  const Vec2 origin = j.Has("origin") ? Vec2Value(j["origin"]) : Vec2(0.0);
  const double rot = j.Number("rotate_deg", 0.0);
  if (!bump) {
    f.a1 = j.Has("albedo") ? AlbedoValue(j["albedo"]) : base;
    if (f.kind != TextureField::Kind::kImage) {
      if (!j.Has("albedo2")) j.Fail(fmt::format("a \"{}\" texture needs \"albedo2\" (the second albedo)", type));
      f.a2 = AlbedoValue(j["albedo2"]);
    }
  }
  if (f.kind == TextureField::Kind::kNoise) {
    f.seed = static_cast<std::uint32_t>(j.Has("seed") ? j["seed"].IntIn(0, 2147483647) : 1);
    f.octaves = j.Has("octaves") ? j["octaves"].IntIn(1, 16) : 4;
    f.gain = j.Has("gain") ? j["gain"].NumberIn(0.0, 1.0) : 0.5;
  }
  if (f.kind != TextureField::Kind::kImage) {
    f.SetFrame(SizeValue(j["size"]), origin, rot);
    return f;
  }
  f.image = TextureImageAt(j["image"], j.Bool("srgb", !bump));
  const int W = f.image->rgb.cols, H = f.image->rgb.rows;
  f.outside = j.Has("outside_albedo") ? AlbedoValue(j["outside_albedo"]) : base;
  std::string wrap = j.Has("georef") ? "none" : "repeat";
  if (j.Has("wrap")) wrap = j["wrap"].String();
  if (wrap == "repeat")
    f.wrap = TextureWrap::kRepeat;
  else if (wrap == "clamp")
    f.wrap = TextureWrap::kClamp;
  else if (wrap == "none")
    f.wrap = TextureWrap::kNone;
  else
    j["wrap"].Fail(fmt::format("must be \"repeat\", \"clamp\" or \"none\", got \"{}\"", wrap));
  if (j.Has("georef")) {
    // §6.5.1: the aerial image laid on the ground. GDAL's geo-transform: X = g0 + c g1 + r g2,
    // Y = g3 + c g4 + r g5 for the pixel-corner coordinates (c, r); north up is g2 = g4 = 0, g5 < 0.
    const JsonReader g = j["georef"];
    if (!ground) g.Fail("\"georef\" is for the ground's texture only (use \"size\" on a model)");
    if (j.Has("size") || j.Has("origin") || j.Has("rotate_deg"))
      g.Fail("give either \"georef\" or \"size\"/\"origin\"/\"rotate_deg\", not both");
    g.CheckKeys({"corner", "pixel_size_m", "geotransform"});
    double gt[6];
    if (g.Has("geotransform")) {
      if (g.Has("corner") || g.Has("pixel_size_m"))
        g.Fail("give either \"geotransform\" or \"corner\" + \"pixel_size_m\"");
      const JsonReader t = g["geotransform"];
      if (!t.IsArray() || t.Size() != 6) t.Fail(fmt::format("must be an array of 6 numbers, got {}", t.Describe()));
      for (size_t k = 0; k < 6; ++k) gt[k] = t.At(k).Number();
    } else {
      const Vec2 corner = Vec2Value(g["corner"]);  // world X, Y of the image's top-left (north-west) corner
      const Vec2 px = SizeValue(g["pixel_size_m"]);
      const double ds[6] = {corner.x, px.x, 0.0, corner.y, 0.0, -px.y};
      std::copy(ds, ds + 6, gt);
    }
    const double det = gt[1] * gt[5] - gt[2] * gt[4];
    const double scale = std::fabs(gt[1]) + std::fabs(gt[2]) + std::fabs(gt[4]) + std::fabs(gt[5]);
    if (!(std::fabs(det) > 1e-12 * scale * scale)) g.Fail("the geo-transform is singular (pixels of zero area)");
    // (c, r) = A⁻¹ ((X, Y) − (g0, g3)).
    const double i00 = gt[5] / det, i01 = -gt[2] / det, i10 = -gt[4] / det, i11 = gt[1] / det;
    f.row0 = Vec3(i00, i01, -(i00 * gt[0] + i01 * gt[3]));
    f.row1 = Vec3(i10, i11, -(i10 * gt[0] + i11 * gt[3]));
    return f;
  }
  // One copy of the image covers size = [su, sw] of (u, w), its bottom-left corner at the origin (u right,
  // w up, image row 0 at the top): c = W s₀, r = H (1 − s₁) with s = R(−θ)((u, w) − origin)/size.
  f.SetFrame(SizeValue(j["size"]), origin, rot);
  f.row0 *= static_cast<double>(W);
  f.row1 *= -static_cast<double>(H);
  f.row1.z += H;
  return f;
}

}  // namespace

std::shared_ptr<const Texture> ParseTexture(const JsonReader& j, bool ground, const Rgb& base) {
  j.ExpectObject();
  if (ground)
    j.CheckKeys({"type", "size", "albedo", "albedo2", "origin", "rotate_deg", "image", "srgb", "wrap", "outside_albedo",
                 "georef", "seed", "octaves", "gain", "bump"});
  else
    j.CheckKeys({"type", "size", "albedo", "albedo2", "origin", "rotate_deg", "image", "srgb", "wrap", "outside_albedo",
                 "seed", "octaves", "gain", "bump", "mapping", "radius", "half_angle_deg", "transform"});
  auto t = std::make_shared<Texture>();
  if (!j.Has("type") && !j.Has("bump")) j.Fail("a texture needs a \"type\" (checker, image, noise) or a \"bump\"");
  if (j.Has("type")) {
    t->albedo = ParseTextureField(j, ground, false, base);
    const TextureField& f = *t->albedo;
    if (f.kind == TextureField::Kind::kImage)
      t->mean = Rgb(cv::mean(f.image->rgb)[0], cv::mean(f.image->rgb)[1], cv::mean(f.image->rgb)[2]);
    else
      t->mean = 0.5 * (f.a1 + f.a2);
  } else {
    t->mean = base;
  }
  if (j.Has("bump")) {
    const JsonReader b = j["bump"];
    b.ExpectObject();
    b.CheckKeys({"type", "height", "size", "origin", "rotate_deg", "image", "srgb", "wrap", "seed", "octaves", "gain"});
    t->bump = ParseTextureField(b, ground, true, Rgb(0.5));
    t->bumpHeight = b["height"].Number();
  }
  if (!ground) {
    const std::string mapping = j.Has("mapping") ? j["mapping"].String() : "planar";
    if (mapping == "planar")
      t->mapping = TextureMapping::kPlanar;
    else if (mapping == "cylindrical")
      t->mapping = TextureMapping::kCylindrical;
    else if (mapping == "spherical")
      t->mapping = TextureMapping::kSpherical;
    else if (mapping == "conical")
      t->mapping = TextureMapping::kConical;
    else
      j["mapping"].Fail(
          fmt::format("must be \"planar\", \"cylindrical\", \"spherical\" or \"conical\", got \"{}\"", mapping));
    if (j.Has("radius")) {
      if (t->mapping != TextureMapping::kCylindrical && t->mapping != TextureMapping::kSpherical)
        j["radius"].Fail("\"radius\" is for the cylindrical and spherical mappings");
      t->radius = j["radius"].Positive();
    }
    if (j.Has("half_angle_deg")) {
      if (t->mapping != TextureMapping::kConical)
        j["half_angle_deg"].Fail("\"half_angle_deg\" is for the conical mapping");
      t->sinHalfAngle = std::sin(Radians(j["half_angle_deg"].NumberIn(1e-3, 90.0)));
    } else if (t->mapping == TextureMapping::kConical) {
      j.Fail("the conical mapping needs \"half_angle_deg\" (the cone's half-angle at its apex)");
    }
    SetTextureTransform(*t, j.Has("transform") ? ParseTransform(j["transform"]) : Affine{});
  }
  t->source = detail::SourceWithAbsoluteImages(j, true).dump();
  return t;
}

Material ParseMaterial(const JsonReader& j, const Material& base, std::shared_ptr<const Texture>* texture) {
  j.CheckKeys({"albedo", "specular", "shininess", "retro", "retro_exponent", "mirror", "transparency", "ior",
               "absorption", "fresnel", "texture"});
  if (j.Has("texture") && !texture)
    j["texture"].Fail("a material texture is not allowed here (the ground takes ground.texture)");
  Material m = base;
  if (j.Has("albedo")) {
    m.albedo = j["albedo"].RgbValue();
    for (int c = 0; c < 3; ++c)
      if (m.albedo[c] < 0 || m.albedo[c] > 1) j["albedo"].Fail(fmt::format("must be in [0, 1], got {}", m.albedo[c]));
  }
  if (j.Has("specular")) m.specular = j["specular"].NonNegative();
  if (j.Has("shininess")) m.shininess = j["shininess"].Positive();
  if (j.Has("retro")) m.retro = j["retro"].NonNegative();
  if (j.Has("retro_exponent")) m.retroExponent = j["retro_exponent"].Positive();
  if (j.Has("mirror")) m.mirror = j["mirror"].NumberIn(0, 1);
  if (j.Has("transparency")) m.transparency = j["transparency"].NumberIn(0, 1);
  if (j.Has("ior")) m.ior = j["ior"].Positive();
  if (j.Has("absorption")) {
    // A number (the same α for every channel) or [r, g, b].
    m.absorption = j["absorption"].RgbValue();
    for (int c = 0; c < 3; ++c)
      if (!(m.absorption[c] >= 0) || !std::isfinite(m.absorption[c]))
        j["absorption"].Fail(fmt::format("must be finite and >= 0, got {}", m.absorption[c]));
  }
  if (m.mirror + m.transparency > 1.0)
    j.Fail(fmt::format("mirror + transparency must be <= 1 (the fractions of the surface), got {} + {}", m.mirror,
                       m.transparency));
  if (j.Has("fresnel")) {
    const std::string f = j["fresnel"].String();
    if (f == "none")
      m.fresnel = Fresnel::kNone;
    else if (f == "schlick")
      m.fresnel = Fresnel::kSchlick;
    else if (f == "dielectric")
      m.fresnel = Fresnel::kDielectric;
    else
      j["fresnel"].Fail(fmt::format("must be \"none\", \"schlick\" or \"dielectric\", got \"{}\"", f));
    // A Fresnel lobe of a smooth surface: ρ_s(θ) itself unless `specular` scales it.
    if (m.fresnel != Fresnel::kNone && !j.Has("specular") && !(m.specular > 0.0)) m.specular = 1.0;
  }
  if (j.Has("texture")) *texture = ParseTexture(j["texture"], false, m.albedo);
  return m;
}

}  // namespace etalon
