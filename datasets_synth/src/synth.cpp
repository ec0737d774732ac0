// The case generator: draws a conveyor-cell configuration as the values of a conditions file, renders them
// and simulates the photo, and writes the file with the scene writer, which reads back as the very values
// rendered (docs/datasets.md describes the distributions).
#include "etalon/datasets_synth/synth.h"

#include <fmt/format.h>
#include <stdlib.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "case_lens.h"
#include "case_render.h"
#include "case_values.h"
#include "distractors.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "etalon/core/gaussian.h"
#include "etalon/core/geometry2d.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/cycles_export.h"
#include "etalon/datasets_synth/photo_chain.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/lens_distortion.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/scene_writer.h"
#include "etalon/renderer/stage.h"
#include "framing.h"
#include "scene_layout.h"
#include "sun_sampling.h"

#ifndef ETALON_DEFAULT_MODELS_DIR
#define ETALON_DEFAULT_MODELS_DIR "models/parts"
#endif

namespace etalon {

using synth::CyclesCaseOptions;
using synth::DistractorBankSeed;
using synth::DrawCaseLens;
using synth::DrawFraming;
using synth::DrawSceneLayout;
using synth::Framing;
using synth::LayoutItem;
using synth::MakeCameraSpec;
using synth::Quantize;
using synth::RenderStrips;
using synth::RenderWithCycles;
using synth::RenderWithPovray;
using synth::SceneLayout;
using synth::ThroughLens;
using synth::WrapDeg;

struct SynthGenerator::Bank {
  std::vector<std::shared_ptr<const Model>> models;
  std::uint64_t distractorBankSeed = 0;  // scenes: the random-part distractors' bank (distractors.h)
};

namespace {

// Random streams of a case: one per concern, so that e.g. the number of sun-search attempts never shifts
// the geometry, and the image size never shifts anything but the noise.
enum Stream : std::uint64_t {
  kParams = 0,
  kNoise = 1,
  kSun = 2,
  kGeometry = 3,
  kLayout = 4,        // a scene's other parts, its distractors and their places
  kBelt = 5,          // a scene's belt texture
  kPerturbation = 6,  // the errors of the stated conditions
  kPhotoFormat = 7,   // PNG or JPEG, and the JPEG quality
  kLens = 8,          // lens distortion
};
enum Kind : std::uint64_t { kPartCase = 0, kEmptyCase = 1, kSceneCase = 2, kClutterCase = 3 };

void CheckRange(double lo, double hi, const char* loName, const char* hiName, double min, double max) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw InputError("", loName, "must be finite");
  if (lo < min) throw InputError("", loName, fmt::format("must be >= {}, got {}", min, lo));
  if (hi > max) throw InputError("", hiName, fmt::format("must be <= {}, got {}", max, hi));
  if (lo > hi) throw InputError("", loName, fmt::format("the range is reversed: minimum {} > maximum {}", lo, hi));
}

// An integer range [lo, hi] within [min, max], named `name` (the option "<name>_min"/"<name>_max").
void CheckCountRange(int lo, int hi, const std::string& name, int min, int max) {
  if (lo < min) throw InputError("", name + "_min", fmt::format("must be >= {}, got {}", min, lo));
  if (hi > max) throw InputError("", name + "_max", fmt::format("must be <= {}, got {}", max, hi));
  if (lo > hi)
    throw InputError("", name + "_min", fmt::format("the range is reversed: minimum {} > maximum {}", lo, hi));
}

nlohmann::json Vec3Json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

void ValidateSynthOptions(const SynthOptions& o) {
  if (o.povray && o.cycles) throw InputError("", "cycles", "POV-Ray and Cycles photos exclude each other");
  if (o.povray && !pov::PovrayAvailable())
    throw InputError("", "povray", "povray is not on PATH (scripts/install_deps.sh installs it)");
  if (o.cycles && !cycles::BlenderAvailable())
    throw InputError("", "cycles", "blender is not on PATH (scripts/install_deps.sh installs it)");
  if (o.cyclesSamples < 1 || o.cyclesSamples > 100000)
    throw InputError("", "cycles_samples", fmt::format("must be in [1, 100000], got {}", o.cyclesSamples));
  if (o.count < 0) throw InputError("", "count", fmt::format("must be >= 0, got {}", o.count));
  if (o.objectFree < 0) throw InputError("", "object_free", fmt::format("must be >= 0, got {}", o.objectFree));
  if (static_cast<long long>(o.count) + o.objectFree > 10'000'000)
    throw InputError("", "count", "count + object_free must not exceed 10000000");
  if (o.width < 32 || o.width > 16384)
    throw InputError("", "width", fmt::format("must be in [32, 16384], got {}", o.width));
  if (o.height < 32 || o.height > 16384)
    throw InputError("", "height", fmt::format("must be in [32, 16384], got {}", o.height));
  CheckRange(o.distanceMin_m, o.distanceMax_m, "distance_min_m", "distance_max_m", 1e-3, 1e6);
  CheckRange(0.0, o.tiltMax_deg, "tilt_max_deg", "tilt_max_deg", 0.0, 80.0);
  CheckRange(o.horizonMargin_deg, o.horizonMargin_deg, "horizon_margin_deg", "horizon_margin_deg", 0.0, 89.0);
  CheckRange(o.spanMin_px, o.spanMax_px, "span_min_px", "span_max_px", 1.0, 1e5);
  CheckRange(0.0, o.beltOffsetMax_m, "belt_offset_max_m", "belt_offset_max_m", 0.0, 1e6);
  CheckRange(o.marginFraction, o.marginFraction, "margin_fraction", "margin_fraction", 0.0, 0.4);
  CheckRange(o.shadowInsideMin, o.shadowInsideMin, "shadow_inside_min", "shadow_inside_min", 0.0, 1.0);
  CheckRange(o.sunElevationMin_deg, o.sunElevationMax_deg, "sun_elevation_min_deg", "sun_elevation_max_deg", 1.0, 89.0);
  CheckRange(o.placeTimeSunFraction, o.placeTimeSunFraction, "place_time_sun_fraction", "place_time_sun_fraction", 0.0,
             1.0);
  CheckRange(o.diffuseRatioMin, o.diffuseRatioMax, "diffuse_ratio_min", "diffuse_ratio_max", 0.0, 100.0);
  CheckRange(o.tau0Min, o.tau0Max, "tau0_min", "tau0_max", 0.0, 5.0);
  CheckRange(o.groundAlbedoMin, o.groundAlbedoMax, "ground_albedo_min", "ground_albedo_max", 0.0, 1.0);
  if (o.supersample < 1 || o.supersample > 16)
    throw InputError("", "supersample",
                     fmt::format("must be in [1, 16] (n×n samples per pixel), got {}", o.supersample));
  CheckRange(o.psfSigmaMin, o.psfSigmaMax, "psf_sigma_min", "psf_sigma_max", 0.0, 50.0);
  CheckRange(o.noiseMin, o.noiseMax, "noise_min", "noise_max", 0.0, 100.0);
  CheckRange(o.whiteLevel, o.whiteLevel, "white_level", "white_level", 1.0, 255.0);
  CheckRange(o.exposureJitter, o.exposureJitter, "exposure_jitter", "exposure_jitter", 0.0, 0.9);
  CheckRange(o.searchAzimuthStep_deg, o.searchAzimuthStep_deg, "search_azimuth_step_deg", "search_azimuth_step_deg",
             0.0, 360.0);
  if (o.threads < 0) throw InputError("", "threads", fmt::format("must be >= 0, got {}", o.threads));
  if (o.sceneMaxInstances < 1 || o.sceneMaxInstances > 64)
    throw InputError("", "scene_max_instances", fmt::format("must be in [1, 64], got {}", o.sceneMaxInstances));
  CheckCountRange(o.partsMin, o.partsMax, "parts", 1, o.sceneMaxInstances);
  CheckCountRange(o.distractorsMin, o.distractorsMax, "distractors", 0, 10);
  CheckRange(o.closeFraction, o.closeFraction, "close_fraction", "close_fraction", 0.0, 1.0);
  CheckRange(o.visibleMin, o.visibleMin, "visible_min", "visible_min", 0.0, 1.0);
  if (o.uncertainty) ValidateCaptureUncertainty(*o.uncertainty);
  CheckRange(o.jpegFraction, o.jpegFraction, "jpeg_fraction", "jpeg_fraction", 0.0, 1.0);
  CheckRange(o.distortionFraction, o.distortionFraction, "distortion_fraction", "distortion_fraction", 0.0, 1.0);
}

std::string DefaultModelDir() {
  if (const char* env = std::getenv("ETALON_MODELS_DIR"); env && *env) return env;
  return ETALON_DEFAULT_MODELS_DIR;
}

std::vector<std::string> ResolveModelFiles(const SynthOptions& o) {
  if (!o.modelFiles.empty()) return o.modelFiles;
  const std::string dir = DefaultModelDir();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir, "", "the default model directory does not exist (give the models explicitly)");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path().string());
  if (ec) throw InputError(dir, "", "cannot list the default model directory: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir, "", "the default model directory holds no *.json model");
  return files;
}

int CaseCount(const SynthOptions& o) { return o.count + o.objectFree; }

std::string CaseId(const SynthOptions& o, int index) {
  if (o.scenes)
    return index < o.count ? fmt::format("scene_{:05d}", index) : fmt::format("clutter_{:05d}", index - o.count);
  return index < o.count ? fmt::format("part_{:05d}", index) : fmt::format("empty_{:05d}", index - o.count);
}

SynthGenerator::SynthGenerator(SynthOptions options) : options_(std::move(options)) {
  ValidateSynthOptions(options_);
  modelFiles_ = ResolveModelFiles(options_);
  auto bank = std::make_unique<Bank>();
  for (const std::string& f : modelFiles_) {
    auto m = std::make_shared<Model>(LoadModel(f));
    if (!m->bounds.IsBounded() || m->bounds.IsEmpty())
      throw InputError(f, "csg", "the part is unbounded (a synthetic part must be a finite solid)");
    if (m->bounds.hi.z <= 0) throw InputError(f, "csg", "the part lies below the belt (z <= 0); models stand on z = 0");
    bank->models.push_back(std::move(m));
  }
  bank->distractorBankSeed = DistractorBankSeed(options_.seed, bank->models, options_.randomBank);
  bank_ = std::move(bank);
}

SynthGenerator::~SynthGenerator() = default;

std::uint64_t SynthGenerator::distractorBankSeed() const { return bank_->distractorBankSeed; }

namespace {

// A case's values from its parameter stream, in the stream's fixed draw order (docs/datasets.md).
struct CaseDraw {
  int modelIndex = 0;
  double azimuth = 0, psfSigma = 0, noiseSigma = 0, exposureJitter = 1, groundAlbedo = 0, diffuseRatio = 0, tau0 = 0;
  double sunElevation = 0, sunAzimuth = 0;
  bool placeTime = false;
};

CaseDraw DrawCase(const SynthOptions& o, int bankSize, Rng& params) {
  CaseDraw c;
  c.modelIndex = params.UniformInt(0, bankSize - 1);
  c.azimuth = WrapDeg(Quantize(params.Uniform(0.0, 360.0), 4));
  c.psfSigma = Quantize(params.Uniform(o.psfSigmaMin, o.psfSigmaMax), 4);
  c.noiseSigma = Quantize(params.Uniform(o.noiseMin, o.noiseMax), 4);
  c.exposureJitter = params.Uniform(1.0 - o.exposureJitter, 1.0 + o.exposureJitter);
  c.groundAlbedo = Quantize(params.Uniform(o.groundAlbedoMin, o.groundAlbedoMax), 4);
  c.diffuseRatio = Quantize(params.Uniform(o.diffuseRatioMin, o.diffuseRatioMax), 4);
  c.tau0 = Quantize(params.Uniform(o.tau0Min, o.tau0Max), 4);
  c.sunElevation = params.Uniform(o.sunElevationMin_deg, o.sunElevationMax_deg);
  c.sunAzimuth = params.Uniform(0.0, 360.0);
  c.placeTime = params.Uniform() < o.placeTimeSunFraction;
  return c;
}

// The sun exactly as the conditions file says it (place + time go through SPA).
SunSpec CaseSun(const CaseDraw& c, Rng& sunRng) {
  if (!c.placeTime) return SunFromAngles(WrapDeg(Quantize(c.sunAzimuth, 4)), Quantize(c.sunElevation, 4));
  const PlaceTimeSun s = DrawPlaceTimeSun(c.sunElevation, sunRng);
  SunObserver observer;
  observer.latitude_deg = s.latitude_deg;
  observer.longitude_deg = s.longitude_deg;
  return SunFromPlaceAndTime(observer, s.time, "sun.");
}

// The true capture conditions of the case (a scene without objects, a plain belt).
SceneDescription CaseCapture(const SynthOptions& o, const CaseDraw& c, const SunSpec& sun, const Framing& fr,
                             const std::string& id) {
  CameraSpec camSpec = MakeCameraSpec(fr.eye, fr.aim, o.width, o.height, 1.0);
  camSpec.hfov_deg = fr.hfov_deg;
  SceneDescription cond;
  cond.file = id + ".conditions.json";
  cond.camera = camSpec;
  cond.sun = sun;
  cond.diffuseRatio = c.diffuseRatio;
  cond.tau0 = c.tau0;
  Ground belt;
  belt.height = 0.0;
  belt.material.albedo = Rgb(c.groundAlbedo);
  cond.ground = belt;
  return cond;
}

// The conditions file's text: the stated conditions, the search, the stated uncertainty.
std::string ConditionsText(const SynthOptions& o, const SceneDescription& cond, int index, const std::string& id) {
  SceneWriteOptions file;
  file.extraMembers.emplace_back(
      "_generator", nlohmann::json(fmt::format("etalon synth, seed {}, case {} ({})", o.seed, index, id)).dump());
  nlohmann::json search = nlohmann::json::object();
  if (o.searchAzimuthStep_deg > 0) search["azimuth_step_deg"] = o.searchAzimuthStep_deg;
  if (o.scenes) search["max_instances"] = o.sceneMaxInstances;
  if (!search.empty()) file.extraMembers.emplace_back("search", search.dump());
  if (o.uncertainty) {
    const CaptureUncertainty& u = *o.uncertainty;
    file.extraMembers.emplace_back("uncertainty", nlohmann::json{{"camera_position_m", u.cameraPosition_m},
                                                                 {"camera_angle_deg", u.cameraAngle_deg},
                                                                 {"focal_rel", u.focalRel},
                                                                 {"sun_angle_deg", u.sunAngle_deg}}
                                                      .dump());
  }
  return SceneDescriptionToJson(cond, file);
}

// A scene's belt: fBm noise between albedos g (1 ∓ c), whose mean is the plain belt's albedo g; the feature
// size log-uniform in [5, 50] mm, the contrast c uniform in [0.1, 0.4] (less where g (1 + c) would exceed 1).
nlohmann::json DrawBeltTexture(double groundAlbedo, Rng& belt) {
  const double contrast = std::min(belt.Uniform(0.1, 0.4), (1.0 - groundAlbedo) / std::max(groundAlbedo, 1e-9));
  const double size = Quantize(std::exp(belt.Uniform(std::log(0.005), std::log(0.05))), 5);
  const int octaves = belt.UniformInt(3, 5);
  const int seed = belt.UniformInt(0, 1 << 30);
  const double dark = Quantize(groundAlbedo * (1.0 - contrast), 5);
  return {{"type", "noise"},    {"size", size}, {"albedo", dark}, {"albedo2", Quantize(2 * groundAlbedo - dark, 5)},
          {"octaves", octaves}, {"seed", seed}};
}

struct CasePhoto {
  cv::Mat photo, clean, id;  // id: the id image of the photo's pixels
  double exposure = 0;
  SunSpec sun;
};

// Renders the scene (the true capture with the objects placed) and simulates the camera: the photo chain of
// photo_chain.h after a render with a border of the blur kernel's radius (the blur sees real scene there).
// The exposure is set for a surface of `exposed`'s albedo.
CasePhoto RenderCasePhoto(const SynthOptions& o, const SceneDescription& rendered, const CaseDraw& c,
                          const Model& exposed, const std::string& id, Rng& noise) {
  SceneDescription d = rendered;
  const Camera camera(d.camera);
  const double albedo = std::max(Luminance(exposed.materials[0].albedo), 0.05);
  d.settings.shadows = true;
  d.settings.samplesPerPixel = o.supersample * o.supersample;
  const int pad = GaussianKernelRadius(c.psfSigma);
  // The same camera over the larger frame: the focal length and the principal point (the centre) stay.
  d.camera.width = o.width + 2 * pad;
  d.camera.height = o.height + 2 * pad;
  d.camera.hfov_deg = Degrees(2.0 * std::atan(0.5 * d.camera.width / camera.focal_px()));
  const Scene scene = BuildScene(d);
  const RenderOutput r = RenderStrips(scene, o.threads);
  const cv::Rect inner(pad, pad, o.width, o.height);
  cv::Mat radiance = r.radiance;
  if (o.povray || o.cycles) {
    // Neither exporter can say etalon's fBm texture: their belt is plain, of the texture's mean albedo.
    auto external = [&](SceneDescription e) {
      if (e.ground) e.ground->texture.reset();
      const Scene exported = BuildScene(e);
      return o.povray ? RenderWithPovray(exported, o.supersample, id)
                      : RenderWithCycles(exported, CyclesCaseOptions(o.cyclesSamples, d.tau0, o.seed, id), id).radiance;
    };
    radiance = d.camera.distortion && !d.camera.distortion->IsNone() ? ThroughLens(d, external) : external(d);
  }
  const cv::Mat blurred = GaussianBlur(radiance, c.psfSigma)(inner);
  // Exposure: a surface of the part's albedo facing the sun (plus the full sky) maps to whiteLevel; Cycles'
  // photos are metered from the frame itself, as a camera would.
  SensorParams sensor;
  sensor.exposure = o.cycles
                        ? MeteredExposure(blurred) * c.exposureJitter
                        : AutoExposure(scene.lighting) * SrgbDecode(o.whiteLevel / 255.0) / albedo * c.exposureJitter;
  sensor.noiseSigma = c.noiseSigma;
  CasePhoto out;
  out.photo = ExposeEncodeQuantise(blurred, sensor, noise, o.keepClean ? &out.clean : nullptr);
  out.id = r.id(inner);
  out.exposure = sensor.exposure;
  out.sun = *d.sun;
  return out;
}

// The pixels of the id image that see object `value`: their count and box [x, y, w, h] ([] when none).
void IdPixels(const cv::Mat& id, int value, nlohmann::json& count, nlohmann::json& box) {
  int visible = 0, x0 = id.cols, y0 = id.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < id.rows; ++y)
    for (int x = 0; x < id.cols; ++x)
      if (id.at<std::uint16_t>(y, x) == value) {
        ++visible;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
  count = visible;
  box = visible > 0 ? nlohmann::json::array({x0, y0, x1 - x0 + 1, y1 - y0 + 1}) : nlohmann::json::array();
}

nlohmann::json ProjectionJson(const Camera& camera, const Vec3& p) {
  const auto px = camera.Project(p);
  ETALON_CHECK(px.has_value(), "a placed object is behind the camera");
  return {px->x, px->y};
}

// The part's truth: where it is, how it is turned, and how much of it the photo shows.
void PartTruth(const Model& model, const std::string& modelFile, const CaseDraw& c, const Framing& fr,
               const Camera& camera, const cv::Mat& id, nlohmann::json& t) {
  t["type"] = model.name;
  t["model_file"] = modelFile;
  t["azimuth_deg"] = c.azimuth;
  t["symmetry_deg"] = model.symmetry_deg;
  t["position_world"] = Vec3Json(fr.position);
  t["position_px"] = ProjectionJson(camera, fr.position);
  t["camera_distance_m"] = glm::length(fr.position - camera.position());
  t["span_px"] = fr.span_px;
  IdPixels(id, 2, t["visible_px"], t["bbox_px"]);
}

nlohmann::json FootprintJson(const std::vector<Vec2>& footprint) {
  nlohmann::json j = nlohmann::json::array();
  for (const Vec2& v : footprint) j.push_back({v.x, v.y});
  return j;
}

// A scene's truth: every part (its instance: the keys of a part case, and how much of it the scene hides) and
// every distractor; the top-level part keys are the first instance's.
void SceneTruth(const SceneLayout& layout, const std::vector<std::string>& modelFiles, const Camera& camera,
                const cv::Mat& id, nlohmann::json& t) {
  nlohmann::json instances = nlohmann::json::array(), distractors = nlohmann::json::array();
  int objectId = 2;
  bool close = false;
  for (const LayoutItem& p : layout.parts) {
    nlohmann::json j = {{"type", p.model->name},
                        {"model_file", modelFiles[static_cast<size_t>(p.bankIndex)]},
                        {"azimuth_deg", p.azimuth_deg},
                        {"symmetry_deg", p.model->symmetry_deg},
                        {"position_world", Vec3Json(p.position)},
                        {"position_px", ProjectionJson(camera, p.position)},
                        {"camera_distance_m", glm::length(p.position - camera.position())},
                        {"span_px", std::max(p.aloneBox.width, p.aloneBox.height)},
                        {"visible_fraction", static_cast<double>(p.visiblePx) / p.alonePx},
                        {"footprint_world", FootprintJson(p.footprint)}};
    IdPixels(id, objectId++, j["visible_px"], j["bbox_px"]);
    if (p.closeTo >= 0) {
      j["close_to"] = p.closeTo;
      j["placement"] = p.placement;
    }
    close = close || p.closeTo >= 0;
    instances.push_back(std::move(j));
  }
  for (const LayoutItem& d : layout.distractors) {
    nlohmann::json j = {{"kind", d.kind},
                        {"name", d.model->name},
                        {"azimuth_deg", d.azimuth_deg},
                        {"position_world", Vec3Json(d.position)},
                        {"position_px", ProjectionJson(camera, d.position)},
                        {"footprint_world", FootprintJson(d.footprint)}};
    IdPixels(id, objectId++, j["visible_px"], j["bbox_px"]);
    distractors.push_back(std::move(j));
  }
  if (instances.empty()) {
    t["type"] = nullptr;
  } else {
    for (const char* key : {"type", "model_file", "azimuth_deg", "symmetry_deg", "position_world", "position_px",
                            "camera_distance_m", "span_px", "visible_px", "bbox_px"})
      t[key] = instances[0][key];
  }
  t["instances"] = std::move(instances);
  t["distractors"] = std::move(distractors);
  t["close"] = close;
}

nlohmann::json PerturbationJson(const CapturePerturbation& p, const CameraSpec& trueCamera) {
  return {{"camera_shift_m", Vec3Json(p.cameraShift_m)},
          {"camera_rotation_deg", Vec3Json(p.cameraRotation_deg)},
          {"camera_angle_deg", glm::length(p.cameraRotation_deg)},
          {"focal_factor", p.focalFactor},
          {"sun_rotation_deg", Vec3Json(p.sunRotation_deg)},
          {"sun_angle_deg", glm::length(p.sunRotation_deg)},
          {"true_camera",
           {{"position", Vec3Json(trueCamera.position)},
            {"look_at", Vec3Json(trueCamera.lookAt)},
            {"up", Vec3Json(trueCamera.up)},
            {"hfov_deg", *trueCamera.hfov_deg}}}};
}

}  // namespace

SynthCase SynthGenerator::Generate(int index) const {
  const SynthOptions& o = options_;
  ETALON_CHECK(index >= 0 && index < CaseCount(o), fmt::format("case index {} out of [0, {})", index, CaseCount(o)));
  const bool objectFree = index >= o.count;
  const std::uint64_t kind =
      o.scenes ? (objectFree ? kClutterCase : kSceneCase) : (objectFree ? kEmptyCase : kPartCase);
  const std::uint64_t k = static_cast<std::uint64_t>(objectFree ? index - o.count : index);
  auto stream = [&](Stream s) { return Rng(StreamSeed(o.seed, kind, k, s)); };
  Rng params = stream(kParams), noise = stream(kNoise), sunRng = stream(kSun), geometry = stream(kGeometry);
  // An object-free case draws a part too: it frames the camera exactly like a part case, and is simply not
  // placed.
  const CaseDraw draw = DrawCase(o, static_cast<int>(bank_->models.size()), params);
  const auto& model = bank_->models[static_cast<size_t>(draw.modelIndex)];
  const SunSpec sun = CaseSun(draw, sunRng);
  const Framing fr = DrawFraming(o, *model, draw.azimuth, sun.dirToSun, geometry, index);

  SynthCase c;
  c.index = index;
  c.id = CaseId(o, index);
  c.searchAzimuthStep_deg = o.searchAzimuthStep_deg;
  const SceneDescription capture = [&] {
    SceneDescription d = CaseCapture(o, draw, sun, fr, c.id);
    Rng lens = stream(kLens);
    if (lens.Uniform() < o.distortionFraction)
      if (const auto l = DrawCaseLens(o, d.camera, lens)) d.camera.distortion = *l;
    return d;
  }();
  const Camera camera(capture.camera);

  // What the photo shows: the part, or a scene's parts and distractors on its textured belt.
  c.rendered = capture;
  std::optional<SceneLayout> layout;
  nlohmann::json beltTexture;
  if (o.scenes) {
    LayoutItem first;
    first.model = model;
    first.bankIndex = draw.modelIndex;
    first.position = fr.position;
    first.azimuth_deg = draw.azimuth;
    Rng layoutRng = stream(kLayout);
    layout = DrawSceneLayout(o, bank_->models, bank_->distractorBankSeed, camera, objectFree ? nullptr : &first,
                             layoutRng, index);
    for (const auto* group : {&layout->parts, &layout->distractors})
      for (const LayoutItem& it : *group)
        c.rendered.objects.push_back(PlacedModel{it.model, it.position, it.azimuth_deg});
    Rng belt = stream(kBelt);
    beltTexture = DrawBeltTexture(draw.groundAlbedo, belt);
    c.rendered.ground->texture =
        ParseTexture(ReadJson(beltTexture, c.id + " belt", "ground.texture"), true, c.rendered.ground->material.albedo);
  } else if (!objectFree) {
    c.rendered.objects.push_back(PlacedModel{model, fr.position, draw.azimuth});
  }

  // What the conditions file says: the capture, its camera and sun perturbed when an uncertainty is stated.
  c.conditions = capture;
  std::optional<CapturePerturbation> perturbation;
  if (o.uncertainty) {
    Rng perturb = stream(kPerturbation);
    perturbation = DrawCapturePerturbation(*o.uncertainty, sun.dirToSun, perturb);
    c.conditions.camera = PerturbedCamera(capture.camera, *perturbation);
    c.conditions.sun = PerturbedSun(sun, *perturbation);
  }
  c.conditionsJson = ConditionsText(o, c.conditions, index, c.id);

  CasePhoto shot = RenderCasePhoto(o, c.rendered, draw, *model, c.id, noise);
  c.photo = std::move(shot.photo);
  c.clean = std::move(shot.clean);
  Rng format = stream(kPhotoFormat);
  const bool jpeg = format.Uniform() < o.jpegFraction;
  if (jpeg) c.jpegQuality = format.UniformInt(80, 95);
  c.photoFile = c.id + (jpeg ? ".jpg" : ".png");

  nlohmann::json& t = c.truth;
  t["id"] = c.id;
  t["index"] = index;
  t["seed"] = o.seed;
  t["object_free"] = objectFree;
  if (layout)
    SceneTruth(*layout, modelFiles_, camera, shot.id, t);
  else if (objectFree)
    t["type"] = nullptr;
  else
    PartTruth(*model, modelFiles_[static_cast<size_t>(draw.modelIndex)], draw, fr, camera, shot.id, t);
  t["photo"] = c.photoFile;
  if (jpeg) t["jpeg_quality"] = c.jpegQuality;
  t["psf_sigma_px"] = draw.psfSigma;
  t["noise_sigma"] = draw.noiseSigma;
  // The noise is independent per channel, so a grey conversion averages part of it away: this is its sigma in
  // the Rec. 601 grey image 0.299 R + 0.587 G + 0.114 B (the grey that OpenCV's cvtColor and `etalon psf` use).
  t["noise_sigma_grey"] = draw.noiseSigma * std::sqrt(0.299 * 0.299 + 0.587 * 0.587 + 0.114 * 0.114);
  t["exposure"] = shot.exposure;
  t["supersample"] = o.supersample;
  t["sun_given_as"] = draw.placeTime ? "place_time" : "azimuth_elevation";
  t["sun_azimuth_deg"] = shot.sun.azimuth_deg;
  t["sun_elevation_deg"] = shot.sun.elevation_deg;
  t["camera_tilt_deg"] = fr.tilt_deg;
  t["camera_azimuth_deg"] = fr.cameraAzimuth_deg;
  if (const auto& d = capture.camera.distortion)
    t["distortion"] = {{"k1", d->k1}, {"k2", d->k2}, {"p1", d->p1}, {"p2", d->p2}, {"k3", d->k3}};
  if (perturbation) t["perturbation"] = PerturbationJson(*perturbation, capture.camera);
  t["ground_albedo"] = draw.groundAlbedo;
  if (o.scenes) t["belt_texture"] = beltTexture;
  t["diffuse_ratio"] = draw.diffuseRatio;
  t["tau0"] = draw.tau0;
  t["renderer"] = o.povray ? "povray-radiosity" : o.cycles ? "cycles" : "etalon";
  if (o.cycles) t["cycles_samples"] = o.cyclesSamples;
  return c;
}

SynthCase GenerateCase(const SynthOptions& options, int index) { return SynthGenerator(options).Generate(index); }

std::vector<SynthCase> GenerateSet(const SynthOptions& options) {
  SynthOptions inner = options;
  inner.threads = 0;  // the renders join the set's arena
  const SynthGenerator gen(inner);
  std::vector<SynthCase> cases(static_cast<size_t>(CaseCount(options)));
  auto run = [&] {
    tbb::parallel_for(0, CaseCount(options), [&](int i) { cases[static_cast<size_t>(i)] = gen.Generate(i); });
  };
  if (options.threads > 0)
    tbb::task_arena(options.threads).execute(run);
  else
    run();
  return cases;
}

}  // namespace etalon
