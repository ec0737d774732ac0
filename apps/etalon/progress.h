// Progress of a long command on stderr (synth, evaluate, bench), one helper for all:
// - on a terminal, one line updated in place: "evaluate: 12/250 (5%), 3.1/s, 4s elapsed, 1m16s left  part_00012";
// - in a log (stderr not a terminal), the same text as a plain line every `every` items or every `seconds`
//   seconds (checked as items finish), and at the last item; never "\r";
// - nothing with -q.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>

namespace etalon::app {

// "42s", "1m16s", "2h05m".
std::string FormatDuration(double seconds);

class Progress {
 public:
  enum class Mode { kQuiet, kTerminal, kLog };
  // kQuiet when quiet, else kTerminal when stderr is a terminal, else kLog.
  static Mode ModeFor(bool quiet);

  struct Options {
    Mode mode = Mode::kLog;
    size_t every = 10;              // log: a line every this many items …
    double seconds = 10;            // … or when this much time has passed since the last line
    std::ostream* out = nullptr;    // nullptr: std::cerr
    std::function<double()> clock;  // seconds since some origin; empty: the steady clock
  };

  Progress(std::string label, size_t total, Options options);
  ~Progress();  // Finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // One item done; `detail` (e.g. the case id) ends the line. Thread-safe.
  void Step(const std::string& detail = "");
  // Ends the terminal line (a newline after the last update); idempotent.
  void Finish();

  Mode mode() const { return options_.mode; }
  size_t done() const { return done_; }

 private:
  double Now() const;
  std::string Line(double now, const std::string& detail) const;

  std::string label_;
  size_t total_;
  Options options_;
  std::ostream& out_;
  std::mutex mutex_;
  double start_ = 0, lastLine_ = 0;
  size_t done_ = 0, lastLineDone_ = 0;
  bool open_ = false;  // a terminal line is on screen without its newline
};

}  // namespace etalon::app
