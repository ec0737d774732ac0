// Scene and conditions files (docs/file-formats.md "Scene file"): JSON → SceneDescription.
#include "etalon/renderer/scene_io.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "etalon/core/limits.h"
#include "etalon/renderer/texture.h"
#include "json_values.h"
#include "sun_from_json.h"

namespace etalon {

std::optional<SunSpec> ParseSun(const JsonReader& j) {
  if (j.IsNull()) return std::nullopt;
  if (!j.IsObject()) j.Fail(fmt::format("must be an object or null, got {}", j.Describe()));
  j.CheckKeys({"azimuth_deg", "elevation_deg", "direction", "latitude_deg", "longitude_deg", "time", "elevation_m",
               "pressure_hpa", "temperature_c"});
  const bool angles = j.Has("azimuth_deg") || j.Has("elevation_deg");
  const bool direction = j.Has("direction");
  const bool place = j.Has("latitude_deg") || j.Has("longitude_deg") || j.Has("time") || j.Has("elevation_m") ||
                     j.Has("pressure_hpa") || j.Has("temperature_c");
  static const char* kForms =
      "azimuth_deg + elevation_deg, or direction, or latitude_deg + longitude_deg + time (or null for no sun)";
  if (int(angles) + int(direction) + int(place) > 1) j.Fail(fmt::format("give one of {}, not a mix", kForms));
  if (!angles && !direction && !place) j.Fail(fmt::format("empty; give {}", kForms));
  if (direction) {
    const Vec3 d = j["direction"].Vec3Value();
    if (!(glm::length(d) > 0) || !IsFinite(d / glm::length(d)))
      j["direction"].Fail("must be a non-zero vector (towards the sun)");
    return SunFromDirection(d);
  }
  if (place) return SunFromPlaceAndTime(j);
  const double azimuth_deg = j["azimuth_deg"].Number();
  return SunFromAngles(azimuth_deg, j["elevation_deg"].NumberIn(-90, 90));
}

namespace {

// camera.distortion of the perspective camera `c` (its size and focal length final): OpenCV's five
// coefficients, each optional (default 0), refused when they are no lens over this image (DistortionProblem).
LensDistortion ParseDistortion(const JsonReader& j, const CameraSpec& c) {
  j.CheckKeys({"k1", "k2", "p1", "p2", "k3"});
  LensDistortion d;
  d.k1 = j.Number("k1", 0);
  d.k2 = j.Number("k2", 0);
  d.p1 = j.Number("p1", 0);
  d.p2 = j.Number("p2", 0);
  d.k3 = j.Number("k3", 0);
  CameraSpec distorted = c;
  distorted.distortion = d;
  const std::string problem = CameraDistortionProblem(distorted);
  if (!problem.empty()) j.Fail(problem);
  return d;
}

CameraSpec ParseCamera(const JsonReader& j) {
  j.CheckKeys({"position", "look_at", "up", "width", "height", "focal_length_mm", "pixel_pitch_um", "hfov_deg",
               "projection", "view_width_m", "line_spacing_m", "optics", "distortion"});
  CameraSpec c;
  c.position = j["position"].Vec3Value();
  c.lookAt = j["look_at"].Vec3Value();
  const Vec3 view = c.lookAt - c.position;
  if (!(glm::length(view) > 0)) j["look_at"].Fail("must differ from camera.position");
  if (!IsFinite(view / glm::length(view))) j["look_at"].Fail("too far from camera.position (the distance overflows)");
  if (j.Has("up")) {
    c.up = j["up"].Vec3Value();
    if (!(glm::length(c.up) > 0) || !IsFinite(c.up / glm::length(c.up))) j["up"].Fail("must be a non-zero vector");
  }
  c.width = j["width"].IntIn(1, kMaxCameraSide);
  c.height = j["height"].IntIn(1, kMaxCameraSide);
  if (static_cast<std::int64_t>(c.width) * c.height > kMaxImagePixels)
    j.Fail(fmt::format("a {}x{} image has {} pixels, more than the limit of {} (16384x16384)", c.width, c.height,
                       static_cast<std::int64_t>(c.width) * c.height, kMaxImagePixels));
  std::string projection = "perspective";
  if (j.Has("projection")) {
    projection = j["projection"].String();
    if (projection == "orthographic" || projection == "isometric")
      c.model = CameraModel::kOrthographic;
    else if (projection == "pushbroom")
      c.model = CameraModel::kPushbroom;
    else if (projection == "panoramic")
      c.model = CameraModel::kPanoramic;
    else if (projection != "perspective")
      j["projection"].Fail(
          fmt::format("must be \"perspective\", \"orthographic\", \"isometric\", \"pushbroom\" or "
                      "\"panoramic\", got \"{}\"",
                      projection));
  }
  if (projection == "isometric") {
    // §1.5.1: the view along a cube diagonal, so that X, Y and Z appear at 120° with equal scale; the
    // octant is the one the given position lies in (seen from look_at).
    const Vec3 v = c.position - c.lookAt;
    const Vec3 diag(v.x < 0 ? -1 : 1, v.y < 0 ? -1 : 1, v.z < 0 ? -1 : 1);
    c.position = c.lookAt + glm::length(v) * diag / std::sqrt(3.0);
  }
  if (j.Has("distortion") && c.model != CameraModel::kPerspective)
    j["distortion"].Fail(fmt::format(
        "applies only to a perspective camera (this one is \"{}\"; the lens model distorts a central projection)",
        projection));
  const bool ortho = c.model == CameraModel::kOrthographic;
  if (j.Has("view_width_m") != ortho)
    ortho ? j.Fail("an orthographic or isometric camera needs view_width_m (the width of the view in metres)")
          : j["view_width_m"].Fail("applies only to an orthographic or isometric camera");
  if (j.Has("line_spacing_m") != (c.model == CameraModel::kPushbroom))
    c.model == CameraModel::kPushbroom
        ? j.Fail("a pushbroom camera needs line_spacing_m (the platform's travel between image rows, metres)")
        : j["line_spacing_m"].Fail("applies only to a pushbroom camera");
  if (ortho) {
    if (j.Has("hfov_deg") || j.Has("focal_length_mm") || j.Has("pixel_pitch_um"))
      j.Fail("an orthographic camera has no field of view: give view_width_m only");
    c.viewWidth_m = j["view_width_m"].Positive();
    return c;
  }
  if (c.model == CameraModel::kPushbroom) c.lineSpacing_m = j["line_spacing_m"].Positive();
  if (j.Has("hfov_deg")) {
    if (j.Has("focal_length_mm") || j.Has("pixel_pitch_um"))
      j.Fail("give either hfov_deg or focal_length_mm + pixel_pitch_um, not both");
    const double f = j["hfov_deg"].Number();
    const double maxFov = c.model == CameraModel::kPanoramic ? 360.0 : 180.0;
    const bool ok = c.model == CameraModel::kPanoramic ? (f > 0 && f <= maxFov) : (f > 0 && f < maxFov);
    if (!ok)
      j["hfov_deg"].Fail(fmt::format("must be in (0, {}{} degrees, got {}", maxFov,
                                     c.model == CameraModel::kPanoramic ? "]" : ")", f));
    c.hfov_deg = f;
  } else {
    if (!j.Has("focal_length_mm") && !j.Has("pixel_pitch_um"))
      j.Fail("needs hfov_deg, or focal_length_mm and pixel_pitch_um");
    if (!j.Has("pixel_pitch_um"))
      throw InputError(j.file(), j.path() + ".pixel_pitch_um",
                       "required with focal_length_mm (or give hfov_deg instead)");
    if (!j.Has("focal_length_mm"))
      throw InputError(j.file(), j.path() + ".focal_length_mm",
                       "required with pixel_pitch_um (or give hfov_deg instead)");
    c.focalLength_mm = j["focal_length_mm"].Positive();
    c.pixelPitch_um = j["pixel_pitch_um"].Positive();
  }
  if (j.Has("distortion")) c.distortion = ParseDistortion(j["distortion"], c);
  return c;
}

CameraOptics ParseOptics(const JsonReader& j) {
  j.CheckKeys({"f_number", "transmittance", "exposure_s", "cos4", "vignetting"});
  CameraOptics o;
  if (j.Has("f_number")) o.fNumber = j["f_number"].NumberIn(0.5, 1000);
  if (j.Has("transmittance")) {
    o.transmittance = j["transmittance"].NumberIn(0, 1);
    if (!(o.transmittance > 0)) j["transmittance"].Fail("must be > 0 (no light would reach the image)");
  }
  if (j.Has("exposure_s")) o.exposure_s = j["exposure_s"].NumberIn(0, 1e6);
  o.cos4 = j.Bool("cos4", true);
  if (j.Has("vignetting")) {
    o.vignetting = j["vignetting"].NumberIn(0, 1);
    if (!(o.vignetting < 1)) j["vignetting"].Fail("must be < 1 (1 would black out the image corners)");
  }
  return o;
}

// An extended source sampled as points (§1.2.3): `lights[i]` with `shape` {"rectangle": {"u", "v"}} (a
// parallelogram centred on `position` with edge vectors u, v) or {"disc": {"radius"}} (normal to `axis`),
// and `samples` points sharing I₀ equally. Rectangles use a √N × √N grid of cell centres; discs the
// equal-area Vogel spiral r_k = R √((k + ½)/N), φ_k = k·137.5°.
void AppendExtendedSource(const JsonReader& l, const PointLight& p, std::vector<PointLight>& out) {
  const JsonReader shape = l["shape"];
  shape.CheckKeys({"rectangle", "disc"});
  const int n = l.Has("samples") ? l["samples"].IntIn(1, kMaxLightSamples) : 16;
  if (shape.Has("rectangle") == shape.Has("disc")) shape.Fail("give one of \"rectangle\" or \"disc\"");
  std::vector<Vec3> offsets;
  if (shape.Has("rectangle")) {
    const JsonReader r = shape["rectangle"];
    r.CheckKeys({"u", "v"});
    const Vec3 u = r["u"].Vec3Value(), v = r["v"].Vec3Value();
    if (!(glm::length(glm::cross(u, v)) > 0)) r.Fail("u and v must be non-zero and not parallel");
    const int k = static_cast<int>(std::lround(std::sqrt(n)));
    if (k * k != n)
      l["samples"].Fail(fmt::format("a rectangle's samples form a k x k grid: give a square number, got {}", n));
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) offsets.push_back(((a + 0.5) / k - 0.5) * u + ((b + 0.5) / k - 0.5) * v);
  } else {
    const JsonReader d = shape["disc"];
    d.CheckKeys({"radius"});
    const double radius = d["radius"].Positive();
    const Vec3 e1 = AnyPerpendicular(p.axis), e2 = glm::cross(p.axis, e1);
    for (int k = 0; k < n; ++k) {
      const double r = radius * std::sqrt((k + 0.5) / n), phi = Radians(137.50776405003785) * k;
      offsets.push_back(r * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
  }
  for (const Vec3& o : offsets) {
    PointLight q = p;
    q.position = p.position + o;
    q.intensity = p.intensity / static_cast<double>(offsets.size());
    out.push_back(q);
  }
}

// `objects[i].model` as a file path: resolved against the scene file's directory; a file shared by several
// objects is read once.
std::shared_ptr<const Model> LoadReferencedModel(const JsonReader& m, const std::filesystem::path& sceneDir,
                                                 std::map<std::string, std::shared_ptr<const Model>>& cache) {
  const std::string given = m.String();
  if (given.empty()) m.Fail("must be a model file path or an inline model object, got an empty string");
  std::filesystem::path p = given;
  if (p.is_relative()) p = (sceneDir / p).lexically_normal();
  const std::string file = p.string();
  if (auto it = cache.find(file); it != cache.end()) return it->second;
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  if (!std::filesystem::exists(st)) m.Fail(fmt::format("cannot open model file {}: no such file", file));
  if (std::filesystem::is_directory(st)) m.Fail(fmt::format("model file {} is a directory", file));
  try {
    auto model = std::make_shared<const Model>(LoadModel(file));
    cache.emplace(file, model);
    return model;
  } catch (const InputError& e) {
    if (e.file() == file && e.jsonPath().empty() && e.problem().rfind("cannot open", 0) == 0)
      m.Fail(fmt::format("cannot open model file {}: {}", file, e.problem().substr(e.problem().find(':') + 2)));
    // The problem is inside the model file: name it (and its path there), and where it was referenced.
    throw InputError(e.file(), e.jsonPath(), fmt::format("{} (model of {}: {})", e.problem(), m.file(), m.path()));
  }
}

}  // namespace

namespace {

// "clouds": [{"ellipsoids": [{"center", "radii"}, ...], "albedo", "texture_share", "terms", "frequency",
// "contrast", "threshold_centre", "threshold_edge", "range"}, ...] (§6.5.2, docs/file-formats.md).
std::vector<Cloud> ParseClouds(const JsonReader& j) {
  j.ExpectArray();
  std::vector<Cloud> clouds;
  size_t total = 0;
  for (size_t i = 0; i < j.Size(); ++i) {
    const JsonReader c = j.At(i);
    c.CheckKeys({"ellipsoids", "albedo", "texture_share", "terms", "frequency", "contrast", "threshold_centre",
                 "threshold_edge", "range"});
    Cloud cl;
    const JsonReader es = c["ellipsoids"];
    es.ExpectArray();
    if (es.Size() == 0) es.Fail("must list at least one ellipsoid");
    for (size_t k = 0; k < es.Size(); ++k) {
      const JsonReader e = es.At(k);
      e.CheckKeys({"center", "radii"});
      CloudEllipsoid ce;
      ce.center = e["center"].Vec3Value();
      ce.radii = e["radii"].Vec3Value();
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(ce.center[a])) e["center"].Fail("must be finite");
        if (!(ce.radii[a] > 0) || !std::isfinite(ce.radii[a]))
          e["radii"].Fail(fmt::format("must be finite and > 0, got {}", ce.radii[a]));
      }
      cl.ellipsoids.push_back(ce);
    }
    total += cl.ellipsoids.size();
    if (total > static_cast<size_t>(kMaxCloudEllipsoids))
      es.Fail(fmt::format("too many cloud ellipsoids in the scene (at most {} in all)", kMaxCloudEllipsoids));
    if (c.Has("albedo")) {
      cl.albedo = c["albedo"].RgbValue();
      for (int a = 0; a < 3; ++a)
        if (!(cl.albedo[a] >= 0 && cl.albedo[a] <= 1))
          c["albedo"].Fail(fmt::format("must be in [0, 1], got {}", cl.albedo[a]));
    }
    if (c.Has("texture_share")) cl.textureShare = c["texture_share"].NumberIn(0, 1);
    if (c.Has("terms")) cl.terms = c["terms"].IntIn(1, 12);
    if (c.Has("frequency")) cl.frequency = c["frequency"].Positive();
    if (c.Has("threshold_centre")) cl.thresholdCentre = c["threshold_centre"].NumberIn(-10, 10);
    if (c.Has("threshold_edge")) cl.thresholdEdge = c["threshold_edge"].NumberIn(-10, 10);
    if (c.Has("range")) cl.range = c["range"].Positive();
    double sumC = 0.0, amp = 1.0;
    for (int t = 0; t < cl.terms; ++t, amp /= std::sqrt(2.0)) sumC += amp;
    if (c.Has("contrast")) cl.contrast = c["contrast"].NumberIn(0, 1e6);
    if (cl.contrast < sumC / cl.terms)
      (c.Has("contrast") ? c["contrast"] : c)
          .Fail(fmt::format(
              "contrast T0 = {} must be >= {:.4f} (the sum of the {} amplitudes / {}) so that the texture is >= 0",
              cl.contrast, sumC / cl.terms, cl.terms, cl.terms));
    clouds.push_back(std::move(cl));
  }
  return clouds;
}

}  // namespace

SceneDescription ParseSceneDescription(const JsonReader& j, std::initializer_list<const char*> extraKeys,
                                       bool allowObjects) {
  j.ExpectObject();
  std::vector<const char*> keys = {"camera", "sun", "sky", "atmosphere", "ground", "lights", "render", "clouds"};
  if (allowObjects) keys.push_back("objects");
  for (const char* k : extraKeys) keys.push_back(k);
  for (const std::string& k : j.Keys()) {
    bool ok = k[0] == '_';
    for (const char* a : keys) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : keys) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(j.file(), k, fmt::format("unknown key (expected one of: {})", list));
    }
  }
  SceneDescription d;
  d.file = j.file();
  d.camera = ParseCamera(j["camera"]);
  if (j["camera"].Has("optics")) d.optics = ParseOptics(j["camera"]["optics"]);
  if (j.Has("sun")) d.sun = ParseSun(j["sun"]);
  if (j.Has("sky") && !j["sky"].IsNull()) {
    const JsonReader s = j["sky"];
    s.CheckKeys({"diffuse_ratio", "distribution", "color_temperature_k", "cloud_cover"});
    if (s.Has("diffuse_ratio")) d.diffuseRatio = s["diffuse_ratio"].NumberIn(0, 100);
    if (s.Has("distribution")) {
      const JsonReader t = s["distribution"];
      if (t.IsNumber()) {
        d.cieSkyType = t.IntIn(1, 15);
      } else {
        const std::string name = t.String();
        if (name == "cie_overcast")
          d.cieSkyType = 1;
        else if (name == "cie_intermediate")
          d.cieSkyType = 7;
        else if (name == "cie_clear")
          d.cieSkyType = 12;
        else if (name != "uniform")
          t.Fail(
              fmt::format("must be \"uniform\", \"cie_overcast\", \"cie_intermediate\", \"cie_clear\" or a CIE "
                          "standard sky type 1 ... 15, got \"{}\"",
                          name));
      }
    }
    if (s.Has("color_temperature_k")) d.skyTemperatureK = s["color_temperature_k"].NumberIn(1000, 100000);
    if (s.Has("cloud_cover")) d.cloudCover = s["cloud_cover"].NumberIn(0, 1);
  }
  if (j.Has("atmosphere") && !j["atmosphere"].IsNull()) {
    const JsonReader a = j["atmosphere"];
    a.CheckKeys({"tau0", "spectral", "sun_temperature_k", "pressure_hpa", "ozone_cm", "water_cm", "extinction_per_km",
                 "visibility_km", "airlight", "length_unit_m"});
    if (a.Has("tau0")) d.tau0 = a["tau0"].NumberIn(0, 5);
    d.spectral = a.Bool("spectral", false);
    if (a.Has("sun_temperature_k")) d.sunTemperatureK = a["sun_temperature_k"].NumberIn(1000, 100000);
    if (a.Has("pressure_hpa")) d.clearSky.pressure_hpa = a["pressure_hpa"].NumberIn(1, 1100);
    if (a.Has("ozone_cm")) d.clearSky.ozone_cm = a["ozone_cm"].NumberIn(0, 1);
    if (a.Has("water_cm")) d.clearSky.water_cm = a["water_cm"].NumberIn(0, 10);
    if (a.Has("extinction_per_km") && a.Has("visibility_km"))
      a.Fail("give extinction_per_km or visibility_km, not both");
    if (a.Has("extinction_per_km")) {
      const Rgb b = a["extinction_per_km"].RgbValue();
      for (int c = 0; c < 3; ++c)
        if (!(b[c] >= 0 && b[c] <= 1000))
          a["extinction_per_km"].Fail(fmt::format("must be in [0, 1000], got {}", b[c]));
      d.extinctionPerKm = b;
    }
    if (a.Has("visibility_km")) d.extinctionPerKm = Rgb(3.912 / a["visibility_km"].NumberIn(1e-3, 1e4));  // Koschmieder
    if (a.Has("airlight")) {
      const Rgb l = a["airlight"].RgbValue();
      for (int c = 0; c < 3; ++c)
        if (!(l[c] >= 0)) a["airlight"].Fail("must be >= 0");
      d.airlight = l;
    }
    if (a.Has("length_unit_m")) d.lengthUnit_m = a["length_unit_m"].Positive();
  }
  if (j.Has("ground")) {
    const JsonReader g = j["ground"];
    if (g.IsNull()) {
      d.ground.reset();
    } else {
      g.CheckKeys({"height", "albedo", "material", "reflected_light", "texture"});
      d.groundReflection = g.Bool("reflected_light", false);
      Ground gr;
      gr.material.albedo = Rgb(0.3);
      if (g.Has("material")) gr.material = ParseMaterial(g["material"], gr.material);
      if (g.Has("height")) gr.height = g["height"].Number();
      if (g.Has("albedo")) {
        gr.material.albedo = g["albedo"].RgbValue();
        for (int c = 0; c < 3; ++c)
          if (gr.material.albedo[c] < 0 || gr.material.albedo[c] > 1) g["albedo"].Fail("must be in [0, 1]");
      }
      if (g.Has("texture")) gr.texture = ParseTexture(g["texture"], true, gr.material.albedo);
      d.ground = gr;
    }
  }
  if (j.Has("clouds")) d.clouds = ParseClouds(j["clouds"]);
  if (j.Has("lights")) {
    const JsonReader L = j["lights"];
    for (size_t i = 0; i < L.Size(); ++i) {
      const JsonReader l = L.At(i);
      l.CheckKeys({"position", "intensity", "axis", "exponent", "shape", "samples"});
      PointLight p;
      p.position = l["position"].Vec3Value();
      if (l.Has("intensity")) {
        p.intensity = l["intensity"].RgbValue();
        for (int c = 0; c < 3; ++c)
          if (p.intensity[c] < 0) l["intensity"].Fail("must be >= 0");
      }
      if (l.Has("axis")) {
        p.axis = l["axis"].Vec3Value();
        if (!(glm::length(p.axis) > 0)) l["axis"].Fail("must be a non-zero vector");
        p.axis = glm::normalize(p.axis);
      }
      if (l.Has("exponent")) p.exponent = l["exponent"].NonNegative();
      if (l.Has("shape"))
        AppendExtendedSource(l, p, d.lights);
      else if (l.Has("samples"))
        l["samples"].Fail("needs a \"shape\" (an extended source)");
      else
        d.lights.push_back(p);
    }
  }
  if (j.Has("render")) {
    const JsonReader r = j["render"];
    r.CheckKeys({"shadows", "samples_per_pixel", "exposure", "response", "max_depth", "min_weight"});
    if (r.Has("response")) {
      const JsonReader c = r["response"];
      ResponseCurve curve;
      if (c.IsString()) {
        const std::string k = c.String();
        if (k == "srgb")
          curve.kind = ResponseCurve::Kind::kSrgb;
        else if (k == "linear")
          curve.kind = ResponseCurve::Kind::kLinear;
        else
          c.Fail(fmt::format("must be \"srgb\", \"linear\", {{\"gamma\": g}} or {{\"film\": {{...}}}}, got \"{}\"", k));
      } else {
        c.CheckKeys({"gamma", "film"});
        if (c.Has("gamma") == c.Has("film")) c.Fail("give one of \"gamma\" or \"film\"");
        if (c.Has("gamma")) {
          curve.kind = ResponseCurve::Kind::kGamma;
          curve.gamma = c["gamma"].NumberIn(0.1, 10);
        } else {
          const JsonReader f = c["film"];
          f.CheckKeys({"d_fog", "d_max", "gamma", "lg_h_mid"});
          curve.kind = ResponseCurve::Kind::kFilm;
          if (f.Has("d_fog")) curve.dFog = f["d_fog"].NumberIn(0, 10);
          if (f.Has("d_max")) curve.dMax = f["d_max"].NumberIn(0, 10);
          if (!(curve.dMax > curve.dFog)) f.Fail("d_max must exceed d_fog");
          if (f.Has("gamma")) curve.filmGamma = f["gamma"].NumberIn(0.01, 10);
          if (f.Has("lg_h_mid")) curve.lgHMid = f["lg_h_mid"].NumberIn(-20, 20);
        }
      }
      d.settings.response = curve;
    }
    d.settings.shadows = r.Bool("shadows", true);
    if (r.Has("samples_per_pixel")) {
      const int spp = r["samples_per_pixel"].IntIn(1, kMaxSamplesPerPixel);
      const int n = static_cast<int>(std::lround(std::sqrt(spp)));
      if (n * n != spp)
        r["samples_per_pixel"].Fail(
            fmt::format("must be a square number (1, 4, 9, 16, ...): the samples form an n x n grid, got {}", spp));
      d.settings.samplesPerPixel = spp;
    }
    if (r.Has("exposure")) d.settings.exposure = r["exposure"].Positive();
    if (r.Has("max_depth")) d.settings.maxDepth = r["max_depth"].IntIn(0, kMaxRayTreeDepth);
    if (r.Has("min_weight")) d.settings.minWeight = r["min_weight"].NumberIn(0, 1);
  }
  if (allowObjects && j.Has("objects")) {
    const JsonReader objs = j["objects"];
    if (objs.Size() > static_cast<size_t>(kMaxSceneObjects))
      objs.Fail(
          fmt::format("{} objects, more than the limit of {} (object ids are 16-bit)", objs.Size(), kMaxSceneObjects));
    const std::filesystem::path dir = std::filesystem::path(j.file()).parent_path();
    std::map<std::string, std::shared_ptr<const Model>> cache;
    for (size_t i = 0; i < objs.Size(); ++i) {
      const JsonReader o = objs.At(i);
      o.CheckKeys({"model", "position", "azimuth_deg"});
      PlacedModel pm;
      const JsonReader m = o["model"];
      if (m.IsString()) {
        pm.model = LoadReferencedModel(m, dir, cache);
      } else if (m.IsObject()) {
        pm.model = std::make_shared<const Model>(ParseModel(m));
      } else {
        m.Fail(fmt::format("must be a model file path or an inline model object, got {}", m.Describe()));
      }
      pm.position = o.Has("position") ? o["position"].Vec3Value() : Vec3(0.0);
      pm.azimuth_deg = o.Has("azimuth_deg") ? o["azimuth_deg"].Number() : 0.0;
      d.objects.push_back(pm);
    }
  }
  return d;
}

SceneDescription LoadSceneDescription(const std::string& file) {
  const JsonDocument doc = JsonDocument::Load(file);
  return ParseSceneDescription(doc.Root());
}

}  // namespace etalon
