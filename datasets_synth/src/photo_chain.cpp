#include "etalon/datasets_synth/photo_chain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "etalon/core/error.h"
#include "etalon/core/image_io.h"

namespace etalon {

int GaussianKernelRadius(double sigma_px) {
  if (!(sigma_px > 0) || !std::isfinite(sigma_px)) return 0;
  return std::max(1, static_cast<int>(std::ceil(3.5 * sigma_px)));
}

cv::Mat GaussianKernel1D(double sigma_px) {
  const int r = GaussianKernelRadius(sigma_px);
  cv::Mat k(2 * r + 1, 1, CV_64F);
  if (r == 0) {
    k.at<double>(0) = 1.0;
    return k;
  }
  double sum = 0;
  for (int i = -r; i <= r; ++i) {
    const double v = std::exp(-0.5 * (i * i) / (sigma_px * sigma_px));
    k.at<double>(i + r) = v;
    sum += v;
  }
  k /= sum;
  return k;
}

cv::Mat GaussianBlurLinear(const cv::Mat& image, double sigma_px) {
  ETALON_CHECK(image.depth() == CV_32F, "GaussianBlurLinear expects a CV_32F image");
  if (GaussianKernelRadius(sigma_px) == 0) return image.clone();
  cv::Mat k;
  GaussianKernel1D(sigma_px).convertTo(k, CV_32F);
  cv::Mat out;
  cv::sepFilter2D(image, out, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  return out;
}

cv::Mat ExposeEncodeQuantise(const cv::Mat& radiance, const SensorParams& sensor, Rng& rng, cv::Mat* clean) {
  ETALON_CHECK(radiance.type() == CV_32FC3, "ExposeEncodeQuantise expects CV_32FC3");
  cv::Mat out(radiance.size(), CV_8UC3);
  if (clean) clean->create(radiance.size(), CV_32FC3);
  for (int y = 0; y < radiance.rows; ++y) {
    const double lineOffset = sensor.lineNoiseSigma > 0.0 ? sensor.lineNoiseSigma * rng.Normal() : 0.0;
    const float* src = radiance.ptr<float>(y);
    std::uint8_t* dst = out.ptr<std::uint8_t>(y);
    float* cl = clean ? clean->ptr<float>(y) : nullptr;
    for (int i = 0; i < radiance.cols * 3; ++i) {
      double x = static_cast<double>(src[i]) * sensor.exposure;
      x = std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0;  // the sensor saturates
      const double e = 255.0 * sensor.response.Apply(x);
      if (cl) cl[i] = static_cast<float>(e);
      // Draw the noise even when sigma is 0, so the stream (and the other cases' noise) never depends on it.
      const double v = e + lineOffset + sensor.noiseSigma * rng.Normal();
      dst[i] = static_cast<std::uint8_t>(std::clamp(std::round(v), 0.0, 255.0));
    }
  }
  return out;
}

}  // namespace etalon
