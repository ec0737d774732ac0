#include "grey_image.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "etalon/core/error.h"

namespace etalon::psf {

cv::Mat ToGreyFloat(const cv::Mat& img, const char* what) {
  if (img.empty()) throw InputError("", "", std::string(what) + " is empty");
  const int ch = img.channels();
  if (ch != 1 && ch != 3 && ch != 4)
    throw InputError("", "", std::string(what) + " has " + std::to_string(ch) + " channels (expected 1, 3 or 4)");
  cv::Mat f;
  img.convertTo(f, CV_32F);
  cv::Mat g;
  if (ch == 3)
    cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
  else if (ch == 4)
    cv::cvtColor(f, g, cv::COLOR_BGRA2GRAY);
  else
    g = f;
  // A NaN or infinite pixel must not poison every sum it touches.
  for (int y = 0; y < g.rows; ++y) {
    float* row = g.ptr<float>(y);
    for (int x = 0; x < g.cols; ++x)
      if (!std::isfinite(row[x])) row[x] = 0.0f;
  }
  return g;
}

}  // namespace etalon::psf
