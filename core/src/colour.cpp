#include "etalon/core/colour.h"

#include <cmath>

#include "etalon/core/error.h"

namespace etalon {

double SrgbEncode(double x) {
  if (!(x > 0.0)) return 0.0;
  if (x >= 1.0) return 1.0;
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double SrgbDecode(double v) {
  if (!(v > 0.0)) return 0.0;
  if (v >= 1.0) return 1.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

cv::Mat LuminanceImage(const cv::Mat& rgb) {
  ETALON_CHECK(rgb.type() == CV_32FC3, "LuminanceImage expects CV_32FC3");
  cv::Mat y(rgb.size(), CV_32F);
  for (int i = 0; i < rgb.rows; ++i) {
    const cv::Vec3f* s = rgb.ptr<cv::Vec3f>(i);
    float* d = y.ptr<float>(i);
    for (int j = 0; j < rgb.cols; ++j) d[j] = Luminance(s[j][0], s[j][1], s[j][2]);
  }
  return y;
}

}  // namespace etalon
