// Reading a case's truth (apps/bench/src/run_case.cpp, ParseTruth): a single-part truth is one instance, an
// object-free one none, a scene's its "instances"; a missing key is an InputError naming it.
#include <gtest/gtest.h>

#include "etalon/bench/run_case.h"
#include "etalon/core/json_interop.h"
#include "support/input_error.h"

namespace etalon {
namespace {

Truth TruthOf(const std::string& text) {
  const nlohmann::json j = ParseJsonText(text, "t.json");
  return ParseTruth(ReadJson(j, "t.json", ""));
}

TEST(BenchTruth, ASinglePartTruthIsOneInstanceSizedByItsSpan) {
  const Truth t = TruthOf(R"({"object_free": false, "type": "cube", "azimuth_deg": 30, "symmetry_deg": 90,
                              "position_px": [80.5, 60.25], "span_px": 44})");
  EXPECT_EQ(t.type, "cube");
  ASSERT_EQ(t.instances.size(), 1u);
  EXPECT_EQ(t.instances[0].type, "cube");
  EXPECT_EQ(t.instances[0].azimuth_deg, 30.0);
  EXPECT_EQ(t.instances[0].symmetry_deg, 90.0);
  EXPECT_EQ(t.instances[0].position_px, Vec2(80.5, 60.25));
  EXPECT_EQ(t.instances[0].diameter_px, 44.0);
  EXPECT_EQ(MatchRadius_px(t.instances[0]), 11.0);
  // Without span_px the size is unknown.
  const Truth old = TruthOf(R"({"object_free": false, "type": "cube", "azimuth_deg": 30, "symmetry_deg": 90,
                                "position_px": [1, 2]})");
  EXPECT_EQ(old.instances.at(0).diameter_px, 0.0);
}

TEST(BenchTruth, AnObjectFreeTruthHasNoInstance) {
  EXPECT_TRUE(TruthOf(R"({"object_free": true, "type": null})").instances.empty());
  // A distractor-only scene.
  const Truth t = TruthOf(R"({"object_free": true, "type": null, "instances": [], "distractors": [{"kind": "bolt"}]})");
  EXPECT_TRUE(t.objectFree);
  EXPECT_TRUE(t.instances.empty());
}

TEST(BenchTruth, ASceneTruthListsItsInstancesAndKeepsTheFirstAtTheTop) {
  const Truth t = TruthOf(R"({"object_free": false, "type": "cone", "azimuth_deg": 0, "symmetry_deg": 0,
      "position_px": [10, 20], "span_px": 30,
      "instances": [{"type": "cone", "azimuth_deg": 0, "symmetry_deg": 0, "position_px": [10, 20], "span_px": 30},
                    {"type": "prism", "azimuth_deg": 75, "symmetry_deg": 120, "position_px": [50, 40],
                     "span_px": 25}]})");
  EXPECT_EQ(t.type, "cone");
  ASSERT_EQ(t.instances.size(), 2u);
  EXPECT_EQ(t.instances[1].type, "prism");
  EXPECT_EQ(t.instances[1].symmetry_deg, 120.0);
  EXPECT_EQ(t.instances[1].position_px, Vec2(50, 40));
}

TEST(BenchTruth, AMissingKeyIsAnInputErrorNamingIt) {
  const InputError e = test::ErrorOf([] {
    TruthOf(R"({"object_free": false, "type": "a", "azimuth_deg": 0, "symmetry_deg": 0, "position_px": [1, 2],
                "instances": [{"type": "a", "azimuth_deg": 0, "symmetry_deg": 0}]})");
  });
  EXPECT_EQ(e.file(), "t.json");
  EXPECT_EQ(e.jsonPath(), "instances[0].position_px");
}

}  // namespace
}  // namespace etalon
