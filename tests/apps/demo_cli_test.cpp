// The `etalon demo` command on bad input (docs/cli.md): one line on stderr, exit code 2, no output.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_run.h"

namespace fs = std::filesystem;

namespace {

using etalon::test::ExpectOneLineBadInput;
using etalon::test::RunEtalon;
using etalon::test::RunResult;

using DemoCli = etalon::test::TempDirTest;

TEST_F(DemoCli, ConveyorRejectsBadPartCount) {
  for (const char* bad : {"0", "-3", "many"}) {
    SCOPED_TRACE(bad);
    ExpectOneLineBadInput(RunEtalon({"demo", "conveyor", "--out", "o", "--parts", bad}, dir_), "--parts");
  }
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(DemoCli, ConveyorRejectsAnUnwritableOutputDirectory) {
  Write("afile", "x");
  ExpectOneLineBadInput(RunEtalon({"demo", "conveyor", "--parts", "1", "--out", "afile/sub"}, dir_), "--out");
}

TEST_F(DemoCli, LandingRejectsBadNumbersAndUnknownOptions) {
  ExpectOneLineBadInput(RunEtalon({"demo", "landing", "--out", "o", "--frames", "0"}, dir_), "--frames");
  ExpectOneLineBadInput(RunEtalon({"demo", "landing", "--out", "o", "--width", "-5"}, dir_), "--width");
  ExpectOneLineBadInput(RunEtalon({"demo", "landing", "--out", "o", "--to-m", "9000"}, dir_), "--to-m");
  ExpectOneLineBadInput(RunEtalon({"demo", "landing", "--out", "o", "--altitude", "3"}, dir_), "--altitude");
  Write("afile", "x");
  ExpectOneLineBadInput(RunEtalon({"demo", "landing", "--frames", "1", "--out", "afile/sub"}, dir_), "--out");
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(DemoCli, UnknownDemoIsAnError) {
  const RunResult r = RunEtalon({"demo", "harbour"}, dir_);
  ExpectOneLineBadInput(r, "harbour");
}

}  // namespace
