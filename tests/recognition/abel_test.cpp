// Tests of the inverse Abel transform (§6.2.4's "Abel-type transformation").
#include "etalon/recognition/abel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "etalon/core/math.h"
#include "etalon/recognition/psf_model.h"

namespace {

using etalon::kPi;

// Abel inversion: an analytic Gaussian LSF L(x) = exp(-x^2/2s^2)/(sqrt(2 pi) s) must invert to the 2-D
// Gaussian h(r) = exp(-r^2/2s^2)/(2 pi s^2), and its sampled kernel must equal the 2-D Gaussian kernel.
TEST(AbelInversion, GaussianLsfGivesGaussianPsf) {
  for (double s : {0.8, 1.5, 3.0, 6.0}) {
    SCOPED_TRACE(s);
    const double dx = 0.25;
    const int n = static_cast<int>(std::ceil(8.0 * s / dx)) + 1;
    std::vector<double> lsf(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double x = i * dx;
      lsf[static_cast<size_t>(i)] = std::exp(-0.5 * x * x / (s * s)) / (std::sqrt(2.0 * kPi) * s);
    }
    const std::vector<double> h = etalon::InverseAbel(lsf, dx);
    ASSERT_EQ(h.size(), lsf.size());
    const double h0 = 1.0 / (2.0 * kPi * s * s);
    double max_rel = 0;
    for (int k = 0; k < n; ++k) {
      const double r = k * dx;
      const double truth = h0 * std::exp(-0.5 * r * r / (s * s));
      ASSERT_TRUE(std::isfinite(h[static_cast<size_t>(k)]));
      max_rel = std::max(max_rel, std::abs(h[static_cast<size_t>(k)] - truth) / h0);
    }
    // Tolerance: the linear-shell discretisation error is that of linear interpolation, about
    // (dx/s)^2 / 8 of the peak; allowed: (dx/s)^2 / 4, i.e. 2.4% at s = 0.8 and 0.17% at s = 6 (plus 1e-4).
    const double tol = 0.25 * (dx / s) * (dx / s) + 1e-4;
    EXPECT_LT(max_rel, tol);
    const int radius = std::max(1, static_cast<int>(std::ceil(3.5 * s)));
    const cv::Mat k = etalon::KernelFromRadialProfile(h, dx, radius);
    const cv::Mat g1 = etalon::MakeGaussianKernel(s);
    const cv::Mat g = g1 * g1.t();
    ASSERT_EQ(k.size(), g.size());
    double maxdiff = 0, maxg = 0;
    cv::minMaxLoc(cv::abs(k - g), nullptr, &maxdiff);
    cv::minMaxLoc(g, nullptr, &maxg);
    // Tolerance: max |kernel difference| below the same fraction of the kernel's peak.
    EXPECT_LT(maxdiff, tol * maxg) << "maxdiff=" << maxdiff << " peak=" << maxg;
    std::printf("Abel sigma=%.1f: max |h - h_true| / h(0) = %.2e, max |K - G| / max G = %.2e\n", s, max_rel,
                maxdiff / maxg);
  }
}

TEST(AbelInversion, RegularisedInversionOfNoisyLsf) {
  std::mt19937_64 rng(99);
  SCOPED_TRACE("seed=99");
  std::normal_distribution<double> nd(0.0, 1.0);
  const double s = 2.0, dx = 0.25;
  const int n = 80;
  std::vector<double> lsf(n);
  const double l0 = 1.0 / (std::sqrt(2.0 * kPi) * s);
  for (int i = 0; i < n; ++i) {
    const double x = i * dx;
    lsf[static_cast<size_t>(i)] = l0 * std::exp(-0.5 * x * x / (s * s)) + 0.002 * l0 * nd(rng);
  }
  const auto h = etalon::InverseAbel(lsf, dx, 1e-3);
  ASSERT_EQ(h.size(), lsf.size());
  const double h0 = 1.0 / (2.0 * kPi * s * s);
  for (int k = 0; k < n; ++k) {
    const double r = k * dx;
    EXPECT_NEAR(h[static_cast<size_t>(k)], h0 * std::exp(-0.5 * r * r / (s * s)), 0.05 * h0) << k;
  }
  EXPECT_TRUE(etalon::InverseAbel({}, 0.25).empty());
  EXPECT_TRUE(etalon::InverseAbel({1.0, 0.5}, 0.0).empty());
}

}  // namespace
