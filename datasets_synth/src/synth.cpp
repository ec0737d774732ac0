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
#include <sstream>

#include "case_render.h"
#include "case_values.h"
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
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/scene_writer.h"
#include "etalon/renderer/stage.h"
#include "framing.h"
#include "sun_sampling.h"

#ifndef ETALON_DEFAULT_MODELS_DIR
#define ETALON_DEFAULT_MODELS_DIR "models/parts"
#endif

namespace etalon {

using synth::CyclesCaseOptions;
using synth::DrawFraming;
using synth::Framing;
using synth::MakeCameraSpec;
using synth::Quantize;
using synth::RenderStrips;
using synth::RenderWithCycles;
using synth::RenderWithPovray;
using synth::WrapDeg;

struct SynthGenerator::Bank {
  std::vector<std::shared_ptr<const Model>> models;
};

namespace {

// Random streams of a case: one per concern, so that e.g. the number of sun-search attempts never shifts
// the geometry, and the image size never shifts anything but the noise.
enum Stream : std::uint64_t { kParams = 0, kNoise = 1, kSun = 2, kGeometry = 3 };
enum Kind : std::uint64_t { kPartCase = 0, kEmptyCase = 1 };

void CheckRange(double lo, double hi, const char* loName, const char* hiName, double min, double max) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw InputError("", loName, "must be finite");
  if (lo < min) throw InputError("", loName, fmt::format("must be >= {}, got {}", min, lo));
  if (hi > max) throw InputError("", hiName, fmt::format("must be <= {}, got {}", max, hi));
  if (lo > hi) throw InputError("", loName, fmt::format("the range is reversed: minimum {} > maximum {}", lo, hi));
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
  bank_ = std::move(bank);
}

SynthGenerator::~SynthGenerator() = default;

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

// The conditions of the case (a scene without objects) and its file's text.
SceneDescription CaseConditions(const SynthOptions& o, const CaseDraw& c, const SunSpec& sun, const Framing& fr,
                                int index, const std::string& id, std::string& fileText) {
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
  SceneWriteOptions file;
  file.extraMembers.emplace_back(
      "_generator", nlohmann::json(fmt::format("etalon synth, seed {}, case {} ({})", o.seed, index, id)).dump());
  if (o.searchAzimuthStep_deg > 0)
    file.extraMembers.emplace_back("search", nlohmann::json{{"azimuth_step_deg", o.searchAzimuthStep_deg}}.dump());
  fileText = SceneDescriptionToJson(cond, file);
  return cond;
}

struct CasePhoto {
  cv::Mat photo, clean, id;  // id: the id image of the photo's pixels
  double exposure = 0;
  SunSpec sun;
};

// Renders the conditions with the part placed (unless object-free) and simulates the camera: the photo chain
// of photo_chain.h after a render with a border of the blur kernel's radius (the blur sees real scene there).
CasePhoto RenderCasePhoto(const SynthOptions& o, const SceneDescription& cond, const CaseDraw& c,
                          const std::shared_ptr<const Model>& model, bool placed, const Vec3& position,
                          const std::string& id, Rng& noise) {
  SceneDescription d = cond;
  const Camera camera(d.camera);
  const double albedo = std::max(Luminance(model->materials[0].albedo), 0.05);
  if (placed) d.objects.push_back(PlacedModel{model, position, c.azimuth});
  d.settings.shadows = true;
  d.settings.samplesPerPixel = o.supersample * o.supersample;
  const int pad = GaussianKernelRadius(c.psfSigma);
  d.camera =
      MakeCameraSpec(d.camera.position, d.camera.lookAt, o.width + 2 * pad, o.height + 2 * pad, camera.focal_px());
  const Scene scene = BuildScene(d);
  const RenderOutput r = RenderStrips(scene, o.threads);
  const cv::Rect inner(pad, pad, o.width, o.height);
  cv::Mat radiance = o.povray ? RenderWithPovray(scene, o.supersample, id) : r.radiance;
  if (o.cycles)
    radiance = RenderWithCycles(scene, CyclesCaseOptions(o.cyclesSamples, cond.tau0, o.seed, id), id).radiance;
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

// The part's truth: where it is, how it is turned, and how much of it the photo shows.
void PartTruth(const Model& model, const std::string& modelFile, const CaseDraw& c, const Framing& fr,
               const Camera& camera, const cv::Mat& id, nlohmann::json& t) {
  const auto px = camera.Project(fr.position);
  ETALON_CHECK(px.has_value(), "the placed part is behind the camera");
  int visible = 0, x0 = id.cols, y0 = id.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < id.rows; ++y)
    for (int x = 0; x < id.cols; ++x)
      if (id.at<std::uint16_t>(y, x) == 2) {
        ++visible;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
  t["type"] = model.name;
  t["model_file"] = modelFile;
  t["azimuth_deg"] = c.azimuth;
  t["symmetry_deg"] = model.symmetry_deg;
  t["position_world"] = Vec3Json(fr.position);
  t["position_px"] = {px->x, px->y};
  t["camera_distance_m"] = glm::length(fr.position - camera.position());
  t["span_px"] = fr.span_px;
  t["visible_px"] = visible;
  t["bbox_px"] = visible > 0 ? nlohmann::json::array({x0, y0, x1 - x0 + 1, y1 - y0 + 1}) : nlohmann::json::array();
}

}  // namespace

SynthCase SynthGenerator::Generate(int index) const {
  const SynthOptions& o = options_;
  ETALON_CHECK(index >= 0 && index < CaseCount(o), fmt::format("case index {} out of [0, {})", index, CaseCount(o)));
  const bool objectFree = index >= o.count;
  const std::uint64_t kind = objectFree ? kEmptyCase : kPartCase;
  const std::uint64_t k = static_cast<std::uint64_t>(objectFree ? index - o.count : index);
  Rng params(StreamSeed(o.seed, kind, k, kParams));
  Rng noise(StreamSeed(o.seed, kind, k, kNoise));
  Rng sunRng(StreamSeed(o.seed, kind, k, kSun));
  Rng geometry(StreamSeed(o.seed, kind, k, kGeometry));
  // An object-free case draws a part too: it frames the camera exactly like a part case, and is simply not
  // placed.
  const CaseDraw draw = DrawCase(o, static_cast<int>(bank_->models.size()), params);
  const auto& model = bank_->models[static_cast<size_t>(draw.modelIndex)];
  const SunSpec sun = CaseSun(draw, sunRng);
  const Framing fr = DrawFraming(o, *model, draw.azimuth, sun.dirToSun, geometry, index);

  SynthCase c;
  c.index = index;
  c.id = CaseId(o, index);
  c.conditions = CaseConditions(o, draw, sun, fr, index, c.id, c.conditionsJson);
  c.searchAzimuthStep_deg = o.searchAzimuthStep_deg;
  // Rendered from the values the file says (the writer reads them back bit for bit), with the part placed.
  CasePhoto shot = RenderCasePhoto(o, c.conditions, draw, model, !objectFree, fr.position, c.id, noise);
  c.photo = std::move(shot.photo);
  c.clean = std::move(shot.clean);

  nlohmann::json& t = c.truth;
  t["id"] = c.id;
  t["index"] = index;
  t["seed"] = o.seed;
  t["object_free"] = objectFree;
  if (objectFree)
    t["type"] = nullptr;
  else
    PartTruth(*model, modelFiles_[static_cast<size_t>(draw.modelIndex)], draw, fr, Camera(c.conditions.camera), shot.id,
              t);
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
  t["ground_albedo"] = draw.groundAlbedo;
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
