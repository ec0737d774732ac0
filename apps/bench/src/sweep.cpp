#include "etalon/bench/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <utility>

#include "etalon/bench/baselines.h"
#include "etalon/bench/run_case.h"
#include "etalon/core/error.h"

namespace etalon {
namespace {

BenchConfig Knob(const std::string& name, const std::string& knob, const std::function<void(BenchConfig&)>& set) {
  BenchConfig c;
  c.name = name;
  c.knob = knob;
  set(c);
  return c;
}

BenchConfig Baseline(const std::string& name, BenchMethod method,
                     const std::function<void(RecognizeOptions&)>& set = {}) {
  BenchConfig c;
  c.name = "baseline_" + name;
  c.baseline = name;
  c.method = method;
  if (set) set(c.options);
  return c;
}

}  // namespace

std::vector<BenchConfig> BenchConfigs(bool full) {
  std::vector<BenchConfig> v;
  v.push_back(Knob("default", "", [](BenchConfig&) {}));
  v.push_back(Baseline("flat", BenchMethod::kRecognize, [](RecognizeOptions& o) { o.pyramid = false; }));
  v.push_back(Baseline("fixed_bank", BenchMethod::kFixedBank));
  v.push_back(Baseline("rotate_2d", BenchMethod::kRotated2D));
  v.push_back(Baseline("no_psf", BenchMethod::kRecognize, [](RecognizeOptions& o) { o.psfAdaptation = false; }));
  v.push_back(Knob("max_level=2", "max_level", [](BenchConfig& c) { c.options.maxLevel = 2; }));
  v.push_back(Knob("azimuth_step=10", "azimuth_step_deg", [](BenchConfig& c) { c.azimuthStep_deg = 10; }));
  v.push_back(Knob("final_spp=1", "final_samples_per_side", [](BenchConfig& c) { c.options.finalSamplesPerSide = 1; }));
  if (!full) return v;
  v.push_back(Knob("max_level=1", "max_level", [](BenchConfig& c) { c.options.maxLevel = 1; }));
  v.push_back(Knob("max_level=4", "max_level", [](BenchConfig& c) { c.options.maxLevel = 4; }));
  v.push_back(Knob("coarsest_level=1", "coarsest_level", [](BenchConfig& c) { c.options.coarsestLevel = 1; }));
  v.push_back(Knob("coarsest_level=2", "coarsest_level", [](BenchConfig& c) { c.options.coarsestLevel = 2; }));
  v.push_back(Knob("azimuth_step=2.5", "azimuth_step_deg", [](BenchConfig& c) { c.azimuthStep_deg = 2.5; }));
  v.push_back(Knob("azimuth_step=15", "azimuth_step_deg", [](BenchConfig& c) { c.azimuthStep_deg = 15; }));
  v.push_back(Knob("localise_step=45", "localise_step_deg", [](BenchConfig& c) { c.options.localiseStep_deg = 45; }));
  v.push_back(Knob("localise_step=180", "localise_step_deg", [](BenchConfig& c) { c.options.localiseStep_deg = 180; }));
  v.push_back(Knob("sweep_step=5", "sweep_step_deg", [](BenchConfig& c) { c.options.sweepStep_deg = 5; }));
  v.push_back(Knob("sweep_step=30", "sweep_step_deg", [](BenchConfig& c) { c.options.sweepStep_deg = 30; }));
  v.push_back(Knob("coarse_steps=off", "localise_step_deg, sweep_step_deg", [](BenchConfig& c) {
    c.options.localiseStep_deg = 15;  // the sweep of earlier versions: 3× the step, then every step
    c.options.sweepStep_deg = 0;
  }));
  v.push_back(Knob("top_k=2", "top_k", [](BenchConfig& c) { c.options.topK = 2; }));
  v.push_back(Knob("top_k=12", "top_k", [](BenchConfig& c) { c.options.topK = 12; }));
  v.push_back(Knob("per_type=1", "per_type", [](BenchConfig& c) { c.options.perType = 1; }));
  v.push_back(Knob("early_stop=0.90", "early_stop_score", [](BenchConfig& c) { c.options.earlyStopScore = 0.90; }));
  v.push_back(Knob("early_stop=off", "early_stop_score", [](BenchConfig& c) { c.options.earlyStopScore = 2.0; }));
  v.push_back(Knob("final_spp=3", "final_samples_per_side", [](BenchConfig& c) { c.options.finalSamplesPerSide = 3; }));
  v.push_back(Knob("refine_azimuth=off", "refine_azimuth", [](BenchConfig& c) { c.options.refineAzimuth = false; }));
  return v;
}

std::vector<UnsweptKnob> UnsweptKnobs() {
  return {{"kernel_precision (float vs double)",
           "the renderer, the correlation and the pyramid have a single double-precision (renderer) / float "
           "(images, OpenCV matchTemplate) path and no switch between them, so this knob cannot be swept"}};
}

bool CorrectAnswer(const Outcome& o) {
  if (o.truth.objectFree) return !o.falseAlarm;
  return o.typeCorrect && o.azimuthError_deg <= kAzimuthTolerance_deg && o.positionError_px <= kPositionTolerance_px;
}

double ErrorRate(const std::vector<Outcome>& outcomes) {
  if (outcomes.empty()) return 0;
  int wrong = 0;
  for (const Outcome& o : outcomes) wrong += !CorrectAnswer(o);
  return double(wrong) / double(outcomes.size());
}

namespace {

// One recognition of case c by a configuration, with its process CPU time (ms).
std::pair<Outcome, double> RunOne(const BenchConfig& config, const BenchCase& c, const std::vector<LoadedModel>& models,
                                  const FixedBank* bank) {
  Conditions cond = c.conditions;
  if (config.azimuthStep_deg > 0) cond.search.azimuthStep_deg = config.azimuthStep_deg;
  Outcome o;
  const std::clock_t c0 = std::clock();
  if (config.method == BenchMethod::kRecognize) {
    o = RecognizeAndScore(c.photo, c.bitDepth, cond, models, config.options, c.truth).outcome;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    const RecognitionResult r =
        config.method == BenchMethod::kFixedBank
            ? bank->Recognize(c.photo, c.bitDepth, cond, models, config.options.detectThreshold)
            : RecognizeRotated2D(c.photo, c.bitDepth, cond, models, config.options.detectThreshold);
    o = Score(r, c.truth, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return {o, 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
}

}  // namespace

std::vector<BenchRecord> RunConfigs(const std::vector<BenchConfig>& configs, const BenchSets& sets, int repeats,
                                    const BenchProgress& progress) {
  const size_t n = configs.size();
  std::vector<BenchRecord> recs(n);
  // One-off set-up: the fixed banks, rendered once per set and reused for every photo of it.
  std::vector<std::vector<std::unique_ptr<FixedBank>>> banks(n);
  for (size_t k = 0; k < n; ++k) {
    recs[k].config = configs[k];
    banks[k].resize(sets.banks.size());
    if (configs[k].method != BenchMethod::kFixedBank) continue;
    for (size_t b = 0; b < sets.banks.size(); ++b) {
      const double step = configs[k].azimuthStep_deg > 0 ? configs[k].azimuthStep_deg : 5.0;
      banks[k][b] = std::make_unique<FixedBank>(sets.banks[b], step);
      recs[k].setupMs += banks[k][b]->buildMs();
    }
  }
  std::vector<std::vector<double>> cpu(n);
  std::vector<std::string> caseSets;
  for (const BenchCase& c : sets.cases) caseSets.push_back(c.set);
  for (size_t i = 0; i < sets.cases.size(); ++i) {
    const BenchCase& c = sets.cases[i];
    const std::vector<LoadedModel>& models = sets.banks[static_cast<size_t>(c.bank)];
    for (size_t j = 0; j < n; ++j) {
      const size_t k = (i + j) % n;  // the order rotates from photo to photo
      const FixedBank* bank = banks[k][static_cast<size_t>(c.bank)].get();
      auto [o, ms] = RunOne(configs[k], c, models, bank);
      for (int r = 1; r < repeats; ++r) {
        const auto again = RunOne(configs[k], c, models, bank);
        ms = std::min(ms, again.second);
        o.latency_ms = std::min(o.latency_ms, again.first.latency_ms);
      }
      cpu[k].push_back(ms);
      recs[k].outcomes.push_back(o);
      if (progress) progress(k, i, sets.cases.size());
    }
  }
  for (size_t k = 0; k < n; ++k) {
    BenchRecord& rec = recs[k];
    rec.metrics = Summarize(rec.outcomes);
    rec.sets = SummarizeBySet(caseSets, rec.outcomes);
    rec.error = ErrorRate(rec.outcomes);
    rec.cpuMedian_ms = Quantile(cpu[k], 0.5);
    rec.cpuP95_ms = Quantile(cpu[k], 0.95);
  }
  return recs;
}

std::vector<SetMetrics> SummarizeBySet(const std::vector<std::string>& caseSets, const std::vector<Outcome>& outcomes) {
  ETALON_CHECK(caseSets.size() == outcomes.size(), "one set name per outcome");
  std::vector<std::string> names;
  std::vector<std::vector<Outcome>> grouped;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    const size_t g = static_cast<size_t>(std::find(names.begin(), names.end(), caseSets[i]) - names.begin());
    if (g == names.size()) {
      names.push_back(caseSets[i]);
      grouped.emplace_back();
    }
    grouped[g].push_back(outcomes[i]);
  }
  std::vector<SetMetrics> out;
  for (size_t g = 0; g < names.size(); ++g) out.push_back({names[g], Summarize(grouped[g])});
  return out;
}

const Metrics* FindSetMetrics(const BenchRecord& r, const std::string& set) {
  for (const SetMetrics& s : r.sets)
    if (s.set == set) return &s.metrics;
  return nullptr;
}

double ErrorOf(const BenchRecord& r, ErrorMeasure m) {
  if (m == ErrorMeasure::kWrongAnswers) return r.error;
  return r.metrics.typeAccuracy > 0 ? r.metrics.azimuthMedian_deg : 180.0;
}

std::vector<bool> NonDominated(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<bool> front(x.size(), true);
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < x.size() && front[i]; ++j)
      if (j != i && x[j] <= x[i] && y[j] <= y[i] && (x[j] < x[i] || y[j] < y[i])) front[i] = false;
  return front;
}

std::vector<bool> NonDominated(const std::vector<double>& x, const std::vector<std::vector<double>>& ys) {
  std::vector<bool> front(x.size(), true);
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < x.size() && front[i]; ++j) {
      if (j == i || x[j] > x[i]) continue;
      bool noWorse = true, better = x[j] < x[i];
      for (size_t k = 0; k < ys[i].size() && noWorse; ++k) {
        noWorse = ys[j][k] <= ys[i][k];
        better = better || ys[j][k] < ys[i][k];
      }
      if (noWorse && better) front[i] = false;
    }
  return front;
}

std::vector<double> JointErrors(const BenchRecord& r) {
  const Metrics& m = r.metrics;
  const bool typed = m.typeAccuracy > 0;
  return {r.error,
          1.0 - m.typeAccuracy,
          typed ? m.azimuthMedian_deg : 180.0,
          typed ? m.azimuthP95_deg : 180.0,
          typed ? m.positionMedian_px : 1e9,
          m.falseAlarmRate,
          m.missRate};
}

bool AtMostAsWrong(const BenchRecord& a, const BenchRecord& b) {
  const std::vector<double> ea = JointErrors(a), eb = JointErrors(b);
  for (size_t k = 0; k < ea.size(); ++k)
    if (ea[k] > eb[k]) return false;
  return true;
}

void CompareRecords(std::vector<BenchRecord>& records) {
  const BenchRecord* def = nullptr;
  for (const BenchRecord& r : records)
    if (r.config.name == "default") def = &r;
  std::vector<double> t, e, a, z;
  std::vector<std::vector<double>> joint;
  for (const BenchRecord& r : records) {
    joint.push_back(JointErrors(r));
    t.push_back(TimeOf(r));
    e.push_back(r.error);
    a.push_back(1.0 - r.metrics.typeAccuracy);
    z.push_back(ErrorOf(r, ErrorMeasure::kAzimuthMedian));
  }
  const std::vector<bool> front = NonDominated(t, e), frontAcc = NonDominated(t, a), frontAz = NonDominated(t, z),
                          frontJoint = NonDominated(t, joint);
  const double t0 = def ? TimeOf(*def) : 0, w0 = def ? def->metrics.latencyMedian_ms : 0, e0 = def ? def->error : 0;
  const double a0 = def ? def->metrics.azimuthMedian_deg : 0;
  for (size_t i = 0; i < records.size(); ++i) {
    BenchRecord& r = records[i];
    r.pareto = front[i];
    r.paretoAccuracy = frontAcc[i];
    r.paretoAzimuth = frontAz[i];
    r.paretoJoint = frontJoint[i];
    r.timeRatio = t0 > 0 ? TimeOf(r) / t0 : 0;
    r.latencyRatio = w0 > 0 ? r.metrics.latencyMedian_ms / w0 : 0;
    r.errorRatio = e0 > 0 ? r.error / e0 : -1;
    r.errorDelta = r.error - e0;
    r.azimuthRatio = a0 > 0 ? r.metrics.azimuthMedian_deg / a0 : -1;
  }
}

}  // namespace etalon
