#include "etalon/demo/landing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <ostream>

#include "demo_common.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/recognition/conditions_writer.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/stage.h"

#ifndef ETALON_DEMO_MODELS_DIR
#define ETALON_DEMO_MODELS_DIR "models"
#endif

namespace etalon::demo {
namespace {

enum Stream : std::uint64_t { kTruth = 0, kNoise = 1 };
constexpr std::uint64_t kLandingKind = 0x1A;

// The airfield and the time of the approach: the sun comes from them through SPA (docs/sun.md).
constexpr double kLatitude_deg = 55.97, kLongitude_deg = 37.41;
constexpr const char* kTime = "2026-09-15T15:30:00+03:00";
constexpr double kGroundAlbedo = 0.22;
// The forecast haze (what the references are rendered with) and the real one (what the photo sees).
constexpr double kForecastTau0 = 0.3, kActualTau0 = 0.38;
// The optics: the camera's nominal PSF (given to the recogniser) and the real one; the read noise.
constexpr double kNominalPsf_px = 1.0, kActualPsf_px = 1.15, kReadNoise = 2.0;
constexpr double kWhiteLevel = 200;
// Where the camera is pointed (the landmark's middle, above its origin) and the plant's width for the zoom.
const Vec3 kAimOffset(20.0, 35.0, 45.0);
constexpr double kLandmarkWidth_m = 280;
constexpr double kRegionMargin_px = 12;

// The camera of a frame, at `position`, with the attitude that points it from `prior` at the aim point.
CameraSpec CameraAt(const Vec3& position, const Vec3& prior, const Vec3& aim, int W, int H, double hfov) {
  CameraSpec c;
  c.position = position;
  c.lookAt = position + (aim - prior);
  c.up = Vec3(0.0, 0.0, 1.0);
  c.width = W;
  c.height = H;
  c.hfov_deg = hfov;
  return c;
}

// Pixel bounds of the landmark origin's projections over the prior's error box (as seen by the prior
// camera: a position error e moves the landmark's image like a landmark displaced by −e).
cv::Rect SearchRegion(const Camera& priorCam, const Vec3& landmark, double alongErr, double crossErr) {
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (int i = 0; i < 9; ++i) {
    const Vec3 q = landmark + Vec3((i % 3 - 1) * crossErr, (i / 3 - 1) * alongErr, 0.0);
    const auto p = priorCam.Project(q);
    if (!p) continue;
    x0 = std::min(x0, p->x), x1 = std::max(x1, p->x), y0 = std::min(y0, p->y), y1 = std::max(y1, p->y);
  }
  const cv::Rect img(0, 0, priorCam.width(), priorCam.height());
  if (x1 < x0) return img;
  const cv::Rect r(static_cast<int>(std::floor(x0 - kRegionMargin_px)),
                   static_cast<int>(std::floor(y0 - kRegionMargin_px)),
                   static_cast<int>(std::ceil(x1 - x0 + 2 * kRegionMargin_px)) + 1,
                   static_cast<int>(std::ceil(y1 - y0 + 2 * kRegionMargin_px)) + 1);
  const cv::Rect in = r & img;
  return in.empty() ? img : in;
}

// Fix error against the distance to the threshold, drawn with OpenCV: axes, ticks, labels, the acceptance
// line, and each frame's error in metres beside its point.
cv::Mat FixErrorPlot(const std::vector<LandingFrame>& frames, double acceptancePct) {
  const int W = 760, H = 440, left = 80, right = 24, top = 44, bottom = 64;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double xMin = 1e30, xMax = -1e30, yMax = acceptancePct * 1.5;
  for (const LandingFrame& f : frames) {
    xMin = std::min(xMin, f.distance_m * 1e-3), xMax = std::max(xMax, f.distance_m * 1e-3);
    if (f.found) yMax = std::max(yMax, f.fixErrorPct * 1.15);
  }
  xMin = std::floor(xMin * 2) / 2 - 0.25, xMax = std::ceil(xMax * 2) / 2 + 0.25;
  if (xMax - xMin < 1) xMax = xMin + 1;
  const double yStep = yMax > 1.5 ? 0.5 : yMax > 0.6 ? 0.1 : 0.05;
  yMax = std::ceil(yMax / yStep) * yStep;
  const int pw = W - left - right, ph = H - top - bottom;
  auto X = [&](double km) {
    return left + static_cast<int>(std::lround((xMax - km) / (xMax - xMin) * pw));
  };  // approach runs left to right
  auto Y = [&](double pct) { return top + ph - static_cast<int>(std::lround(pct / yMax * ph)); };
  const cv::Scalar axis(0, 0, 0), grid(225, 225, 225), series(200, 90, 20), limit(40, 40, 220);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double y = 0; y <= yMax + 1e-9; y += yStep) {
    cv::line(img, {left, Y(y)}, {left + pw, Y(y)}, grid, 1);
    cv::line(img, {left - 5, Y(y)}, {left, Y(y)}, axis, 1);
    cv::putText(img, fmt::format("{:.2f}", y), {left - 52, Y(y) + 5}, font, 0.45, axis, 1, cv::LINE_AA);
  }
  for (double km = std::ceil(xMin * 2) / 2; km <= xMax + 1e-9; km += 0.5) {
    cv::line(img, {X(km), top + ph}, {X(km), top + ph + 5}, axis, 1);
    cv::putText(img, fmt::format("{:.1f}", km), {X(km) - 14, top + ph + 22}, font, 0.45, axis, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {left + pw, top + ph}, axis, 1);
  for (int x = left; x < left + pw; x += 12)
    cv::line(img, {x, Y(acceptancePct)}, {std::min(x + 6, left + pw), Y(acceptancePct)}, limit, 1);
  cv::putText(img, fmt::format("acceptance {:.1f} %", acceptancePct), {left + pw - 150, Y(acceptancePct) - 6}, font,
              0.45, limit, 1, cv::LINE_AA);
  cv::Point prev(-1, -1);
  for (const LandingFrame& f : frames) {
    if (!f.found) continue;
    const cv::Point p(X(f.distance_m * 1e-3), Y(f.fixErrorPct));
    if (prev.x >= 0) cv::line(img, prev, p, series, 1, cv::LINE_AA);
    cv::circle(img, p, 4, series, cv::FILLED, cv::LINE_AA);
    cv::putText(img, fmt::format("{:.1f} m", f.fixError_m), {p.x - 16, p.y - 9}, font, 0.38, series, 1, cv::LINE_AA);
    prev = p;
  }
  cv::putText(img, "distance to the runway threshold, km", {left + pw / 2 - 150, H - 18}, font, 0.5, axis, 1,
              cv::LINE_AA);
  cv::putText(img, "fix error, % of slant range", {left, top - 24}, font, 0.5, axis, 1, cv::LINE_AA);
  cv::putText(img, "etalon demo landing: position fix on the power plant, 3 deg glide path", {left, top - 8}, font,
              0.45, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  return img;
}

// The landmark alone is the bank; it must be a finite solid.
std::vector<LoadedModel> LoadLandmark(const LandingOptions& o) {
  const std::string landmarkFile = o.landmarkFile.empty() ? DefaultLandmarkFile() : o.landmarkFile;
  std::vector<LoadedModel> models{{landmarkFile, std::make_shared<Model>(LoadModel(landmarkFile))}};
  if (!models[0].model->bounds.IsBounded())
    throw InputError(landmarkFile, "csg", "the landmark must be a finite solid");
  return models;
}

// The site's other buildings (LandingOptions::surroundingsFile), or null.
std::shared_ptr<const Model> LoadSurroundings(const LandingOptions& o) {
  if (!o.surroundings) return nullptr;
  std::string file = o.surroundingsFile;
  if (file.empty() && o.landmarkFile.empty()) file = DefaultSurroundingsFile();
  if (file.empty()) return nullptr;
  return std::make_shared<Model>(LoadModel(file));
}

// What stays fixed over the approach: the landmark, the image size, the aim point, the glide path, the sun.
struct Approach {
  std::vector<LoadedModel> models;            // the landmark
  std::shared_ptr<const Model> surroundings;  // the site's other buildings (fixed content), or null
  int W = 0, H = 0;
  Vec3 landmark, aim;
  double tanGlide = 0;
  SunSpec sun;
};

Approach MakeApproach(const LandingOptions& o, std::vector<LoadedModel> models) {
  Approach a;
  a.models = std::move(models);
  a.W = o.width_px;
  a.H = o.width_px * 3 / 4;
  a.landmark = Vec3(o.landmarkX_m, o.landmarkY_m, 0.0);
  a.aim = a.landmark + kAimOffset;
  a.tanGlide = std::tan(Radians(o.glideSlope_deg));
  SunObserver airfield;
  airfield.latitude_deg = kLatitude_deg;
  airfield.longitude_deg = kLongitude_deg;
  a.sun = SunFromPlaceAndTime(airfield, kTime, "sun.");
  return a;
}

// The aircraft's true and prior positions in the runway frame (east, north, up).
Vec3 TruePosition(const LandingFrame& f) { return Vec3(f.trueCross_m, -f.trueAlong_m, f.altitude_m); }
Vec3 PriorPosition(const LandingFrame& f) { return Vec3(f.priorCross_m, -f.priorAlong_m, f.altitude_m); }

// Where the aircraft really is, and where its navigation thinks it is (same known altitude). The draws
// from `truthRng` keep this order.
LandingFrame DrawFrameTruth(const LandingOptions& o, const Approach& a, int k, Rng& truthRng) {
  LandingFrame f;
  f.index = k;
  f.distance_m =
      o.frames == 1 ? o.fromDistance_m : o.fromDistance_m + (o.toDistance_m - o.fromDistance_m) * k / (o.frames - 1.0);
  f.altitude_m = o.thresholdCrossingHeight_m + f.distance_m * a.tanGlide;
  f.trueAlong_m = f.distance_m;
  f.trueCross_m = truthRng.Uniform(-o.crossTrackSpread_m, o.crossTrackSpread_m);
  f.priorAlong_m = f.trueAlong_m + truthRng.Uniform(-o.priorAlongError_m, o.priorAlongError_m);
  f.priorCross_m = f.trueCross_m + truthRng.Uniform(-o.priorCrossError_m, o.priorCrossError_m);
  f.slantRange_m = glm::length(a.landmark - TruePosition(f));
  f.priorError_m = std::hypot(f.priorAlong_m - f.trueAlong_m, f.priorCross_m - f.trueCross_m);
  return f;
}

// The zoom that makes the plant span the given fraction of the image, seen from the prior.
double ZoomHfov_deg(const LandingOptions& o, const Approach& a, const Vec3& prior) {
  const double focal_px = o.landmarkSpan_px * a.W * glm::length(a.aim - prior) / kLandmarkWidth_m;
  return Degrees(2.0 * std::atan(0.5 * a.W / focal_px));
}

// The forecast conditions at the prior: the camera pointed at the landmark from there (its attitude is known
// exactly), the forecast haze and nominal PSF, the azimuth fixed and the search region covering the prior's
// error box.
Conditions FrameConditions(const LandingOptions& o, const Approach& a, const Vec3& prior, double hfov_deg) {
  Conditions cond;
  cond.scene.file = "landing.conditions.json";
  cond.scene.camera = CameraAt(prior, prior, a.aim, a.W, a.H, hfov_deg);
  cond.scene.sun = a.sun;
  cond.scene.tau0 = kForecastTau0;
  Ground ground;
  ground.height = 0.0;
  ground.material.albedo = Rgb(kGroundAlbedo);
  cond.scene.ground = ground;
  cond.psfSigma_px = kNominalPsf_px;
  // The site map's other buildings: known, always there — fixed content of every reference.
  // They stand where the site map says, rigid with the landmark: the landmark's image offset is the
  // camera's error and they share it, so they are carried with every reference, in the landmark's frame
  // (conditions.h carryFixedContent).
  if (a.surroundings) {
    cond.scene.objects.push_back(PlacedModel{a.surroundings, Vec3(0.0), 0.0});
    cond.search.carryFixedContent = true;
  }
  const Camera priorCam(cond.scene.camera);
  cond.search.azimuthFrom_deg = cond.search.azimuthTo_deg = 0.0;
  cond.search.fullCircle = false;
  cond.search.region =
      SearchRegion(priorCam, a.landmark, o.priorAlongError_m * 4.0 / 3.0, o.priorCrossError_m * 4.0 / 3.0);
  return cond;
}

// The photo: the true position, the real haze and optics.
cv::Mat SimulateFramePhoto(const Conditions& cond, const Approach& a, const Vec3& truth, const Vec3& prior,
                           double hfov_deg, Rng& noise) {
  SceneDescription scene = cond.scene;
  scene.file = "landing.photo.json";
  scene.camera = CameraAt(truth, prior, a.aim, a.W, a.H, hfov_deg);
  scene.tau0 = kActualTau0;
  scene.objects.clear();  // the conditions' carried surroundings are in the landmark's frame
  scene.objects.push_back(PlacedModel{a.models[0].model, a.landmark, 0.0});
  if (a.surroundings) scene.objects.push_back(PlacedModel{a.surroundings, a.landmark, 0.0});
  PhotoChain chain;
  chain.psfSigma_px = kActualPsf_px;
  chain.sensor.noiseSigma = kReadNoise;
  const double albedo = std::max(0.05, a.models[0].model->materials[0].albedo.g);
  chain.sensor.exposure = ExposureForWhite(scene, kWhiteLevel, albedo);
  return SimulatePhoto(scene, chain, noise);
}

// The fix from the found image position, under the prior camera's attitude, and its error against the truth.
void FixFromResult(const RecognitionResult& r, const Conditions& cond, const Vec3& landmark, LandingFrame& f) {
  std::optional<Vec3> fix;
  if (!r.candidates.empty())
    fix = FixFromBearing(Camera(cond.scene.camera), r.best.position_px, landmark, f.altitude_m);
  f.score = r.candidates.empty() ? 0.0 : r.best.score;
  f.found = r.detected && fix.has_value();
  if (fix) {
    f.fixAlong_m = -fix->y;
    f.fixCross_m = fix->x;
    f.fixError_m = std::hypot(f.fixAlong_m - f.trueAlong_m, f.fixCross_m - f.trueCross_m);
    f.fixErrorPct = 100.0 * f.fixError_m / f.slantRange_m;
  }
}

// Recognition with the azimuth fixed, then the fix; the latency covers both.
RecognitionResult RecognizeFrame(const cv::Mat& photo, const Conditions& cond, const Approach& a, LandingFrame& f) {
  const auto t0 = Clock::now();
  const RecognitionResult r = Recognize(RecognizerInput(photo), 8, cond, a.models);
  FixFromResult(r, cond, a.landmark, f);
  f.latency_ms = MsSince(t0);
  return r;
}

// The frame's line of fixes.jsonl, newline included.
std::string FixLine(const LandingFrame& f, const RecognitionResult& r, const cv::Rect& region) {
  const nlohmann::json line = {
      {"frame", f.index},
      {"distance_to_threshold_m", f.distance_m},
      {"altitude_m", f.altitude_m},
      {"slant_range_m", f.slantRange_m},
      {"found", f.found},
      {"score", f.score},
      {"fix", {{"along_track_m", f.fixAlong_m}, {"cross_track_m", f.fixCross_m}}},
      {"truth", {{"along_track_m", f.trueAlong_m}, {"cross_track_m", f.trueCross_m}}},
      {"prior", {{"along_track_m", f.priorAlong_m}, {"cross_track_m", f.priorCross_m}}},
      {"fix_error_m", f.found ? nlohmann::json(f.fixError_m) : nlohmann::json(nullptr)},
      {"fix_error_pct_of_range", f.found ? nlohmann::json(f.fixErrorPct) : nlohmann::json(nullptr)},
      {"prior_error_m", f.priorError_m},
      {"position_px", {r.best.position_px.x, r.best.position_px.y}},
      {"search_region_px", {region.x, region.y, region.width, region.height}},
      {"latency_ms", f.latency_ms}};
  return line.dump() + "\n";
}

void LogFrame(std::ostream& log, const LandingFrame& f) {
  log << fmt::format(
             "frame {:2d}  {:4.2f} km  alt {:5.1f} m  range {:6.0f} m  prior off {:5.1f} m  ->  fix along {:7.1f} "
             "cross {:+6.1f} m  error {:5.2f} m = {:.3f} %  score {:.3f}  {:4.0f} ms{}\n",
             f.index, f.distance_m * 1e-3, f.altitude_m, f.slantRange_m, f.priorError_m, f.fixAlong_m, f.fixCross_m,
             f.fixError_m, f.fixErrorPct, f.score, f.latency_ms, f.found ? "" : "  NOT FOUND")
      << std::flush;
}

// The photo and its conditions under photos/, and the frame's overlay with the search region.
void WriteFramePictures(const std::filesystem::path& out, const cv::Mat& photo, const Conditions& cond,
                        const Approach& a, const RecognitionResult& r, const LandingFrame& f) {
  const std::string id = fmt::format("frame_{:02d}", f.index);
  WriteImage((out / "photos" / (id + ".png")).string(), photo);
  const std::string comment =
      fmt::format("etalon demo landing, frame {}: the forecast conditions at the prior position", f.index);
  WriteConditions((out / "photos" / (id + ".conditions.json")).string(), cond,
                  {{}, {{"_comment", nlohmann::json(comment).dump()}}});
  cv::Mat bgr = DisplayBgr(photo);
  cv::rectangle(bgr, *cond.search.region, cv::Scalar(0, 200, 255), 1);
  // Where the prior expects the landmark (orange) and where it was found (green).
  DrawModelOutline(bgr, cond.scene, *a.models[0].model, a.landmark, 0.0, cv::Scalar(0, 140, 255));
  if (!r.candidates.empty())
    DrawModelOutline(bgr, cond.scene, *a.models[0].model, r.best.ground, 0.0,
                     f.found ? cv::Scalar(60, 220, 60) : cv::Scalar(40, 40, 255));
  const double scale = std::max(0.4, a.W / 1600.0);
  DrawCaption(bgr,
              fmt::format("{:.2f} km to threshold, alt {:.0f} m, range {:.0f} m", f.distance_m * 1e-3, f.altitude_m,
                          f.slantRange_m),
              0, scale);
  DrawCaption(bgr,
              fmt::format("prior off {:.1f} m (orange) -> fix error {:.2f} m = {:.3f} % (green), score {:.3f}",
                          f.priorError_m, f.fixError_m, f.fixErrorPct, f.score),
              1, scale);
  WriteBgrPng((out / (id + ".png")).string(), bgr);
}

// One frame of the approach: the truth and the prior, the photo, the fix, its line and pictures.
LandingFrame RunFrame(const LandingOptions& o, const Approach& a, int k, const std::filesystem::path& out,
                      std::string& fixes, std::ostream& log) {
  Rng truthRng(StreamSeed(o.seed, kLandingKind, static_cast<std::uint64_t>(k), kTruth));
  Rng noise(StreamSeed(o.seed, kLandingKind, static_cast<std::uint64_t>(k), kNoise));
  LandingFrame f = DrawFrameTruth(o, a, k, truthRng);
  const Vec3 prior = PriorPosition(f);
  const double hfov_deg = ZoomHfov_deg(o, a, prior);
  const Conditions cond = FrameConditions(o, a, prior, hfov_deg);
  const cv::Mat photo = SimulateFramePhoto(cond, a, TruePosition(f), prior, hfov_deg, noise);
  const RecognitionResult r = RecognizeFrame(photo, cond, a, f);
  fixes += FixLine(f, r, *cond.search.region);
  LogFrame(log, f);
  if (o.pictures) WriteFramePictures(out, photo, cond, a, r, f);
  return f;
}

int FoundFrames(const LandingSummary& s) {
  return static_cast<int>(
      std::count_if(s.results.begin(), s.results.end(), [](const LandingFrame& f) { return f.found; }));
}

// The medians over the frames (the fix errors over the found ones) and the acceptance.
void SummarizeLanding(LandingSummary& s, const LandingOptions& o) {
  std::vector<double> errM, errPct, priorM;
  for (const LandingFrame& f : s.results) {
    if (f.found) {
      errM.push_back(f.fixError_m);
      errPct.push_back(f.fixErrorPct);
      s.maxFixErrorPct = std::max(s.maxFixErrorPct, f.fixErrorPct);
    }
    priorM.push_back(f.priorError_m);
  }
  s.frames = o.frames;
  s.medianFixError_m = Median(errM);
  s.medianFixErrorPct = Median(errPct);
  s.medianPriorError_m = Median(priorM);
  s.accepted = FoundFrames(s) == s.frames && s.medianFixErrorPct <= o.acceptancePct;
}

void WriteLandingOutputs(const std::filesystem::path& out, const LandingOptions& o, const LandingSummary& s,
                         const std::string& fixes) {
  WriteFileAtomically((out / "fixes.jsonl").string(), fixes);
  WriteJsonAtomic((out / "summary.json").string(), {{"frames", s.frames},
                                                    {"found", FoundFrames(s)},
                                                    {"median_fix_error_m", s.medianFixError_m},
                                                    {"median_fix_error_pct_of_range", s.medianFixErrorPct},
                                                    {"max_fix_error_pct_of_range", s.maxFixErrorPct},
                                                    {"median_prior_error_m", s.medianPriorError_m},
                                                    {"acceptance_pct_of_range", o.acceptancePct},
                                                    {"seed", o.seed}});
  if (o.pictures) WriteBgrPng((out / "fix_error.png").string(), FixErrorPlot(s.results, o.acceptancePct));
}

void LogLandingSummary(std::ostream& log, const LandingOptions& o, const LandingSummary& s,
                       const std::filesystem::path& out) {
  log << fmt::format(
      "summary: {}/{} frames fixed; median fix error {:.2f} m = {:.3f} % of slant range (max {:.3f} %, "
      "acceptance <= {:.1f} %: {}); the prior was off by {:.1f} m (median)\n",
      FoundFrames(s), s.frames, s.medianFixError_m, s.medianFixErrorPct, s.maxFixErrorPct, o.acceptancePct,
      s.accepted ? "met" : "NOT met", s.medianPriorError_m);
  const std::string where = AbsoluteOutputDirectory(out);
  log << fmt::format("results: {}/fixes.jsonl, {}/summary.json\n", where, where);
  if (o.pictures)
    log << fmt::format("pictures: {}/fix_error.png (fix error against distance) and {}/frame_NN.png (overlays)\n",
                       where, where);
}

}  // namespace

// The landmark's origin is seen at the pixel whose ray, under the known attitude, leaves the camera at
// altitude h and meets the ground at the landmark L: L = C + t·d with t = (L.z − C.z)/d.z, so
// C = L − t·d. (A second camera at the prior position with the same attitude sees the ground point
// g = P + t·d at that same pixel, so C = P + (L − g): the fix moves the prior by what the match says.)
std::optional<Vec3> FixFromBearing(const Camera& attitude, const Vec2& px, const Vec3& landmark, double altitude_m) {
  const Vec3 d = attitude.Direction(px.x, px.y);
  if (!(d.z < -1e-9)) return std::nullopt;  // the ray does not go down: no fix
  const double t = (landmark.z - altitude_m) / d.z;
  return landmark - t * d;
}

std::string DefaultLandmarkFile() { return std::string(ETALON_DEMO_MODELS_DIR) + "/landmarks/power_plant.json"; }

std::string DefaultSurroundingsFile() {
  return std::string(ETALON_DEMO_MODELS_DIR) + "/landmarks/power_plant_surroundings.json";
}

void ValidateLandingOptions(const LandingOptions& o) {
  if (o.frames < 1 || o.frames > 1000)
    throw InputError("", "--frames", fmt::format("must be in [1, 1000], got {}", o.frames));
  if (o.width_px < 160 || o.width_px > 4096)
    throw InputError("", "--width", fmt::format("must be in [160, 4096] px, got {}", o.width_px));
  if (!(o.fromDistance_m >= 500 && o.fromDistance_m <= 20000))
    throw InputError("", "--from-m", fmt::format("must be in [500, 20000] m, got {}", o.fromDistance_m));
  if (!(o.toDistance_m >= 500 && o.toDistance_m <= o.fromDistance_m))
    throw InputError("", "--to-m",
                     fmt::format("must be in [500, --from-m = {}] m, got {}", o.fromDistance_m, o.toDistance_m));
  if (-o.landmarkY_m >= o.toDistance_m - 200)
    throw InputError(
        "", "--to-m",
        fmt::format("the last frame must stay at least 200 m before the landmark ({} m from the threshold)",
                    -o.landmarkY_m));
}

LandingSummary RunLanding(const LandingOptions& o, std::ostream& log) {
  ValidateLandingOptions(o);
  std::vector<LoadedModel> models = LoadLandmark(o);
  std::shared_ptr<const Model> surroundings = LoadSurroundings(o);
  const std::filesystem::path out = PrepareDemoOutputs(o.outDir, o.pictures);
  Approach a = MakeApproach(o, std::move(models));
  a.surroundings = std::move(surroundings);
  log << fmt::format(
      "landing approach: {} frames from {:.1f} to {:.1f} km, {:g} deg glide path; landmark {} at ({:g}, {:g}) m{}; "
      "sun at {:g} N {:g} E, {}\n",
      o.frames, o.fromDistance_m * 1e-3, o.toDistance_m * 1e-3, o.glideSlope_deg, a.models[0].model->name,
      o.landmarkX_m, o.landmarkY_m, a.surroundings ? " among the site's other buildings (fixed content)" : "",
      kLatitude_deg, kLongitude_deg, kTime);

  LandingSummary s;
  std::string fixes;
  for (int k = 0; k < o.frames; ++k) s.results.push_back(RunFrame(o, a, k, out, fixes, log));
  SummarizeLanding(s, o);
  WriteLandingOutputs(out, o, s, fixes);
  LogLandingSummary(log, o, s, out);
  return s;
}

}  // namespace etalon::demo
