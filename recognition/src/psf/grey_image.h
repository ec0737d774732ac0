// The photo as the PSF estimator reads it: one grey CV_32F channel in the photo's own units.
#pragma once

#include <opencv2/core.hpp>

namespace etalon::psf {

// Pixel (x, y) of a CV_32F image, as a double.
inline double Px(const cv::Mat& m, int y, int x) { return static_cast<double>(m.at<float>(y, x)); }

// Grey CV_32F in the photo's own units (no rescaling: the noise sigma must come out in photo units).
// img: any depth, 1, 3 (BGR) or 4 (BGRA) channels; NaN and inf pixels become 0. `what` names the image
// in the InputError thrown for an empty image or another channel count.
cv::Mat ToGreyFloat(const cv::Mat& img, const char* what);

}  // namespace etalon::psf
