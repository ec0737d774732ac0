// The outputs of `etalon bench` (docs/cli.md): results.csv, results.json, results.md and
// pareto.png, each written to a temporary beside its path and renamed.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/bench/sweep.h"

namespace etalon {

// One set of the run: its object photos, its object-free photos and where it came from.
struct BenchSetInfo {
  std::string name, source;
  int photos = 0, objectFree = 0;
};

struct BenchRunInfo {
  std::string mode;                      // "quick" or "full"
  std::string command;                   // the command line
  std::string machine;                   // CPU, cores, load
  double conditionsAzimuthStep_deg = 5;  // the sets' own search step (configurations with azimuthStep_deg 0)
  int conveyorPhotos = 0, conveyorEmpty = 0, landmarkPhotos = 0, landmarkEmpty = 0;
  std::vector<BenchSetInfo> sets;  // every set, conveyor and landmark included, in the order of the records' sets
  int width = 0, height = 0;
  std::uint64_t seed = 1;
  double setsMs = 0, totalMs = 0;
};

// Where the default stands against a Pareto front (latency median against one error measure).
struct ParetoStatus {
  bool onFront = false;
  double timeGap = 0;             // latency / that of the fastest front point at most as wrong, − 1
  double errorGap = 0;            // error − that of the least wrong front point at most as slow
  bool withinTenPercent = false;  // on the front, or timeGap ≤ 10 % (relative tolerance 1e-9)
};
ParetoStatus DefaultParetoStatus(const std::vector<BenchRecord>& records,
                                 ErrorMeasure measure = ErrorMeasure::kWrongAnswers);
// Against the joint front (JointErrors): timeGap against the fastest front point at most as wrong in every
// measure; errorGap is not defined there (0).
ParetoStatus DefaultJointParetoStatus(const std::vector<BenchRecord>& records);

nlohmann::json KnobsJson(const BenchConfig& c, double conditionsAzimuthStep_deg);
// The sets other than conveyor and landmark (which have their own keys and columns), in the order they
// first appear in the records.
std::vector<std::string> ExtraSetNames(const std::vector<BenchRecord>& records);
// Per set: type accuracy, azimuth median, position median and false-alarm rate of every configuration.
std::string SetsMarkdown(const std::vector<BenchRecord>& records);

nlohmann::json RecordJson(const BenchRecord& r, double conditionsAzimuthStep_deg);
nlohmann::json ResultsJson(const std::vector<BenchRecord>& records, const BenchRunInfo& info);
std::string ResultsCsv(const std::vector<BenchRecord>& records, const BenchRunInfo& info);
std::string ResultsMarkdown(const std::vector<BenchRecord>& records, const BenchRunInfo& info);
// Latency (x, log) against the error, the Pareto front joined, the default ringed; CV_8UC3 (BGR).
cv::Mat ParetoPlot(const std::vector<BenchRecord>& records, const BenchRunInfo& info);

void WriteBenchOutputs(const std::string& dir, const std::vector<BenchRecord>& records, const BenchRunInfo& info);

}  // namespace etalon
