// The test sets of `etalon bench` (docs/benchmarks.md "Sets"). Seeded sets generated in memory by the
// synthetic-photo generator (etalon synth): conveyor parts seen from above at 0.4–0.8 m, a landing-approach
// landmark (models/landmarks/bench_hangar.json) seen obliquely from 300–700 m, and a bank of random parts
// (random_parts.h) on the conveyor, each with object-free photos for the false-alarm rate; and sets read
// from disk (`--photo-set NAME=DIR`: a directory written by etalon synth, e.g. path-traced photos).
#pragma once

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/recognition/evaluation.h"

namespace etalon {

// The seed of the random set's bank: fixed, whatever --seed says, so the set's parts stay the same across
// runs (the photos follow --seed). Distinct from the bank seeds the tests and docs use (101, 102, 201–204).
inline constexpr std::uint64_t kRandomBankSeed = 9001;

struct BenchSetOptions {
  std::uint64_t seed = 1;
  int conveyorParts = 6, conveyorEmpty = 2;
  int landmarkCases = 2, landmarkEmpty = 1;
  int width = 320, height = 240;
  double landmarkMinTilt_deg = 40;  // oblique approach: landmark cases with a steeper view are skipped
  std::string landmarkModel;        // empty: DefaultLandmarkModel()
  // The random set: randomBankParts parts of bank seed kRandomBankSeed written into randomBankDir, seen like
  // the conveyor set (as many part and object-free photos). An empty randomBankDir: no random set.
  std::string randomBankDir;
  int randomBankParts = 8;
};

struct BenchCase {
  std::string set;  // "conveyor", "landmark", "random" or a --photo-set name
  std::string id;   // the generator's case id
  int bank = 0;     // index into BenchSets::banks
  cv::Mat photo;    // CV_32FC3, R, G, B in 0–255: what ReadImage returns for the 8-bit PNG
  int bitDepth = 8;
  Conditions conditions;
  Truth truth;
};

struct BenchSets {
  std::vector<BenchCase> cases;                 // set by set: conveyor, landmark, random, then sets from disk
  std::vector<std::vector<LoadedModel>> banks;  // [0] conveyor parts, [1] the landmark, [2] the random parts, ...
};

// models/landmarks/bench_hangar.json of the source tree (set at build time).
std::string DefaultLandmarkModel();

// Deterministic in the options (the generator seeds every case from (seed, kind, index)).
BenchSets MakeBenchSets(const BenchSetOptions& options);

// The names of the sets, in the order they first appear in sets.cases.
std::vector<std::string> SetNames(const BenchSets& sets);

// A `--photo-set NAME=DIR` flag.
struct PhotoSetFlag {
  std::string name, dir;
};
// Parses every value of --photo-set. Throws InputError("", "--photo-set", problem) for a value without '=',
// an empty directory, a name that is empty, not made of letters, digits, '_' and '-', one of the generated
// sets' names (conveyor, landmark, random) or given twice.
std::vector<PhotoSetFlag> ParsePhotoSetFlags(const std::vector<std::string>& values);

// Reads an image file as CV_32F with its bit depth (ReadImage, image_io.h, or the command line's ReadPhoto).
using PhotoReader = std::function<cv::Mat(const std::string& file, int* bitDepth)>;

// The set on disk at `dir` (ReadSetIndex, set_index.h) as set `name` with its own bank (the index's
// models): its first `limit` cases (all when limit ≤ 0), photos read by `read` (ReadImage when empty),
// conditions by LoadConditions. Throws InputError naming the directory or the file that cannot be read.
BenchSets LoadPhotoSet(const std::string& name, const std::string& dir, int limit = 0, const PhotoReader& read = {});

// Appends `more`'s cases and banks to `sets` (its cases then refer to the appended banks).
void AppendBenchSets(BenchSets& sets, BenchSets more);

}  // namespace etalon
