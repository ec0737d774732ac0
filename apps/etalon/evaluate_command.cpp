// `etalon evaluate --set DIR`: runs `recognize` over a generated set (etalon synth) and scores it.
#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "etalon/bench/run_case.h"
#include "etalon/bench/set_index.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/recognition/evaluation.h"
#include "photo_input.h"
#include "progress.h"
#include "search_options.h"

namespace etalon::app {
namespace {

struct EvaluateArgs {
  std::string set, out, outcomes;
  std::vector<std::string> models;
  int limit = 0, threads = 0;
  bool quiet = false, compareFlat = false;
  SearchKnobs knobs;
};

nlohmann::json TimingJson(const RecognitionTiming& t) {
  return {{"total", t.total_ms}, {"psf", t.psf_ms},       {"render", t.render_ms},  {"correlate", t.correlate_ms},
          {"sweep", t.sweep_ms}, {"refine", t.refine_ms}, {"azimuth", t.azimuth_ms}};
}

// Two searches give the same answer: both reject, or both detect the same type at azimuths within 2° (modulo
// the type's symmetry) and positions within 1.5 px.
bool SameAnswer(const RecognitionResult& a, const RecognitionResult& b, const std::vector<LoadedModel>& models) {
  if (a.detected != b.detected) return false;
  if (!a.detected) return true;
  if (a.best.type != b.best.type) return false;
  const double sym = models[static_cast<size_t>(a.best.model)].model->symmetry_deg;
  return AzimuthError(a.best.azimuth_deg, b.best.azimuth_deg, sym) <= 2.0 &&
         glm::length(a.best.position_px - b.best.position_px) <= 1.5;
}

// A photo's reported instances and what each matched (its outcomes line, docs/cli.md).
nlohmann::json InstancesJson(const std::vector<Candidate>& reports, const InstanceOutcome& io) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < reports.size(); ++i) {
    const Candidate& c = reports[i];
    const InstanceMatch& m = io.reports[i];
    nlohmann::json r = {{"type", c.type},
                        {"score", c.score},
                        {"azimuth_deg", c.azimuth_deg},
                        {"position_px", {c.position_px.x, c.position_px.y}},
                        {"truth", m.truth >= 0 ? nlohmann::json(m.truth) : nlohmann::json(nullptr)}};
    if (m.truth >= 0) {
      r["azimuth_error_deg"] = m.azimuthError_deg;
      r["position_error_px"] = m.positionError_px;
    }
    list.push_back(std::move(r));
  }
  return {{"truths", io.truths}, {"matched", io.Matched()}, {"reports", std::move(list)}};
}

// What the set's cases produced, in case order.
struct Evaluation {
  std::vector<Outcome> outcomes, flatOutcomes;
  std::vector<InstanceOutcome> instances;
  std::vector<RecognitionTiming> timings;
  std::vector<double> flatMs, cpuMs;
  int agree = 0, compared = 0;
  nlohmann::json lines = nlohmann::json::array();
};

// Recognises case `c` of the set (and, with --compare-flat, by the flat search too) and records it.
void EvaluateCase(const EvaluateArgs& a, const SetIndexCase& c, const std::vector<LoadedModel>& models,
                  RecognizeOptions opt, Evaluation& e) {
  if (!a.knobs.dumpCorrelation.empty()) {
    opt.dumpDir = (std::filesystem::path(a.knobs.dumpCorrelation) / c.id).string();
    PrepareDumpDirectory(opt.dumpDir);
  }
  const Truth truth = ReadTruthFile(c.truth);
  const Conditions cond = LoadConditions(c.conditions);
  int bits = 8;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const cv::Mat photo =
      ReadCameraPhoto(c.photo, &bits, cond.scene.camera.width, cond.scene.camera.height, c.conditions);
  const RecognitionResult r = Recognize(photo, bits, cond, models, opt);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // CPU time of all threads: on a machine shared with other work the wall time alone says little.
  const double cpu = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  e.cpuMs.push_back(cpu);
  const Outcome o = Score(r, truth, ms);
  e.outcomes.push_back(o);
  e.timings.push_back(r.timing);
  nlohmann::json line = {{"id", c.id},
                         {"object_free", truth.objectFree},
                         {"true_type", truth.type},
                         {"detected", o.detected},
                         {"type", o.type},
                         {"score", o.score},
                         {"true_azimuth_deg", truth.azimuth_deg},
                         {"azimuth_deg", o.azimuth_deg},
                         {"azimuth_error_deg", o.azimuthError_deg},
                         {"position_error_px", o.positionError_px},
                         {"type_correct", o.typeCorrect},
                         {"latency_ms", ms},
                         {"cpu_ms", cpu},
                         {"timing_ms", TimingJson(r.timing)},
                         {"coarsest_level", r.coarsestLevel},
                         {"references", r.timing.references}};
  const InstanceOutcome io = ScoreInstances(r.instances, truth.instances);
  e.instances.push_back(io);
  line["instances"] = InstancesJson(r.instances, io);
  if (r.runnerUp) {
    line["margin"] = r.margin;
    line["runner_up"] = {{"type", r.runnerUp->type}, {"score", r.runnerUp->score}};
  }
  if (a.compareFlat) {
    // The same photo by the flat full-resolution search (§6.2.3's baseline): do both give the same answer?
    RecognizeOptions flatOpt = opt;
    flatOpt.pyramid = false;
    const auto f0 = std::chrono::steady_clock::now();
    const RecognitionResult rf = Recognize(photo, bits, cond, models, flatOpt);
    const double fms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
    const Outcome of = Score(rf, truth, fms);
    e.flatOutcomes.push_back(of);
    e.flatMs.push_back(fms);
    const bool same = SameAnswer(r, rf, models);
    e.agree += same;
    ++e.compared;
    line["flat"] = {{"detected", of.detected},
                    {"type", of.type},
                    {"azimuth_deg", of.azimuth_deg},
                    {"position_px", {rf.best.position_px.x, rf.best.position_px.y}},
                    {"latency_ms", fms},
                    {"same_answer", same}};
  }
  e.lines.push_back(line);
}

// The metrics, the medians of every phase of the time breakdown (docs/recognition.md) and of the work, and
// the flat comparison.
nlohmann::json SummaryJson(const Evaluation& e, bool compareFlat) {
  nlohmann::json j = MetricsJson(Summarize(e.outcomes));
  j["instances"] = InstanceMetricsJson(SummarizeInstances(e.instances));
  auto median = [&](auto field) {
    std::vector<double> v;
    for (const RecognitionTiming& t : e.timings) v.push_back(static_cast<double>(field(t)));
    return Quantile(v, 0.5);
  };
  j["timing_median_ms"] = {{"total", median([](const RecognitionTiming& t) { return t.total_ms; })},
                           {"psf", median([](const RecognitionTiming& t) { return t.psf_ms; })},
                           {"render", median([](const RecognitionTiming& t) { return t.render_ms; })},
                           {"correlate", median([](const RecognitionTiming& t) { return t.correlate_ms; })},
                           {"sweep", median([](const RecognitionTiming& t) { return t.sweep_ms; })},
                           {"refine", median([](const RecognitionTiming& t) { return t.refine_ms; })},
                           {"azimuth", median([](const RecognitionTiming& t) { return t.azimuth_ms; })}};
  j["cpu_median_ms"] = Quantile(e.cpuMs, 0.5);
  j["work_median"] = {{"references", median([](const RecognitionTiming& t) { return t.references; })},
                      {"rays", median([](const RecognitionTiming& t) { return t.rays; })},
                      {"rays_saved_by_reuse", median([](const RecognitionTiming& t) { return t.raysSavedByReuse; })}};
  if (compareFlat) {
    nlohmann::json f = MetricsJson(Summarize(e.flatOutcomes));
    f["same_answer"] = e.agree;
    f["compared"] = e.compared;
    f["agreement"] = e.compared ? double(e.agree) / e.compared : 0.0;
    std::vector<double> latencies;
    for (const Outcome& o : e.outcomes) latencies.push_back(o.latency_ms);
    const double pm = Quantile(latencies, 0.5);
    f["speedup_median"] = pm > 0 ? Quantile(e.flatMs, 0.5) / pm : 0.0;
    j["flat"] = f;
  }
  return j;
}

int RunEvaluate(const EvaluateArgs& a) {
  const SetIndex index = ReadSetIndex(a.set);
  if (a.models.empty() && index.models.empty())
    throw InputError(index.file, "models", "the set lists no models; pass --models");
  const std::vector<LoadedModel> models = LoadModelFiles(a.models.empty() ? index.models : a.models);
  const ThreadLimit threadLimit(a.threads);
  const RecognizeOptions opt = RecognizeOptionsOf(a.knobs);
  const size_t n =
      a.limit > 0 ? std::min<size_t>(static_cast<size_t>(a.limit), index.cases.size()) : index.cases.size();
  Evaluation e;
  Progress::Options po;
  po.mode = Progress::ModeFor(a.quiet);
  po.every = 10;
  Progress progress("evaluate", n, po);
  for (size_t i = 0; i < n; ++i) {
    EvaluateCase(a, index.cases[i], models, opt, e);
    progress.Step(index.cases[i].id);
  }
  progress.Finish();
  const nlohmann::json j = SummaryJson(e, a.compareFlat);
  if (!a.outcomes.empty()) {
    std::string text;
    for (const auto& l : e.lines) text += l.dump() + "\n";
    WriteFileAtomically(a.outcomes, text);
  }
  if (!a.out.empty()) WriteFileAtomically(a.out, j.dump(2) + "\n");
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void AddEvaluateCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* c = root.add_subcommand("evaluate",
                                    "Run recognize over a generated set (etalon synth) and score it against the truth");
  c->add_option("--set", args->set, "Directory written by etalon synth (with index.json)")->required();
  c->add_option("--models", args->models, "Candidate models (default: the set's bank)")->expected(1, -1);
  c->add_option("--limit", args->limit, "Use only the first N cases")->check(CLI::Range(0, 1000000));
  c->add_option("-o,--output", args->out, "Write the metrics JSON here");
  c->add_option("--outcomes", args->outcomes, "Write one JSON line per case here");
  c->add_flag("--compare-flat", args->compareFlat,
              "Also run the flat full-resolution search on every photo: print both runs' agreement and the speed-up");
  AddThreadsOption(c, args->threads, "Worker threads (0: all cores, the default)");
  c->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  AddSearchOptions(c, args->knobs);
  c->callback([args, &action] { action = [args] { return RunEvaluate(*args); }; });
}

}  // namespace etalon::app
