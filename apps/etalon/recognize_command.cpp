// `etalon recognize --photo P --conditions C.json --models M1.json …`: type and pose of the object (§6.2).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/image_io.h"
#include "etalon/pyramid/reference.h"
#include "etalon/recognition/recognizer.h"
#include "etalon/renderer/stage.h"
#include "photo_input.h"

namespace etalon::app {
namespace {

struct RecognizeArgs {
  std::string photo, conditions, out, overlay, dump;
  std::vector<std::string> models;
  bool flat = false, noPsf = false, quiet = false;
  double threshold = -1;
  int level = -1;
};

nlohmann::json CandidateJson(const Candidate& c) {
  return {{"type", c.type},
          {"azimuth_deg", c.azimuth_deg},
          {"position_px", {c.position_px.x, c.position_px.y}},
          {"position_world", {c.ground.x, c.ground.y, c.ground.z}},
          {"score", c.score},
          {"joint_score", c.jointScore},
          {"level_scores", c.levelScores}};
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
  if (r.detected || !r.candidates.empty()) {
    const Candidate& b = r.best;
    const Stage stage = BuildStage(cond.scene);
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = models[static_cast<size_t>(b.model)].model.get();
    rq.pose = Pose{b.ground, b.azimuth_deg};
    rq.includeShadow = false;
    const Reference ref = RenderReference(rq);
    if (!ref.objectMask.empty()) {
      // The object's own outline (id image), not the shadow that Reference::mask also holds.
      cv::Mat full = cv::Mat::zeros(photo.size(), CV_8U);
      ref.objectMask.copyTo(full(ref.rect));
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(full, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      cv::drawContours(disp, contours, -1, r.detected ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 165, 255), 1,
                       cv::LINE_AA);
    }
    cv::drawMarker(
        disp, cv::Point(static_cast<int>(std::lround(b.position_px.x)), static_cast<int>(std::lround(b.position_px.y))),
        cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 12, 1);
    caption = fmt::format("{}{}  az {:.1f} deg  score {:.3f}", r.detected ? "" : "(rejected) ", b.type, b.azimuth_deg,
                          b.score);
  }
  cv::putText(disp, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(disp, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  cv::Mat rgb;
  cv::cvtColor(disp, rgb, cv::COLOR_BGR2RGB);
  WriteImage(path, rgb);
}

int RunRecognize(const RecognizeArgs& a) {
  if (a.models.empty()) throw InputError("", "--models", "give at least one candidate model file");
  if (!a.overlay.empty() && ExtensionOf(a.overlay) != ".png")
    throw InputError(a.overlay, "", "--overlay must be a .png file");
  const Conditions cond = LoadConditions(a.conditions);
  std::vector<LoadedModel> models;
  for (const std::string& f : a.models) models.push_back({f, std::make_shared<Model>(LoadModel(f))});
  int bits = 8;
  const cv::Mat photo =
      ReadCameraPhoto(a.photo, &bits, cond.scene.camera.width, cond.scene.camera.height, a.conditions);
  if (!a.dump.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.dump, ec);
    if (ec) throw InputError(a.dump, "", "cannot create the correlation dump directory: " + ec.message());
  }
  RecognizeOptions opt;
  opt.pyramid = !a.flat;
  opt.psfAdaptation = !a.noPsf;
  opt.dumpDir = a.dump;
  if (a.threshold >= 0) opt.detectThreshold = a.threshold;
  if (a.level >= 0) opt.coarsestLevel = a.level;
  const RecognitionResult r = Recognize(photo, bits, cond, models, opt);

  nlohmann::json j;
  j["detected"] = r.detected;
  if (!r.candidates.empty()) {
    const Candidate& b = r.best;
    j["type"] = b.type;
    j["azimuth_deg"] = b.azimuth_deg;
    j["position_px"] = {b.position_px.x, b.position_px.y};
    j["position_world"] = {b.ground.x, b.ground.y, b.ground.z};
    j["score"] = b.score;
    j["symmetry_deg"] = models[static_cast<size_t>(b.model)].model->symmetry_deg;
    if (r.runnerUp) {
      j["margin"] = r.margin;
      j["runner_up"] = CandidateJson(*r.runnerUp);
    }
  }
  j["candidates"] = nlohmann::json::array();
  for (const Candidate& c : r.candidates) j["candidates"].push_back(CandidateJson(c));
  j["psf"] = {{"model", "gaussian"}, {"sigma_px", r.psfSigma_px}, {"estimated", r.psfEstimated}};
  j["noise_sigma"] = r.noiseSigma;
  j["pyramid"] = {
      {"coarsest_level", r.coarsestLevel}, {"hypothesis_cells", r.hypothesisCells}, {"second_pass", r.secondPass}};
  j["pyramid"]["types"] = nlohmann::json::array();
  for (const TypePlan& p : r.plans)
    j["pyramid"]["types"].push_back({{"type", p.type},
                                     {"diameter_px", p.diameter_px},
                                     {"thickness_px", p.thickness_px},
                                     {"reach_px", p.reach_px},
                                     {"localise_step_deg", p.localiseStep_deg},
                                     {"sweep_step_deg", p.sweepStep_deg}});
  j["timing_ms"] = {{"total", r.timing.total_ms},         {"psf", r.timing.psf_ms},     {"render", r.timing.render_ms},
                    {"correlate", r.timing.correlate_ms}, {"sweep", r.timing.sweep_ms}, {"refine", r.timing.refine_ms},
                    {"azimuth", r.timing.azimuth_ms}};
  j["work"] = {
      {"references", r.timing.references}, {"rays", r.timing.rays}, {"rays_saved_by_reuse", r.timing.raysSavedByReuse}};
  const std::string text = j.dump(2) + "\n";
  if (!a.out.empty()) WriteFileAtomically(a.out, text);
  if (!a.overlay.empty()) WriteOverlay(a.overlay, photo, bits, cond, models, r);
  if (!a.quiet) std::cout << text;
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
  c->add_option("-o,--output", args->out, "Also write the result JSON here");
  c->add_option("--overlay", args->overlay, "Write a PNG of the photo with the found outline, type, azimuth and score");
  c->add_option("--dump-correlation", args->dump, "Write every coarse correlation map (EXR) into this directory");
  c->add_option("--threshold", args->threshold, "Detection threshold on the final correlation (default 0.55)")
      ->check(CLI::Range(-1.0, 1.0));
  c->add_option("--coarsest-level", args->level, "Coarsest pyramid level (default: automatic)")
      ->check(CLI::Range(0, 5));
  c->add_flag("--flat", args->flat, "No pyramid: search at full resolution (slow; the baseline)");
  c->add_flag("--no-psf", args->noPsf, "Do not blur references by the photo's PSF (a baseline)");
  c->add_flag("-q,--quiet", args->quiet, "Do not print the result");
  c->callback([args, &action] { action = [args] { return RunRecognize(*args); }; });
}

}  // namespace etalon::app
