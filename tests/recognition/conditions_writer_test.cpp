// The conditions writer (recognition/src/conditions_writer.cpp): ParseConditions of what it writes gives back
// the conditions field by field, doubles bit for bit — random conditions covering every key (a seeded
// property test) and every conditions file of a generated synth set.
#include "etalon/recognition/conditions_writer.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "datasets_synth/support/small_options.h"
#include "etalon/core/json_interop.h"
#include "etalon/core/rng.h"
#include "etalon/datasets_synth/synth.h"
#include "support/scene_compare.h"

namespace etalon {
namespace {

Conditions ConditionsFromText(const std::string& text, const std::string& file) {
  const nlohmann::json j = ParseJsonText(text, file);
  return ParseConditions(ReadJson(j, file, ""));
}

// SceneDifferences plus the keys of a conditions file.
std::vector<std::string> ConditionsDifferences(const Conditions& a, const Conditions& b) {
  test::Differences d;
  d.Scene(a.scene, b.scene);
  d.Num("search.azimuthStep_deg", a.search.azimuthStep_deg, b.search.azimuthStep_deg);
  d.Num("search.azimuthFrom_deg", a.search.azimuthFrom_deg, b.search.azimuthFrom_deg);
  d.Num("search.azimuthTo_deg", a.search.azimuthTo_deg, b.search.azimuthTo_deg);
  d.Int("search.fullCircle", a.search.fullCircle, b.search.fullCircle);
  if (d.Both("search.region", a.search.region, b.search.region)) {
    d.Int("search.region.x", a.search.region->x, b.search.region->x);
    d.Int("search.region.y", a.search.region->y, b.search.region->y);
    d.Int("search.region.width", a.search.region->width, b.search.region->width);
    d.Int("search.region.height", a.search.region->height, b.search.region->height);
  }
  d.Int("search.maxInstances", a.search.maxInstances, b.search.maxInstances);
  d.Int("search.carryFixedContent", a.search.carryFixedContent, b.search.carryFixedContent);
  if (d.Both("psfSigma_px", a.psfSigma_px, b.psfSigma_px)) d.Num("psfSigma_px", *a.psfSigma_px, *b.psfSigma_px);
  d.Int("response.kind", int(a.response.kind), int(b.response.kind));
  d.Num("response.gamma", a.response.gamma, b.response.gamma);
  if (d.Both("uncertainty", a.uncertainty, b.uncertainty)) {
    d.Num("uncertainty.cameraPosition_m", a.uncertainty->cameraPosition_m, b.uncertainty->cameraPosition_m);
    d.Num("uncertainty.cameraAngle_deg", a.uncertainty->cameraAngle_deg, b.uncertainty->cameraAngle_deg);
    d.Num("uncertainty.focalRel", a.uncertainty->focalRel, b.uncertainty->focalRel);
    d.Num("uncertainty.sunAngle_deg", a.uncertainty->sunAngle_deg, b.uncertainty->sunAngle_deg);
  }
  return d.list;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "\n  " + x;
  return s;
}

TEST(ConditionsWriter, RandomConditionsRoundTripExactly) {
  constexpr std::uint64_t kSeed = 77031;
  Rng rng(kSeed);
  for (int i = 0; i < 500; ++i) {
    SCOPED_TRACE(fmt::format("seed {}, conditions {}", kSeed, i));
    Conditions c;
    c.scene.camera.width = rng.UniformInt(16, 2000);
    c.scene.camera.height = rng.UniformInt(16, 2000);
    c.scene.camera.position = Vec3(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(1, 10));
    c.scene.camera.hfov_deg = rng.Uniform(5, 120);
    if (rng.Uniform() < 0.8)
      c.scene.sun = SunFromAngles(rng.Uniform(0, 360), rng.Uniform(1, 89));
    else
      c.scene.sun = SunFromDirection(Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0.1, 1)));
    if (rng.Uniform() < 0.5) c.scene.diffuseRatio = rng.Uniform(0, 1);
    if (rng.Uniform() < 0.5) c.scene.tau0 = rng.Uniform(0, 1);
    if (rng.Uniform() < 0.5) c.search.azimuthStep_deg = rng.Uniform(0.1, 180);
    if (rng.Uniform() < 0.5) {
      c.search.azimuthFrom_deg = rng.Uniform(-360, 360);
      c.search.azimuthTo_deg = c.search.azimuthFrom_deg + (rng.Uniform() < 0.2 ? 0.0 : rng.Uniform(0, 360));
      if (rng.Uniform() < 0.1) c.search.azimuthTo_deg = c.search.azimuthFrom_deg + 360;
      c.search.fullCircle = c.search.azimuthTo_deg - c.search.azimuthFrom_deg >= 360;
    }
    if (rng.Uniform() < 0.5) {
      const int x = rng.UniformInt(0, c.scene.camera.width - 1), y = rng.UniformInt(0, c.scene.camera.height - 1);
      c.search.region =
          cv::Rect(x, y, rng.UniformInt(1, c.scene.camera.width - x), rng.UniformInt(1, c.scene.camera.height - y));
    }
    if (rng.Uniform() < 0.5) c.search.maxInstances = rng.UniformInt(1, kMaxInstances);
    c.search.carryFixedContent = c.search.maxInstances == 1 && rng.Uniform() < 0.5;
    if (rng.Uniform() < 0.5) c.psfSigma_px = rng.Uniform(0, 50);
    c.response.kind = static_cast<CameraResponse::Kind>(rng.UniformInt(0, 3));
    if (c.response.kind == CameraResponse::Kind::kGamma) c.response.gamma = rng.Uniform(0.2, 5);
    if (rng.Uniform() < 0.5) {
      Uncertainty u;
      u.cameraPosition_m = rng.Uniform(0, 0.01);
      u.cameraAngle_deg = rng.Uniform(0, 1);
      u.focalRel = rng.Uniform(0, 0.01);
      u.sunAngle_deg = rng.Uniform(0, 5);
      c.uncertainty = u;
    }
    const std::string text = ConditionsToJson(c);
    const std::vector<std::string> diff = ConditionsDifferences(c, ConditionsFromText(text, "c.json"));
    ASSERT_TRUE(diff.empty()) << "differences:" << Join(diff) << "\nwritten:\n" << text;
  }
}

TEST(ConditionsWriter, EveryConditionsFileOfASynthSetRoundTrips) {
  SynthOptions o = test::Small();  // the synth tests' set (both kinds of case, both forms of the sun)
  o.supersample = 1;
  for (const SynthCase& s : GenerateSet(o)) {
    SCOPED_TRACE(s.id);
    const Conditions c = ConditionsFromText(s.conditionsJson, s.id + ".conditions.json");
    const std::vector<std::string> diff = ConditionsDifferences(c, ConditionsFromText(ConditionsToJson(c), "w.json"));
    EXPECT_TRUE(diff.empty()) << Join(diff);
    // The case's own values are what its file says.
    const std::vector<std::string> carried = test::SceneDifferences(c.scene, s.conditions);
    EXPECT_TRUE(carried.empty()) << Join(carried);
    EXPECT_EQ(c.search.azimuthStep_deg, s.searchAzimuthStep_deg);
  }
}

// Known fixed content: a conditions file's objects are read as a scene's and written back as such.
TEST(ConditionsWriter, FixedContentObjectsRoundTrip) {
  const Conditions c = ConditionsFromText(R"({"camera": {"position": [0, -0.3, 0.4], "look_at": [0, 0, 0],
      "width": 64, "height": 48, "hfov_deg": 40}, "sun": {"azimuth_deg": 200, "elevation_deg": 45},
      "ground": {"height": 0}, "search": {"azimuth_step_deg": 5},
      "objects": [{"model": {"name": "fixture", "csg": {"box": {"min": [0.05, 0.05, 0], "max": [0.08, 0.07, 0.04]}}},
                   "position": [0.01, 0, 0], "azimuth_deg": 15}]})",
                                          "fixed.json");
  ASSERT_EQ(c.scene.objects.size(), 1u);
  EXPECT_EQ(c.scene.objects[0].model->name, "fixture");
  const std::vector<std::string> diff = ConditionsDifferences(c, ConditionsFromText(ConditionsToJson(c), "w.json"));
  EXPECT_TRUE(diff.empty()) << Join(diff);
}

TEST(ConditionsWriter, WritesOnlyWhatDiffersFromTheDefaults) {
  Conditions c;
  c.scene.camera.hfov_deg = 50;
  c.psfSigma_px = 1.25;
  c.search.azimuthFrom_deg = c.search.azimuthTo_deg = 30;
  c.search.fullCircle = false;
  c.response.kind = CameraResponse::Kind::kLinear;
  const nlohmann::json w = ParseJsonText(ConditionsToJson(c), "w.json");
  EXPECT_EQ(w["psf"], ParseJsonText(R"({"sigma_px": 1.25})", "e.json"));
  EXPECT_EQ(w["search"], ParseJsonText(R"({"azimuth_range_deg": [30.0, 30.0]})", "e.json"));
  EXPECT_EQ(w["camera_response"], "linear");
  EXPECT_FALSE(ParseJsonText(ConditionsToJson(Conditions{}), "w.json").contains("search"));
}

}  // namespace
}  // namespace etalon
