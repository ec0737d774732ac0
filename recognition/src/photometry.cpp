#include "etalon/recognition/photometry.h"

#include <cmath>
#include <vector>

#include "etalon/core/colour.h"
#include "etalon/core/image_io.h"

namespace etalon {

cv::Mat GreyInPhotoUnits(const cv::Mat& photo) {
  const int nch = photo.channels();
  cv::Mat g(photo.size(), CV_32F);
  for (int i = 0; i < photo.rows; ++i) {
    const float* s = photo.ptr<float>(i);
    float* d = g.ptr<float>(i);
    for (int j = 0; j < photo.cols; ++j) {
      const float* p = s + j * nch;
      d[j] = nch >= 3 ? Luminance(p[0], p[1], p[2]) : p[0];
    }
  }
  return g;
}

cv::Mat LinearLuminance(const cv::Mat& photo, int bitDepth, const CameraResponse& response) {
  CameraResponse::Kind kind = response.kind;
  if (kind == CameraResponse::Kind::kAuto)
    kind = bitDepth == 8 ? CameraResponse::Kind::kSrgb : CameraResponse::Kind::kLinear;
  const double full = bitDepth == 8 ? 255.0 : (bitDepth == 16 ? 65535.0 : 1.0);
  // Decode per channel first (the response acts on each channel), then weight to luminance.
  std::vector<float> lut;
  if (bitDepth == 8) {
    lut.resize(256);
    for (int v = 0; v < 256; ++v) {
      const double e = v / 255.0;
      double l = e;
      if (kind == CameraResponse::Kind::kSrgb)
        l = SrgbDecode(e);
      else if (kind == CameraResponse::Kind::kGamma)
        l = std::pow(e, response.gamma);
      lut[static_cast<size_t>(v)] = static_cast<float>(l);
    }
  }
  auto decode = [&](float v) -> float {
    if (!lut.empty()) {
      const int k = static_cast<int>(std::lround(v));
      return lut[static_cast<size_t>(std::clamp(k, 0, 255))];
    }
    const double e = std::max(0.0, static_cast<double>(v) / full);
    if (kind == CameraResponse::Kind::kSrgb) return static_cast<float>(SrgbDecode(std::min(e, 1.0)));
    if (kind == CameraResponse::Kind::kGamma) return static_cast<float>(std::pow(e, response.gamma));
    return static_cast<float>(e);
  };
  const int nch = photo.channels();
  cv::Mat y(photo.size(), CV_32F);
  for (int i = 0; i < photo.rows; ++i) {
    const float* s = photo.ptr<float>(i);
    float* d = y.ptr<float>(i);
    for (int j = 0; j < photo.cols; ++j) {
      const float* p = s + j * nch;
      d[j] = nch >= 3 ? Luminance(decode(p[0]), decode(p[1]), decode(p[2])) : decode(p[0]);
    }
  }
  return y;
}

}  // namespace etalon
