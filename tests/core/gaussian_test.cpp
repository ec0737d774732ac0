// Tests of the one Gaussian kernel (core/gaussian.h): its radius rule, its normalisation and symmetry, its
// discrete variance, its taps against the closed form, and the separable blur by it.
#include "etalon/core/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using etalon::GaussianBlur;
using etalon::GaussianKernel1D;
using etalon::GaussianKernelRadius;

// The sigmas of the sweeps: 0.3 to 3 px in steps of 0.05, which crosses the 1.5 px switch to plain samples.
std::vector<double> Sigmas() {
  std::vector<double> s;
  for (int i = 0; i <= 54; ++i) s.push_back(0.3 + 0.05 * i);
  return s;
}

double Variance(const cv::Mat& k) {
  const int r = k.rows / 2;
  double var = 0;
  for (int i = -r; i <= r; ++i) var += k.at<double>(i + r) * i * i;
  return var;
}

TEST(GaussianKernel, RadiusRule) {
  EXPECT_EQ(GaussianKernelRadius(0.0), 0);
  EXPECT_EQ(GaussianKernelRadius(-1.0), 0);
  EXPECT_EQ(GaussianKernelRadius(1e-7), 0);
  EXPECT_EQ(GaussianKernelRadius(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(GaussianKernelRadius(std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(GaussianKernelRadius(0.1), 1);
  EXPECT_EQ(GaussianKernelRadius(0.2), 1);
  EXPECT_EQ(GaussianKernelRadius(1.0), 4);
  EXPECT_EQ(GaussianKernelRadius(3.0), 11);
  EXPECT_EQ(GaussianKernelRadius(1e6), 4096);
  for (double s : Sigmas()) {
    SCOPED_TRACE(s);
    const int r = std::max(1, static_cast<int>(std::ceil(3.5 * s)));
    EXPECT_EQ(GaussianKernelRadius(s), r);
    const cv::Mat k = GaussianKernel1D(s);
    EXPECT_EQ(k.type(), CV_64F);
    EXPECT_EQ(k.cols, 1);
    EXPECT_EQ(k.rows, 2 * r + 1);
  }
}

TEST(GaussianKernel, SumsToOneAndIsSymmetric) {
  for (double s : Sigmas()) {
    SCOPED_TRACE(s);
    const cv::Mat k = GaussianKernel1D(s);
    EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-12);
    for (int i = 0; i < k.rows; ++i) EXPECT_EQ(k.at<double>(i), k.at<double>(k.rows - 1 - i)) << i;
    for (int i = 0; i < k.rows / 2; ++i) EXPECT_LT(k.at<double>(i), k.at<double>(i + 1)) << i;  // one peak
  }
}

// The kernel's discrete variance is sigma^2: below 1.5 px by construction (the width is matched to the
// untruncated sampled variance), above because sampling a Gaussian wider than ~1 px keeps its variance.
// What remains is the truncation at r = ceil(3.5 sigma): cut at exactly 3.5 sigma a Gaussian would keep
// E[x^2 | |x| < 3.5 sigma] = 0.9939 sigma^2, and rounding r up keeps more; over 0.3-3 px the kernel's
// variance is at most 0.32% short (at 2.85 px). Tolerance: 0.4% of sigma^2.
TEST(GaussianKernel, DiscreteVarianceIsSigmaSquared) {
  for (double s : Sigmas()) {
    SCOPED_TRACE(s);
    EXPECT_NEAR(Variance(GaussianKernel1D(s)), s * s, 4e-3 * s * s);
  }
  // A plain sampled Gaussian would fall far short at small sigma: the widening is what matters there.
  const double s = 0.3;
  double sum = 0, var = 0;
  for (int i = -1; i <= 1; ++i) {
    const double e = std::exp(-0.5 * i * i / (s * s));
    sum += e;
    var += e * i * i;
  }
  EXPECT_LT(var / sum, 0.1 * s * s);
  EXPECT_NEAR(Variance(GaussianKernel1D(s)), s * s, 1e-9);
}

// From 1.5 px on the taps are the plain sampled Gaussian exp(-i^2 / 2 sigma^2), normalised over -r..r.
TEST(GaussianKernel, PlainSampledGaussianFromOnePointFivePx) {
  for (double s : {1.5, 1.7, 2.0, 2.5, 3.0, 4.0, 7.5}) {
    SCOPED_TRACE(s);
    const cv::Mat k = GaussianKernel1D(s);
    const int r = k.rows / 2;
    double sum = 0;
    for (int i = -r; i <= r; ++i) sum += std::exp(-0.5 * i * i / (s * s));
    for (int i = -r; i <= r; ++i) EXPECT_NEAR(k.at<double>(i + r), std::exp(-0.5 * i * i / (s * s)) / sum, 1e-7) << i;
  }
}

TEST(GaussianKernel, IdentityForNoBlur) {
  cv::Mat img(7, 9, CV_32FC3);
  cv::RNG rng(1234);
  rng.fill(img, cv::RNG::UNIFORM, -50.0, 50.0);
  for (double s : {0.0, -2.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(s);
    const cv::Mat k = GaussianKernel1D(s);
    ASSERT_EQ(k.rows, 1);
    EXPECT_EQ(k.at<double>(0), 1.0);
    const cv::Mat out = GaussianBlur(img, s);
    ASSERT_EQ(out.type(), CV_32FC3);
    EXPECT_EQ(cv::norm(out, img, cv::NORM_INF), 0.0);
  }
  EXPECT_TRUE(GaussianBlur(cv::Mat(), 1.0).empty());
}

// A delta blurs into the kernel's outer product, in every channel; a constant image stays constant at the
// replicated border; other depths come back as CV_32F.
TEST(GaussianBlur, DeltaGivesTheOuterProduct) {
  for (double s : {0.3, 0.6, 1.0, 1.5, 2.2}) {
    SCOPED_TRACE(s);
    const int n = 31, c = 15;
    cv::Mat delta(n, n, CV_32FC3, cv::Scalar::all(0));
    delta.at<cv::Vec3f>(c, c) = cv::Vec3f(1.0f, 2.0f, 4.0f);
    const cv::Mat out = GaussianBlur(delta, s);
    ASSERT_EQ(out.type(), CV_32FC3);
    const cv::Mat k = GaussianKernel1D(s);
    const int r = k.rows / 2;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const int dy = y - c, dx = x - c;
        const double w = std::abs(dy) <= r && std::abs(dx) <= r ? k.at<double>(dy + r) * k.at<double>(dx + r) : 0.0;
        for (int ch = 0; ch < 3; ++ch)
          ASSERT_NEAR(out.at<cv::Vec3f>(y, x)[ch], (1 << ch) * w, 1e-6) << y << "," << x << " ch " << ch;
      }
  }
  const cv::Mat flat(12, 20, CV_8UC1, cv::Scalar(77));
  const cv::Mat out = GaussianBlur(flat, 2.0);
  ASSERT_EQ(out.type(), CV_32FC1);
  double mn = 0, mx = 0;
  cv::minMaxLoc(out, &mn, &mx);
  EXPECT_NEAR(mn, 77.0, 1e-4);
  EXPECT_NEAR(mx, 77.0, 1e-4);
}

}  // namespace
