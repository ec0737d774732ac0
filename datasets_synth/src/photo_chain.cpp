#include "etalon/datasets_synth/photo_chain.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"

namespace etalon {

double MeteredExposure(const cv::Mat& radiance) {
  ETALON_CHECK(radiance.type() == CV_32FC3 && !radiance.empty(), "MeteredExposure expects a CV_32FC3 image");
  double sum = 0;  // in row order: the same bits on every run
  for (int y = 0; y < radiance.rows; ++y) {
    const float* p = radiance.ptr<float>(y);
    for (int x = 0; x < radiance.cols; ++x) sum += Luminance(Rgb(p[3 * x], p[3 * x + 1], p[3 * x + 2]));
  }
  const double mean = sum / static_cast<double>(radiance.total());
  ETALON_CHECK(mean > 0 && std::isfinite(mean), fmt::format("MeteredExposure: the frame's mean luminance is {}", mean));
  return kMeteredMeanLevel / mean;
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
