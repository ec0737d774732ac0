#include "etalon/recognition/correlation.h"

#include <gtest/gtest.h>

#include <cmath>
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

// The two-sided masked correlation against its definition, evaluated directly at every placement: random
// images, templates and supports (seeded; the seed is printed on failure).
TEST(CorrelateNormedMasked, EqualsTheCorrelationOverTheSupportedOverlap) {
  constexpr unsigned kSeed = 4242;
  std::mt19937 g(kSeed);
  std::uniform_real_distribution<float> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    SCOPED_TRACE(testing::Message() << "seed " << kSeed << ", trial " << trial);
    cv::Mat img(40 + trial * 7, 50 + trial * 5, CV_32F), t(9 + trial, 13 + trial, CV_32F);
    cv::Mat mi(img.size(), CV_8U), mt(t.size(), CV_8U);
    for (auto it = img.begin<float>(); it != img.end<float>(); ++it) *it = 100.f + 10.f * u(g);  // far from 0
    for (auto it = t.begin<float>(); it != t.end<float>(); ++it) *it = 0.2f + u(g);
    for (auto it = mi.begin<uchar>(); it != mi.end<uchar>(); ++it) *it = u(g) < 0.75f ? 255 : 0;
    for (auto it = mt.begin<uchar>(); it != mt.end<uchar>(); ++it) *it = u(g) < 0.7f ? 255 : 0;
    const cv::Mat r = CorrelateNormedMasked(img, t, mi, mt, 0.0);
    ASSERT_EQ(r.size(), cv::Size(img.cols - t.cols + 1, img.rows - t.rows + 1));
    double worst = 0;
    for (int y = 0; y < r.rows; ++y)
      for (int x = 0; x < r.cols; ++x) {
        double n = 0, si = 0, st = 0, sii = 0, stt = 0, sit = 0;
        for (int i = 0; i < t.rows; ++i)
          for (int j = 0; j < t.cols; ++j) {
            if (!mt.at<uchar>(i, j) || !mi.at<uchar>(y + i, x + j)) continue;
            const double a = img.at<float>(y + i, x + j), b = t.at<float>(i, j);
            n += 1;
            si += a;
            st += b;
            sii += a * a;
            stt += b * b;
            sit += a * b;
          }
        const double v = (sit - si * st / n) / std::sqrt((sii - si * si / n) * (stt - st * st / n));
        worst = std::max(worst, std::fabs(v - static_cast<double>(r.at<float>(y, x))));
      }
    EXPECT_LT(worst, 1e-4);  // single-precision sums over ≤ 400 pixels
  }
}

// Full supports give the unmasked coefficient; a template hidden by the image's support (too little
// overlap) gives 0; an embedded template is found exactly even with a third of the image masked over it.
TEST(CorrelateNormedMasked, AgreesUnmaskedAndFindsAPartlyHiddenTemplate) {
  std::mt19937 g(7);
  std::uniform_real_distribution<float> u(0, 1);
  cv::Mat img(60, 80, CV_32F);
  for (auto it = img.begin<float>(); it != img.end<float>(); ++it) *it = u(g);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
  const cv::Mat t = img(cv::Rect(30, 20, 21, 15)).clone();
  const cv::Mat all(img.size(), CV_8U, cv::Scalar(255)), allT(t.size(), CV_8U, cv::Scalar(255));
  const cv::Mat plain = CorrelateNormed(img, t), masked = CorrelateNormedMasked(img, t, all, allT, 0.5);
  EXPECT_LT(cv::norm(plain, masked, cv::NORM_INF), 1e-4);
  cv::Mat mi = all.clone();
  mi(cv::Rect(30, 20, 7, 15)).setTo(0);      // a third of the template's place hidden
  img(cv::Rect(30, 20, 7, 15)).setTo(5.0f);  // and something else there
  const cv::Mat r = CorrelateNormedMasked(img, t, mi, allT, 0.5);
  double best;
  cv::Point at;
  cv::minMaxLoc(r, nullptr, &best, nullptr, &at);
  EXPECT_EQ(at, cv::Point(30, 20));
  EXPECT_GT(best, 0.9999);
  cv::Mat none = all.clone();
  none(cv::Rect(25, 15, 30, 25)).setTo(0);
  EXPECT_EQ(CorrelateNormedMasked(img, t, none, allT, 0.5).at<float>(20, 30), 0.f);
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
