// The sets of `etalon bench` (docs/benchmarks.md "Sets"): per-set figures in the order the sets first
// appear, in every output; a set read from disk (--photo-set), and its bad input.
#include "etalon/bench/bench_sets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "etalon/bench/report.h"
#include "etalon/bench/sweep.h"
#include "etalon/core/error.h"
#include "etalon/datasets_synth/synth.h"
#include "support/input_error.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;

Outcome Photo(bool typeCorrect, double latency_ms) {
  Outcome o;
  o.typeCorrect = typeCorrect;
  o.detected = typeCorrect;
  o.latency_ms = latency_ms;
  return o;
}

std::vector<std::string> Names(const std::vector<SetMetrics>& sets) {
  std::vector<std::string> names;
  for (const SetMetrics& s : sets) names.push_back(s.set);
  return names;
}

size_t Count(const std::string& s, char c) { return static_cast<size_t>(std::count(s.begin(), s.end(), c)); }

TEST(BenchSets, RecordCarriesOneMetricsEntryPerSetInFirstAppearanceOrder) {
  const std::vector<std::string> caseSets = {"landmark", "conveyor", "landmark", "random", "conveyor"};
  const std::vector<Outcome> outcomes = {Photo(true, 10), Photo(false, 20), Photo(false, 30), Photo(true, 40),
                                         Photo(true, 50)};
  BenchRecord r;
  r.config.name = "default";
  r.metrics = Summarize(outcomes);
  r.sets = SummarizeBySet(caseSets, outcomes);
  ASSERT_EQ(Names(r.sets), (std::vector<std::string>{"landmark", "conveyor", "random"}));
  const Metrics landmark = Summarize({outcomes[0], outcomes[2]}), conveyor = Summarize({outcomes[1], outcomes[4]});
  EXPECT_EQ(r.sets[0].metrics.photos, 2);
  EXPECT_DOUBLE_EQ(r.sets[0].metrics.typeAccuracy, landmark.typeAccuracy);
  EXPECT_DOUBLE_EQ(r.sets[0].metrics.latencyMedian_ms, landmark.latencyMedian_ms);
  EXPECT_DOUBLE_EQ(r.sets[1].metrics.latencyMedian_ms, conveyor.latencyMedian_ms);
  EXPECT_EQ(r.sets[2].metrics.photos, 1);
  ASSERT_NE(FindSetMetrics(r, "random"), nullptr);
  EXPECT_EQ(FindSetMetrics(r, "cycles"), nullptr);

  // results.json keeps "conveyor" and "landmark" and adds "sets" with every set; results.csv adds columns
  // for the other sets only; results.md a per-set table.
  std::vector<BenchRecord> rs = {r};
  CompareRecords(rs);
  const nlohmann::json j = RecordJson(rs[0], 5);
  EXPECT_DOUBLE_EQ(j["landmark"]["latency_median_ms"].get<double>(), landmark.latencyMedian_ms);
  EXPECT_DOUBLE_EQ(j["conveyor"]["type_accuracy"].get<double>(), conveyor.typeAccuracy);
  ASSERT_EQ(j["sets"].size(), 3u);
  EXPECT_EQ(j["sets"]["conveyor"], j["conveyor"]);
  EXPECT_EQ(j["sets"]["landmark"], j["landmark"]);
  for (const char* set : {"conveyor", "landmark", "random"}) {
    for (const char* key :
         {"type_accuracy", "azimuth_median_deg", "position_median_px", "false_alarm_rate", "latency_median_ms"})
      EXPECT_TRUE(j["sets"][set][key].is_number()) << set << " " << key;
  }
  BenchRunInfo info;
  info.mode = "quick";
  info.sets = {{"landmark", "generated", 1, 1}, {"conveyor", "generated", 1, 1}, {"random", "bank 9001", 1, 0}};
  const nlohmann::json all = ResultsJson(rs, info);
  EXPECT_EQ(all["sets"]["random_photos"], 1);
  EXPECT_EQ(all["sets"]["sources"]["random"], "bank 9001");
  const std::string csv = ResultsCsv(rs, info);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",random_type_accuracy,random_azimuth_median_deg,random_position_median_px,"
                        "random_false_alarm_rate"),
            std::string::npos);
  EXPECT_EQ(header.find("conveyor_"), std::string::npos);
  EXPECT_EQ(Count(csv, '\n'), 2u);  // the header and one row
  EXPECT_EQ(Count(header, ','), Count(csv.substr(header.size() + 1), ','));
  const std::string md = ResultsMarkdown(rs, info);
  const size_t table = md.find("## Per set");
  ASSERT_NE(table, std::string::npos);
  EXPECT_LT(md.find("landmark type acc."), md.find("conveyor type acc."));
  EXPECT_NE(md.find("| **default** | 0.50 |", table), std::string::npos);  // landmark: 1 of 2 typed right
}

// A tiny set written by the synth library, as `etalon synth` writes it.
class BenchPhotoSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_ = std::make_unique<test::TempDir>("bench-photo-set");
    SynthOptions o;
    o.width = 96;
    o.height = 72;
    o.count = 2;
    o.objectFree = 1;
    o.supersample = 1;
    WriteSet(o, set_->File("tiny"));
  }
  static void TearDownTestSuite() { set_.reset(); }
  static std::string Dir() { return set_->File("tiny"); }
  static std::unique_ptr<test::TempDir> set_;
};
std::unique_ptr<test::TempDir> BenchPhotoSet::set_;

TEST_F(BenchPhotoSet, ReadsATinySynthSetAndReportsItUnderSets) {
  const BenchSets tiny = LoadPhotoSet("tiny", Dir());
  ASSERT_EQ(tiny.cases.size(), 3u);
  ASSERT_EQ(tiny.banks.size(), 1u);
  EXPECT_FALSE(tiny.banks[0].empty());
  for (const BenchCase& c : tiny.cases) {
    EXPECT_EQ(c.set, "tiny");
    EXPECT_EQ(c.bank, 0);
    EXPECT_EQ(c.bitDepth, 8);
    EXPECT_EQ(c.photo.type(), CV_32FC3);
    EXPECT_EQ(c.photo.cols, 96);
  }
  EXPECT_TRUE(tiny.cases[2].truth.objectFree);
  EXPECT_EQ(LoadPhotoSet("tiny", Dir(), 2).cases.size(), 2u);

  // Two sets, "first" (one case) before "tiny": each keeps its own bank, the record its order.
  BenchSets sets = LoadPhotoSet("first", Dir(), 1);
  AppendBenchSets(sets, tiny);
  ASSERT_EQ(sets.banks.size(), 2u);
  EXPECT_EQ(sets.cases.back().bank, 1);
  EXPECT_EQ(SetNames(sets), (std::vector<std::string>{"first", "tiny"}));
  std::vector<BenchRecord> rs = RunConfigs({BenchConfigs(false).front()}, sets);
  ASSERT_EQ(rs.size(), 1u);
  ASSERT_EQ(Names(rs[0].sets), (std::vector<std::string>{"first", "tiny"}));
  EXPECT_EQ(rs[0].sets[0].metrics.photos, 1);
  EXPECT_EQ(rs[0].sets[1].metrics.photos, 3);
  EXPECT_EQ(rs[0].sets[1].metrics.objectFreePhotos, 1);
  CompareRecords(rs);
  const nlohmann::json j = RecordJson(rs[0], 5);
  ASSERT_TRUE(j["sets"].contains("tiny"));
  EXPECT_TRUE(j["sets"]["tiny"]["type_accuracy"].is_number());
  EXPECT_NE(ResultsCsv(rs, BenchRunInfo{}).find(",tiny_type_accuracy,"), std::string::npos);
}

TEST_F(BenchPhotoSet, BadInputIsAnInputErrorNamingTheFlagOrFile) {
  for (const char* bad : {"foo", "=dir", "a b=dir", "name=", "random=dir"}) {
    const InputError e = test::ErrorOf([&] { ParsePhotoSetFlags({bad}); });
    EXPECT_EQ(e.jsonPath(), "--photo-set") << bad;
  }
  EXPECT_NE(test::ErrorOf([] { ParsePhotoSetFlags({"foo"}); }).problem().find("NAME=DIR"), std::string::npos);
  EXPECT_EQ(test::ErrorOf([] { ParsePhotoSetFlags({"a=x", "a=y"}); }).jsonPath(), "--photo-set");
  const std::vector<PhotoSetFlag> ok = ParsePhotoSetFlags({"cycles=/data/cyc", "pov-1=a=b"});
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[1].name, "pov-1");
  EXPECT_EQ(ok[1].dir, "a=b");

  const test::TempDir tmp("bench-bad-set");
  EXPECT_EQ(test::ErrorOf([&] { LoadPhotoSet("x", tmp.File("missing")); }).file(), tmp.File("missing"));
  EXPECT_EQ(test::ErrorOf([&] { LoadPhotoSet("x", tmp.path().string()); }).file(), tmp.File("index.json"));
  // A set whose first photo is not an image.
  fs::copy(Dir(), tmp.File("broken"), fs::copy_options::recursive);
  tmp.Write("broken/part_00000.png", "not a png");
  EXPECT_EQ(test::ErrorOf([&] { LoadPhotoSet("x", tmp.File("broken")); }).file(), tmp.File("broken/part_00000.png"));
}

}  // namespace
}  // namespace etalon
