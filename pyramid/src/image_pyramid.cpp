#include "etalon/pyramid/image_pyramid.h"

#include "etalon/core/error.h"

namespace etalon {

cv::Mat Downsample2x2(const cv::Mat& image) {
  ETALON_CHECK(image.type() == CV_32F, "Downsample2x2 expects CV_32F");
  const int w = image.cols / 2, h = image.rows / 2;
  cv::Mat out(h, w, CV_32F);
  for (int i = 0; i < h; ++i) {
    const float* a = image.ptr<float>(2 * i);
    const float* b = image.ptr<float>(2 * i + 1);
    float* o = out.ptr<float>(i);
    for (int j = 0; j < w; ++j) o[j] = 0.25f * ((a[2 * j] + a[2 * j + 1]) + (b[2 * j] + b[2 * j + 1]));
  }
  return out;
}

std::vector<cv::Mat> BuildPyramid(const cv::Mat& image, int levels) {
  std::vector<cv::Mat> p;
  p.push_back(image);
  for (int k = 1; k < levels && p.back().cols >= 4 && p.back().rows >= 4; ++k) p.push_back(Downsample2x2(p.back()));
  return p;
}

}  // namespace etalon
