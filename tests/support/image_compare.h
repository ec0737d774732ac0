// Test support: comparing images bit for bit, reading a pixel as a vector.
#pragma once

#include <cstring>
#include <opencv2/core.hpp>

#include "etalon/core/math.h"

namespace etalon::test {

// Same size, type and bytes (NaNs compare by their bits); continuous or not.
inline bool SameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  const size_t rowBytes = static_cast<size_t>(a.cols) * a.elemSize();
  for (int i = 0; i < a.rows; ++i)
    if (std::memcmp(a.ptr(i), b.ptr(i), rowBytes) != 0) return false;
  return true;
}

// Pixel (i, j) of a CV_32FC3 image (radiance, normals) as a vector.
inline Vec3 PixelVec3(const cv::Mat& m, int i, int j) {
  const cv::Vec3f v = m.at<cv::Vec3f>(i, j);
  return Vec3(v[0], v[1], v[2]);
}

}  // namespace etalon::test
