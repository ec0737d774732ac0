// `etalon evaluate --set DIR`: runs `recognize` over a generated set (etalon synth) and scores it.
#include "commands.h"

#include "etalon/bench/run_case.h"
#include "etalon/renderer/image_io.h"
#include "etalon/renderer/json_reader.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace etalon::app {
namespace {

struct EvaluateArgs {
  std::string set, out, outcomes;
  std::vector<std::string> models;
  int limit = 0;
  bool flat = false, noPsf = false, quiet = false;
  double threshold = -1;
};

Truth ReadTruth(const std::string& file) {
  const nlohmann::json j = LoadJsonFile(file);
  return ParseTruth(JsonReader(j, file, ""));
}

int RunEvaluate(const EvaluateArgs& a) {
  namespace fs = std::filesystem;
  const std::string indexFile = (fs::path(a.set) / "index.json").string();
  const nlohmann::json index = LoadJsonFile(indexFile);
  const JsonReader idx(index, indexFile, "");
  std::vector<std::string> modelFiles = a.models;
  if (modelFiles.empty())
    for (size_t i = 0; i < idx["models"].Size(); ++i) modelFiles.push_back(idx["models"].At(i).String());
  std::vector<LoadedModel> models;
  for (const std::string& f : modelFiles) models.push_back({f, std::make_shared<Model>(LoadModel(f))});
  RecognizeOptions opt;
  opt.pyramid = !a.flat;
  opt.psfAdaptation = !a.noPsf;
  if (a.threshold >= 0) opt.detectThreshold = a.threshold;

  const JsonReader cases = idx["cases"];
  const size_t n = a.limit > 0 ? std::min<size_t>(static_cast<size_t>(a.limit), cases.Size()) : cases.Size();
  std::vector<Outcome> outcomes;
  nlohmann::json lines = nlohmann::json::array();
  for (size_t i = 0; i < n; ++i) {
    const JsonReader c = cases.At(i);
    const fs::path dir(a.set);
    const Truth truth = ReadTruth((dir / c["truth"].String()).string());
    const Conditions cond = LoadConditions((dir / c["conditions"].String()).string());
    int bits = 8;
    const cv::Mat photo = ReadImage((dir / c["photo"].String()).string(), &bits);
    const ScoredRun run = RecognizeAndScore(photo, bits, cond, models, opt, truth);
    const Outcome& o = run.outcome;
    const double ms = o.latency_ms;
    outcomes.push_back(o);
    nlohmann::json line = {{"id", c["id"].String()}, {"object_free", truth.objectFree}, {"true_type", truth.type},
                           {"detected", o.detected}, {"type", o.type}, {"score", o.score},
                           {"true_azimuth_deg", truth.azimuth_deg}, {"azimuth_deg", o.azimuth_deg},
                           {"azimuth_error_deg", o.azimuthError_deg}, {"position_error_px", o.positionError_px},
                           {"type_correct", o.typeCorrect}, {"latency_ms", ms}};
    lines.push_back(line);
    if (!a.quiet) std::cerr << fmt::format("\r[{}/{}] {}   ", i + 1, n, c["id"].String()) << std::flush;
  }
  if (!a.quiet) std::cerr << "\n";
  const Metrics m = Summarize(outcomes);
  const nlohmann::json j = MetricsJson(m);
  if (!a.outcomes.empty()) {
    std::ofstream f(a.outcomes);
    if (!f) throw InputError(a.outcomes, "", "cannot write the file");
    for (const auto& l : lines) f << l.dump() << "\n";
  }
  if (!a.out.empty()) {
    std::ofstream f(a.out);
    if (!f) throw InputError(a.out, "", "cannot write the file");
    f << j.dump(2) << "\n";
  }
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void AddEvaluateCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* c = root.add_subcommand("evaluate", "Run recognize over a generated set (etalon synth) and score it against the truth");
  c->add_option("--set", args->set, "Directory written by etalon synth (with index.json)")->required();
  c->add_option("--models", args->models, "Candidate models (default: the set's bank)")->expected(1, -1);
  c->add_option("--limit", args->limit, "Use only the first N cases")->check(CLI::Range(0, 1000000));
  c->add_option("-o,--output", args->out, "Write the metrics JSON here");
  c->add_option("--outcomes", args->outcomes, "Write one JSON line per case here");
  c->add_option("--threshold", args->threshold, "Detection threshold")->check(CLI::Range(-1.0, 1.0));
  c->add_flag("--flat", args->flat, "No pyramid (the flat full-resolution baseline)");
  c->add_flag("--no-psf", args->noPsf, "References without PSF adaptation");
  c->add_flag("-q,--quiet", args->quiet, "No progress line");
  c->callback([args, &action] { action = [args] { return RunEvaluate(*args); }; });
}

}  // namespace etalon::app
