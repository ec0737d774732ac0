#include "etalon/core/gaussian.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace etalon {
namespace {

// Variance of the untruncated sampled Gaussian of width s.
double SampledVariance(double s) {
  const int rr = static_cast<int>(std::ceil(8.0 * s)) + 2;
  double sum = 0, var = 0;
  for (int i = -rr; i <= rr; ++i) {
    const double e = std::exp(-0.5 * (i / s) * (i / s));
    sum += e;
    var += e * i * i;
  }
  return var / sum;
}

// The width whose sampled Gaussian has the discrete variance sigma^2 (bisection, 60 halvings).
double VarianceMatchedWidth(double sigma_px) {
  double lo = 0.5 * sigma_px, hi = 3.0 * sigma_px + 0.5;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (SampledVariance(mid) < sigma_px * sigma_px)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

int GaussianKernelRadius(double sigma_px) {
  if (!std::isfinite(sigma_px) || sigma_px <= 1e-6) return 0;
  return std::clamp(static_cast<int>(std::ceil(3.5 * sigma_px)), 1, 4096);
}

cv::Mat GaussianKernel1D(double sigma_px) {
  const int r = GaussianKernelRadius(sigma_px);
  cv::Mat k(2 * r + 1, 1, CV_64F);
  if (r == 0) {
    k.at<double>(0) = 1.0;
    return k;
  }
  // The width of the samples: widened below 1.5 px so that the discrete variance is sigma^2 (header).
  const double sUse = sigma_px < 1.5 ? VarianceMatchedWidth(sigma_px) : sigma_px;
  std::vector<double> v(static_cast<size_t>(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) {
    const double e = std::exp(-0.5 * (i / sUse) * (i / sUse));
    v[static_cast<size_t>(i + r)] = e;
    sum += e;
  }
  for (int i = 0; i < 2 * r + 1; ++i) k.at<double>(i) = v[static_cast<size_t>(i)] / sum;
  return k;
}

cv::Mat GaussianBlur(const cv::Mat& image, double sigma_px) {
  if (image.empty()) return cv::Mat();
  cv::Mat src;
  image.convertTo(src, CV_32F);
  if (GaussianKernelRadius(sigma_px) == 0) return src;
  cv::Mat k;
  GaussianKernel1D(sigma_px).convertTo(k, CV_32F);
  cv::Mat out;
  cv::sepFilter2D(src, out, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace etalon
