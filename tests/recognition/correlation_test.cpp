#include "etalon/recognition/correlation.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

namespace etalon {
namespace {

cv::Mat Noise(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_32F);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
  return m;
}

TEST(CorrelateNormed, FindsAnEmbeddedTemplateExactly) {
  const cv::Mat img = Noise(120, 90, 5);
  const cv::Mat t = img(cv::Rect(37, 21, 15, 11)).clone();
  const cv::Mat c = CorrelateNormed(img, t);
  const auto peaks = FindPeaks(c, 1, 3);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_EQ(peaks[0].cell, cv::Point(37, 21));
  EXPECT_NEAR(peaks[0].score, 1.0, 1e-4);
}

TEST(CorrelateNormed, FlatTemplateGivesNothing) {
  const cv::Mat img = Noise(50, 50, 1);
  EXPECT_TRUE(CorrelateNormed(img, cv::Mat(8, 8, CV_32F, cv::Scalar(0.5))).empty());
}

TEST(CorrelateNormed, FlatPhotoWindowsGiveZeroNotNan) {
  cv::Mat img(60, 60, CV_32F, cv::Scalar(0.3));
  Noise(20, 20, 3).copyTo(img(cv::Rect(40, 40, 20, 20)));
  const cv::Mat c = CorrelateNormed(img, Noise(9, 9, 4));
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(cv::checkRange(c, true, nullptr, -1.0, 1.0 + 1e-6));
  EXPECT_EQ(c.at<float>(0, 0), 0.0f);  // entirely flat window
}

TEST(CorrelateNormed, SaturatedAndTinyTemplatesStayInRange) {
  cv::Mat img = Noise(64, 64, 7) * 1e6;  // huge values
  cv::Mat sat = img.clone();
  cv::threshold(sat, sat, 5e5, 1e6, cv::THRESH_TRUNC);
  for (const cv::Mat& t :
       {sat(cv::Rect(3, 3, 2, 2)).clone(), img(cv::Rect(10, 10, 1, 2)).clone(), sat(cv::Rect(0, 0, 64, 64)).clone()}) {
    const cv::Mat c = CorrelateNormed(sat, t);
    if (c.empty()) continue;
    EXPECT_TRUE(cv::checkRange(c, true, nullptr, -1.0, 1.0 + 1e-6));
  }
  EXPECT_TRUE(CorrelateNormed(img(cv::Rect(0, 0, 4, 4)), img).empty());  // template larger than the image
}

TEST(SubpixelPeak, RecoversAParabolaVertex) {
  cv::Mat c(5, 5, CV_32F);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x)
      c.at<float>(y, x) = static_cast<float>(1.0 - 0.1 * ((x - 2.3) * (x - 2.3) + (y - 1.8) * (y - 1.8)));
  const cv::Point2d p = SubpixelPeak(c, {2, 2});
  EXPECT_NEAR(p.x, 2.3, 1e-5);
  EXPECT_NEAR(p.y, 1.8, 1e-5);
}

TEST(ParabolaVertex, FlatOrConvexKeepsTheCentre) {
  double off, val;
  ParabolaVertex(1, 1, 1, 2.5, off, val);
  EXPECT_EQ(off, 0);
  ParabolaVertex(0.9, 0.95, 0.9, 2.5, off, val);
  EXPECT_NEAR(off, 0, 1e-12);
  ParabolaVertex(0.8, 0.9, 0.9, 2.5, off, val);
  EXPECT_NEAR(off, 1.25, 1e-12);  // symmetric about +h/2
}

}  // namespace
}  // namespace etalon
