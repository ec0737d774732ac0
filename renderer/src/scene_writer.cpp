// SceneDescription → scene file JSON (docs/file-formats.md "Scene file"), key for key what
// ParseSceneDescription (scene_io.cpp) reads.
#include "etalon/renderer/scene_writer.h"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>

#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/renderer/texture.h"
#include "json_values.h"

namespace etalon {
namespace {

using nlohmann::json;

// Bit-equality: a written -0.0 must stay -0.0, so "is the default" compares bits.
bool Same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool Same(const Vec3& a, const Vec3& b) { return Same(a.x, b.x) && Same(a.y, b.y) && Same(a.z, b.z); }

json VecJson(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
// A colour: one number when the channels are equal (the parser reads a grey number as [g, g, g]).
json ColourJson(const Rgb& c) { return Same(c.r, c.g) && Same(c.g, c.b) ? json(c.r) : VecJson(c); }

// A vector the parser normalises to exactly the unit vector u (a light's axis: the parser keeps
// glm::normalize of the vector it reads, and normalising u again may move it by an ulp or two). Normalising
// ignores a power-of-two scale, so the candidates are u scaled by 1 + j/1024 (j < 1024) and their neighbours
// up to `radius` ulps away per component: u itself in most cases, one of the first few hundred otherwise. In
// about 1 case in 50 000 none lands on u; then u is written (it reads back within 2 ulps).
Vec3 NormalisedTo(const Vec3& u) {
  auto ulps = [](double x, int n) {
    for (; n > 0; --n) x = std::nextafter(x, kInf);
    for (; n < 0; ++n) x = std::nextafter(x, -kInf);
    return x;
  };
  if (Same(glm::normalize(u), u)) return u;
  for (int radius = 1; radius <= 2; ++radius)
    for (int j = 0; j < 1024; ++j) {
      const Vec3 base = u * (1.0 + j / 1024.0);
      for (int a = -radius; a <= radius; ++a)
        for (int b = -radius; b <= radius; ++b)
          for (int c = -radius; c <= radius; ++c) {
            const Vec3 w(ulps(base.x, a), ulps(base.y, b), ulps(base.z, c));
            if (Same(glm::normalize(w), u)) return w;
          }
    }
  return u;
}

// A file or image path as it is written: relative to the directory the text is read from, or absolute.
std::string PathFor(const std::string& file, const SceneWriteOptions& o) {
  const std::filesystem::path abs = std::filesystem::absolute(file).lexically_normal();
  if (o.directory.empty()) return abs.string();
  const std::filesystem::path dir = std::filesystem::absolute(o.directory).lexically_normal();
  const std::filesystem::path rel = abs.lexically_relative(dir);
  return rel.empty() ? abs.string() : rel.string();
}

// Kept JSON (Model::source, Texture::source) with its absolute image names rewritten for the directory.
json KeptSource(const std::string& source, bool isTexture, const SceneWriteOptions& o, const std::string& what) {
  json v = ParseJsonText(source, what);
  detail::ForEachTextureImage(v, isTexture, [&](json& name) { name = PathFor(name.get<std::string>(), o); });
  return v;
}

json CameraJson(const CameraSpec& c, const std::optional<CameraOptics>& optics) {
  json j = {{"position", VecJson(c.position)},
            {"look_at", VecJson(c.lookAt)},
            {"up", VecJson(c.up)},
            {"width", c.width},
            {"height", c.height}};
  switch (c.model) {
    case CameraModel::kPerspective:
      break;
    case CameraModel::kOrthographic:
      j["projection"] = "orthographic";
      j["view_width_m"] = c.viewWidth_m;
      break;
    case CameraModel::kPushbroom:
      j["projection"] = "pushbroom";
      j["line_spacing_m"] = c.lineSpacing_m;
      break;
    case CameraModel::kPanoramic:
      j["projection"] = "panoramic";
      break;
  }
  if (c.model != CameraModel::kOrthographic) {
    if (c.hfov_deg) {
      j["hfov_deg"] = *c.hfov_deg;
    } else {
      j["focal_length_mm"] = c.focalLength_mm;
      j["pixel_pitch_um"] = c.pixelPitch_um;
    }
  }
  if (c.distortion)
    j["distortion"] = {{"k1", c.distortion->k1},
                       {"k2", c.distortion->k2},
                       {"p1", c.distortion->p1},
                       {"p2", c.distortion->p2},
                       {"k3", c.distortion->k3}};
  if (optics) {
    const CameraOptics dflt;
    json o = json::object();
    if (!Same(optics->fNumber, dflt.fNumber)) o["f_number"] = optics->fNumber;
    if (!Same(optics->transmittance, dflt.transmittance)) o["transmittance"] = optics->transmittance;
    if (!Same(optics->exposure_s, dflt.exposure_s)) o["exposure_s"] = optics->exposure_s;
    if (optics->cos4 != dflt.cos4) o["cos4"] = optics->cos4;
    if (!Same(optics->vignetting, dflt.vignetting)) o["vignetting"] = optics->vignetting;
    j["optics"] = o;
  }
  return j;
}

json SunJson(const SunSpec& s) {
  switch (s.form) {
    case SunSpec::Form::kAngles:
      return {{"azimuth_deg", s.azimuth_deg}, {"elevation_deg", s.elevation_deg}};
    case SunSpec::Form::kDirection:
      return {{"direction", VecJson(s.direction)}};
    case SunSpec::Form::kPlaceTime: {
      const SunObserver dflt;
      json j = {
          {"latitude_deg", s.observer.latitude_deg}, {"longitude_deg", s.observer.longitude_deg}, {"time", s.time}};
      if (!Same(s.observer.elevation_m, dflt.elevation_m)) j["elevation_m"] = s.observer.elevation_m;
      if (!Same(s.observer.pressure_hpa, dflt.pressure_hpa)) j["pressure_hpa"] = s.observer.pressure_hpa;
      if (!Same(s.observer.temperature_c, dflt.temperature_c)) j["temperature_c"] = s.observer.temperature_c;
      return j;
    }
  }
  return nullptr;
}

json SkyJson(const SceneDescription& d) {
  json j = json::object();
  if (d.diffuseRatio) j["diffuse_ratio"] = *d.diffuseRatio;
  if (d.cieSkyType) j["distribution"] = *d.cieSkyType;
  if (d.skyTemperatureK) j["color_temperature_k"] = *d.skyTemperatureK;
  if (!Same(d.cloudCover, 0.0)) j["cloud_cover"] = d.cloudCover;
  return j;
}

json AtmosphereJson(const SceneDescription& d) {
  const SceneDescription dflt;
  ETALON_CHECK(Same(d.clearSky.groundAlbedo, dflt.clearSky.groundAlbedo) &&
                   Same(d.clearSky.forwardScatter, dflt.clearSky.forwardScatter),
               "a scene file cannot say ClearSkyOptions::groundAlbedo or forwardScatter");
  json j = json::object();
  if (!Same(d.tau0, dflt.tau0)) j["tau0"] = d.tau0;
  if (d.spectral) j["spectral"] = true;
  if (!Same(d.sunTemperatureK, dflt.sunTemperatureK)) j["sun_temperature_k"] = d.sunTemperatureK;
  if (!Same(d.clearSky.pressure_hpa, dflt.clearSky.pressure_hpa)) j["pressure_hpa"] = d.clearSky.pressure_hpa;
  if (!Same(d.clearSky.ozone_cm, dflt.clearSky.ozone_cm)) j["ozone_cm"] = d.clearSky.ozone_cm;
  if (!Same(d.clearSky.water_cm, dflt.clearSky.water_cm)) j["water_cm"] = d.clearSky.water_cm;
  if (d.extinctionPerKm) j["extinction_per_km"] = ColourJson(*d.extinctionPerKm);
  if (d.airlight) j["airlight"] = ColourJson(*d.airlight);
  if (!Same(d.lengthUnit_m, dflt.lengthUnit_m)) j["length_unit_m"] = d.lengthUnit_m;
  return j;
}

// The ground's material apart from its albedo (written as ground.albedo), against the parser's defaults.
json GroundMaterialJson(const Material& m) {
  const Material dflt;
  json j = json::object();
  // With a Fresnel lobe an absent "specular" would read as 1: say it whenever a Fresnel lobe is given.
  if (!Same(m.specular, dflt.specular) || m.fresnel != Fresnel::kNone) j["specular"] = m.specular;
  if (!Same(m.shininess, dflt.shininess)) j["shininess"] = m.shininess;
  if (!Same(m.retro, dflt.retro)) j["retro"] = m.retro;
  if (!Same(m.retroExponent, dflt.retroExponent)) j["retro_exponent"] = m.retroExponent;
  if (!Same(m.mirror, dflt.mirror)) j["mirror"] = m.mirror;
  if (!Same(m.transparency, dflt.transparency)) j["transparency"] = m.transparency;
  if (!Same(m.ior, dflt.ior)) j["ior"] = m.ior;
  if (!Same(m.absorption, dflt.absorption)) j["absorption"] = ColourJson(m.absorption);
  if (m.fresnel == Fresnel::kSchlick) j["fresnel"] = "schlick";
  if (m.fresnel == Fresnel::kDielectric) j["fresnel"] = "dielectric";
  return j;
}

json GroundJson(const SceneDescription& d, const SceneWriteOptions& o) {
  ETALON_CHECK(d.ground || !d.groundReflection, "ground.reflected_light needs a ground");
  if (!d.ground) return nullptr;
  const Ground& g = *d.ground;
  json j = {{"height", g.height}, {"albedo", ColourJson(g.material.albedo)}};
  if (json m = GroundMaterialJson(g.material); !m.empty()) j["material"] = m;
  if (d.groundReflection) j["reflected_light"] = true;
  if (g.texture) {
    ETALON_CHECK(!g.texture->source.empty(), "the ground texture has no source (Texture::source) to write");
    j["texture"] = KeptSource(g.texture->source, true, o, "ground.texture");
  }
  return j;
}

json LightJson(const PointLight& l) {
  const PointLight dflt;
  json j = {{"position", VecJson(l.position)}};
  if (!Same(l.intensity, dflt.intensity)) j["intensity"] = ColourJson(l.intensity);
  if (!Same(l.axis, dflt.axis)) j["axis"] = VecJson(NormalisedTo(l.axis));
  if (!Same(l.exponent, dflt.exponent)) j["exponent"] = l.exponent;
  return j;
}

json ResponseJson(const ResponseCurve& c) {
  switch (c.kind) {
    case ResponseCurve::Kind::kSrgb:
      return "srgb";
    case ResponseCurve::Kind::kLinear:
      return "linear";
    case ResponseCurve::Kind::kGamma:
      return {{"gamma", c.gamma}};
    case ResponseCurve::Kind::kFilm: {
      const ResponseCurve dflt;
      json f = json::object();
      if (!Same(c.dFog, dflt.dFog)) f["d_fog"] = c.dFog;
      if (!Same(c.dMax, dflt.dMax)) f["d_max"] = c.dMax;
      if (!Same(c.filmGamma, dflt.filmGamma)) f["gamma"] = c.filmGamma;
      if (!Same(c.lgHMid, dflt.lgHMid)) f["lg_h_mid"] = c.lgHMid;
      return {{"film", f}};
    }
  }
  return nullptr;
}

json RenderJson(const RenderSettings& s) {
  const RenderSettings dflt;
  json j = json::object();
  if (s.shadows != dflt.shadows) j["shadows"] = s.shadows;
  if (s.samplesPerPixel != dflt.samplesPerPixel) j["samples_per_pixel"] = s.samplesPerPixel;
  if (!Same(s.exposure, dflt.exposure)) j["exposure"] = s.exposure;
  if (s.response) j["response"] = ResponseJson(*s.response);
  if (s.maxDepth != dflt.maxDepth) j["max_depth"] = s.maxDepth;
  if (!Same(s.minWeight, dflt.minWeight)) j["min_weight"] = s.minWeight;
  return j;
}

json CloudJson(const Cloud& c) {
  const Cloud dflt;
  json es = json::array();
  for (const CloudEllipsoid& e : c.ellipsoids)
    es.push_back({{"center", VecJson(e.center)}, {"radii", VecJson(e.radii)}});
  json j = {{"ellipsoids", es}};
  if (!Same(c.albedo, dflt.albedo)) j["albedo"] = ColourJson(c.albedo);
  if (!Same(c.textureShare, dflt.textureShare)) j["texture_share"] = c.textureShare;
  if (c.terms != dflt.terms) j["terms"] = c.terms;
  if (!Same(c.frequency, dflt.frequency)) j["frequency"] = c.frequency;
  if (!Same(c.contrast, dflt.contrast)) j["contrast"] = c.contrast;
  if (!Same(c.thresholdCentre, dflt.thresholdCentre)) j["threshold_centre"] = c.thresholdCentre;
  if (!Same(c.thresholdEdge, dflt.thresholdEdge)) j["threshold_edge"] = c.thresholdEdge;
  if (!Same(c.range, dflt.range)) j["range"] = c.range;
  return j;
}

json ObjectJson(const PlacedModel& pm, size_t i, const SceneWriteOptions& o) {
  ETALON_CHECK(pm.model != nullptr, fmt::format("objects[{}] has no model", i));
  const Model& m = *pm.model;
  json j = {{"position", VecJson(pm.position)}};
  if (!m.file.empty()) {
    j["model"] = PathFor(m.file, o);
  } else {
    ETALON_CHECK(!m.source.empty(),
                 fmt::format("objects[{}]: model \"{}\" has neither a file nor a source to write", i, m.name));
    j["model"] = KeptSource(m.source, false, o, fmt::format("objects[{}].model", i));
  }
  if (!Same(pm.azimuth_deg, 0.0)) j["azimuth_deg"] = pm.azimuth_deg;
  return j;
}

}  // namespace

std::string SceneDescriptionToJson(const SceneDescription& d, const SceneWriteOptions& options) {
  json j = json::object();
  j["camera"] = CameraJson(d.camera, d.optics);
  if (d.sun) j["sun"] = SunJson(*d.sun);
  if (json s = SkyJson(d); !s.empty()) j["sky"] = s;
  if (json a = AtmosphereJson(d); !a.empty()) j["atmosphere"] = a;
  j["ground"] = GroundJson(d, options);
  if (!d.lights.empty()) {
    json l = json::array();
    for (const PointLight& p : d.lights) l.push_back(LightJson(p));
    j["lights"] = l;
  }
  if (json r = RenderJson(d.settings); !r.empty()) j["render"] = r;
  if (!d.clouds.empty()) {
    json c = json::array();
    for (const Cloud& cl : d.clouds) c.push_back(CloudJson(cl));
    j["clouds"] = c;
  }
  if (!d.objects.empty()) {
    json objs = json::array();
    for (size_t i = 0; i < d.objects.size(); ++i) objs.push_back(ObjectJson(d.objects[i], i, options));
    j["objects"] = objs;
  }
  for (const auto& [key, text] : options.extraMembers) {
    ETALON_CHECK(!key.empty() && !j.contains(key), fmt::format("extra member \"{}\" is empty or already written", key));
    j[key] = ParseJsonText(text, key);
  }
  return j.dump(2) + "\n";
}

void WriteSceneDescription(const std::string& path, const SceneDescription& d, SceneWriteOptions options) {
  options.directory = std::filesystem::absolute(path).parent_path().string();
  WriteFileAtomically(path, SceneDescriptionToJson(d, options));
}

}  // namespace etalon
