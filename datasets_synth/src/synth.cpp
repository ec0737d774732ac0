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

#include "etalon/core/atomic_file.h"
#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "etalon/core/gaussian.h"
#include "etalon/core/geometry2d.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/photo_chain.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/scene_writer.h"
#include "etalon/renderer/stage.h"
#include "sun_sampling.h"

#ifndef ETALON_DEFAULT_MODELS_DIR
#define ETALON_DEFAULT_MODELS_DIR "models/parts"
#endif

namespace etalon {

struct SynthGenerator::Bank {
  std::vector<std::shared_ptr<const Model>> models;
};

namespace {

// Random streams of a case: one per concern, so that e.g. the number of sun-search attempts never shifts
// the geometry, and the image size never shifts anything but the noise.
enum Stream : std::uint64_t { kParams = 0, kNoise = 1, kSun = 2, kGeometry = 3 };
enum Kind : std::uint64_t { kPartCase = 0, kEmptyCase = 1 };

constexpr int kMaxFramingAttempts = 5000;
constexpr int kRenderStripRows = 64;  // bounds the renderer's per-sample memory for large images

// Values written to the files are rounded to `decimals` first (readable files), then used as written.
double Quantize(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;  // a correctly rounded quotient: prints as the short decimal
}
double WrapDeg(double a) {
  a = std::fmod(a, 360.0);
  if (a < 0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

void CheckRange(double lo, double hi, const char* loName, const char* hiName, double min, double max) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw InputError("", loName, "must be finite");
  if (lo < min) throw InputError("", loName, fmt::format("must be >= {}, got {}", min, lo));
  if (hi > max) throw InputError("", hiName, fmt::format("must be <= {}, got {}", max, hi));
  if (lo > hi) throw InputError("", loName, fmt::format("the range is reversed: minimum {} > maximum {}", lo, hi));
}

nlohmann::json Vec3Json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// The camera of a case: at `eye`, looking at belt point `aim`, focal length f_px (given as hfov_deg).
CameraSpec MakeCameraSpec(const Vec3& eye, const Vec3& aim, int width, int height, double focal_px) {
  CameraSpec c;
  c.position = eye;
  c.lookAt = aim;
  c.up = Vec3(0, 0, 1);
  c.width = width;
  c.height = height;
  c.hfov_deg = Degrees(2.0 * std::atan(0.5 * width / focal_px));
  return c;
}

// The part's model-frame box, rotated and placed: its 8 corners bound the placed solid.
std::array<Vec3, 8> PlacedCorners(const Bounds3& b, const Vec3& position, double azimuth_deg) {
  const Affine w = PlacementTransform(position, azimuth_deg);
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) c[static_cast<size_t>(i)] = w.Apply(b.Corner(i));
  return c;
}

// The larger side of the part's silhouette box in the image: rays on a grid over the projected model box
// (cheap: a few thousand rays against one object, no ground).
double SilhouetteSpan(const Model& model, const Vec3& position, double azimuth_deg, const Camera& cam, double x0,
                      double y0, double x1, double y1) {
  constexpr int kGrid = 48;
  Scene s;
  s.camera = cam;
  s.ground.reset();
  s.AddObject(model, position, azimuth_deg);
  s.Finalize();
  const double dx = (x1 - x0) / kGrid, dy = (y1 - y0) / kGrid;
  double lx = kInf, ly = kInf, hx = -kInf, hy = -kInf;
  for (int i = 0; i <= kGrid; ++i)
    for (int j = 0; j <= kGrid; ++j) {
      const double x = x0 + j * dx, y = y0 + i * dy;
      if (TraceRay(s, cam.PrimaryRay(x, y)).id != 2) continue;
      lx = std::min(lx, x), hx = std::max(hx, x), ly = std::min(ly, y), hy = std::max(hy, y);
    }
  if (!(hx >= lx)) return 0.0;
  return std::max(hx - lx + dx, hy - ly + dy);  // + one cell: the sampled extent under-estimates by ~a cell
}

struct Framing {
  Vec3 eye, aim, position;
  double hfov_deg = 0, tilt_deg = 0, cameraAzimuth_deg = 0, span_px = 0;
};

// Where the ray through pixel (x, y) meets the belt (z = 0); nullopt when it does not go down.
std::optional<Vec3> OnBelt(const Camera& cam, double x, double y) {
  const Vec3 d = cam.Direction(x, y);
  if (!(d.z < -1e-9)) return std::nullopt;
  return cam.position() + d * (-cam.position().z / d.z);
}

// Bounding box in pixels of projected points; false when a point is behind the camera.
bool ProjectBox(const Camera& cam, const std::array<Vec3, 8>& pts, double& x0, double& y0, double& x1, double& y1) {
  x0 = y0 = kInf;
  x1 = y1 = -kInf;
  for (const Vec3& p : pts) {
    const auto q = cam.Project(p);
    if (!q) return false;
    x0 = std::min(x0, q->x);
    y0 = std::min(y0, q->y);
    x1 = std::max(x1, q->x);
    y1 = std::max(y1, q->y);
  }
  return true;
}

// Fraction of the part's shadow shell (its box and the box swept along the sun onto the belt, §5.3) that
// projects inside the image.
double ShadowInsideFraction(const Camera& cam, const std::array<Vec3, 8>& box, const Vec3& toSun) {
  std::vector<Vec2> ground;
  for (const Vec3& c : box) {
    const double h = std::max(0.0, c.z);
    ground.emplace_back(c.x, c.y);
    ground.emplace_back(c.x - toSun.x * h / toSun.z, c.y - toSun.y * h / toSun.z);
  }
  std::vector<Vec2> image;
  for (const Vec2& g : ConvexHull(ground)) {
    const auto q = cam.Project(Vec3(g.x, g.y, 0.0));
    if (!q) return 0.0;
    image.push_back(*q);
  }
  // A projective map keeps straight lines straight, so the projected hull is the hull of the projections.
  const std::vector<Vec2> poly = ConvexHull(image);
  const double total = PolygonArea(poly);
  if (!(total > 0)) return 1.0;
  const double inside = PolygonArea(ClipToRect(poly, -0.5, -0.5, cam.width() - 0.5, cam.height() - 0.5));
  return inside / total;
}

// Draws the camera pose, focal length and the part's position until the framing constraints hold.
Framing DrawFraming(const SynthOptions& o, const Model& model, double azimuth_deg, const Vec3& toSun, Rng& rng,
                    int index) {
  const int W = o.width, H = o.height;
  const double spanScale = std::min(W / 640.0, H / 480.0);
  const double margin = std::max(2.0, o.marginFraction * std::min(W, H));
  const double diameter = std::max(glm::length(model.bounds.Diagonal()), 1e-9);
  const double horizonLimit = -std::sin(Radians(o.horizonMargin_deg));
  for (int attempt = 0; attempt < kMaxFramingAttempts; ++attempt) {
    const double R = rng.Uniform(o.distanceMin_m, o.distanceMax_m);
    const double tilt = rng.Uniform(0.0, o.tiltMax_deg);
    const double phi = rng.Uniform(0.0, 360.0);
    const Vec3 aim(Quantize(rng.Uniform(-o.beltOffsetMax_m, o.beltOffsetMax_m), 5),
                   Quantize(rng.Uniform(-o.beltOffsetMax_m, o.beltOffsetMax_m), 5), 0.0);
    const double span = rng.Uniform(o.spanMin_px, o.spanMax_px) * spanScale;
    const double px = rng.Uniform(margin, W - 1 - margin);
    const double py = rng.Uniform(margin, H - 1 - margin);
    const double t = Radians(tilt), p = Radians(phi);
    const Vec3 forward(std::sin(t) * std::sin(p), std::sin(t) * std::cos(p), -std::cos(t));
    Vec3 eye = aim - R * forward;
    eye = Vec3(Quantize(eye.x, 5), Quantize(eye.y, 5), Quantize(eye.z, 5));

    // Focal length so that the part's silhouette spans `span` pixels (the larger side of its image box).
    // The image size is nearly proportional to f, so fixed-point steps converge: first on the projected model
    // box (cheap), then on the silhouette itself.
    double f = span * R / diameter;
    std::optional<Vec3> X;
    double bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;
    bool ok = true;
    for (int it = 0; it < 6 && ok; ++it) {
      const Camera cam(MakeCameraSpec(eye, aim, W, H, f));
      X = OnBelt(cam, px, py);
      if (!X || !ProjectBox(cam, PlacedCorners(model.bounds, *X, azimuth_deg), bx0, by0, bx1, by1)) {
        ok = false;
        break;
      }
      const double s =
          it < 4 ? std::max(bx1 - bx0, by1 - by0) : SilhouetteSpan(model, *X, azimuth_deg, cam, bx0, by0, bx1, by1);
      if (!(s > 0)) {
        ok = false;
        break;
      }
      f *= span / s;
    }
    if (!ok) continue;
    // The field of view as written in the conditions file (6 decimals), and the camera it makes.
    const double hfov = Quantize(Degrees(2.0 * std::atan(0.5 * W / f)), 6);
    CameraSpec spec = MakeCameraSpec(eye, aim, W, H, f);
    spec.hfov_deg = hfov;
    const Camera cam(spec);
    X = OnBelt(cam, px, py);
    if (!X) continue;
    const Vec3 position(Quantize(X->x, 5), Quantize(X->y, 5), 0.0);
    const auto box = PlacedCorners(model.bounds, position, azimuth_deg);
    if (!ProjectBox(cam, box, bx0, by0, bx1, by1)) continue;
    // The whole frame shows the belt, well below the horizon.
    bool belowHorizon = true;
    for (int c = 0; c < 4; ++c)
      belowHorizon = belowHorizon && cam.Direction((c & 1) ? W - 0.5 : -0.5, (c & 2) ? H - 0.5 : -0.5).z < horizonLimit;
    if (!belowHorizon) continue;
    // The part (its box) inside the image with the margin, and most of its shadow inside the image.
    if (bx0 < margin || by0 < margin || bx1 > W - 1 - margin || by1 > H - 1 - margin) continue;
    if (ShadowInsideFraction(cam, box, toSun) < o.shadowInsideMin) continue;
    Framing fr;
    fr.eye = eye;
    fr.aim = aim;
    fr.position = position;
    fr.hfov_deg = hfov;
    // The pose as written (after rounding the eye), not as drawn.
    const Vec3 axis = aim - eye;
    fr.tilt_deg = Degrees(std::acos(std::clamp(-axis.z / glm::length(axis), -1.0, 1.0)));
    fr.cameraAzimuth_deg = std::hypot(axis.x, axis.y) > 0 ? WrapDeg(Degrees(std::atan2(axis.x, axis.y))) : 0.0;
    fr.span_px = SilhouetteSpan(model, position, azimuth_deg, cam, bx0, by0, bx1, by1);
    return fr;
  }
  throw InputError("", "",
                   fmt::format("case {}: no framing satisfies the constraints after {} attempts (the image "
                               "is too small for the part, its margin and its shadow; widen the ranges)",
                               index, kMaxFramingAttempts));
}

// Renders the description in horizontal strips (identical to one full render: pixels are independent).
RenderOutput RenderStrips(const Scene& scene, int threads) {
  const int W = scene.camera.width(), H = scene.camera.height();
  RenderOutput all;
  all.radiance.create(H, W, CV_32FC3);
  all.id.create(H, W, CV_16U);
  FramePool pool;  // the strips are frames of one size
  RenderOptions ro;
  ro.threads = threads;
  ro.framePool = &pool;
  for (int y0 = 0; y0 < H; y0 += kRenderStripRows) {
    const int h = std::min(kRenderStripRows, H - y0);
    const RenderOutput r = Render(scene, RenderWindow{0, y0, W, h, 1}, ro);
    r.radiance.copyTo(all.radiance(cv::Rect(0, y0, W, h)));
    r.id.copyTo(all.id(cv::Rect(0, y0, W, h)));
  }
  return all;
}

}  // namespace

namespace {

// The case's scene rendered by POV-Ray with radiosity (SynthOptions::povray): linear radiance, CV_32FC3, the
// same units as etalon's RenderOutput::radiance. Works in a temporary directory under /tmp (POV-Ray's I/O
// restrictions allow it), removed afterwards.
cv::Mat RenderWithPovray(const Scene& scene, int supersample, const std::string& id) {
  char tmpl[] = "/tmp/etalon-synth-pov-XXXXXX";
  if (!::mkdtemp(tmpl))
    throw InputError("", "povray", fmt::format("cannot create a temporary directory for case {}", id));
  const std::filesystem::path dir(tmpl);
  struct Cleanup {
    std::filesystem::path d;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  } cleanup{dir};
  pov::PovExportOptions ex;
  ex.mode = pov::PovMode::kRadiosity;
  ex.nativeShapes = true;
  const std::string pov = (dir / "scene.pov").string(), hdr = (dir / "photo.hdr").string();
  WriteFileAtomically(pov, pov::ExportPovScene(scene, ex));
  pov::PovRunOptions run;
  run.width = scene.camera.width();
  run.height = scene.camera.height();
  run.threads = 1;  // cases run in parallel
  run.output = pov::PovOutput::kHdr;
  run.supersample = supersample;
  run.workDir = dir.string();
  const pov::PovRunResult r = pov::RunPovray(pov, hdr, run);
  std::error_code ec;
  if (r.exitCode != 0 || !std::filesystem::exists(hdr, ec)) {
    std::ifstream log(r.logFile);
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty()) last = line;
    throw InputError("", "povray", fmt::format("POV-Ray failed on case {} (exit {}): {}", id, r.exitCode, last));
  }
  cv::Mat rad = ReadImage(hdr);
  if (rad.channels() != 3 || rad.cols != run.width || rad.rows != run.height)
    throw InputError(hdr, "", fmt::format("POV-Ray wrote an unexpected image for case {}", id));
  // The export scaled radiance by the display exposure (a white surface facing the sun and sky = 1).
  rad *= 1.0 / AutoExposure(scene.lighting);
  return rad;
}

}  // namespace

void ValidateSynthOptions(const SynthOptions& o) {
  if (o.povray && !pov::PovrayAvailable())
    throw InputError("", "povray", "povray is not on PATH (scripts/install_deps.sh installs it)");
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

  // Fixed draw order on the parameter stream (docs/datasets.md). An object-free case draws a part too: it
  // frames the camera exactly like a part case, and is simply not placed.
  const int modelIndex = params.UniformInt(0, static_cast<int>(bank_->models.size()) - 1);
  const Model& model = *bank_->models[static_cast<size_t>(modelIndex)];
  const double azimuth = WrapDeg(Quantize(params.Uniform(0.0, 360.0), 4));
  const double psfSigma = Quantize(params.Uniform(o.psfSigmaMin, o.psfSigmaMax), 4);
  const double noiseSigma = Quantize(params.Uniform(o.noiseMin, o.noiseMax), 4);
  const double exposureJitter = params.Uniform(1.0 - o.exposureJitter, 1.0 + o.exposureJitter);
  const double groundAlbedo = Quantize(params.Uniform(o.groundAlbedoMin, o.groundAlbedoMax), 4);
  const double diffuseRatio = Quantize(params.Uniform(o.diffuseRatioMin, o.diffuseRatioMax), 4);
  const double tau0 = Quantize(params.Uniform(o.tau0Min, o.tau0Max), 4);
  const double sunElevation = params.Uniform(o.sunElevationMin_deg, o.sunElevationMax_deg);
  const double sunAzimuth = params.Uniform(0.0, 360.0);
  const bool placeTime = params.Uniform() < o.placeTimeSunFraction;

  // The sun exactly as the conditions file says it (place + time go through SPA).
  SunSpec sun;
  if (placeTime) {
    const PlaceTimeSun s = DrawPlaceTimeSun(sunElevation, sunRng);
    SunObserver observer;
    observer.latitude_deg = s.latitude_deg;
    observer.longitude_deg = s.longitude_deg;
    sun = SunFromPlaceAndTime(observer, s.time, "sun.");
  } else {
    sun = SunFromAngles(WrapDeg(Quantize(sunAzimuth, 4)), Quantize(sunElevation, 4));
  }

  const Framing fr = DrawFraming(o, model, azimuth, sun.dirToSun, geometry, index);
  CameraSpec camSpec = MakeCameraSpec(fr.eye, fr.aim, o.width, o.height, 1.0);
  camSpec.hfov_deg = fr.hfov_deg;

  SynthCase c;
  c.index = index;
  c.id = CaseId(o, index);
  SceneDescription& cond = c.conditions;
  cond.file = c.id + ".conditions.json";
  cond.camera = camSpec;
  cond.sun = sun;
  cond.diffuseRatio = diffuseRatio;
  cond.tau0 = tau0;
  Ground belt;
  belt.height = 0.0;
  belt.material.albedo = Rgb(groundAlbedo);
  cond.ground = belt;
  c.searchAzimuthStep_deg = o.searchAzimuthStep_deg;
  SceneWriteOptions file;
  file.extraMembers.emplace_back(
      "_generator", nlohmann::json(fmt::format("etalon synth, seed {}, case {} ({})", o.seed, index, c.id)).dump());
  if (o.searchAzimuthStep_deg > 0)
    file.extraMembers.emplace_back("search", nlohmann::json{{"azimuth_step_deg", o.searchAzimuthStep_deg}}.dump());
  c.conditionsJson = SceneDescriptionToJson(cond, file);

  // Rendered from the values the file says (the writer reads them back bit for bit), with the part placed.
  SceneDescription d = cond;
  const Camera camera(d.camera);
  if (!objectFree)
    d.objects.push_back(PlacedModel{bank_->models[static_cast<size_t>(modelIndex)], fr.position, azimuth});
  d.settings.shadows = true;
  d.settings.samplesPerPixel = o.supersample * o.supersample;
  // Render a border of the kernel radius around the image, so the blur sees real scene there too.
  const int pad = GaussianKernelRadius(psfSigma);
  d.camera =
      MakeCameraSpec(d.camera.position, d.camera.lookAt, o.width + 2 * pad, o.height + 2 * pad, camera.focal_px());
  const Scene scene = BuildScene(d);
  const RenderOutput r = RenderStrips(scene, o.threads);

  const cv::Rect inner(pad, pad, o.width, o.height);
  const cv::Mat radiance = o.povray ? RenderWithPovray(scene, o.supersample, c.id) : r.radiance;
  const cv::Mat blurred = GaussianBlur(radiance, psfSigma)(inner);
  const cv::Mat id = r.id(inner);
  // Exposure: a surface of the part's albedo facing the sun (plus the full sky) maps to whiteLevel.
  const double albedo = std::max(Luminance(model.materials[0].albedo), 0.05);
  SensorParams sensor;
  sensor.exposure = AutoExposure(scene.lighting) * SrgbDecode(o.whiteLevel / 255.0) / albedo * exposureJitter;
  sensor.noiseSigma = noiseSigma;
  c.photo = ExposeEncodeQuantise(blurred, sensor, noise, o.keepClean ? &c.clean : nullptr);

  nlohmann::json& t = c.truth;
  t["id"] = c.id;
  t["index"] = index;
  t["seed"] = o.seed;
  t["object_free"] = objectFree;
  if (objectFree) {
    t["type"] = nullptr;
  } else {
    const auto px = camera.Project(fr.position);
    ETALON_CHECK(px.has_value(), "the placed part is behind the camera");
    int visible = 0, x0 = o.width, y0 = o.height, x1 = -1, y1 = -1;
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
    t["model_file"] = modelFiles_[static_cast<size_t>(modelIndex)];
    t["azimuth_deg"] = azimuth;
    t["symmetry_deg"] = model.symmetry_deg;
    t["position_world"] = Vec3Json(fr.position);
    t["position_px"] = {px->x, px->y};
    t["camera_distance_m"] = glm::length(fr.position - camera.position());
    t["span_px"] = fr.span_px;
    t["visible_px"] = visible;
    t["bbox_px"] = visible > 0 ? nlohmann::json::array({x0, y0, x1 - x0 + 1, y1 - y0 + 1}) : nlohmann::json::array();
  }
  t["psf_sigma_px"] = psfSigma;
  t["noise_sigma"] = noiseSigma;
  // The noise is independent per channel, so a grey conversion averages part of it away: this is its sigma in
  // the Rec. 601 grey image 0.299 R + 0.587 G + 0.114 B (the grey that OpenCV's cvtColor and `etalon psf` use).
  t["noise_sigma_grey"] = noiseSigma * std::sqrt(0.299 * 0.299 + 0.587 * 0.587 + 0.114 * 0.114);
  t["exposure"] = sensor.exposure;
  t["supersample"] = o.supersample;
  t["sun_given_as"] = placeTime ? "place_time" : "azimuth_elevation";
  t["sun_azimuth_deg"] = d.sun->azimuth_deg;
  t["sun_elevation_deg"] = d.sun->elevation_deg;
  t["camera_tilt_deg"] = fr.tilt_deg;
  t["camera_azimuth_deg"] = fr.cameraAzimuth_deg;
  t["ground_albedo"] = groundAlbedo;
  t["diffuse_ratio"] = diffuseRatio;
  t["tau0"] = tau0;
  t["renderer"] = o.povray ? "povray-radiosity" : "etalon";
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
