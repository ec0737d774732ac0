// The shape measurements that steer the coarse passes (recognition/src/search/shape_scale.h), pinned on
// shapes whose mean inner distance is known in closed form.
#include "shape_scale.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace etalon::search {
namespace {

TEST(ShapeScale, ALongBarIsAsThickAsItIsWide) {
  // A w × L bar's mean distance to its outline is w/4 − w²/(12 L): 4× that is w (1 − w/(3L)).
  cv::Mat m = cv::Mat::zeros(60, 440, CV_8U);
  m(cv::Rect(20, 20, 400, 20)).setTo(255);
  const ShapeScale s = MeasureShape(m, 1.0, Vec2(220, 30));
  EXPECT_NEAR(s.thickness_px, 20.0 * (1 - 20.0 / 1200), 0.6);
  EXPECT_NEAR(s.reach_px, std::hypot(200.0, 10.0), 1.0);
}

TEST(ShapeScale, ASquareAndADiscAreTwoThirdsOfTheirWidth) {
  cv::Mat square = cv::Mat::zeros(140, 140, CV_8U);
  square(cv::Rect(20, 20, 100, 100)).setTo(255);
  EXPECT_NEAR(MeasureShape(square, 1.0, Vec2(70, 70)).thickness_px, 200.0 / 3, 1.0);
  cv::Mat disc = cv::Mat::zeros(140, 140, CV_8U);
  cv::circle(disc, cv::Point(70, 70), 50, cv::Scalar(255), cv::FILLED);
  const ShapeScale d = MeasureShape(disc, 1.0, Vec2(70.5, 70.5));
  EXPECT_NEAR(d.thickness_px, 200.0 / 3, 1.5);
  EXPECT_NEAR(d.reach_px, 50.0, 1.0);
  // The turn scale of a compact part is about one radian; a thin bar's is its width over its half length.
  EXPECT_GT(d.TurnScale(), 1.2);
}

TEST(ShapeScale, ACoarserMaskMeasuresInFullResolutionPixels) {
  cv::Mat fine = cv::Mat::zeros(80, 400, CV_8U), coarse;
  fine(cv::Rect(40, 20, 320, 40)).setTo(255);
  cv::resize(fine, coarse, cv::Size(200, 40), 0, 0, cv::INTER_NEAREST);
  const ShapeScale a = MeasureShape(fine, 1.0, Vec2(200, 40)), b = MeasureShape(coarse, 2.0, Vec2(100, 20));
  EXPECT_NEAR(b.thickness_px, a.thickness_px, 0.05 * a.thickness_px);
  EXPECT_NEAR(b.reach_px, a.reach_px, 2.0);
}

TEST(ShapeScale, ATeeLiesBetweenItsStemAndItsBar) {
  // A T: a 20 px bar 200 px long and a 6 px stem 150 px long: 4 × the mean distance weighs both by area.
  cv::Mat m = cv::Mat::zeros(220, 240, CV_8U);
  m(cv::Rect(20, 20, 200, 20)).setTo(255);
  m(cv::Rect(117, 40, 6, 150)).setTo(255);
  const double t = MeasureShape(m, 1.0, Vec2(120, 100)).thickness_px;
  EXPECT_GT(t, 6.0);
  EXPECT_LT(t, 20.0);
}

TEST(ShapeScale, AnEmptyMaskMeasuresNothing) {
  const ShapeScale s = MeasureShape(cv::Mat::zeros(10, 10, CV_8U), 1.0, Vec2(5, 5));
  EXPECT_EQ(s.thickness_px, 0.0);
  EXPECT_EQ(s.reach_px, 0.0);
  EXPECT_EQ(s.TurnScale(), 1.0);
}

TEST(ShapeScale, TheLevelKeepsThePartAndItsFeature) {
  ShapeScale s;
  s.diameter_px = 100;
  s.thickness_px = 1e9;
  EXPECT_EQ(CoarsestLevelFor(s, 3, 16, 0), 2);  // 100/4 = 25 ≥ 16, 100/8 < 16
  s.thickness_px = 12;
  EXPECT_EQ(CoarsestLevelFor(s, 3, 16, 2.5), 2);  // 12/4 = 3 ≥ 2.5
  s.thickness_px = 8;
  EXPECT_EQ(CoarsestLevelFor(s, 3, 16, 2.5), 1);  // 8/4 = 2 < 2.5
  EXPECT_EQ(CoarsestLevelFor(s, 0, 16, 2.5), 0);
}

TEST(ShapeScale, StepsDivideTheCircle) {
  EXPECT_EQ(SnapAzimuthStep(90, 5), 90);
  EXPECT_EQ(SnapAzimuthStep(89, 5), 72);
  EXPECT_EQ(SnapAzimuthStep(35, 5), 30);
  EXPECT_EQ(SnapAzimuthStep(16, 5), 15);
  EXPECT_EQ(SnapAzimuthStep(1, 5), 5);  // never finer than the floor (the azimuth step)
  EXPECT_EQ(SnapAzimuthStep(400, 5), 360);
  for (double limit = 5; limit <= 360; limit += 0.7) {
    const double step = SnapAzimuthStep(limit, 5);
    EXPECT_LE(step, limit + 1e-9);
    const double n = 360.0 / step;
    EXPECT_NEAR(n, std::round(n), 1e-9) << "limit " << limit;
  }
}

}  // namespace
}  // namespace etalon::search
