#include "etalon/pyramid/image_pyramid.h"

#include <gtest/gtest.h>

namespace etalon {
namespace {

TEST(ImagePyramid, LevelsAreBlockMeans) {
  cv::Mat img(17, 13, CV_32F);
  for (int i = 0; i < img.rows; ++i)
    for (int j = 0; j < img.cols; ++j) img.at<float>(i, j) = static_cast<float>(i * 10 + j);
  const auto p = BuildPyramid(img, 3);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1].cols, 6);
  EXPECT_EQ(p[1].rows, 8);
  // Level 2 pixel (0,0) is the mean of receptors [0,4)×[0,4).
  double m = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m += double(img.at<float>(i, j));
  EXPECT_FLOAT_EQ(p[2].at<float>(0, 0), static_cast<float>(m / 16));
}

TEST(ImagePyramid, StopsBeforeDegenerateLevels) {
  const auto p = BuildPyramid(cv::Mat(6, 6, CV_32F, cv::Scalar(1)), 5);
  EXPECT_LE(p.size(), 2u);
}

}  // namespace
}  // namespace etalon
