// `etalon bench [--quick | --full] --out DIR [--photo-set NAME=DIR]...`: run time against error over seeded
// synthetic sets and sets read from disk, with the baselines of docs/benchmarks.md in the same run (docs/cli.md).
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <thread>

#include "commands.h"
#include "etalon/bench/report.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "photo_input.h"
#include "progress.h"
#include "search_options.h"

namespace etalon::app {
namespace {

struct BenchArgs {
  bool quick = false, full = false, quiet = false;
  std::string out;
  int cases = 0;
  int threads = 1;
  int repeats = 0;  // 0: 2 in full mode, 1 in quick mode
  std::uint64_t seed = 1;
  std::vector<std::string> photoSets;  // --photo-set NAME=DIR
  int limitPhotoSet = 0;               // 0: every case of each photo set
};

std::string FirstLineWith(const std::string& file, const std::string& key) {
  std::ifstream f(file);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "";
}

std::string MachineDescription() {
  std::string cpu = FirstLineWith("/proc/cpuinfo", "model name");
  std::string load;
  std::ifstream("/proc/loadavg") >> load;
  return fmt::format("{} ({} hardware threads), load average {} at the start", cpu.empty() ? "unknown CPU" : cpu,
                     std::thread::hardware_concurrency(), load.empty() ? "?" : load);
}

BenchSetOptions SetOptionsOf(const BenchArgs& a) {
  BenchSetOptions so;
  so.seed = a.seed;
  so.randomBankDir = (std::filesystem::path(a.out) / "random_bank").string();
  if (a.full) {
    so.conveyorParts = 32, so.conveyorEmpty = 10, so.landmarkCases = 10, so.landmarkEmpty = 4;
  } else {
    so.conveyorParts = 3, so.conveyorEmpty = 1, so.landmarkCases = 1, so.landmarkEmpty = 1;
  }
  if (a.cases > 0) {
    so.conveyorParts = a.cases;
    so.conveyorEmpty = std::max(1, a.cases / 3);
    so.landmarkCases = std::max(1, a.cases / 2);
    so.landmarkEmpty = std::max(1, a.cases / 4);
  }
  return so;
}

// The --photo-set sets, read before anything is generated or written (bad input fails at once).
BenchSets ReadPhotoSets(const BenchArgs& a) {
  BenchSets sets;
  for (const PhotoSetFlag& f : ParsePhotoSetFlags(a.photoSets)) {
    BenchSets one = LoadPhotoSet(f.name, f.dir, a.limitPhotoSet, ReadPhoto);
    // Said after the read: on bad input the error is the only line.
    if (!a.quiet) std::cerr << fmt::format("bench: photo set {}: {} photos from {}\n", f.name, one.cases.size(), f.dir);
    AppendBenchSets(sets, std::move(one));
  }
  return sets;
}

// Where each set came from (results.json "sets"."sources", results.md).
std::string SetSource(const BenchArgs& a, const BenchSetOptions& so, const std::string& set) {
  if (set == "conveyor") return fmt::format("generated, seed {}", so.seed);
  if (set == "landmark") return fmt::format("generated, seed {} + 7919", so.seed);
  if (set == "random")
    return fmt::format("generated, seed {} + 104729; bank of {} random parts, bank seed {}, in {}", so.seed,
                       so.randomBankParts, kRandomBankSeed, so.randomBankDir);
  for (const PhotoSetFlag& f : ParsePhotoSetFlags(a.photoSets))
    if (f.name == set)
      return fmt::format("read from {}{}", f.dir,
                         a.limitPhotoSet > 0 ? fmt::format(" (first {} cases)", a.limitPhotoSet) : "");
  return "";
}

std::string CommandLine(const BenchArgs& a, const std::string& mode) {
  std::string photoSets;
  for (const std::string& p : a.photoSets) photoSets += " --photo-set " + p;
  return fmt::format("etalon bench --{} --out {}{}{}{}{}{}{}", mode, a.out,
                     a.cases > 0 ? fmt::format(" --cases {}", a.cases) : "",
                     a.seed != 1 ? fmt::format(" --seed {}", a.seed) : "",
                     a.threads != 1 ? fmt::format(" --threads {}", a.threads) : "",
                     a.repeats > 0 ? fmt::format(" --repeats {}", a.repeats) : "", photoSets,
                     a.limitPhotoSet > 0 ? fmt::format(" --limit-photo-set {}", a.limitPhotoSet) : "");
}

BenchRunInfo RunInfoOf(const BenchArgs& a, const BenchSetOptions& so, const BenchSets& sets, int repeats) {
  BenchRunInfo info;
  info.mode = a.full ? "full" : "quick";
  info.command = CommandLine(a, info.mode);
  info.machine = MachineDescription() + fmt::format(
                                            ", {} worker thread(s), least CPU time of {} run(s) per recognition, "
                                            "configurations interleaved photo by photo",
                                            a.threads > 0 ? std::to_string(a.threads) : "all", repeats);
  info.conditionsAzimuthStep_deg = sets.cases.empty() ? 5.0 : sets.cases[0].conditions.search.azimuthStep_deg;
  for (const std::string& name : SetNames(sets)) info.sets.push_back({name, SetSource(a, so, name)});
  for (const BenchCase& c : sets.cases) {
    for (BenchSetInfo& s : info.sets)
      if (s.name == c.set) ++(c.truth.objectFree ? s.objectFree : s.photos);
    if (c.set == "conveyor") ++(c.truth.objectFree ? info.conveyorEmpty : info.conveyorPhotos);
    if (c.set == "landmark") ++(c.truth.objectFree ? info.landmarkEmpty : info.landmarkPhotos);
  }
  info.width = so.width;
  info.height = so.height;
  info.seed = so.seed;
  return info;
}

int RunBench(const BenchArgs& a) {
  using Clock = std::chrono::steady_clock;
  const auto tStart = Clock::now();
  BenchSets photoSets = ReadPhotoSets(a);  // bad input fails before anything is written
  PrepareOutputDirectory(a.out);           // fail before the long run, not after it
  // One worker thread by default: the process CPU time per photo is then the work behind the latency, without
  // the waiting and the idle spinning of a thread pool shared with other programs' load.
  const ThreadLimit threadLimit(a.threads);
  const BenchSetOptions so = SetOptionsOf(a);
  if (!a.quiet) std::cerr << "bench: generating the sets…\n";
  BenchSets sets = MakeBenchSets(so);
  AppendBenchSets(sets, std::move(photoSets));
  const double setsMs = std::chrono::duration<double, std::milli>(Clock::now() - tStart).count();

  const std::vector<BenchConfig> configs = BenchConfigs(a.full);
  // Warm-up, untimed: the first recognition of a process pays for first-touch allocations and lazy
  // initialisation, which would otherwise be charged to whichever configuration runs first (the default).
  if (!sets.cases.empty()) {
    const BenchCase& c = sets.cases.front();
    (void)Recognize(c.photo, c.bitDepth, c.conditions, sets.banks[static_cast<size_t>(c.bank)], RecognizeOptions{});
  }
  // One item a recognition (repeats not counted); in a log a line a photo, once every configuration has it.
  Progress::Options po;
  po.mode = Progress::ModeFor(a.quiet);
  po.every = configs.size();
  Progress progress("bench", configs.size() * sets.cases.size(), po);
  const int repeats = a.repeats > 0 ? a.repeats : (a.full ? 2 : 1);
  std::vector<BenchRecord> records = RunConfigs(configs, sets, repeats, [&](size_t c, size_t p, size_t n) {
    progress.Step(fmt::format("config {}/{} {}, photo {}/{}", c + 1, configs.size(), configs[c].name, p + 1, n));
  });
  progress.Finish();
  if (!a.quiet && progress.mode() == Progress::Mode::kLog)
    for (size_t i = 0; i < records.size(); ++i) {
      const BenchRecord& r = records[i];
      std::cerr << fmt::format(
          "bench: [{}/{}] {}: median {:.0f} ms CPU, {:.0f} ms wall, type accuracy {:.2f}, error "
          "{:.2f}\n",
          i + 1, configs.size(), r.config.name, r.cpuMedian_ms, r.metrics.latencyMedian_ms, r.metrics.typeAccuracy,
          r.error);
    }
  CompareRecords(records);
  BenchRunInfo info = RunInfoOf(a, so, sets, repeats);
  info.setsMs = setsMs;
  info.totalMs = std::chrono::duration<double, std::milli>(Clock::now() - tStart).count();
  WriteBenchOutputs(a.out, records, info);
  const ParetoStatus ps = DefaultParetoStatus(records), pj = DefaultJointParetoStatus(records);
  std::cout << fmt::format(
      "bench: {} configurations × {} photos in {}; default {} the wrong-answer Pareto front (time "
      "gap {:+.0f} %), {} the joint front of every error measure (time gap {:+.0f} %); results in {}\n",
      records.size(), sets.cases.size(), FormatDuration(info.totalMs / 1000), ps.onFront ? "on" : "not on",
      100 * ps.timeGap, pj.onFront ? "on" : "not on", 100 * pj.timeGap, a.out);
  return 0;
}

}  // namespace

void AddBenchCommand(CLI::App& root, Action& action) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* c = root.add_subcommand(
      "bench", "Run time against error: sweep the recogniser's knobs and the baselines over seeded synthetic sets");
  CLI::Option* quick =
      c->add_flag("--quick", args->quick, "A small set and a few configurations (the default; < 2 min)");
  c->add_flag("--full", args->full, "The full sweep")->excludes(quick);
  c->add_option("--out", args->out, "Output directory (results.csv, results.json, results.md, pareto.png)")->required();
  c->add_option("--cases", args->cases, "Part photos of the conveyor set (the other subsets scale with it)")
      ->check(CLI::Range(1, 10000));
  c->add_option("--seed", args->seed, "Seed of the generated sets");
  AddThreadsOption(c, args->threads,
                   "Worker threads (0: all cores). Default 1: the CPU time per photo is then the work itself");
  c->add_option("--repeats", args->repeats,
                "Times each recognition is repeated; the least CPU time is kept (default: 2 in full mode, 1 in quick)")
      ->check(CLI::Range(1, 100));
  c->add_option("--photo-set", args->photoSets,
                "NAME=DIR: also measure over the set DIR written by etalon synth (e.g. with --cycles), reported "
                "as set NAME; repeatable")
      ->allow_extra_args(false);
  c->add_option("--limit-photo-set", args->limitPhotoSet, "Use only the first N cases of each --photo-set")
      ->check(CLI::Range(1, 1000000));
  c->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  c->callback([args, &action] { action = [args] { return RunBench(*args); }; });
}

}  // namespace etalon::app
