// `etalon synth` on bad values of its scene, uncertainty, JPEG and distortion flags (docs/cli.md): one line
// on stderr naming the flag, exit code 2, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/cli_run.h"

namespace fs = std::filesystem;

namespace {

using etalon::test::ExpectOneLineBadInput;
using etalon::test::RunEtalon;

using SynthCli = etalon::test::TempDirTest;

void ExpectBad(const fs::path& dir, std::vector<std::string> flags, const std::string& mention) {
  SCOPED_TRACE(testing::PrintToString(flags));
  std::vector<std::string> args = {"synth", "--out", "o", "--count", "1", "--object-free", "0"};
  args.insert(args.end(), flags.begin(), flags.end());
  ExpectOneLineBadInput(RunEtalon(args, dir), mention);
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST_F(SynthCli, BadPartsRangeIsOneLine) {
  ExpectBad(dir_, {"--scenes", "--parts", "3,2"}, "--parts");    // reversed
  ExpectBad(dir_, {"--scenes", "--parts", "0,2"}, "--parts");    // a scene holds a part
  ExpectBad(dir_, {"--scenes", "--parts", "2,40"}, "--parts");   // more than max_instances
  ExpectBad(dir_, {"--scenes", "--parts", "2,x"}, "--parts");    // not an integer
  ExpectBad(dir_, {"--scenes", "--parts", "1.5,3"}, "--parts");  // not an integer
  ExpectBad(dir_, {"--parts", "2,3"}, "--parts");                // needs --scenes
}

TEST_F(SynthCli, BadDistractorsRangeIsOneLine) {
  ExpectBad(dir_, {"--scenes", "--distractors", "-1,2"}, "--distractors");
  ExpectBad(dir_, {"--scenes", "--distractors", "3,1"}, "--distractors");
  ExpectBad(dir_, {"--scenes", "--distractors", "0,99"}, "--distractors");
  ExpectBad(dir_, {"--distractors", "1,2"}, "--distractors");
}

TEST_F(SynthCli, BadUncertaintyIsOneLine) {
  ExpectBad(dir_, {"--uncertainty", "-1,0.2,0.003,2"}, "--uncertainty");
  ExpectBad(dir_, {"--uncertainty", "0.003,0.2,0.003"}, "--uncertainty");  // three numbers
  ExpectBad(dir_, {"--uncertainty", "0.003,0.2,0.003,2,1"}, "--uncertainty");
  ExpectBad(dir_, {"--uncertainty", "0.003,wide,0.003,2"}, "--uncertainty");
  ExpectBad(dir_, {"--uncertainty", "0.003,0.2,0.9,2"}, "--uncertainty");  // focal sigma beyond 0.1
}

TEST_F(SynthCli, BadFractionsAreOneLine) {
  ExpectBad(dir_, {"--jpeg-fraction", "2"}, "--jpeg-fraction");
  ExpectBad(dir_, {"--jpeg-fraction", "half"}, "--jpeg-fraction");
  ExpectBad(dir_, {"--distortion-fraction", "-0.1"}, "--distortion-fraction");
  ExpectBad(dir_, {"--distortion-fraction", "nan"}, "--distortion-fraction");
}

}  // namespace
