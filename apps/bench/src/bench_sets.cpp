#include "etalon/bench/bench_sets.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>

#include "etalon/bench/run_case.h"
#include "etalon/bench/set_index.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/random_parts.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/recognition/conditions.h"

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

// Generates `indices` of `gen` in parallel; the result is in index order whatever the scheduling.
std::vector<SynthCase> GenerateIndices(const SynthGenerator& gen, const std::vector<int>& indices) {
  std::vector<SynthCase> out(indices.size());
  tbb::parallel_for(size_t(0), indices.size(), [&](size_t i) { out[i] = gen.Generate(indices[i]); });
  return out;
}

// The conveyor set: the generator's own defaults (docs/datasets.md) at the bench's image size.
SynthOptions ConveyorOptions(const BenchSetOptions& o) {
  SynthOptions conveyor;
  conveyor.seed = o.seed;
  conveyor.count = o.conveyorParts;
  conveyor.objectFree = o.conveyorEmpty;
  conveyor.width = o.width;
  conveyor.height = o.height;
  conveyor.threads = 0;  // the renders join the arena of the parallel loop below
  return conveyor;
}

// Every case of `options` as set `name`, with the generator's bank as a new bank.
void AddWholeSet(BenchSets& sets, const SynthOptions& options, const std::string& name) {
  const SynthGenerator gen(options);
  const int bank = static_cast<int>(sets.banks.size());
  sets.banks.push_back(LoadModelFiles(gen.modelFiles()));
  std::vector<int> idx(static_cast<size_t>(CaseCount(options)));
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  for (const SynthCase& c : GenerateIndices(gen, idx)) sets.cases.push_back(ToBenchCase(c, name, bank));
}

// Landing approach: one known landmark, far and oblique. The generator draws the tilt uniformly in
// [0, tiltMax]; cases steeper than landmarkMinTilt_deg are skipped (drawn in order, so deterministic).
void AddLandmarkSet(BenchSets& sets, const BenchSetOptions& o, const SynthOptions& conveyor) {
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
  const int bank = static_cast<int>(sets.banks.size());
  sets.banks.push_back(LoadModelFiles(landmarkGen.modelFiles()));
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
  for (const SynthCase& c : chosen) sets.cases.push_back(ToBenchCase(c, "landmark", bank));
}

}  // namespace

std::string DefaultLandmarkModel() { return ETALON_BENCH_LANDMARK_MODEL; }

BenchSets MakeBenchSets(const BenchSetOptions& o) {
  BenchSets sets;
  const SynthOptions conveyor = ConveyorOptions(o);
  AddWholeSet(sets, conveyor, "conveyor");
  AddLandmarkSet(sets, o, conveyor);
  if (!o.randomBankDir.empty()) {
    // Random parts: the conveyor set's views of a bank the recogniser was not tuned on.
    SynthOptions random = conveyor;
    random.randomBank = RandomBankOptions{kRandomBankSeed, o.randomBankParts, false};
    random.modelFiles = WriteRandomBank(*random.randomBank, o.randomBankDir);
    random.seed = o.seed + 104729;  // streams unrelated to the other sets'
    AddWholeSet(sets, random, "random");
  }
  return sets;
}

std::vector<std::string> SetNames(const BenchSets& sets) {
  std::vector<std::string> names;
  for (const BenchCase& c : sets.cases)
    if (std::find(names.begin(), names.end(), c.set) == names.end()) names.push_back(c.set);
  return names;
}

void AppendBenchSets(BenchSets& sets, BenchSets more) {
  const int offset = static_cast<int>(sets.banks.size());
  for (auto& bank : more.banks) sets.banks.push_back(std::move(bank));
  for (BenchCase& c : more.cases) {
    c.bank += offset;
    sets.cases.push_back(std::move(c));
  }
}

std::vector<PhotoSetFlag> ParsePhotoSetFlags(const std::vector<std::string>& values) {
  std::vector<PhotoSetFlag> flags;
  auto nameChar = [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
  };
  for (const std::string& v : values) {
    const size_t eq = v.find('=');
    if (eq == std::string::npos) throw InputError("", "--photo-set", fmt::format("expected NAME=DIR, got '{}'", v));
    PhotoSetFlag f{v.substr(0, eq), v.substr(eq + 1)};
    if (f.name.empty() || !std::all_of(f.name.begin(), f.name.end(), nameChar))
      throw InputError("", "--photo-set",
                       fmt::format("the set name in '{}' must be letters, digits, '_' or '-' (NAME=DIR)", v));
    if (f.dir.empty()) throw InputError("", "--photo-set", fmt::format("no directory after '=' in '{}'", v));
    for (const char* generated : {"conveyor", "landmark", "random"})
      if (f.name == generated)
        throw InputError("", "--photo-set", fmt::format("'{}' is the name of a generated set", f.name));
    for (const PhotoSetFlag& g : flags)
      if (g.name == f.name)
        throw InputError("", "--photo-set", fmt::format("the set name '{}' is given twice", f.name));
    flags.push_back(std::move(f));
  }
  return flags;
}

BenchSets LoadPhotoSet(const std::string& name, const std::string& dir, int limit, const PhotoReader& read) {
  const SetIndex index = ReadSetIndex(dir);
  if (index.cases.empty()) throw InputError(index.file, "cases", "the set has no cases");
  if (index.models.empty()) throw InputError(index.file, "models", "the set lists no models");
  BenchSets sets;
  sets.banks.push_back(LoadModelFiles(index.models));
  const size_t n = limit > 0 ? std::min(static_cast<size_t>(limit), index.cases.size()) : index.cases.size();
  for (size_t i = 0; i < n; ++i) {
    const SetIndexCase& ic = index.cases[i];
    BenchCase c;
    c.set = name;
    c.id = ic.id;
    c.bank = 0;
    c.conditions = LoadConditions(ic.conditions);
    // A photo of another size than its camera is refused from its header, before it is decoded.
    CheckPhotoSize(ic.photo, c.conditions.scene.camera.width, c.conditions.scene.camera.height, ic.conditions);
    c.photo = read ? read(ic.photo, &c.bitDepth) : ReadImage(ic.photo, &c.bitDepth);
    c.truth = ReadTruthFile(ic.truth);
    sets.cases.push_back(std::move(c));
  }
  return sets;
}

}  // namespace etalon
