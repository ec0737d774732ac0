// The two applications of §6.2 (apps/demo): a tiny stream of each, checked for well-formed outputs and right
// answers (the `etalon demo` command on bad input: demo_cli_test.cpp).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "etalon/datasets_synth/photo_chain.h"
#include "etalon/demo/conveyor.h"
#include "etalon/demo/landing.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;

namespace {

using etalon::test::TempDir;

std::vector<nlohmann::json> ReadJsonLines(const fs::path& file) {
  std::ifstream f(file);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream f(file);
  return nlohmann::json::parse(f);
}

}  // namespace

// The fix inverts the projection: a camera at C that sees the landmark at pixel px is recovered from px,
// the attitude (a camera elsewhere with the same orientation) and C's altitude, for random poses.
TEST(LandingFix, RecoversTheCameraFromTheLandmarksPixelAndTheAltitude) {
  constexpr std::uint64_t kSeed = 20261213;
  etalon::Rng rng(kSeed);
  for (int i = 0; i < 1000; ++i) {
    SCOPED_TRACE(::testing::Message() << "seed " << kSeed << ", case " << i);
    const etalon::Vec3 truth(rng.Uniform(-300, 300), rng.Uniform(-8000, -1000), rng.Uniform(50, 500));
    const etalon::Vec3 landmark(rng.Uniform(-800, 800), rng.Uniform(-1500, 0), rng.Uniform(-5, 5));
    const etalon::Vec3 offset(rng.Uniform(-200, 200), rng.Uniform(-200, 200), 0.0);  // the prior's error
    const etalon::Vec3 aim = landmark + etalon::Vec3(rng.Uniform(-30, 30), rng.Uniform(-30, 30), rng.Uniform(0, 60));
    etalon::CameraSpec spec;
    spec.width = 800;
    spec.height = 600;
    spec.hfov_deg = rng.Uniform(3, 40);
    spec.position = truth;
    spec.lookAt = aim;
    const etalon::Camera trueCam(spec);
    spec.position = truth + offset;  // same attitude, elsewhere
    spec.lookAt = aim + offset;
    const etalon::Camera attitude(spec);
    const auto px = trueCam.Project(landmark);
    ASSERT_TRUE(px.has_value());
    const auto fix = etalon::demo::FixFromBearing(attitude, *px, landmark, truth.z);
    ASSERT_TRUE(fix.has_value());
    // Tolerance: 1e-9 of the range (double rounding of the projection and its inverse).
    const double tol = 1e-9 * glm::length(landmark - truth);
    EXPECT_NEAR(fix->x, truth.x, tol);
    EXPECT_NEAR(fix->y, truth.y, tol);
    EXPECT_NEAR(fix->z, truth.z, tol);
  }
  // A ray that does not go down gives no fix.
  etalon::CameraSpec up;
  up.position = etalon::Vec3(0, 0, 100);
  up.lookAt = etalon::Vec3(0, 1000, 200);
  EXPECT_FALSE(etalon::demo::FixFromBearing(etalon::Camera(up), etalon::Vec2(320, 240), etalon::Vec3(0, 500, 0), 100)
                   .has_value());
}

TEST(ConveyorDemo, TwoPartsGiveCorrectGraspCommandsAndPictures) {
  const TempDir tmp("demo");
  const fs::path& out = tmp.path();
  etalon::demo::ConveyorOptions o;
  o.outDir = out.string();
  o.parts = 2;
  o.seed = 5;
  std::ostringstream log;
  const etalon::demo::ConveyorSummary s = etalon::demo::RunConveyor(o, log);
  SCOPED_TRACE("seed 5\n" + log.str());
  ASSERT_EQ(s.results.size(), 2u);
  EXPECT_EQ(s.correct, 2);

  const std::vector<nlohmann::json> grasps = ReadJsonLines(out / "grasps.jsonl");
  ASSERT_EQ(grasps.size(), 2u);
  for (size_t i = 0; i < grasps.size(); ++i) {
    const nlohmann::json& g = grasps[i];
    const etalon::demo::ConveyorPart& p = s.results[i];
    EXPECT_EQ(g.at("type").get<std::string>(), p.trueType);
    ASSERT_EQ(g.at("position_belt_m").size(), 2u);
    EXPECT_NEAR(g["position_belt_m"][0].get<double>(), p.trueX_m, 0.002);
    EXPECT_NEAR(g["position_belt_m"][1].get<double>(), p.trueY_m, 0.002);
    EXPECT_LE(g.at("azimuth_error_deg").get<double>(), 3.0);
    EXPECT_GE(g.at("azimuth_deg").get<double>(), 0.0);
    const double sym = g.at("symmetry_deg").get<double>();
    if (sym > 0) {
      EXPECT_LT(g["azimuth_deg"].get<double>(), sym);  // folded into one symmetry period
    }
    EXPECT_GT(g.at("score").get<double>(), 0.55);
  }
  const nlohmann::json sum = ReadJson(out / "summary.json");
  EXPECT_EQ(sum.at("parts").get<int>(), 2);
  EXPECT_EQ(sum.at("correct").get<int>(), 2);
  EXPECT_DOUBLE_EQ(sum.at("accuracy").get<double>(), 1.0);
  EXPECT_GT(sum.at("parts_per_second").get<double>(), 0.0);
  EXPECT_GT(sum.at("latency_median_ms").get<double>(), 0.0);
  for (const char* f :
       {"part_000.png", "part_001.png", "contact_sheet.png", "photos/part_000.png", "photos/part_000.conditions.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  EXPECT_NE(log.str().find("summary: 2/2"), std::string::npos);
}

TEST(LandingDemo, TwoFramesGiveFixesWithinTheAcceptance) {
  const TempDir tmp("demo");
  const fs::path& out = tmp.path();
  etalon::demo::LandingOptions o;
  o.outDir = out.string();
  o.frames = 2;
  o.width_px = 400;
  std::ostringstream log;
  const etalon::demo::LandingSummary s = etalon::demo::RunLanding(o, log);
  SCOPED_TRACE("seed 1\n" + log.str());
  ASSERT_EQ(s.results.size(), 2u);
  const std::vector<nlohmann::json> fixes = ReadJsonLines(out / "fixes.jsonl");
  ASSERT_EQ(fixes.size(), 2u);
  for (size_t i = 0; i < fixes.size(); ++i) {
    const nlohmann::json& f = fixes[i];
    EXPECT_TRUE(f.at("found").get<bool>());
    const double along = f.at("fix").at("along_track_m").get<double>(),
                 cross = f["fix"].at("cross_track_m").get<double>();
    const double tAlong = f.at("truth").at("along_track_m").get<double>(),
                 tCross = f["truth"].at("cross_track_m").get<double>();
    const double range = f.at("slant_range_m").get<double>();
    // The fix is far better than the prior, and within 0.5 % of the range at this small image size.
    EXPECT_LT(std::hypot(along - tAlong, cross - tCross), 0.005 * range);
    EXPECT_LT(f.at("fix_error_m").get<double>(), f.at("prior_error_m").get<double>());
    EXPECT_NEAR(f.at("fix_error_pct_of_range").get<double>(), 100 * f["fix_error_m"].get<double>() / range, 1e-9);
  }
  EXPECT_GT(fixes[0]["distance_to_threshold_m"].get<double>(), fixes[1]["distance_to_threshold_m"].get<double>());
  const nlohmann::json sum = ReadJson(out / "summary.json");
  EXPECT_EQ(sum.at("frames").get<int>(), 2);
  EXPECT_GE(sum.at("median_fix_error_m").get<double>(), 0.0);
  EXPECT_LT(sum.at("median_fix_error_pct_of_range").get<double>(), 0.5);
  for (const char* f : {"frame_00.png", "frame_01.png", "fix_error.png", "photos/frame_00.png"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
}
