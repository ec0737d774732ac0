#include "progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace etalon::app {

std::string FormatDuration(double seconds) {
  const long t = std::lround(std::max(0.0, seconds));
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  return t >= 60 ? fmt::format("{}m{:02d}s", t / 60, t % 60) : fmt::format("{}s", t);
}

Progress::Mode Progress::ModeFor(bool quiet) {
  if (quiet) return Mode::kQuiet;
  return ::isatty(2) ? Mode::kTerminal : Mode::kLog;
}

Progress::Progress(std::string label, size_t total, Options options)
    : label_(std::move(label)),
      total_(total),
      options_(std::move(options)),
      out_(options_.out ? *options_.out : std::cerr) {
  options_.every = std::max<size_t>(1, options_.every);
  start_ = lastLine_ = Now();
}

Progress::~Progress() { Finish(); }

double Progress::Now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Progress::Line(double now, const std::string& detail) const {
  const double elapsed = now - start_;
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0;
  std::string text = fmt::format("{}: {}/{}", label_, done_, total_);
  if (total_ > 0) text += fmt::format(" ({:.0f}%)", 100.0 * static_cast<double>(done_) / static_cast<double>(total_));
  if (rate >= 1)
    text += fmt::format(", {:.1f}/s", rate);
  else if (rate > 0)
    text += fmt::format(", {:.1f} s each", 1 / rate);
  text += fmt::format(", {} elapsed", FormatDuration(elapsed));
  if (done_ < total_ && rate > 0)
    text += fmt::format(", {} left", FormatDuration(static_cast<double>(total_ - done_) / rate));
  if (!detail.empty()) text += "  " + detail;
  return text;
}

void Progress::Step(const std::string& detail) {
  if (options_.mode == Mode::kQuiet) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  const double now = Now();
  if (options_.mode == Mode::kTerminal) {
    out_ << '\r' << Line(now, detail) << "\x1b[K" << std::flush;  // ESC[K: clear the rest of the old line
    open_ = true;
    return;
  }
  if (done_ - lastLineDone_ >= options_.every || now - lastLine_ >= options_.seconds || done_ == total_) {
    out_ << Line(now, detail) << '\n' << std::flush;
    lastLineDone_ = done_;
    lastLine_ = now;
  }
}

void Progress::Finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return;
  out_ << '\n' << std::flush;
  open_ = false;
}

}  // namespace etalon::app
