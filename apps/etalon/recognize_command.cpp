// `etalon recognize --photo P --conditions C.json --models M1.json …`: type and pose of the object (§6.2).
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "commands.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/image_io.h"
#include "etalon/pyramid/reference.h"
#include "etalon/recognition/recognizer.h"
#include "etalon/renderer/stage.h"
#include "photo_input.h"
#include "search_options.h"

namespace etalon::app {
namespace {

struct RecognizeArgs {
  std::string photo, conditions, out, overlay;
  std::vector<std::string> models;
  SearchKnobs knobs;
  int threads = 0;
  bool quiet = false, json = false, human = false;
};

nlohmann::ordered_json CandidateJson(const Candidate& c) {
  return {{"type", c.type},
          {"azimuth_deg", c.azimuth_deg},
          {"position_px", {c.position_px.x, c.position_px.y}},
          {"position_world", {c.ground.x, c.ground.y, c.ground.z}},
          {"score", c.score},
          {"joint_score", c.jointScore},
          {"level_scores", c.levelScores}};
}

// The world-from-model rotation of an upright instance: azimuth_deg about +Z, row-major.
nlohmann::ordered_json RotationJson(double azimuth_deg) {
  const double a = Radians(azimuth_deg), c = std::cos(a), s = std::sin(a);
  return nlohmann::ordered_json::array({{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}});
}

nlohmann::ordered_json InstanceJson(const Candidate& c) {
  return {{"type", c.type},
          {"azimuth_deg", c.azimuth_deg},
          {"rotation", RotationJson(c.azimuth_deg)},
          {"position_px", {c.position_px.x, c.position_px.y}},
          {"position_world", {c.ground.x, c.ground.y, c.ground.z}},
          {"score", c.score}};
}

void WriteOverlay(const std::string& path, const cv::Mat& photo, int bits, const Conditions& cond,
                  const std::vector<LoadedModel>& models, const RecognitionResult& r) {
  // The photo as 8-bit display, the found reference's outline, and a caption.
  cv::Mat disp;
  const double scale = bits == 8 ? 1.0 : (bits == 16 ? 255.0 / 65535.0 : 255.0);
  cv::Mat grey;
  if (photo.channels() >= 3) {
    std::vector<cv::Mat> ch;
    cv::split(photo, ch);
    cv::merge(std::vector<cv::Mat>{ch[2], ch[1], ch[0]}, disp);  // R,G,B → OpenCV's B,G,R
  } else {
    cv::cvtColor(photo, disp, cv::COLOR_GRAY2BGR);
  }
  disp.convertTo(disp, CV_8UC3, scale);
  std::string caption = "no credible object";
  Stage stage = BuildStage(cond.scene);
  // Carried fixed content is in the candidate's frame (conditions.h): placed with each outline's candidate.
  std::vector<PlacedModel> carried;
  if (cond.search.carryFixedContent) carried = std::exchange(stage.fixedObjects, {});
  // One outline per instance (green), or the rejected best guess (orange) when nothing is credible.
  auto outline = [&](const Candidate& b, const cv::Scalar& colour) {
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = models[static_cast<size_t>(b.model)].model.get();
    rq.pose = Pose{b.ground, b.azimuth_deg};
    rq.includeShadow = false;
    rq.carried = carried;
    const Reference ref = RenderReference(rq);
    if (!ref.objectMask.empty()) {
      // The object's own outline (id image), not the shadow that Reference::mask also holds.
      cv::Mat full = cv::Mat::zeros(photo.size(), CV_8U);
      ref.objectMask.copyTo(full(ref.rect));
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(full, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      cv::drawContours(disp, contours, -1, colour, 1, cv::LINE_AA);
    }
    cv::drawMarker(
        disp, cv::Point(static_cast<int>(std::lround(b.position_px.x)), static_cast<int>(std::lround(b.position_px.y))),
        cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 12, 1);
  };
  if (r.detected) {
    for (const Candidate& b : r.instances) outline(b, cv::Scalar(0, 255, 0));
    const Candidate& b = r.instances[0];
    caption = fmt::format("{}  az {:.1f} deg  score {:.3f}", b.type, b.azimuth_deg, b.score);
    if (r.instances.size() > 1) caption += fmt::format("  (+{} more)", r.instances.size() - 1);
  } else if (!r.candidates.empty()) {
    const Candidate& b = r.best;
    outline(b, cv::Scalar(0, 165, 255));
    caption = fmt::format("(rejected) {}  az {:.1f} deg  score {:.3f}", b.type, b.azimuth_deg, b.score);
  }
  cv::putText(disp, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(disp, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  cv::Mat rgb;
  cv::cvtColor(disp, rgb, cv::COLOR_BGR2RGB);
  WriteImage(path, rgb);
}

// The result, the answer's keys first (what a reader looks for), the candidates last.
nlohmann::ordered_json ResultJson(const RecognitionResult& r, const std::vector<LoadedModel>& models) {
  nlohmann::ordered_json j;
  if (!r.candidates.empty()) {
    const Candidate& b = r.best;
    j["type"] = b.type;
    j["azimuth_deg"] = b.azimuth_deg;
    j["position_px"] = {b.position_px.x, b.position_px.y};
    j["position_world"] = {b.ground.x, b.ground.y, b.ground.z};
    j["score"] = b.score;
    if (r.runnerUp) {
      j["margin"] = r.margin;
      j["runner_up"] = CandidateJson(*r.runnerUp);
    }
  }
  j["detected"] = r.detected;
  j["instances"] = nlohmann::ordered_json::array();
  for (const Candidate& c : r.instances) j["instances"].push_back(InstanceJson(c));
  if (!r.candidates.empty()) j["symmetry_deg"] = models[static_cast<size_t>(r.best.model)].model->symmetry_deg;
  j["psf"] = {{"model", "gaussian"}, {"sigma_px", r.psfSigma_px}, {"estimated", r.psfEstimated}};
  j["noise_sigma"] = r.noiseSigma;
  j["pyramid"] = {
      {"coarsest_level", r.coarsestLevel}, {"hypothesis_cells", r.hypothesisCells}, {"second_pass", r.secondPass}};
  j["pyramid"]["types"] = nlohmann::ordered_json::array();
  for (const TypePlan& p : r.plans)
    j["pyramid"]["types"].push_back({{"type", p.type},
                                     {"diameter_px", p.diameter_px},
                                     {"thickness_px", p.thickness_px},
                                     {"reach_px", p.reach_px},
                                     {"localise_step_deg", p.localiseStep_deg},
                                     {"sweep_step_deg", p.sweepStep_deg}});
  j["timing_ms"] = {{"total", r.timing.total_ms},         {"psf", r.timing.psf_ms},      {"render", r.timing.render_ms},
                    {"correlate", r.timing.correlate_ms}, {"sweep", r.timing.sweep_ms},  {"refine", r.timing.refine_ms},
                    {"azimuth", r.timing.azimuth_ms},     {"verify", r.timing.verify_ms}};
  j["work"] = {
      {"references", r.timing.references}, {"rays", r.timing.rays}, {"rays_saved_by_reuse", r.timing.raysSavedByReuse}};
  j["candidates"] = nlohmann::ordered_json::array();
  for (const Candidate& c : r.candidates) j["candidates"].push_back(CandidateJson(c));
  return j;
}

// A few lines for a person at a terminal (docs/cli.md "etalon recognize").
std::string HumanSummary(const RecognitionResult& r, const std::vector<LoadedModel>& models, double threshold,
                         const std::string& out) {
  std::string s;
  if (r.candidates.empty()) {
    s += "nothing    no candidate survived the search\n";
  } else {
    const Candidate& b = r.best;
    s += r.detected ? fmt::format("detected   {} (score {:.3f} >= threshold {:.2f})\n", b.type, b.score, threshold)
                    : fmt::format("rejected   best guess {} (score {:.3f} < threshold {:.2f}): no credible object\n",
                                  b.type, b.score, threshold);
    const double sym = models[static_cast<size_t>(b.model)].model->symmetry_deg;
    s += fmt::format("azimuth    {:.2f} deg{}\n", b.azimuth_deg,
                     sym <= 0    ? std::string(" (any: a body of revolution)")
                     : sym < 360 ? fmt::format(" (period {:g} deg)", sym)
                                 : std::string());
    const auto shown = [](double v) { return std::fabs(v) < 5e-5 ? 0.0 : v; };  // no "-0.0000"
    s += fmt::format("position   ({:.1f}, {:.1f}) px; world ({:.4f}, {:.4f}, {:.4f})\n", b.position_px.x,
                     b.position_px.y, shown(b.ground.x), shown(b.ground.y), shown(b.ground.z));
    if (r.runnerUp)
      s += fmt::format("runner-up  {} (score {:.3f}), margin {:.3f}\n", r.runnerUp->type, r.runnerUp->score, r.margin);
    for (size_t i = 1; i < r.instances.size(); ++i) {
      const Candidate& c = r.instances[i];
      s += fmt::format("also       {} (score {:.3f}) az {:.2f} deg at ({:.1f}, {:.1f}) px\n", c.type, c.score,
                       c.azimuth_deg, c.position_px.x, c.position_px.y);
    }
  }
  s += fmt::format("time       {:.0f} ms, {} references\n", r.timing.total_ms, r.timing.references);
  s += out.empty() ? "json       not written (-o FILE or --json)\n" : fmt::format("json       {}\n", out);
  return s;
}

int RunRecognize(const RecognizeArgs& a) {
  const ThreadLimit threadLimit(a.threads);
  if (a.models.empty()) throw InputError("", "--models", "give at least one candidate model file");
  if (!a.overlay.empty() && ExtensionOf(a.overlay) != ".png")
    throw InputError(a.overlay, "", "--overlay must be a .png file");
  const Conditions cond = LoadConditions(a.conditions);
  std::vector<LoadedModel> models;
  for (const std::string& f : a.models) models.push_back({f, std::make_shared<Model>(LoadModel(f))});
  int bits = 8;
  const cv::Mat photo =
      ReadCameraPhoto(a.photo, &bits, cond.scene.camera.width, cond.scene.camera.height, a.conditions);
  if (!a.knobs.dumpCorrelation.empty()) PrepareDumpDirectory(a.knobs.dumpCorrelation);
  RecognizeOptions opt = RecognizeOptionsOf(a.knobs);
  opt.dumpDir = a.knobs.dumpCorrelation;
  const RecognitionResult r = Recognize(photo, bits, cond, models, opt);

  const std::string text = ResultJson(r, models).dump(2) + "\n";
  if (!a.out.empty()) WriteFileAtomically(a.out, text);
  if (!a.overlay.empty()) WriteOverlay(a.overlay, photo, bits, cond, models, r);
  if (a.quiet) return 0;
  // A person at a terminal reads the summary; a program (a pipe, a file) gets the JSON.
  if (a.json || (!a.human && !::isatty(1)))
    std::cout << text;
  else
    std::cout << HumanSummary(r, models, opt.detectThreshold, a.out);
  return 0;
}

}  // namespace

void AddRecognizeCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<RecognizeArgs>();
  CLI::App* c =
      root.add_subcommand("recognize", "Find which candidate object is in a photo, at which azimuth and where");
  c->add_option("--photo", args->photo, "The photo (PNG/TIFF/JPEG 8 or 16 bit, or float EXR; grey or colour)")
      ->required();
  c->add_option("--conditions", args->conditions,
                "Capture conditions: a scene file without objects (+ search, psf, camera_response)")
      ->required();
  c->add_option("--models", args->models, "Candidate model files (JSON)")->required()->expected(1, -1);
  c->add_option("-o,--output", args->out,
                "Write the result JSON to this file (on stdout only off a terminal, or with --json)");
  c->add_option("--overlay", args->overlay, "Write a PNG of the photo with the found outline, type, azimuth and score");
  CLI::Option* json = c->add_flag(
      "--json", args->json, "Print the result JSON on stdout even on a terminal (the default when stdout is not one)");
  c->add_flag("--human", args->human, "Print the short summary even when stdout is not a terminal (the default on one)")
      ->excludes(json);
  AddThreadsOption(c, args->threads, "Worker threads (0: all cores, the default)");
  c->add_flag("-q,--quiet", args->quiet, "Do not print the result");
  AddSearchOptions(c, args->knobs);
  c->callback([args, &action] { action = [args] { return RunRecognize(*args); }; });
}

}  // namespace etalon::app
