#include "etalon/datasets_synth/photo_chain.h"

#include "etalon/renderer/error.h"
#include "etalon/renderer/image_io.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace etalon {

double SynthRng::Uniform() {
  // The top 53 bits as a double in [0, 1): exact, and the same on every platform.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double SynthRng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

int SynthRng::UniformInt(int lo, int hi) {
  ETALON_CHECK(lo <= hi, "UniformInt: empty range");
  const std::uint64_t n = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  // Rejection of the incomplete last block keeps every value equally likely.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do x = engine_();
  while (x >= limit);
  return static_cast<int>(static_cast<std::int64_t>(lo) + static_cast<std::int64_t>(x % n));
}

double SynthRng::Normal() {
  if (hasSpare_) {
    hasSpare_ = false;
    return spare_;
  }
  // Box-Muller: u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * 3.14159265358979323846 * u2;
  spare_ = r * std::sin(a);
  hasSpare_ = true;
  return r * std::cos(a);
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t kind, std::uint64_t k, std::uint64_t stream) {
  std::uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ (kind * 0xD1B54A32D192ED03ull));
  h = SplitMix64(h ^ k);
  return SplitMix64(h ^ (stream * 0x8CB92BA72F3D8DD7ull));
}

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

cv::Mat ExposeEncodeQuantise(const cv::Mat& radiance, const SensorParams& sensor, SynthRng& rng, cv::Mat* clean) {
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
