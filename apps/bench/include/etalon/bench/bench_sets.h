// The seeded test sets of `etalon bench` (docs/benchmarks.md), generated in memory by the synthetic-photo
// generator (etalon synth): conveyor parts seen from above at 0.4–0.8 m, and a landing-approach landmark
// (models/landmarks/bench_hangar.json) seen obliquely from 300–700 m, each with object-free photos for
// the false-alarm rate.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/recognition/evaluation.h"

namespace etalon {

struct BenchSetOptions {
  std::uint64_t seed = 1;
  int conveyorParts = 6, conveyorEmpty = 2;
  int landmarkCases = 2, landmarkEmpty = 1;
  int width = 320, height = 240;
  double landmarkMinTilt_deg = 40;  // oblique approach: landmark cases with a steeper view are skipped
  std::string landmarkModel;        // empty: DefaultLandmarkModel()
};

struct BenchCase {
  std::string set;  // "conveyor" or "landmark"
  std::string id;   // the generator's case id
  int bank = 0;     // index into BenchSets::banks
  cv::Mat photo;    // CV_32FC3, R, G, B in 0–255: what ReadImage returns for the 8-bit PNG
  int bitDepth = 8;
  Conditions conditions;
  Truth truth;
};

struct BenchSets {
  std::vector<BenchCase> cases;                 // conveyor first, then landmark
  std::vector<std::vector<LoadedModel>> banks;  // [0] conveyor parts, [1] the landmark
};

// models/landmarks/bench_hangar.json of the source tree (set at build time).
std::string DefaultLandmarkModel();

// Deterministic in the options (the generator seeds every case from (seed, kind, index)).
BenchSets MakeBenchSets(const BenchSetOptions& options);

}  // namespace etalon
