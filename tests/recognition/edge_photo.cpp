#include "edge_photo.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "etalon/core/math.h"

namespace etalon::test {
namespace {

// Each of the pixel's 16x16 subsamples takes Phi(d / sigma).
cv::Mat RenderOptical(int size, double nx, double ny, double cx, double cy, double sigma) {
  const double reach = 6.0 * sigma + 1.0;
  // Phi(ds / sigma) tabulated every 1/1024 px (linear interpolation error < 1e-7 of the contrast).
  const double step = 1.0 / 1024.0, lo = -reach - 1.0;
  std::vector<double> tab(static_cast<size_t>(std::ceil(2.0 * (reach + 1.0) / step)) + 2);
  for (size_t i = 0; i < tab.size(); ++i)
    tab[i] = 0.5 * std::erfc(-(lo + static_cast<double>(i) * step) / (sigma * std::sqrt(2.0)));
  auto phi = [&](double ds) {
    const double u = (ds - lo) / step;
    const size_t i = static_cast<size_t>(u);
    const double f = u - static_cast<double>(i);
    return tab[i] * (1.0 - f) + tab[i + 1] * f;
  };
  cv::Mat cov(size, size, CV_32F);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double d = nx * (x - cx) + ny * (y - cy);
      double v = d > reach ? 1.0 : 0.0;
      if (std::abs(d) <= reach) {
        v = 0.0;
        for (int i = 0; i < 16; ++i)
          for (int j = 0; j < 16; ++j) {
            const double ds = d + nx * ((j + 0.5) / 16.0 - 0.5) + ny * ((i + 0.5) / 16.0 - 0.5);
            v += phi(ds);
          }
        v /= 256.0;
      }
      cov.at<float>(y, x) = static_cast<float>(v);
    }
  return cov;
}

// The antialiased step on a padded canvas, blurred by cv::GaussianBlur, cropped.
cv::Mat RenderDiscrete(int size, double nx, double ny, double cx, double cy, double sigma) {
  const int pad = static_cast<int>(std::ceil(4.0 * sigma)) + 4;
  const int n = size + 2 * pad;
  cv::Mat cov(n, n, CV_32F);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double px = x - pad, py = y - pad;
      const double d = nx * (px - cx) + ny * (py - cy);
      double v;
      if (d > 0.75) {
        v = 1.0;
      } else if (d < -0.75) {
        v = 0.0;
      } else {
        int in = 0;
        for (int i = 0; i < 16; ++i)
          for (int j = 0; j < 16; ++j) {
            const double sx = px - 0.5 + (j + 0.5) / 16.0, sy = py - 0.5 + (i + 0.5) / 16.0;
            if (nx * (sx - cx) + ny * (sy - cy) > 0.0) ++in;
          }
        v = in / 256.0;
      }
      cov.at<float>(y, x) = static_cast<float>(v);
    }
  }
  cv::Mat blurred;
  if (sigma > 0.0) {
    const int k = 2 * static_cast<int>(std::ceil(4.0 * sigma)) + 1;
    cv::GaussianBlur(cov, blurred, cv::Size(k, k), sigma, sigma, cv::BORDER_REPLICATE);
  } else {
    blurred = cov;
  }
  return blurred(cv::Rect(pad, pad, size, size)).clone();
}

}  // namespace

std::string Describe(const EdgeSpec& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "seed=%llu angle=%.1f sigma=%.2f noise=%.1f flip=%d dark=%.0f bright=%.0f %s",
                static_cast<unsigned long long>(s.seed), s.angle_deg, s.sigma, s.noise, s.flip ? 1 : 0, s.dark,
                s.bright, s.blur == Blur::kDiscrete ? "discrete" : "optical");
  return buf;
}

cv::Mat RenderCoverage(int size, double angle_deg, double cx, double cy, bool flip, double sigma, Blur blur) {
  const double a = angle_deg * kPi / 180.0;
  const double nx = -std::sin(a) * (flip ? -1.0 : 1.0), ny = std::cos(a) * (flip ? -1.0 : 1.0);
  return blur == Blur::kOptical ? RenderOptical(size, nx, ny, cx, cy, sigma)
                                : RenderDiscrete(size, nx, ny, cx, cy, sigma);
}

cv::Mat Quantise8(const cv::Mat& cov, double dark, double bright, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  cv::Mat out(cov.size(), CV_8U);
  for (int y = 0; y < cov.rows; ++y)
    for (int x = 0; x < cov.cols; ++x) {
      const double v = dark + (bright - dark) * static_cast<double>(cov.at<float>(y, x)) + noise * nd(rng);
      out.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(std::lround(v));
    }
  return out;
}

cv::Mat RenderEdge(const EdgeSpec& s) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> off(-3.0, 3.0);
  const double cx = 0.5 * (s.size - 1) + off(rng), cy = 0.5 * (s.size - 1) + off(rng);
  const cv::Mat cov = RenderCoverage(s.size, s.angle_deg, cx, cy, s.flip, s.sigma, s.blur);
  return Quantise8(cov, s.dark, s.bright, s.noise, rng);
}

}  // namespace etalon::test
