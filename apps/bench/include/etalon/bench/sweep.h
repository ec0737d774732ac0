// The configurations `etalon bench` measures and the per-configuration record (docs/benchmarks.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "etalon/bench/bench_sets.h"
#include "etalon/recognition/recognizer.h"

namespace etalon {

enum class BenchMethod {
  kRecognize,  // Recognize() with the configuration's options (default, knob variations, baselines a, d)
  kFixedBank,  // baseline (b): non-adaptive references (FixedBank)
  kRotated2D,  // baseline (c): one reference per type rotated in 2-D (RecognizeRotated2D)
};

struct BenchConfig {
  std::string name;      // unique, e.g. "default", "max_level=2"
  std::string knob;      // the knob varied from the default ("" for the default and the baselines)
  std::string baseline;  // "" or one of "flat", "fixed_bank", "rotate_2d", "no_psf"
  BenchMethod method = BenchMethod::kRecognize;
  RecognizeOptions options;
  double azimuthStep_deg = 0;  // 0: the conditions' own search.azimuth_step_deg
};

// quick: the default, the four baselines and a few knob variations; full: every knob of the sweep.
std::vector<BenchConfig> BenchConfigs(bool full);

// The knobs that cannot be swept, with the reason (reported in the outputs, never faked).
struct UnsweptKnob {
  std::string knob, reason;
};
std::vector<UnsweptKnob> UnsweptKnobs();

// A set's figures: Summarize over the outcomes of its photos.
struct SetMetrics {
  std::string set;
  Metrics metrics;
};

struct BenchRecord {
  BenchConfig config;
  Metrics metrics;               // over every photo of every set
  std::vector<SetMetrics> sets;  // per set, in the order the sets first appear in BenchSets::cases
  double error = 0;              // wrong-answer rate over all photos (see CorrectAnswer)
  // Process CPU time per photo: with one worker thread it is the work behind the latency without the
  // waiting that other programs' load adds, so it is what the Pareto fronts and time ratios use.
  double cpuMedian_ms = 0, cpuP95_ms = 0;
  double timeRatio = 0;         // CPU median / the default's
  double latencyRatio = 0;      // latency (wall) median / the default's
  double errorRatio = -1;       // error / the default's error (−1 when the default's error is 0)
  double errorDelta = 0;        // error − the default's error
  double azimuthRatio = -1;     // azimuth median / the default's (−1 when that is 0)
  double setupMs = 0;           // one-off work not counted per photo (the fixed bank's rendering)
  bool pareto = false;          // non-dominated in (latency median, error)
  bool paretoAccuracy = false;  // non-dominated in (latency median, 1 − type accuracy)
  bool paretoAzimuth = false;   // non-dominated in (latency median, azimuth median error)
  bool paretoJoint = false;     // non-dominated in (latency median, every error measure of JointErrors)
  std::vector<Outcome> outcomes;
};

// The tolerances of a right answer: an object photo is right when detected with the right type, the
// azimuth within kAzimuthTolerance_deg (modulo symmetry) and the origin within kPositionTolerance_px;
// an object-free photo when nothing is detected.
inline constexpr double kAzimuthTolerance_deg = 10.0;
inline constexpr double kPositionTolerance_px = 5.0;
bool CorrectAnswer(const Outcome& o);
double ErrorRate(const std::vector<Outcome>& outcomes);

// The metrics of each set: caseSets[i] names the set of outcomes[i]; one entry per set, in the order of
// first appearance in caseSets.
std::vector<SetMetrics> SummarizeBySet(const std::vector<std::string>& caseSets, const std::vector<Outcome>& outcomes);
// The figures of set `set` in r (nullptr when r has none).
const Metrics* FindSetMetrics(const BenchRecord& r, const std::string& set);

// Called after every recognition: (configuration index, photo index, photos per configuration).
using BenchProgress = std::function<void(size_t config, size_t photo, size_t photos)>;

// Runs every configuration over every case, interleaved: photo by photo, each photo recognised by every
// configuration in an order that rotates from photo to photo. A drift of the machine's speed (other
// programs' load, clock frequency, the allocator's state) then spreads over all configurations instead of
// falling on whichever ran during it. With `repeats` > 1 every recognition is timed that many times and the
// least CPU time is kept (the work itself, without interference; the answers are deterministic).
std::vector<BenchRecord> RunConfigs(const std::vector<BenchConfig>& configs, const BenchSets& sets, int repeats = 1,
                                    const BenchProgress& progress = {});

// The error measures the Pareto fronts are taken against: the wrong-answer rate, and the azimuth median
// error (180° for a configuration that types no photo right: it has no azimuth to show).
enum class ErrorMeasure { kWrongAnswers, kAzimuthMedian };
double ErrorOf(const BenchRecord& r, ErrorMeasure m);

// Every error measure at once, each lower-is-better: wrong-answer rate, 1 − type accuracy, azimuth median
// and p95, position median, false-alarm and miss rates (the azimuth and position ones 180° / 1e9 px when
// no photo is typed right). The joint front: a configuration is dominated when another is at most as slow
// and at most as wrong in every measure, and better in one.
std::vector<double> JointErrors(const BenchRecord& r);
// True when a is at most as wrong as b in every measure of JointErrors.
bool AtMostAsWrong(const BenchRecord& a, const BenchRecord& b);

// The time the fronts and ratios are taken against: the median CPU time per photo.
inline double TimeOf(const BenchRecord& r) { return r.cpuMedian_ms; }

// Fills the ratios against the record named "default" and the Pareto flags.
void CompareRecords(std::vector<BenchRecord>& records);

// Indices of the points not dominated in (x ↓, y ↓): no other point is at most as large in both and
// smaller in one.
std::vector<bool> NonDominated(const std::vector<double>& x, const std::vector<double>& y);
// The same with several y measures per point (ys[i] has the same length for every i).
std::vector<bool> NonDominated(const std::vector<double>& x, const std::vector<std::vector<double>>& ys);

}  // namespace etalon
