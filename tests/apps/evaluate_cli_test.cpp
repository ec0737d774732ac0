// `etalon evaluate --compare-flat` on a tiny generated set (a smoke test of the pyramid-vs-flat benchmark,
// docs/recognition.md): both searches run on every photo, their answers are compared and the speed-up is
// printed. No timed assertion: the ratio is reported, never required.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_run.h"

namespace {

using etalon::test::RunEtalon;
using etalon::test::RunResult;

class EvaluateCli : public etalon::test::TempDirTest {};

TEST_F(EvaluateCli, PyramidAndFlatSearchesAgreeOnATinySet) {
  const std::string parts = std::string(ETALON_SOURCE_DIR) + "/models/parts/";
  const RunResult s = RunEtalon(
      {"synth", "--out", "set", "--count", "2", "--object-free", "1", "--seed", "5", "--width", "160", "--height",
       "120", "--supersample", "2", "--models", parts + "cube.json", parts + "bracket.json", "-q"},
      dir_);
  ASSERT_EQ(s.code, 0) << s.err;
  const RunResult r = RunEtalon({"evaluate", "--set", "set", "--compare-flat", "-q"}, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("flat"));
  EXPECT_EQ(j["flat"]["compared"].get<int>(), 3);
  // Both searches are right on every photo of the tiny set (the azimuth to a few degrees: a 160×120 photo
  // shows a part ~20 px wide). "Same answer" also asks the two azimuths to agree within 2°, which the two
  // searches' own errors can exceed: on photo 1 the flat search is 4.1° off, the pyramid 0.2°.
  EXPECT_GE(j["flat"]["same_answer"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(j["type_accuracy"].get<double>(), 1.0);
  EXPECT_LE(j["azimuth_p95_deg"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["false_alarm_rate"].get<double>(), 0.0);
  EXPECT_GT(j["flat"]["speedup_median"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("timing_median_ms"));
  std::printf("tiny set: pyramid vs flat agreement %d/3, flat/pyramid median time ratio %.2f\n",
              j["flat"]["same_answer"].get<int>(), j["flat"]["speedup_median"].get<double>());
}

// Without --object-free, synth adds a quarter of --count as object-free cases (rounded): --count 6 writes
// 6 + 2 (before, always 50 — 56 photos for a "6-photo" set).
TEST_F(EvaluateCli, SynthObjectFreeDefaultsToAQuarterOfTheCount) {
  const std::string parts = std::string(ETALON_SOURCE_DIR) + "/models/parts/";
  const RunResult s = RunEtalon({"synth", "--out", "set", "--count", "6", "--seed", "5", "--width", "64", "--height",
                                 "48", "--supersample", "1", "--models", parts + "cube.json", "-q"},
                                dir_);
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json index = nlohmann::json::parse(std::ifstream(dir_ / "set" / "index.json"));
  int parts_ = 0, empty = 0;
  for (const auto& c : index["cases"]) (c["object_free"].get<bool>() ? empty : parts_) += 1;
  EXPECT_EQ(parts_, 6);
  EXPECT_EQ(empty, 2);
}

// `evaluate` takes the knobs `recognize` has (one option group): --coarsest-level, --dump-correlation (one
// subdirectory of maps per case) and --threads. Off a terminal (stderr is a pipe here) the progress of synth
// and evaluate is plain lines, never "\r".
TEST_F(EvaluateCli, AcceptsTheRecognizeKnobsAndLogsPlainProgress) {
  const std::string parts = std::string(ETALON_SOURCE_DIR) + "/models/parts/";
  const RunResult s =
      RunEtalon({"synth", "--out", "set", "--count", "1", "--object-free", "0", "--seed", "5", "--width", "160",
                 "--height", "120", "--supersample", "2", "--models", parts + "cube.json", parts + "bracket.json"},
                dir_);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(s.err.rfind("synth: 1/1 (100%), ", 0), 0u) << s.err;
  const RunResult r = RunEtalon(
      {"evaluate", "--set", "set", "--coarsest-level", "1", "--dump-correlation", "maps", "--threads", "1"}, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("evaluate: 1/1 (100%), ", 0), 0u) << r.err;
  const std::string ending = "elapsed  part_00000\n";
  ASSERT_GE(r.err.size(), ending.size());
  EXPECT_EQ(r.err.substr(r.err.size() - ending.size()), ending) << r.err;
  for (const std::string* err : {&s.err, &r.err}) {
    EXPECT_EQ(err->find('\r'), std::string::npos) << *err;
    EXPECT_EQ(std::count(err->begin(), err->end(), '\n'), 1) << *err;
  }
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["type_accuracy"].get<double>(), 1.0);
  int maps = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir_ / "maps"))
    if (e.path().extension() == ".exr") {
      ++maps;
      EXPECT_EQ(e.path().parent_path().filename().string().rfind("part_", 0), 0u) << e.path();
    }
  EXPECT_GT(maps, 0);
}

// A scene set end to end: synth --scenes with JPEG photos and stated uncertainty, then evaluate reads every
// photo (PNG or JPEG) and every conditions file, and scores the instances: one outcomes line per case with
// its reports and what they matched, and the set's instance metrics.
TEST_F(EvaluateCli, ScoresTheInstancesOfAScenesSet) {
  const std::string parts = std::string(ETALON_SOURCE_DIR) + "/models/parts/";
  const RunResult s = RunEtalon({"synth",
                                 "--scenes",
                                 "--out",
                                 "set",
                                 "--count",
                                 "2",
                                 "--object-free",
                                 "1",
                                 "--seed",
                                 "5",
                                 "--width",
                                 "160",
                                 "--height",
                                 "120",
                                 "--supersample",
                                 "1",
                                 "--parts",
                                 "2,2",
                                 "--jpeg-fraction",
                                 "0.5",
                                 "--uncertainty",
                                 "0.003,0.2,0.003,2",
                                 "--models",
                                 parts + "cube.json",
                                 parts + "bracket.json",
                                 "-q"},
                                dir_);
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json index = nlohmann::json::parse(std::ifstream(dir_ / "set" / "index.json"));
  int jpegs = 0;
  for (const auto& c : index["cases"]) {
    const std::string photo = c["photo"].get<std::string>();
    EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "set" / photo)) << photo;
    jpegs += photo.size() > 4 && photo.substr(photo.size() - 4) == ".jpg";
  }
  const RunResult r = RunEtalon({"evaluate", "--set", "set", "-q", "--outcomes", "o.jsonl"}, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("instances")) << r.out;
  const nlohmann::json& m = j["instances"];
  EXPECT_EQ(m["photos"].get<int>(), 3);
  EXPECT_EQ(m["truths"].get<int>(), 4);  // two parts in each of the two scenes
  EXPECT_EQ(m["empty_photos"].get<int>(), 1);
  EXPECT_LE(m["matched"].get<int>(), m["reported"].get<int>());
  EXPECT_GE(m["f1"].get<double>(), 0.0);
  EXPECT_LE(m["f1"].get<double>(), 1.0);
  std::ifstream lines(dir_ / "o.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json o = nlohmann::json::parse(line);
    ASSERT_TRUE(o.contains("instances")) << line;
    EXPECT_EQ(o["instances"]["truths"].get<int>(), o["object_free"].get<bool>() ? 0 : 2) << line;
    EXPECT_EQ(o["instances"]["reports"].size() >= static_cast<size_t>(o["instances"]["matched"].get<int>()), true);
    ++n;
  }
  EXPECT_EQ(n, 3);
  std::printf("scene set: %d of 3 photos JPEG; %d of 4 instances found, %d reported\n", jpegs, m["matched"].get<int>(),
              m["reported"].get<int>());
}

}  // namespace
