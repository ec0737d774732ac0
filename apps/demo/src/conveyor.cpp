#include "etalon/demo/conveyor.h"

#include <fmt/format.h>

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

namespace etalon::demo {
namespace {

// Random streams of a part (datasets_synth's StreamSeed): the stream index never shifts another's draws.
enum Stream : std::uint64_t { kPlacement = 0, kNoise = 1 };
constexpr std::uint64_t kConveyorKind = 0xC0;

// The cell's lighting: a floodlight far enough to act as a distant source (the "sun" key) plus the diffuse
// light of the hall (the uniform "sky"), and the camera's fixed exposure: a surface of albedo 0.7 facing the
// floodlight reads 200 of 255.
constexpr double kLampAzimuth_deg = 135, kLampElevation_deg = 55, kDiffuseRatio = 0.35, kBeltAlbedo = 0.25;
constexpr double kWhiteLevel = 200, kWhiteAlbedo = 0.7;
// The lens's PSF as calibrated for the cell (the conditions say it; each photo's true PSF scatters about it),
// and the sensor's read noise.
constexpr double kCalibratedPsf_px = 0.8, kPsfScatter_px = 0.1, kNoiseMin = 1.0, kNoiseMax = 2.0;
constexpr double kExposureFlicker = 0.05;
constexpr double kSearchStep_deg = 5;

// The cell's capture conditions (written beside each photo with `pictures`).
Conditions CellConditions(const ConveyorOptions& o) {
  const double focal_px = o.cameraHeight_m / (o.mmPerPx * 1e-3);
  Conditions c;
  c.scene.file = "conveyor.conditions.json";
  CameraSpec& cam = c.scene.camera;
  cam.position = Vec3(0.0, 0.0, o.cameraHeight_m);
  cam.lookAt = Vec3(0.0);
  cam.up = Vec3(1.0, 0.0, 0.0);
  cam.width = cam.height = o.image_px;
  cam.hfov_deg = Degrees(2.0 * std::atan(0.5 * o.image_px / focal_px));
  c.scene.sun = SunFromAngles(kLampAzimuth_deg, kLampElevation_deg);
  c.scene.diffuseRatio = kDiffuseRatio;
  Ground belt;
  belt.height = 0.0;
  belt.material.albedo = Rgb(kBeltAlbedo);
  c.scene.ground = belt;
  c.search.azimuthStep_deg = kSearchStep_deg;
  c.psfSigma_px = kCalibratedPsf_px;
  return c;
}

// The "_comment" of the written conditions files, as JSON text.
constexpr const char* kCellComment =
    "\"etalon demo conveyor: the cell's capture conditions (camera straight down, x along the belt)\"";

// The image point of belt point (x, y), rounded to a pixel for drawing.
cv::Point ImageOf(const Camera& cam, double x, double y) {
  const auto p = cam.Project(Vec3(x, y, 0.0));
  return p ? cv::Point(static_cast<int>(std::lround(p->x)), static_cast<int>(std::lround(p->y))) : cv::Point(-1, -1);
}

// The overlay of one part: the found outline, the grasp point, the gripper's jaw axis and the verdict.
cv::Mat PartOverlay(const cv::Mat& photo, const Conditions& cond, const Model* found, const ConveyorPart& p) {
  cv::Mat bgr = DisplayBgr(photo);
  const Camera cam(cond.scene.camera);
  const cv::Scalar verdict = p.correct ? cv::Scalar(60, 220, 60) : cv::Scalar(40, 40, 255);
  if (found) {
    DrawModelOutline(bgr, cond.scene, *found, Vec3(p.grasp.x_m, p.grasp.y_m, 0.0), p.grasp.azimuth_deg, verdict);
    // The jaws close across this axis: the gripper azimuth is counter-clockwise from the belt's x axis.
    const double a = Radians(p.grasp.azimuth_deg), half = 0.035;
    const cv::Point j0 = ImageOf(cam, p.grasp.x_m - half * std::cos(a), p.grasp.y_m - half * std::sin(a));
    const cv::Point j1 = ImageOf(cam, p.grasp.x_m + half * std::cos(a), p.grasp.y_m + half * std::sin(a));
    cv::line(bgr, j0, j1, cv::Scalar(255, 200, 0), 1, cv::LINE_AA);
    cv::drawMarker(bgr, ImageOf(cam, p.grasp.x_m, p.grasp.y_m), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 14, 2);
  }
  DrawCaption(
      bgr,
      fmt::format("#{:02d} {}  az {:.1f}  score {:.3f}", p.index, p.grasp.type, p.grasp.azimuth_deg, p.grasp.score), 0);
  DrawCaption(bgr,
              p.correct ? fmt::format("OK  {:.2f} mm  {:.2f} deg", p.positionError_m * 1e3, p.azimuthError_deg)
                        : fmt::format("WRONG (truth {})  {:.1f} mm  {:.1f} deg", p.trueType, p.positionError_m * 1e3,
                                      p.azimuthError_deg),
              1, 0.5, verdict);
  return bgr;
}

// A grid of the overlays, each halved, with a frame in the verdict's colour.
cv::Mat ContactSheet(const std::vector<cv::Mat>& tiles, const std::vector<bool>& ok) {
  const int cols = std::min<int>(8, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  const int tw = tiles[0].cols / 2, th = tiles[0].rows / 2, gap = 4;
  cv::Mat sheet(rows * (th + gap) + gap, cols * (tw + gap) + gap, CV_8UC3, cv::Scalar(40, 40, 40));
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    const cv::Rect at(gap + c * (tw + gap), gap + r * (th + gap), tw, th);
    cv::resize(tiles[i], sheet(at), at.size(), 0, 0, cv::INTER_AREA);
    cv::rectangle(sheet, at, ok[i] ? cv::Scalar(60, 220, 60) : cv::Scalar(40, 40, 255), 2);
  }
  return sheet;
}

// The part bank (the given model files, or the default bank); each part must be a finite solid.
std::vector<LoadedModel> LoadPartBank(const ConveyorOptions& o) {
  SynthOptions bankOptions;
  bankOptions.modelFiles = o.modelFiles;
  std::vector<LoadedModel> models;
  for (const std::string& f : ResolveModelFiles(bankOptions)) {
    auto m = std::make_shared<Model>(LoadModel(f));
    if (!m->bounds.IsBounded() || m->bounds.IsEmpty())
      throw InputError(f, "csg", "a conveyor part must be a finite solid");
    models.push_back({f, std::move(m)});
  }
  return models;
}

// What stays fixed over a run: the part bank, the capture conditions and the camera's exposure.
struct Cell {
  std::vector<LoadedModel> models;
  Conditions cond;
  double exposure = 0;
};

// A part as it arrives: its truth, which model of the bank it is, and the camera chain of its photo.
struct ArrivingPart {
  ConveyorPart part;
  size_t model = 0;
  PhotoChain chain;
};

// The part's type, where it lies when the camera fires, how it is turned, and how this photo's optics,
// noise and exposure scatter. The draws from `place` keep this order.
ArrivingPart DrawArrivingPart(const ConveyorOptions& o, const Cell& cell, int k, Rng& place) {
  ArrivingPart a;
  ConveyorPart& p = a.part;
  p.index = k;
  a.model = static_cast<size_t>(place.UniformInt(0, static_cast<int>(cell.models.size()) - 1));
  const Model& truth = *cell.models[a.model].model;
  p.trueType = truth.name;
  p.symmetry_deg = truth.symmetry_deg;
  p.trueX_m = place.Uniform(-o.triggerJitter_m, o.triggerJitter_m);
  p.trueY_m = place.Uniform(-o.lateralRange_m, o.lateralRange_m);
  p.trueAzimuth_deg = place.Uniform(0.0, 360.0);
  a.chain.psfSigma_px = kCalibratedPsf_px + place.Uniform(-kPsfScatter_px, kPsfScatter_px);
  a.chain.sensor.noiseSigma = place.Uniform(kNoiseMin, kNoiseMax);
  a.chain.sensor.exposure = cell.exposure * place.Uniform(1.0 - kExposureFlicker, 1.0 + kExposureFlicker);
  return a;
}

// The camera fires: the photo is simulated (timed into the part's synth_ms).
cv::Mat SimulatePartPhoto(const Cell& cell, ArrivingPart& a, Rng& noise) {
  ConveyorPart& p = a.part;
  const auto tSynth = Clock::now();
  SceneDescription scene = cell.cond.scene;
  scene.objects.push_back(PlacedModel{cell.models[a.model].model, Vec3(p.trueX_m, p.trueY_m, 0.0), p.trueAzimuth_deg});
  const cv::Mat photo = SimulatePhoto(scene, a.chain, noise);
  p.synth_ms = MsSince(tSynth);
  return photo;
}

// The grasp command of a recognised part `found`: the found image position's ray meets the belt plane
// (GroundPointAt), the azimuth is folded into the part's symmetry period.
GraspCommand GraspFromResult(const RecognitionResult& r, const Conditions& cond, const Model& found) {
  GraspCommand grasp;
  const auto g = GroundPointAt(Camera(cond.scene.camera), cond.scene.ground->height, r.best.position_px);
  grasp.type = r.best.type;
  grasp.detected = r.detected && g.has_value();
  if (g) {
    grasp.x_m = g->x;
    grasp.y_m = g->y;
  }
  grasp.azimuth_deg = FoldAzimuth(r.best.azimuth_deg, found.symmetry_deg);
  grasp.score = r.best.score;
  return grasp;
}

// Recognises the photo and fills in the grasp command and its latency (photo in, command out). Returns the
// found part's model, or nullptr when there is no candidate.
const Model* RecognizePart(const cv::Mat& photo, const Cell& cell, ConveyorPart& p) {
  const auto tRec = Clock::now();
  const RecognitionResult r = Recognize(RecognizerInput(photo), 8, cell.cond, cell.models);
  const Model* found = r.candidates.empty() ? nullptr : cell.models[static_cast<size_t>(r.best.model)].model.get();
  if (found) p.grasp = GraspFromResult(r, cell.cond, *found);
  p.latency_ms = MsSince(tRec);
  return found;
}

// Checks the grasp command against the truth: the type, and the azimuth and position within the tolerances.
void ScoreGrasp(const ConveyorOptions& o, ConveyorPart& p) {
  p.positionError_m = std::hypot(p.grasp.x_m - p.trueX_m, p.grasp.y_m - p.trueY_m);
  p.azimuthError_deg = AzimuthError(p.grasp.azimuth_deg, p.trueAzimuth_deg, p.symmetry_deg);
  p.correct = p.grasp.detected && p.grasp.type == p.trueType && p.azimuthError_deg <= o.azimuthTolerance_deg &&
              p.positionError_m <= o.positionTolerance_m;
}

// The part's line of grasps.jsonl, newline included.
std::string GraspLine(const ConveyorPart& p, const Model* found) {
  const nlohmann::json line = {{"part", p.index},
                               {"type", p.grasp.detected ? nlohmann::json(p.grasp.type) : nlohmann::json(nullptr)},
                               {"position_belt_m", {p.grasp.x_m, p.grasp.y_m}},
                               {"azimuth_deg", p.grasp.azimuth_deg},
                               {"score", p.grasp.score},
                               {"symmetry_deg", found ? found->symmetry_deg : 360.0},
                               {"latency_ms", p.latency_ms},
                               {"truth",
                                {{"type", p.trueType},
                                 {"position_belt_m", {p.trueX_m, p.trueY_m}},
                                 {"azimuth_deg", FoldAzimuth(p.trueAzimuth_deg, p.symmetry_deg)}}},
                               {"position_error_mm", p.positionError_m * 1e3},
                               {"azimuth_error_deg", p.azimuthError_deg},
                               {"correct", p.correct}};
  return line.dump() + "\n";
}

void LogPart(std::ostream& log, const ConveyorPart& p) {
  log << fmt::format(
             "part {:3d}  {:<8} at ({:+.4f}, {:+.4f}) m az {:6.1f}  ->  grasp {:<8} at ({:+.4f}, {:+.4f}) m "
             "az {:6.1f}  score {:.3f}  err {:.2f} mm {:.2f} deg  {:5.0f} ms  {}\n",
             p.index, p.trueType, p.trueX_m, p.trueY_m, FoldAzimuth(p.trueAzimuth_deg, p.symmetry_deg), p.grasp.type,
             p.grasp.x_m, p.grasp.y_m, p.grasp.azimuth_deg, p.grasp.score, p.positionError_m * 1e3, p.azimuthError_deg,
             p.latency_ms, p.correct ? "OK" : "WRONG")
      << std::flush;
}

// What a run writes besides the summary, gathered over the parts.
struct ConveyorOutputs {
  std::string grasps;          // grasps.jsonl
  std::vector<cv::Mat> tiles;  // the overlays, for the contact sheet
  std::vector<bool> tileOk;
};

// The photo and its conditions under photos/, and the part's overlay (kept for the contact sheet).
void WritePartPictures(const std::filesystem::path& out, const cv::Mat& photo, const Conditions& cond,
                       const Model* found, const ConveyorPart& p, ConveyorOutputs& outputs) {
  const std::string id = fmt::format("part_{:03d}", p.index);
  WriteImage((out / "photos" / (id + ".png")).string(), photo);
  WriteConditions((out / "photos" / (id + ".conditions.json")).string(), cond, {{}, {{"_comment", kCellComment}}});
  const cv::Mat overlay = PartOverlay(photo, cond, found, p);
  WriteBgrPng((out / (id + ".png")).string(), overlay);
  outputs.tiles.push_back(overlay);
  outputs.tileOk.push_back(p.correct);
}

// One part through the cell: it arrives, the camera fires, the grasp command is found, checked and written.
ConveyorPart RunPart(const ConveyorOptions& o, const Cell& cell, int k, const std::filesystem::path& out,
                     ConveyorOutputs& outputs, std::ostream& log) {
  Rng place(StreamSeed(o.seed, kConveyorKind, static_cast<std::uint64_t>(k), kPlacement));
  Rng noise(StreamSeed(o.seed, kConveyorKind, static_cast<std::uint64_t>(k), kNoise));
  ArrivingPart a = DrawArrivingPart(o, cell, k, place);
  const cv::Mat photo = SimulatePartPhoto(cell, a, noise);
  ConveyorPart& p = a.part;
  const Model* found = RecognizePart(photo, cell, p);
  ScoreGrasp(o, p);
  outputs.grasps += GraspLine(p, found);
  LogPart(log, p);
  if (o.pictures) WritePartPictures(out, photo, cell.cond, found, p, outputs);
  return std::move(a.part);
}

// The run's totals: accuracy, and throughput and latency of recognition alone.
void Summarize(ConveyorSummary& s, int parts, double wall_ms) {
  s.wall_s = wall_ms * 1e-3;
  s.parts = parts;
  for (const ConveyorPart& p : s.results) s.correct += p.correct ? 1 : 0;
  s.accuracy = static_cast<double>(s.correct) / s.parts;
  std::vector<double> lat;
  double sum_ms = 0;
  for (const ConveyorPart& p : s.results) {
    lat.push_back(p.latency_ms);
    sum_ms += p.latency_ms;
    s.latencyMax_ms = std::max(s.latencyMax_ms, p.latency_ms);
  }
  s.latencyMedian_ms = Median(lat);
  s.partsPerSecond = sum_ms > 0 ? s.parts / (sum_ms * 1e-3) : 0.0;
}

void WriteConveyorOutputs(const std::filesystem::path& out, const ConveyorOptions& o, const ConveyorSummary& s,
                          const ConveyorOutputs& outputs) {
  WriteFileAtomically((out / "grasps.jsonl").string(), outputs.grasps);
  WriteJsonAtomic(
      (out / "summary.json").string(),
      {{"parts", s.parts},
       {"correct", s.correct},
       {"accuracy", s.accuracy},
       {"parts_per_second", s.partsPerSecond},
       {"latency_median_ms", s.latencyMedian_ms},
       {"latency_max_ms", s.latencyMax_ms},
       {"wall_s", s.wall_s},
       {"seed", o.seed},
       {"tolerances", {{"azimuth_deg", o.azimuthTolerance_deg}, {"position_mm", o.positionTolerance_m * 1e3}}}});
  if (o.pictures) WriteBgrPng((out / "contact_sheet.png").string(), ContactSheet(outputs.tiles, outputs.tileOk));
}

void LogConveyorSummary(std::ostream& log, const ConveyorOptions& o, const ConveyorSummary& s,
                        const std::filesystem::path& out) {
  log << fmt::format(
      "summary: {}/{} grasp commands correct ({:.1f} %; type, azimuth within {:g} deg modulo symmetry, "
      "position within {:g} mm)\n",
      s.correct, s.parts, 100.0 * s.accuracy, o.azimuthTolerance_deg, o.positionTolerance_m * 1e3);
  log << fmt::format(
      "throughput: {:.2f} parts/s (recognition), latency median {:.0f} ms, max {:.0f} ms; wall {:.1f} s "
      "with the photo simulation\n",
      s.partsPerSecond, s.latencyMedian_ms, s.latencyMax_ms, s.wall_s);
  const std::string where = AbsoluteOutputDirectory(out);
  log << fmt::format("results: {}/grasps.jsonl, {}/summary.json\n", where, where);
  if (o.pictures)
    log << fmt::format(
        "pictures: {}/contact_sheet.png and {}/part_NNN.png (overlays); photos and conditions in {}/photos\n", where,
        where, where);
}

}  // namespace

void ValidateConveyorOptions(const ConveyorOptions& o) {
  if (o.parts < 1 || o.parts > 100000)
    throw InputError("", "--parts", fmt::format("must be in [1, 100000], got {}", o.parts));
  if (o.image_px < 64 || o.image_px > 4096)
    throw InputError("", "--image-px", fmt::format("must be in [64, 4096], got {}", o.image_px));
  if (!(o.cameraHeight_m >= 0.2 && o.cameraHeight_m <= 10))
    throw InputError("", "--camera-height", fmt::format("must be in [0.2, 10] m, got {}", o.cameraHeight_m));
  if (!(o.mmPerPx >= 0.05 && o.mmPerPx <= 5))
    throw InputError("", "--mm-per-px", fmt::format("must be in [0.05, 5], got {}", o.mmPerPx));
  if (!(o.triggerJitter_m >= 0 && o.triggerJitter_m <= 1))
    throw InputError("", "--trigger-jitter", fmt::format("must be in [0, 1] m, got {}", o.triggerJitter_m));
  if (!(o.lateralRange_m >= 0 && o.lateralRange_m <= 1))
    throw InputError("", "--lateral-range", fmt::format("must be in [0, 1] m, got {}", o.lateralRange_m));
}

ConveyorSummary RunConveyor(const ConveyorOptions& o, std::ostream& log) {
  ValidateConveyorOptions(o);
  Cell cell;
  cell.models = LoadPartBank(o);
  const std::filesystem::path out = PrepareDemoOutputs(o.outDir, o.pictures);
  cell.cond = CellConditions(o);
  cell.exposure = ExposureForWhite(cell.cond.scene, kWhiteLevel, kWhiteAlbedo);
  log << fmt::format(
      "conveyor cell: camera {:.2f} m above the belt, {}x{} px, {:.2f} mm/px; {} part types; {} parts, seed {}\n",
      o.cameraHeight_m, o.image_px, o.image_px, o.mmPerPx, cell.models.size(), o.parts, o.seed);

  ConveyorSummary s;
  ConveyorOutputs outputs;
  const auto tRun = Clock::now();
  for (int k = 0; k < o.parts; ++k) s.results.push_back(RunPart(o, cell, k, out, outputs, log));
  Summarize(s, o.parts, MsSince(tRun));
  WriteConveyorOutputs(out, o, s, outputs);
  LogConveyorSummary(log, o, s, out);
  return s;
}

}  // namespace etalon::demo
