#include "etalon/bench/bench_sets.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <memory>

#include "etalon/bench/run_case.h"
#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/renderer/model_io.h"

#ifndef ETALON_BENCH_LANDMARK_MODEL
#define ETALON_BENCH_LANDMARK_MODEL "models/landmarks/bench_hangar.json"
#endif

namespace etalon {
namespace {

BenchCase ToBenchCase(const SynthCase& c, const std::string& set, int bank) {
  BenchCase b;
  b.set = set;
  b.id = c.id;
  b.bank = bank;
  c.photo.convertTo(b.photo, CV_32FC3);
  b.bitDepth = 8;
  const std::string where = set + "/" + c.id;
  // The conditions the case's file says, as values (no psf, the default camera response).
  b.conditions.scene = c.conditions;
  b.conditions.scene.file = where + ".conditions.json";
  if (c.searchAzimuthStep_deg > 0) b.conditions.search.azimuthStep_deg = c.searchAzimuthStep_deg;
  b.truth = ParseTruth(ReadJson(c.truth, where + ".truth.json", ""));
  return b;
}

std::vector<LoadedModel> LoadBank(const std::vector<std::string>& files) {
  std::vector<LoadedModel> bank;
  for (const std::string& f : files) bank.push_back({f, std::make_shared<Model>(LoadModel(f))});
  return bank;
}

// Generates `indices` of `gen` in parallel; the result is in index order whatever the scheduling.
std::vector<SynthCase> GenerateIndices(const SynthGenerator& gen, const std::vector<int>& indices) {
  std::vector<SynthCase> out(indices.size());
  tbb::parallel_for(size_t(0), indices.size(), [&](size_t i) { out[i] = gen.Generate(indices[i]); });
  return out;
}

}  // namespace

std::string DefaultLandmarkModel() { return ETALON_BENCH_LANDMARK_MODEL; }

BenchSets MakeBenchSets(const BenchSetOptions& o) {
  BenchSets sets;
  // Conveyor: the generator's own defaults (docs/datasets.md) at the bench's image size.
  SynthOptions conveyor;
  conveyor.seed = o.seed;
  conveyor.count = o.conveyorParts;
  conveyor.objectFree = o.conveyorEmpty;
  conveyor.width = o.width;
  conveyor.height = o.height;
  conveyor.threads = 0;  // the renders join the arena of the parallel loop below
  const SynthGenerator conveyorGen(conveyor);
  sets.banks.push_back(LoadBank(conveyorGen.modelFiles()));
  {
    std::vector<int> idx(static_cast<size_t>(CaseCount(conveyor)));
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
    for (const SynthCase& c : GenerateIndices(conveyorGen, idx)) sets.cases.push_back(ToBenchCase(c, "conveyor", 0));
  }

  // Landing approach: one known landmark, far and oblique. The generator draws the tilt uniformly in
  // [0, tiltMax]; cases steeper than landmarkMinTilt_deg are skipped (drawn in order, so deterministic).
  SynthOptions landmark = conveyor;
  landmark.seed = o.seed + 7919;  // streams unrelated to the conveyor set's (same seed, same draws otherwise)
  landmark.modelFiles = {o.landmarkModel.empty() ? DefaultLandmarkModel() : o.landmarkModel};
  landmark.distanceMin_m = 300;
  landmark.distanceMax_m = 700;
  landmark.tiltMax_deg = 72;
  landmark.beltOffsetMax_m = 200;
  landmark.count = 8 * o.landmarkCases + 8;  // candidates; only the first oblique ones are used
  landmark.objectFree = o.landmarkEmpty;
  const SynthGenerator landmarkGen(landmark);
  sets.banks.push_back(LoadBank(landmarkGen.modelFiles()));
  std::vector<SynthCase> chosen;
  for (int next = 0; static_cast<int>(chosen.size()) < o.landmarkCases;) {
    if (next >= landmark.count)
      throw InputError(
          "", "landmark",
          fmt::format("fewer than {} oblique landmark views among {} drawn", o.landmarkCases, landmark.count));
    // Batches of a few candidates generated in parallel; a candidate is kept when oblique enough.
    std::vector<int> batch;
    for (int k = 0; k < 4 && next < landmark.count; ++k) batch.push_back(next++);
    for (SynthCase& c : GenerateIndices(landmarkGen, batch))
      if (static_cast<int>(chosen.size()) < o.landmarkCases &&
          c.truth["camera_tilt_deg"].get<double>() >= o.landmarkMinTilt_deg)
        chosen.push_back(std::move(c));
  }
  std::vector<int> empty;
  for (int k = 0; k < o.landmarkEmpty; ++k) empty.push_back(landmark.count + k);
  for (SynthCase& c : GenerateIndices(landmarkGen, empty)) chosen.push_back(std::move(c));
  for (const SynthCase& c : chosen) sets.cases.push_back(ToBenchCase(c, "landmark", 1));
  return sets;
}

}  // namespace etalon
