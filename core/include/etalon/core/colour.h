// Colour: the sRGB transfer function and Rec. 709 luminance, the one definition of each used everywhere
// (photos are read through the first; references, photos and textures are compared through the second).
#pragma once

#include <opencv2/core.hpp>

#include "etalon/core/math.h"

namespace etalon {

// sRGB transfer function (IEC 61966-2-1) on [0, 1] and its inverse; values outside are clamped, NaN gives 0.
double SrgbEncode(double linear);
double SrgbDecode(double encoded);

// Rec. 709 (ITU-R BT.709) luminance weights of linear R, G, B.
inline constexpr double kRec709R = 0.2126, kRec709G = 0.7152, kRec709B = 0.0722;

inline double Luminance(const Rgb& c) { return kRec709R * c.r + kRec709G * c.g + kRec709B * c.b; }
inline float Luminance(float r, float g, float b) {
  return 0.2126f * r + 0.7152f * g + 0.0722f * b;  // the same weights, in float
}

// Luminance of a CV_32FC3 image whose channels are in R, G, B order; returns CV_32F.
cv::Mat LuminanceImage(const cv::Mat& rgb);

}  // namespace etalon
