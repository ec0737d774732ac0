// Tests of the PSF kernels and blurring by them (§6.2.4).
#include "etalon/recognition/psf_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

TEST(Kernels, SumToOneOddSizeAndRadius) {
  for (double s : {0.0, 0.1, 0.3, 0.7, 1.0, 2.5, 10.0}) {
    SCOPED_TRACE(s);
    const cv::Mat k = etalon::MakeGaussianKernel(s);
    EXPECT_EQ(k.type(), CV_32F);
    EXPECT_EQ(k.cols, 1);
    const int r = std::max(1, static_cast<int>(std::ceil(3.5 * s)));
    EXPECT_EQ(k.rows, 2 * r + 1);
    EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-6);
    const auto psf = etalon::MakeGaussianPsf(s);
    EXPECT_EQ(psf.kernel.rows, 2 * r + 1);
    EXPECT_EQ(psf.kernel.cols, 2 * r + 1);
    EXPECT_NEAR(cv::sum(psf.kernel)[0], 1.0, 1e-5);
  }
  // The discrete kernel's variance is sigma^2 (for small sigma, plain point samples would fall far short);
  // the truncation at 3.5 sigma costs up to 0.4% of it.
  for (double s : {0.2, 0.3, 0.5, 0.7, 1.0, 2.0, 4.0}) {
    const cv::Mat k = etalon::MakeGaussianKernel(s);
    double var = 0;
    for (int i = 0; i < k.rows; ++i) var += static_cast<double>(k.at<float>(i, 0)) * std::pow(i - k.rows / 2, 2.0);
    EXPECT_NEAR(var, s * s, 5e-3 * s * s + 1e-6) << s;
  }
  const cv::Mat kr = etalon::KernelFromRadialProfile({1.0, 0.8, 0.4, 0.1}, 0.5);
  EXPECT_EQ(kr.rows % 2, 1);
  EXPECT_NEAR(cv::sum(kr)[0], 1.0, 1e-6);
  EXPECT_NEAR(cv::sum(etalon::MakeGaussianKernel(std::nan("")))[0], 1.0, 1e-6);
}

TEST(Blur, ConstantImageStaysConstant) {
  const cv::Mat img(64, 80, CV_32F, cv::Scalar(123.25));
  etalon::PsfModel m = etalon::MakeGaussianPsf(2.3);
  for (int pass = 0; pass < 2; ++pass) {
    const cv::Mat out = etalon::BlurWithPsf(img, m);
    ASSERT_EQ(out.size(), img.size());
    ASSERT_EQ(out.type(), CV_32F);
    double mn, mx;
    cv::minMaxLoc(out, &mn, &mx);
    EXPECT_NEAR(mn, 123.25, 1e-3);
    EXPECT_NEAR(mx, 123.25, 1e-3);
    m.kind = etalon::PsfModel::Kind::kMeasured;
    m.kernel = etalon::KernelFromRadialProfile({1.0, 0.9, 0.5, 0.2, 0.05}, 0.7);
  }
}

TEST(Blur, SeparableMatchesFullKernelAndConvolutionOrientation) {
  cv::Mat img(96, 128, CV_32F);
  cv::RNG rng(1234);
  rng.fill(img, cv::RNG::UNIFORM, 0.0, 255.0);
  const etalon::PsfModel g = etalon::MakeGaussianPsf(1.7);
  etalon::PsfModel full = g;
  full.kind = etalon::PsfModel::Kind::kMeasured;
  const cv::Mat a = etalon::BlurWithPsf(img, g), b = etalon::BlurWithPsf(img, full);
  double maxdiff;
  cv::minMaxLoc(cv::abs(a - b), nullptr, &maxdiff);
  EXPECT_LT(maxdiff, 1e-3);
  // Convolution, not correlation: a delta reproduces an asymmetric kernel unflipped.
  cv::Mat delta = cv::Mat::zeros(15, 15, CV_32F);
  delta.at<float>(7, 7) = 1.0f;
  etalon::PsfModel asym;
  asym.kind = etalon::PsfModel::Kind::kMeasured;
  asym.kernel = (cv::Mat_<float>(3, 3) << 0.0f, 0.5f, 0.0f, 0.0f, 0.2f, 0.3f, 0.0f, 0.0f, 0.0f);
  const cv::Mat out = etalon::BlurWithPsf(delta, asym);
  EXPECT_NEAR(static_cast<double>(out.at<float>(6, 7)), 0.5, 1e-6);
  EXPECT_NEAR(static_cast<double>(out.at<float>(7, 8)), 0.3, 1e-6);
  EXPECT_NEAR(static_cast<double>(out.at<float>(7, 7)), 0.2, 1e-6);
  // Other depths and channels are accepted and come back as float of the same shape.
  const cv::Mat c8(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat oc = etalon::BlurWithPsf(c8, g);
  EXPECT_EQ(oc.type(), CV_32FC3);
  EXPECT_NEAR(oc.at<cv::Vec3f>(10, 15)[2], 30.0f, 1e-3f);
}

}  // namespace
