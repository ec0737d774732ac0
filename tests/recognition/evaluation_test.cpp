// Scoring against the truth (recognition/src/evaluation.cpp): instance matching and its metrics on hand-made
// photos — which report matches which truth instance and why not, then precision, recall, F1 and the error
// quantiles over a small set.
#include "etalon/recognition/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace etalon {
namespace {

InstanceTruth Truth(const std::string& type, double x, double y, double azimuth, double symmetry, double diameter = 0) {
  InstanceTruth t;
  t.type = type;
  t.position_px = Vec2(x, y);
  t.azimuth_deg = azimuth;
  t.symmetry_deg = symmetry;
  t.diameter_px = diameter;
  return t;
}

Candidate Report(const std::string& type, double x, double y, double azimuth) {
  Candidate c;
  c.type = type;
  c.position_px = Vec2(x, y);
  c.azimuth_deg = azimuth;
  return c;
}

TEST(InstanceMatching, RadiusIsEightPixelsOrAQuarterOfTheDiameter) {
  EXPECT_EQ(MatchRadius_px(Truth("a", 0, 0, 0, 360)), 8.0);       // unknown size
  EXPECT_EQ(MatchRadius_px(Truth("a", 0, 0, 0, 360, 20)), 8.0);   // small: the floor
  EXPECT_EQ(MatchRadius_px(Truth("a", 0, 0, 0, 360, 60)), 15.0);  // 0.25 × 60
}

// One photo: two A (the first 40 px across) and one B of 90° symmetry; five reports, best first.
TEST(InstanceMatching, ReportsMatchInOrderTheNearestUnmatchedTruthOfTheirTypeWithinBothTolerances) {
  const std::vector<InstanceTruth> truths = {Truth("A", 100, 100, 10, 360, 40), Truth("A", 200, 100, 50, 360),
                                             Truth("B", 50, 50, 0, 90)};
  const std::vector<Candidate> reports = {
      Report("A", 203, 102, 55),  // the second A: 3.6 px, 5°
      Report("A", 105, 100, 29),  // the first A: 5 px (within its 10 px), 19°
      Report("A", 101, 100, 10),  // a duplicate: both A are taken
      Report("B", 50, 60, 85),    // 5° off modulo 90°, but 10 px > 8 px
      Report("C", 0, 0, 0),       // no such type in the photo
  };
  const InstanceOutcome o = ScoreInstances(reports, truths);
  EXPECT_EQ(o.truths, 3);
  ASSERT_EQ(o.reports.size(), 5u);
  EXPECT_EQ(o.reports[0].truth, 1);
  EXPECT_NEAR(o.reports[0].positionError_px, std::sqrt(13.0), 1e-12);
  EXPECT_NEAR(o.reports[0].azimuthError_deg, 5.0, 1e-12);
  EXPECT_EQ(o.reports[1].truth, 0);
  EXPECT_NEAR(o.reports[1].azimuthError_deg, 19.0, 1e-12);
  EXPECT_EQ(o.reports[2].truth, -1);
  EXPECT_EQ(o.reports[3].truth, -1);
  EXPECT_EQ(o.reports[4].truth, -1);
  EXPECT_EQ(o.Matched(), 2);
}

TEST(InstanceMatching, AzimuthBeyondTheToleranceIsNoMatchButASymmetryPeriodIs) {
  const std::vector<InstanceTruth> truths = {Truth("A", 10, 10, 0, 360), Truth("S", 40, 40, 0, 0),
                                             Truth("Q", 80, 80, 5, 90)};
  const InstanceOutcome o =
      ScoreInstances({Report("A", 10, 10, 20.5), Report("S", 41, 40, 123), Report("Q", 80, 80, 5 + 270 + 15)}, truths);
  EXPECT_EQ(o.reports[0].truth, -1);  // 20.5° > 20°
  EXPECT_EQ(o.reports[1].truth, 1);   // a body of revolution: any azimuth
  EXPECT_FALSE(o.reports[1].oriented);
  EXPECT_EQ(o.reports[2].truth, 2);  // 285° off is 15° modulo 90°
  EXPECT_TRUE(o.reports[2].oriented);
  EXPECT_NEAR(o.reports[2].azimuthError_deg, 15.0, 1e-9);
}

TEST(InstanceMatching, AnEarlierReportKeepsItsTruthEvenWhenALaterOneIsCloser) {
  const std::vector<InstanceTruth> truths = {Truth("A", 0, 0, 0, 360), Truth("A", 10, 0, 0, 360)};
  // The first report is nearer the second truth (4 px) than the first (6 px): it takes the second; the later,
  // exact report of the second then falls back on the first (10 px > 8 px: no match).
  const InstanceOutcome o = ScoreInstances({Report("A", 6, 0, 0), Report("A", 10, 0, 0)}, truths);
  EXPECT_EQ(o.reports[0].truth, 1);
  EXPECT_EQ(o.reports[1].truth, -1);
}

TEST(InstanceMetrics, PrecisionRecallF1AndErrorsOverASet) {
  const std::vector<InstanceTruth> truths = {Truth("A", 100, 100, 10, 360, 40), Truth("A", 200, 100, 50, 360),
                                             Truth("B", 50, 50, 0, 90)};
  std::vector<InstanceOutcome> set;
  set.push_back(ScoreInstances({Report("A", 203, 102, 55), Report("A", 105, 100, 29), Report("A", 101, 100, 10),
                                Report("B", 50, 60, 85), Report("C", 0, 0, 0)},
                               truths));
  // The first photo alone: 2 of 5 reports right, 2 of 3 objects found.
  InstanceMetrics m = SummarizeInstances(set);
  EXPECT_DOUBLE_EQ(m.precision, 0.4);
  EXPECT_DOUBLE_EQ(m.recall, 2.0 / 3);
  EXPECT_DOUBLE_EQ(m.f1, 0.5);
  EXPECT_EQ(m.emptyPhotos, 0);
  // Two photos without objects (distractors only), one with a report.
  set.push_back(ScoreInstances({Report("A", 5, 5, 0)}, {}));
  set.push_back(ScoreInstances({}, {}));
  m = SummarizeInstances(set);
  EXPECT_EQ(m.photos, 3);
  EXPECT_EQ(m.reported, 6);
  EXPECT_EQ(m.truths, 3);
  EXPECT_EQ(m.matched, 2);
  EXPECT_DOUBLE_EQ(m.precision, 1.0 / 3);
  EXPECT_DOUBLE_EQ(m.recall, 2.0 / 3);
  EXPECT_DOUBLE_EQ(m.f1, 4.0 / 9);
  EXPECT_EQ(m.emptyPhotos, 2);
  EXPECT_DOUBLE_EQ(m.emptyReportRate, 0.5);
  EXPECT_NEAR(m.azimuthMedian_deg, 12.0, 1e-12);  // 5° and 19°
  EXPECT_NEAR(m.azimuthP95_deg, 5 + 0.95 * 14, 1e-12);
  EXPECT_NEAR(m.positionMedian_px, 0.5 * (std::sqrt(13.0) + 5), 1e-12);
}

TEST(InstanceMetrics, NothingReportedOrNothingToFindIsZeroNotADivisionByZero) {
  const InstanceMetrics none = SummarizeInstances({ScoreInstances({}, {Truth("A", 0, 0, 0, 360)})});
  EXPECT_EQ(none.precision, 0.0);
  EXPECT_EQ(none.recall, 0.0);
  EXPECT_EQ(none.f1, 0.0);
  const InstanceMetrics empty = SummarizeInstances({});
  EXPECT_EQ(empty.photos, 0);
  EXPECT_EQ(empty.f1, 0.0);
  EXPECT_EQ(empty.emptyReportRate, 0.0);
}

}  // namespace
}  // namespace etalon
