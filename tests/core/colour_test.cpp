// Colour (core/src/colour.cpp): the sRGB curve and Rec. 709 luminance.
#include "etalon/core/colour.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace etalon {
namespace {

TEST(Colour, SrgbKnownValuesAndRoundTrip) {
  EXPECT_DOUBLE_EQ(SrgbEncode(0.0), 0.0);
  EXPECT_DOUBLE_EQ(SrgbEncode(1.0), 1.0);
  // The linear toe below 0.0031308 and the power law above it meet continuously.
  EXPECT_NEAR(SrgbEncode(0.0031308), 12.92 * 0.0031308, 1e-7);
  EXPECT_NEAR(SrgbEncode(0.5), 0.735356983052449, 1e-12);
  EXPECT_NEAR(SrgbDecode(0.5), 0.214041140482232, 1e-12);
  for (int i = 0; i <= 1000; ++i) {
    const double x = i / 1000.0;
    EXPECT_NEAR(SrgbDecode(SrgbEncode(x)), x, 1e-12) << x;
  }
  // Clamped, and NaN gives 0.
  EXPECT_EQ(SrgbEncode(-1.0), 0.0);
  EXPECT_EQ(SrgbEncode(7.0), 1.0);
  EXPECT_EQ(SrgbDecode(std::numeric_limits<double>::quiet_NaN()), 0.0);
}

TEST(Colour, Rec709LuminanceWeightsSumToOne) {
  EXPECT_DOUBLE_EQ(kRec709R + kRec709G + kRec709B, 1.0);
  EXPECT_DOUBLE_EQ(Luminance(Rgb(1.0)), 1.0);
  EXPECT_DOUBLE_EQ(Luminance(Rgb(0, 1, 0)), 0.7152);
  EXPECT_FLOAT_EQ(Luminance(1.f, 1.f, 1.f), 1.f);
}

TEST(Colour, LuminanceImageIsThePixelwiseLuminance) {
  cv::Mat rgb(2, 3, CV_32FC3);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) rgb.at<cv::Vec3f>(i, j) = cv::Vec3f(0.1f * j, 0.2f * i, 0.3f);
  const cv::Mat y = LuminanceImage(rgb);
  ASSERT_EQ(y.type(), CV_32F);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) {
      const cv::Vec3f c = rgb.at<cv::Vec3f>(i, j);
      EXPECT_EQ(y.at<float>(i, j), Luminance(c[0], c[1], c[2]));
      EXPECT_NEAR(y.at<float>(i, j), Luminance(Rgb(c[0], c[1], c[2])), 1e-6);
    }
}

}  // namespace
}  // namespace etalon
