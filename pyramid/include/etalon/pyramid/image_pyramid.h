// Image pyramids of §6.2.3: level k is the photo averaged over 2^k × 2^k blocks of receptors.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace etalon {

// levels[0] = image (CV_32F, one channel); levels[k] = 2×2 block means of levels[k − 1] (an odd last
// row/column is dropped, so pixel (i, j) of level k covers receptors [2^k j, 2^k (j + 1)) × …).
std::vector<cv::Mat> BuildPyramid(const cv::Mat& image, int levels);

// 2×2 block mean of a CV_32F image (odd last row/column dropped).
cv::Mat Downsample2x2(const cv::Mat& image);

}  // namespace etalon
