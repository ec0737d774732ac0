// The pieces of `etalon bench` that decide what the report says: the Pareto front, the default's place
// against it, the wrong-answer rate, the 2-D rotation of baseline (c), and the output formats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "etalon/bench/baselines.h"
#include "etalon/bench/report.h"
#include "etalon/core/json_interop.h"
#include "etalon/pyramid/reference.h"
#include "etalon/recognition/correlation.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

BenchRecord Record(const std::string& name, double latency_ms, double error, const std::string& baseline = "") {
  BenchRecord r;
  r.config.name = name;
  r.config.baseline = baseline;
  r.metrics.photos = 10;
  r.metrics.latencyMedian_ms = latency_ms;
  r.cpuMedian_ms = latency_ms;
  r.metrics.latencyP95_ms = 1.5 * latency_ms;
  r.metrics.typeAccuracy = 1.0 - error;
  r.metrics.azimuthMedian_deg = 2.0;
  r.error = error;
  return r;
}

TEST(BenchPareto, DominatedPointsAreOffTheFront) {
  //            fast,bad   mid,mid   slow,good  dominated  tie in error, slower
  const std::vector<double> t = {10, 20, 40, 30, 25};
  const std::vector<double> e = {0.5, 0.2, 0.0, 0.3, 0.2};
  const std::vector<bool> f = NonDominated(t, e);
  EXPECT_EQ(f, (std::vector<bool>{true, true, true, false, false}));
}

TEST(BenchPareto, RandomFrontsHoldNoDominatedPair) {
  const std::uint64_t seed = 20261213;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> t(12), e(12);
    for (size_t i = 0; i < t.size(); ++i) t[i] = u(rng), e[i] = std::round(u(rng) * 5) / 5;
    const std::vector<bool> f = NonDominated(t, e);
    for (size_t i = 0; i < t.size(); ++i) {
      bool dominated = false;
      for (size_t j = 0; j < t.size(); ++j)
        dominated = dominated || (t[j] <= t[i] && e[j] <= e[i] && (t[j] < t[i] || e[j] < e[i]));
      EXPECT_EQ(f[i], !dominated) << "seed " << seed << " trial " << trial << " point " << i;
    }
  }
}

TEST(BenchPareto, DefaultStatusMeasuresTheTimeGap) {
  std::vector<BenchRecord> rs = {Record("default", 110, 0.1), Record("fast", 100, 0.1), Record("slow", 300, 0.0),
                                 Record("baseline_flat", 400, 0.1, "flat")};
  CompareRecords(rs);
  EXPECT_FALSE(rs[0].pareto);
  EXPECT_TRUE(rs[1].pareto);
  EXPECT_TRUE(rs[2].pareto);
  EXPECT_FALSE(rs[3].pareto);
  EXPECT_NEAR(rs[3].timeRatio, 400.0 / 110.0, 1e-12);
  EXPECT_NEAR(rs[3].errorRatio, 1.0, 1e-12);
  EXPECT_NEAR(rs[2].errorDelta, -0.1, 1e-12);
  const ParetoStatus s = DefaultParetoStatus(rs);
  EXPECT_FALSE(s.onFront);
  EXPECT_NEAR(s.timeGap, 0.10, 1e-12);
  EXPECT_TRUE(s.withinTenPercent);
  rs[0].cpuMedian_ms = 120;
  CompareRecords(rs);
  EXPECT_FALSE(DefaultParetoStatus(rs).withinTenPercent);
}

TEST(BenchPareto, JointFrontWeighsEveryErrorMeasure) {
  // "fast" has as few wrong answers as the default but a worse azimuth: it does not dominate the default on
  // the joint front (it does on the wrong-answer front). "same" is the default's twin, 5 % faster.
  std::vector<BenchRecord> rs = {Record("default", 100, 0.0), Record("fast", 80, 0.0), Record("same", 95, 0.0),
                                 Record("slow", 200, 0.0)};
  rs[1].metrics.azimuthMedian_deg = 2.5;
  rs[3].metrics.azimuthMedian_deg = 1.0;
  CompareRecords(rs);
  EXPECT_EQ((std::vector<bool>{rs[0].pareto, rs[1].pareto, rs[2].pareto, rs[3].pareto}),
            (std::vector<bool>{false, true, false, false}));
  EXPECT_EQ((std::vector<bool>{rs[0].paretoJoint, rs[1].paretoJoint, rs[2].paretoJoint, rs[3].paretoJoint}),
            (std::vector<bool>{false, true, true, true}));
  EXPECT_FALSE(DefaultParetoStatus(rs).withinTenPercent);  // 25 % slower than "fast"
  const ParetoStatus j = DefaultJointParetoStatus(rs);
  EXPECT_FALSE(j.onFront);
  EXPECT_NEAR(j.timeGap, 100.0 / 95.0 - 1.0, 1e-12);
  EXPECT_TRUE(j.withinTenPercent);
}

TEST(BenchPareto, RandomJointFrontsHoldNoDominatedPair) {
  const std::uint64_t seed = 20261214;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> t(10);
    std::vector<std::vector<double>> ys(10, std::vector<double>(3));
    for (size_t i = 0; i < t.size(); ++i) {
      t[i] = std::round(u(rng) * 8);
      for (double& y : ys[i]) y = std::round(u(rng) * 3);
    }
    const std::vector<bool> f = NonDominated(t, ys);
    for (size_t i = 0; i < t.size(); ++i) {
      bool dominated = false;
      for (size_t j = 0; j < t.size(); ++j) {
        if (j == i) continue;
        bool le = t[j] <= t[i], lt = t[j] < t[i];
        for (size_t k = 0; k < 3; ++k) le = le && ys[j][k] <= ys[i][k], lt = lt || ys[j][k] < ys[i][k];
        dominated = dominated || (le && lt);
      }
      EXPECT_EQ(f[i], !dominated) << "seed " << seed << " trial " << trial << " point " << i;
    }
  }
}

TEST(BenchError, CountsEveryKindOfWrongAnswer) {
  Outcome right;
  right.typeCorrect = true;
  right.azimuthError_deg = 3;
  right.positionError_px = 1;
  Outcome wrongAzimuth = right, wrongPlace = right, wrongType = right, falseAlarm, quiet;
  wrongAzimuth.azimuthError_deg = 12;
  wrongPlace.positionError_px = 6;
  wrongType.typeCorrect = false;
  falseAlarm.truth.objectFree = quiet.truth.objectFree = true;
  falseAlarm.falseAlarm = true;
  EXPECT_TRUE(CorrectAnswer(right));
  EXPECT_TRUE(CorrectAnswer(quiet));
  EXPECT_DOUBLE_EQ(ErrorRate({right, wrongAzimuth, wrongPlace, wrongType, falseAlarm, quiet}), 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(ErrorRate({}), 0.0);
}

// A bright dot at (+10, 0) from the centre, rotated by +90° in the pixel frame (x towards y), lands at
// (0, +10): the rotation sense RecognizeRotated2D relies on.
TEST(BenchRotate2D, RotatesFromXTowardsYAboutTheCentre) {
  cv::Mat img(41, 61, CV_32F, cv::Scalar(0.2f));
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
  img.at<float>(15, 40) = 1.0f;  // centre (30, 15) + (10, 0)
  mask(cv::Rect(25, 10, 20, 10)).setTo(255);
  Vec2 centre(30, 15);
  const cv::Mat out = RotateAbout(img, mask, 0.5 * 3.14159265358979323846, centre, 2);
  cv::Point at;
  double maxVal = 0;
  cv::minMaxLoc(out, nullptr, &maxVal, nullptr, &at);
  EXPECT_NEAR(at.x - centre.x, 0.0, 0.51);
  EXPECT_NEAR(at.y - centre.y, 10.0, 0.51);
  EXPECT_GT(maxVal, 0.9);
  // Cropped to the rotated mask (10 wide, 20 high) plus the margin.
  EXPECT_NEAR(out.cols, 10 + 4, 1);
  EXPECT_NEAR(out.rows, 20 + 4, 1);
}

TEST(BenchSweep, AzimuthsCoverOnePeriod) {
  EXPECT_EQ(SweepAzimuths(90, 5).size(), 18u);
  EXPECT_EQ(SweepAzimuths(360, 10).size(), 36u);
  EXPECT_EQ(SweepAzimuths(0, 5), std::vector<double>{0.0});
  EXPECT_EQ(CoarseLevelFor(128, 320), 3);
  EXPECT_EQ(CoarseLevelFor(40, 320), 1);
  EXPECT_EQ(CoarseLevelFor(400, 64), 1);  // 64 >> 2 = 16 < 24 px
}

TEST(BenchSweep, ConfigurationsAreUniqueAndHoldTheBaselines) {
  for (bool full : {false, true}) {
    const std::vector<BenchConfig> cs = BenchConfigs(full);
    std::set<std::string> names, baselines;
    for (const BenchConfig& c : cs) {
      EXPECT_TRUE(names.insert(c.name).second) << c.name;
      if (!c.baseline.empty()) baselines.insert(c.baseline);
    }
    EXPECT_EQ(cs.front().name, "default");
    EXPECT_EQ(baselines, (std::set<std::string>{"flat", "fixed_bank", "rotate_2d", "no_psf"}));
  }
  EXPECT_GT(BenchConfigs(true).size(), BenchConfigs(false).size());
  EXPECT_FALSE(UnsweptKnobs().empty());
}

TEST(BenchReport, FormatsHoldEveryConfigurationAndTheContractFields) {
  std::vector<BenchRecord> rs = {Record("default", 100, 0.1), Record("baseline_flat", 300, 0.1, "flat")};
  CompareRecords(rs);
  BenchRunInfo info;
  info.mode = "quick";
  const nlohmann::json j = ResultsJson(rs, info);
  ASSERT_EQ(j["configurations"].size(), 2u);
  for (const char* key : {"latency_median_ms", "latency_p95_ms", "type_accuracy", "azimuth_median_deg",
                          "position_median_px", "false_alarm_rate", "pareto", "baseline", "knobs"})
    EXPECT_TRUE(j["configurations"][0].contains(key)) << key;
  EXPECT_TRUE(j["configurations"][0]["baseline"].is_null());
  EXPECT_EQ(j["configurations"][1]["baseline"], "flat");
  const std::string csv = ResultsCsv(rs, info);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const std::string md = ResultsMarkdown(rs, info);
  EXPECT_NE(md.find("| **default** |"), std::string::npos);
  EXPECT_NE(md.find("| flat | 3.00 |"), std::string::npos);
  const cv::Mat plot = ParetoPlot(rs, info);
  EXPECT_EQ(plot.type(), CV_8UC3);
  EXPECT_GT(plot.cols, 400);
}

}  // namespace
}  // namespace etalon

namespace etalon {
namespace {

// Baseline (c)'s geometry: seen straight down under a sun near the zenith (no shading change, almost no
// shadow), the azimuth-0 reference rotated in 2-D must match the reference rendered at azimuth 40° at the
// same place — the rotation sense, angle and origin bookkeeping are then right, and what the benchmark
// measures for (c) under oblique views and low suns is the method's failure, not a bookkeeping error.
TEST(BenchRotate2D, NadirHighSunRotationMatchesTheRenderedAzimuth) {
  const nlohmann::json j = {{"camera",
                             {{"position", {0.0, 0.0, 0.6}},
                              {"look_at", {0.0, 0.0, 0.0}},
                              {"up", {0.0, 1.0, 0.0}},
                              {"width", 160},
                              {"height", 160},
                              {"hfov_deg", 20.0}}},
                            {"sun", {{"azimuth_deg", 180.0}, {"elevation_deg", 89.0}}},
                            {"sky", {{"diffuse_ratio", 0.25}}},
                            {"ground", {{"height", 0.0}, {"albedo", 0.3}}}};
  const Conditions cond = ParseConditions(ReadJson(j, "test", ""));
  const Model model = LoadModel(std::string(ETALON_SOURCE_DIR) + "/models/parts/bracket.json");
  const Stage stage = BuildStage(cond.scene);
  auto render = [&](double az) {
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = &model;
    rq.pose = Pose{Vec3(0.0), az};
    rq.psfSigma_px = 1.0;
    return RenderReference(rq);
  };
  const Reference r0 = render(0), r40 = render(40);
  const Camera camera(cond.scene.camera);
  const double angle =
      ImageAngleOfAzimuth(camera, Vec3(0.0), 40, 0.02) - ImageAngleOfAzimuth(camera, Vec3(0.0), 0, 0.02);
  Vec2 centre = r0.origin_px - Vec2(r0.rect.x, r0.rect.y);
  const cv::Mat rotated = RotateAbout(r0.image, r0.mask, angle, centre, 3);
  cv::Mat canvas;
  constexpr int kPad = 30;
  cv::copyMakeBorder(r40.image, canvas, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
  const cv::Mat corr = CorrelateNormed(canvas, rotated);
  ASSERT_FALSE(corr.empty());
  const std::vector<Peak> p = FindPeaks(corr, 1, 3);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_GT(p[0].score, 0.9);
  const Vec2 found = Vec2(p[0].at.x, p[0].at.y) + centre - Vec2(kPad, kPad);
  const Vec2 truth = r40.origin_px - Vec2(r40.rect.x, r40.rect.y);
  EXPECT_NEAR(found.x, truth.x, 1.5);
  EXPECT_NEAR(found.y, truth.y, 1.5);
}

}  // namespace
}  // namespace etalon
