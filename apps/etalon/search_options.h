// The search knobs shared by `etalon recognize` and `etalon evaluate` (one option group, "Search", the same
// flags with the same meaning on both), and --threads of every command that works in parallel.
#pragma once

#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "etalon/recognition/recognizer.h"

namespace etalon::app {

// What the flags say; a negative (or zero, where noted) value leaves the recogniser's default.
struct SearchKnobs {
  double threshold = -1;
  int coarsestLevel = -1;
  bool flat = false, noPsf = false, noReuse = false;
  int finalSamples = 0;    // 0: default
  double scaleChange = 0;  // 0: default
  double localiseStep = -1, sweepStep = -1;
  bool noShapeAdaptive = false, noPhotometricFit = false, noFitClimb = false;
  double typePrune = -1, minFeature = -1, minLocaliseFeature = -1, localiseTurn = -1, sweepTurn = -1;
  int supportMargin = -2;       // < −1: default
  std::string dumpCorrelation;  // "" : no dump
};

// Adds the knobs to `command` under the help heading "Search".
void AddSearchOptions(CLI::App* command, SearchKnobs& knobs);

// The recogniser's options the knobs give (dumpDir left empty: see PrepareDumpDirectory).
RecognizeOptions RecognizeOptionsOf(const SearchKnobs& knobs);

// Creates `dir` (and its parents) for --dump-correlation; an InputError naming it when it cannot be.
void PrepareDumpDirectory(const std::string& dir);

// --threads N (0: all cores), checked to 0 … 1024.
CLI::Option* AddThreadsOption(CLI::App* command, int& threads, const std::string& description);

// Bounds the worker threads of TBB and of OpenCV's own pool for the life of the object (0: no bound). The one
// place every command's --threads takes effect.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  std::unique_ptr<tbb::global_control> control_;
};

}  // namespace etalon::app
