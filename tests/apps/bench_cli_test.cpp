// `etalon bench` as a subprocess: the smallest quick run (with a tiny --photo-set) writes all four outputs,
// well-formed; bad input gives one line and exit code 2 (docs/cli.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "etalon/core/image_io.h"
#include "etalon/datasets_synth/synth.h"
#include "support/cli_run.h"

namespace fs = std::filesystem;

namespace {

using etalon::test::ExpectOneLineBadInput;
using etalon::test::ReadFile;
using etalon::test::RunEtalon;
using etalon::test::RunResult;

using BenchCli = etalon::test::TempDirTest;

// A tiny set on disk as `etalon synth` writes it: 2 part photos and 1 object-free, 96 × 72 px.
void WriteTinySet(const fs::path& dir) {
  etalon::SynthOptions o;
  o.width = 96;
  o.height = 72;
  o.count = 2;
  o.objectFree = 1;
  o.supersample = 1;
  etalon::WriteSet(o, dir.string());
}

TEST_F(BenchCli, SmallestQuickRunWritesAllOutputs) {
  WriteTinySet(dir_ / "tiny");
  const RunResult r = RunEtalon(
      {"bench", "--quick", "--cases", "1", "--out", "out", "-q", "--photo-set", "tiny=tiny", "--limit-photo-set", "2"},
      dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path out = dir_ / "out";
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "results.json"));
  const nlohmann::json& cs = j.at("configurations");
  ASSERT_GE(cs.size(), 5u);
  bool sawDefault = false;
  for (const nlohmann::json& c : cs) {
    for (const char* key :
         {"latency_median_ms", "latency_p95_ms", "type_accuracy", "azimuth_median_deg", "position_median_px",
          "false_alarm_rate", "miss_rate", "error", "time_ratio", "cpu_median_ms"})
      EXPECT_TRUE(c.at(key).is_number()) << c.at("name") << " " << key;
    EXPECT_TRUE(c.at("pareto").is_boolean());
    EXPECT_TRUE(c.at("knobs").is_object());
    EXPECT_GT(c.at("latency_median_ms").get<double>(), 0.0);
    // 1 part + 1 object-free each of conveyor, landmark and random, and the first 2 photos of the tiny set.
    EXPECT_EQ(c.at("photos").get<int>(), 8);
    const nlohmann::json& sets = c.at("sets");
    EXPECT_EQ(sets.size(), 4u);
    for (const char* set : {"conveyor", "landmark", "random", "tiny"})
      EXPECT_TRUE(sets.at(set).at("type_accuracy").is_number()) << set;
    EXPECT_EQ(sets.at("conveyor"), c.at("conveyor"));
    sawDefault = sawDefault || c.at("name") == "default";
  }
  EXPECT_TRUE(sawDefault);
  EXPECT_TRUE(j.at("unswept_knobs").is_array());
  const std::string csv = ReadFile(out / "results.csv");
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), cs.size() + 1);
  EXPECT_EQ(csv.rfind("name,baseline,knob,", 0), 0u);
  EXPECT_NE(csv.find(",random_type_accuracy,"), std::string::npos);
  EXPECT_NE(csv.find(",tiny_false_alarm_rate\n"), std::string::npos);
  EXPECT_EQ(j.at("sets").at("tiny_photos"), 2);
  EXPECT_EQ(std::distance(fs::directory_iterator(out / "random_bank"), fs::directory_iterator()), 8);
  const std::string md = ReadFile(out / "results.md");
  EXPECT_NE(md.find("| **default** |"), std::string::npos);
  EXPECT_NE(md.find("## Baselines against the default"), std::string::npos);
  EXPECT_NE(md.find("## Per set"), std::string::npos);
  int bits = 0;
  const cv::Mat png = etalon::ReadImage((out / "pareto.png").string(), &bits);
  EXPECT_EQ(bits, 8);
  EXPECT_EQ(png.channels(), 3);
  EXPECT_FALSE(png.empty());
  EXPECT_GT(png.cols, 400);
  for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST_F(BenchCli, UnknownOptionIsOneLine) {
  const RunResult r = RunEtalon({"bench", "--quick", "--bogus", "--out", "out"}, dir_);
  ExpectOneLineBadInput(r, "--bogus");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(BenchCli, UnwritableOutIsOneLine) {
  std::ofstream(dir_ / "file") << "not a directory";
  const RunResult r = RunEtalon({"bench", "--quick", "--out", "file/sub"}, dir_);
  ExpectOneLineBadInput(r, "file/sub");
}

TEST_F(BenchCli, PhotoSetWithoutEqualsIsOneLine) {
  const RunResult r = RunEtalon({"bench", "--quick", "--photo-set", "foo", "--out", "out"}, dir_);
  ExpectOneLineBadInput(r, "--photo-set");
  EXPECT_NE(r.err.find("NAME=DIR"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(BenchCli, PhotoSetWithoutIndexIsOneLine) {
  fs::create_directories(dir_ / "empty");
  const RunResult r = RunEtalon({"bench", "--full", "--photo-set", "cyc=empty", "--out", "out"}, dir_);
  ExpectOneLineBadInput(r, "empty/index.json");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(BenchCli, QuickAndFullExcludeEachOther) {
  const RunResult r = RunEtalon({"bench", "--quick", "--full", "--out", "out"}, dir_);
  ExpectOneLineBadInput(r, "--full");
}

}  // namespace
