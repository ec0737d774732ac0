// The photo chain's response curves and line-correlated noise (docs/physics.md, "Camera").
#include "etalon/datasets_synth/photo_chain.h"

#include <gtest/gtest.h>

#include <cmath>

namespace etalon {
namespace {

TEST(PhotoChain, LineCorrelatedNoiseIsOneOffsetPerRow) {
  const std::uint64_t seed = 77;
  cv::Mat flat(200, 64, CV_32FC3, cv::Scalar(0.2, 0.2, 0.2));
  SensorParams sensor;
  sensor.response.kind = ResponseCurve::Kind::kLinear;
  sensor.lineNoiseSigma = 6.0;
  Rng rng(seed);
  const cv::Mat out = ExposeEncodeQuantise(flat, sensor, rng);
  double sum = 0, sum2 = 0;
  for (int y = 0; y < out.rows; ++y) {
    const cv::Vec3b first = out.at<cv::Vec3b>(y, 0);
    for (int x = 0; x < out.cols; ++x) ASSERT_EQ(out.at<cv::Vec3b>(y, x), first) << "seed " << seed << " row " << y;
    const double d = first[0] - 255.0 * 0.2;
    sum += d;
    sum2 += d * d;
  }
  const double sd = std::sqrt(sum2 / out.rows - (sum / out.rows) * (sum / out.rows));
  EXPECT_NEAR(sd, 6.0, 1.2) << "seed " << seed;  // 200 rows: the standard deviation to ~10 %
}

TEST(PhotoChain, ResponseCurvesEncodeTheSignal) {
  cv::Mat ramp(1, 5, CV_32FC3);
  for (int x = 0; x < 5; ++x) ramp.at<cv::Vec3f>(0, x) = cv::Vec3f(0.25f * x, 0.25f * x, 0.25f * x);
  SensorParams sensor;
  Rng rng(1);
  sensor.response.kind = ResponseCurve::Kind::kGamma;
  sensor.response.gamma = 2.0;
  const cv::Mat g = ExposeEncodeQuantise(ramp, sensor, rng);
  EXPECT_EQ(g.at<cv::Vec3b>(0, 1)[0], 128);  // 255·√0.25 = 127.5 → 128
  sensor.response.kind = ResponseCurve::Kind::kFilm;
  sensor.response.lgHMid = std::log10(0.5);
  const cv::Mat f = ExposeEncodeQuantise(ramp, sensor, rng);
  EXPECT_EQ(f.at<cv::Vec3b>(0, 2)[0], 128);  // the characteristic curve's midpoint
  for (int x = 1; x < 5; ++x) EXPECT_GT(f.at<cv::Vec3b>(0, x)[0], f.at<cv::Vec3b>(0, x - 1)[0]);
}

}  // namespace
}  // namespace etalon
