// The progress helper of synth, evaluate and bench (apps/etalon/progress.h): in a log, plain lines every N
// items or every 10 s and at the end, never "\r"; on a terminal one line rewritten in place; nothing quiet.
#include "progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace {

using etalon::app::FormatDuration;
using etalon::app::Progress;

struct FakeClock {
  double now = 100;
};

Progress::Options OptionsFor(Progress::Mode mode, std::ostream& out, FakeClock& clock, size_t every = 10) {
  Progress::Options o;
  o.mode = mode;
  o.every = every;
  o.out = &out;
  o.clock = [&clock] { return clock.now; };
  return o;
}

TEST(Progress, LogWritesAPlainLineEveryNItemsAndAtTheEnd) {
  std::ostringstream out;
  FakeClock clock;
  {
    Progress p("evaluate", 25, OptionsFor(Progress::Mode::kLog, out, clock));
    for (int i = 0; i < 25; ++i) {
      clock.now += 0.5;  // 2 items a second
      p.Step("part_000" + std::to_string(10 + i));
    }
  }
  EXPECT_EQ(out.str(),
            "evaluate: 10/25 (40%), 2.0/s, 5s elapsed, 8s left  part_00019\n"
            "evaluate: 20/25 (80%), 2.0/s, 10s elapsed, 3s left  part_00029\n"
            "evaluate: 25/25 (100%), 2.0/s, 13s elapsed  part_00034\n");
  EXPECT_EQ(out.str().find('\r'), std::string::npos);
  EXPECT_EQ(out.str().find('\x1b'), std::string::npos);
}

TEST(Progress, LogWritesALineWhenTenSecondsHavePassed) {
  std::ostringstream out;
  FakeClock clock;
  Progress p("synth", 1000, OptionsFor(Progress::Mode::kLog, out, clock, 100));
  clock.now += 4;
  p.Step();  // 4 s: nothing yet
  EXPECT_EQ(out.str(), "");
  clock.now += 8;
  p.Step();  // 12 s since the start
  EXPECT_EQ(out.str(), "synth: 2/1000 (0%), 6.0 s each, 12s elapsed, 1h39m left\n");
  clock.now += 5;
  p.Step();  // 5 s since the last line
  EXPECT_EQ(out.str(), "synth: 2/1000 (0%), 6.0 s each, 12s elapsed, 1h39m left\n");
}

TEST(Progress, TerminalRewritesOneLine) {
  std::ostringstream out;
  FakeClock clock;
  {
    Progress p("bench", 3, OptionsFor(Progress::Mode::kTerminal, out, clock));
    for (int i = 0; i < 3; ++i) {
      clock.now += 2;
      p.Step();
    }
  }
  EXPECT_EQ(out.str(),
            "\rbench: 1/3 (33%), 2.0 s each, 2s elapsed, 4s left\x1b[K"
            "\rbench: 2/3 (67%), 2.0 s each, 4s elapsed, 2s left\x1b[K"
            "\rbench: 3/3 (100%), 2.0 s each, 6s elapsed\x1b[K\n");
}

TEST(Progress, QuietWritesNothing) {
  std::ostringstream out;
  FakeClock clock;
  {
    Progress p("evaluate", 3, OptionsFor(Progress::Mode::kQuiet, out, clock));
    for (int i = 0; i < 3; ++i) p.Step("x");
  }
  EXPECT_EQ(out.str(), "");
}

TEST(Progress, Durations) {
  EXPECT_EQ(FormatDuration(0.4), "0s");
  EXPECT_EQ(FormatDuration(59.4), "59s");
  EXPECT_EQ(FormatDuration(76), "1m16s");
  EXPECT_EQ(FormatDuration(3600 + 5 * 60 + 10), "1h05m");
}

}  // namespace
