#include "json_values.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace etalon::detail {

Affine ParseTransform(const JsonReader& j) {
  j.CheckKeys({"scale", "rotate_deg", "translate"});
  Vec3 scale(1.0), rot(0.0), tr(0.0);
  if (j.Has("scale")) {
    const JsonReader s = j["scale"];
    scale = s.IsNumber() ? Vec3(s.Number()) : s.Vec3Value();
    for (int a = 0; a < 3; ++a)
      if (scale[a] == 0.0) s.Fail("scale factors must be non-zero (a zero scale flattens the solid)");
  }
  if (j.Has("rotate_deg")) rot = j["rotate_deg"].Vec3Value();
  if (j.Has("translate")) tr = j["translate"].Vec3Value();
  auto rx = [](double d) {
    const double c = std::cos(Radians(d)), s = std::sin(Radians(d));
    return Mat3(Vec3(1, 0, 0), Vec3(0, c, s), Vec3(0, -s, c));  // columns (glm)
  };
  auto ry = [](double d) {
    const double c = std::cos(Radians(d)), s = std::sin(Radians(d));
    return Mat3(Vec3(c, 0, -s), Vec3(0, 1, 0), Vec3(s, 0, c));
  };
  auto rz = [](double d) {
    const double c = std::cos(Radians(d)), s = std::sin(Radians(d));
    return Mat3(Vec3(c, s, 0), Vec3(-s, c, 0), Vec3(0, 0, 1));
  };
  Mat3 S(0.0);
  S[0][0] = scale.x;
  S[1][1] = scale.y;
  S[2][2] = scale.z;
  return Affine{rz(rot.z) * ry(rot.y) * rx(rot.x) * S, tr};
}

Rgb AlbedoValue(const JsonReader& v) {
  const Rgb a = v.RgbValue();
  for (int c = 0; c < 3; ++c)
    if (a[c] < 0 || a[c] > 1) v.Fail(fmt::format("must be in [0, 1], got {}", a[c]));
  return a;
}

Vec2 SizeValue(const JsonReader& v) {
  if (v.IsNumber()) {
    const double x = v.Positive();
    return {x, x};
  }
  if (!v.IsArray() || v.Size() != 2) v.Fail(fmt::format("must be a positive number or [su, sw], got {}", v.Describe()));
  return {v.At(0).Positive(), v.At(1).Positive()};
}

Vec2 Vec2Value(const JsonReader& v) {
  if (!v.IsArray() || v.Size() != 2) v.Fail(fmt::format("must be [x, y], got {}", v.Describe()));
  return {v.At(0).Number(), v.At(1).Number()};
}

std::vector<std::array<double, 4>> ParsePlanes(const JsonReader& j) {
  std::vector<std::array<double, 4>> out;
  for (size_t i = 0; i < j.Size(); ++i) {
    const JsonReader p = j.At(i);
    if (!p.IsArray() || p.Size() != 4) p.Fail(fmt::format("a plane must be [a, b, c, d], got {}", p.Describe()));
    out.push_back({p.At(0).Number(), p.At(1).Number(), p.At(2).Number(), p.At(3).Number()});
    const double n = std::hypot(out.back()[0], out.back()[1], out.back()[2]);
    if (!(n > 0) || !std::isfinite(n)) p.Fail("a plane needs a non-zero (and finite) normal (a, b, c)");
  }
  return out;
}

void ForEachTextureImage(nlohmann::json& v, bool isTexture, const std::function<void(nlohmann::json& name)>& visit) {
  auto image = [&](nlohmann::json& field) {
    if (field.is_object() && field.contains("image") && field["image"].is_string()) visit(field["image"]);
  };
  if (isTexture) {
    image(v);
    if (v.is_object() && v.contains("bump")) image(v["bump"]);
  } else if (v.is_array() || v.is_object()) {
    for (auto& [key, member] : v.items()) ForEachTextureImage(member, v.is_object() && key == "texture", visit);
  }
}

nlohmann::json SourceWithAbsoluteImages(const JsonReader& j, bool isTexture) {
  nlohmann::json v = JsonValueOf(j);
  const std::filesystem::path dir = std::filesystem::path(j.file()).parent_path();
  ForEachTextureImage(v, isTexture, [&](nlohmann::json& name) {
    std::filesystem::path p(name.get<std::string>());
    if (p.is_relative()) p = dir / p;
    name = std::filesystem::absolute(p).lexically_normal().string();
  });
  return v;
}

}  // namespace etalon::detail
