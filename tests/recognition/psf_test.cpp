// Tests of PSF and noise estimation (Ivanov & Batrakov 1995, §6.2.4; slanted edge after ISO 12233).
// Every synthetic photo comes from a fixed seed, printed through SCOPED_TRACE when an assertion fails.
#include "etalon/recognition/psf.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// How the blur is applied to the synthetic photo.
//  Discrete: the 16x16-supersampled (antialiased) step is blurred on the pixel grid by cv::GaussianBlur,
//            i.e. exactly what etalon does to a rendered reference.
//  Optical:  the blur acts before the pixel integrates: each of the 16x16 subsamples takes the
//            analytically blurred step Phi(d / sigma), i.e. a continuous Gaussian optic, then the pixel.
enum class Blur { Discrete, Optical };

struct EdgeSpec {
  double angle_deg = 5.0;  // direction of the edge line, from +x towards +y
  double sigma = 1.0;      // Gaussian blur, px
  double noise = 2.0;      // additive Gaussian noise, 8-bit units
  bool flip = false;       // polarity
  std::uint64_t seed = 1;
  double dark = 60.0, bright = 190.0;
  int size = 256;
  Blur blur = Blur::Discrete;
};

std::string Describe(const EdgeSpec& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "seed=%llu angle=%.1f sigma=%.2f noise=%.1f flip=%d dark=%.0f bright=%.0f %s",
                static_cast<unsigned long long>(s.seed), s.angle_deg, s.sigma, s.noise, s.flip ? 1 : 0, s.dark,
                s.bright, s.blur == Blur::Discrete ? "discrete" : "optical");
  return buf;
}

// Coverage (0..1) of the bright half-plane over each pixel, supersampled 16x16, on a padded canvas so that
// the blur sees the edge continue past the photo's border; then Gaussian blur, crop.
cv::Mat RenderCoverage(int size, double angle_deg, double cx, double cy, bool flip, double sigma,
                       Blur blur = Blur::Discrete) {
  if (blur == Blur::Optical) {
    const double a = angle_deg * kPi / 180.0;
    const double nx = -std::sin(a) * (flip ? -1.0 : 1.0), ny = std::cos(a) * (flip ? -1.0 : 1.0);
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
  const int pad = static_cast<int>(std::ceil(4.0 * sigma)) + 4;
  const int n = size + 2 * pad;
  const double a = angle_deg * kPi / 180.0;
  const double nx = -std::sin(a) * (flip ? -1.0 : 1.0), ny = std::cos(a) * (flip ? -1.0 : 1.0);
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

// Levels + noise, rounded and saturated to 8 bits.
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

double AngleError(double a, double b) {
  double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

void ExpectFinite(const etalon::PsfEstimate& e) {
  EXPECT_TRUE(std::isfinite(e.gaussian_sigma_px));
  EXPECT_TRUE(std::isfinite(e.fit_residual_gaussian));
  EXPECT_TRUE(std::isfinite(e.fit_residual_measured));
  EXPECT_TRUE(std::isfinite(e.noise_sigma));
  EXPECT_TRUE(std::isfinite(e.edge_angle_deg));
  EXPECT_TRUE(std::isfinite(e.edge_contrast));
  EXPECT_TRUE(std::isfinite(e.psf.sigma_px));
  ASSERT_FALSE(e.psf.kernel.empty());
  EXPECT_EQ(e.psf.kernel.type(), CV_32F);
  EXPECT_EQ(e.psf.kernel.rows % 2, 1);
  EXPECT_EQ(e.psf.kernel.rows, e.psf.kernel.cols);
  EXPECT_TRUE(cv::checkRange(e.psf.kernel));
  EXPECT_NEAR(cv::sum(e.psf.kernel)[0], 1.0, 1e-4);
}

cv::Mat Outer(const cv::Mat& k) { return k * k.t(); }

// max |measured kernel - Gaussian kernel of the true sigma| / Gaussian peak, over the common support.
double MeasuredDeviation(const etalon::PsfEstimate& est, double sigma) {
  if (est.measured_kernel.empty()) return -1.0;
  const cv::Mat g = Outer(etalon::MakeGaussianKernel(sigma));
  const cv::Mat& m = est.measured_kernel;
  const int r = std::min(g.rows, m.rows) / 2;
  const cv::Mat a = m(cv::Rect(m.cols / 2 - r, m.rows / 2 - r, 2 * r + 1, 2 * r + 1));
  const cv::Mat b = g(cv::Rect(g.cols / 2 - r, g.rows / 2 - r, 2 * r + 1, 2 * r + 1));
  double maxdiff = 0, peak = 0;
  cv::minMaxLoc(cv::abs(a - b), nullptr, &maxdiff);
  cv::minMaxLoc(g, nullptr, &peak);
  return maxdiff / peak;
}

// ---------------------------------------------------------------------------------------------------------
// Acceptance: 4 angles x 4 blurs x 3 noise levels, both polarities, both ways of blurring; sigma within
// 10%, noise within 15%.
void RunAccuracyTable(Blur blur, std::uint64_t seed) {
  const std::vector<double> angles{5.0, 8.0, 30.0, 95.0};
  const std::vector<double> sigmas{0.7, 1.2, 2.0, 3.0};
  const std::vector<double> noises{1.0, 2.0, 4.0};
  struct Row {
    EdgeSpec spec;
    etalon::PsfEstimate est;
  };
  std::vector<Row> rows;
  int index = 0;
  for (double a : angles)
    for (double s : sigmas)
      for (double nz : noises) {
        EdgeSpec spec;
        spec.angle_deg = a;
        spec.sigma = s;
        spec.noise = nz;
        spec.flip = (index++ % 2) == 1;
        spec.seed = seed++;
        spec.blur = blur;
        rows.push_back({spec, etalon::EstimatePsf(RenderEdge(spec))});
      }
  std::printf(
      "\n%s blur\n angle  sigma noise flip | sigma_est  err%%  | noise_est  err%%  | angle_err  kind      res_g   "
      "res_m  meas_dev\n",
      blur == Blur::Discrete ? "Discrete (antialiased step, then cv::GaussianBlur)"
                             : "Optical (continuous Gaussian, then 16x16 pixel integration)");
  double worst_s = 0, worst_n = 0;
  for (const auto& r : rows) {
    const double es = 100.0 * (r.est.gaussian_sigma_px - r.spec.sigma) / r.spec.sigma;
    const double en = 100.0 * (r.est.noise_sigma - r.spec.noise) / r.spec.noise;
    worst_s = std::max(worst_s, std::abs(es));
    worst_n = std::max(worst_n, std::abs(en));
    std::printf("%6.1f %6.2f %5.1f %4d | %8.4f %+6.2f | %8.4f %+6.2f | %8.3f  %-8s %7.3f %7.3f %7.3f\n",
                r.spec.angle_deg, r.spec.sigma, r.spec.noise, r.spec.flip ? 1 : 0, r.est.gaussian_sigma_px, es,
                r.est.noise_sigma, en, AngleError(r.est.edge_angle_deg, r.spec.angle_deg),
                r.est.psf.kind == etalon::PsfModel::Kind::Gaussian ? "Gaussian" : "Measured",
                r.est.fit_residual_gaussian, r.est.fit_residual_measured, MeasuredDeviation(r.est, r.spec.sigma));
  }
  std::printf("worst |sigma error| = %.2f%%, worst |noise error| = %.2f%%\n", worst_s, worst_n);
  for (const auto& r : rows) {
    SCOPED_TRACE(Describe(r.spec));
    ASSERT_TRUE(r.est.edge_found);
    ExpectFinite(r.est);
    ASSERT_LE(std::abs(r.est.gaussian_sigma_px - r.spec.sigma), 0.10 * r.spec.sigma);
    ASSERT_LE(std::abs(r.est.noise_sigma - r.spec.noise), 0.15 * r.spec.noise);
    EXPECT_LE(AngleError(r.est.edge_angle_deg, r.spec.angle_deg), 0.3);
    EXPECT_NEAR(r.est.edge_contrast, r.spec.bright - r.spec.dark, 3.0);
    // A Gaussian blur must be recognised as Gaussian.
    EXPECT_EQ(r.est.psf.kind, etalon::PsfModel::Kind::Gaussian);
    EXPECT_NEAR(r.est.psf.sigma_px, r.est.gaussian_sigma_px, 1e-12);
    EXPECT_FALSE(r.est.edge_roi.empty());
    EXPECT_FALSE(r.est.flat_roi.empty());
  }
}

TEST(PsfEstimate, SlantedEdgeAccuracyTableDiscreteBlur) { RunAccuracyTable(Blur::Discrete, 20240601); }
TEST(PsfEstimate, SlantedEdgeAccuracyTableOpticalBlur) { RunAccuracyTable(Blur::Optical, 20250601); }

// Exactly axis-aligned edges give no sub-pixel phase diversity (only 1 of 4 bins fills) but must still work.
TEST(PsfEstimate, AxisAlignedEdges) {
  for (Blur blur : {Blur::Discrete, Blur::Optical})
    for (double a : {0.0, 90.0}) {
      for (double s : {0.7, 1.5}) {
        EdgeSpec spec;
        spec.angle_deg = a;
        spec.sigma = s;
        spec.noise = 2.0;
        spec.blur = blur;
        spec.seed = 77 + static_cast<std::uint64_t>(a + 10 * s);
        SCOPED_TRACE(Describe(spec));
        const auto est = etalon::EstimatePsf(RenderEdge(spec));
        ASSERT_TRUE(est.edge_found);
        ExpectFinite(est);
        // Discrete blur of an exactly axis-aligned edge: the ESF is seen at one sub-pixel phase only, where the
        // grid blur's piecewise-linear ESF and a continuous one differ; allow 20% at 0.7 px there.
        const double tol = blur == Blur::Discrete && s < 1.0 ? 0.20 : 0.10;
        EXPECT_LE(std::abs(est.gaussian_sigma_px - s), tol * s) << est.gaussian_sigma_px;
        EXPECT_LE(AngleError(est.edge_angle_deg, a), 0.3);
        std::printf("axis-aligned %s angle %.0f sigma %.2f -> %.4f (%+.1f%%)\n",
                    blur == Blur::Discrete ? "discrete" : "optical", a, s, est.gaussian_sigma_px,
                    100.0 * (est.gaussian_sigma_px - s) / s);
      }
    }
}

TEST(PsfEstimate, TinyAndHugeSigma) {
  {
    EdgeSpec spec;
    spec.angle_deg = 6.0;
    spec.sigma = 0.3;
    spec.noise = 1.0;
    spec.seed = 301;
    // Optical: a sampled 0.3 px Gaussian on the pixel grid would only blur by 0.09 px (see Kernels tests).
    spec.blur = Blur::Optical;
    SCOPED_TRACE(Describe(spec));
    const auto est = etalon::EstimatePsf(RenderEdge(spec));
    ASSERT_TRUE(est.edge_found);
    ExpectFinite(est);
    // Below half a pixel the ESF is dominated by the pixel aperture; sigma is still resolved.
    EXPECT_LE(std::abs(est.gaussian_sigma_px - 0.3), 0.06) << est.gaussian_sigma_px;
    std::printf("tiny: sigma 0.3 -> %.4f\n", est.gaussian_sigma_px);
    EXPECT_LE(est.psf.kernel.rows, 5);
  }
  {
    EdgeSpec spec;
    spec.angle_deg = 12.0;
    spec.sigma = 10.0;
    spec.noise = 2.0;
    spec.seed = 1001;
    SCOPED_TRACE(Describe(spec));
    const auto est = etalon::EstimatePsf(RenderEdge(spec));
    ASSERT_TRUE(est.edge_found);
    ExpectFinite(est);
    EXPECT_LE(std::abs(est.gaussian_sigma_px - 10.0), 0.5) << est.gaussian_sigma_px;
    std::printf("huge: sigma 10 -> %.4f\n", est.gaussian_sigma_px);
    EXPECT_LE(std::abs(est.noise_sigma - 2.0), 0.3);
  }
}

TEST(PsfEstimate, NoEdgeGivesNoEdge) {
  std::mt19937_64 rng(4242);
  SCOPED_TRACE("seed=4242");
  cv::Mat flat(200, 240, CV_32F, cv::Scalar(120.0));
  const cv::Mat noisy = Quantise8(cv::Mat::zeros(200, 240, CV_32F), 120.0, 120.0, 3.0, rng);
  auto est = etalon::EstimatePsf(noisy);
  EXPECT_FALSE(est.edge_found);
  ExpectFinite(est);
  EXPECT_NEAR(est.noise_sigma, 3.0, 0.45);
  EXPECT_EQ(est.gaussian_sigma_px, 0.0);
  // A smooth illumination ramp with noise is not an edge either.
  cv::Mat ramp(200, 240, CV_32F);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = static_cast<float>(x) / 239.0f;
  est = etalon::EstimatePsf(Quantise8(ramp, 80.0, 160.0, 2.0, rng));
  EXPECT_FALSE(est.edge_found);
  ExpectFinite(est);
  EXPECT_NEAR(est.noise_sigma, 2.0, 0.3);
}

TEST(PsfEstimate, FlatPhoto) {
  for (int type : {CV_8UC1, CV_16UC1, CV_32FC1, CV_8UC3}) {
    SCOPED_TRACE(type);
    const cv::Mat flat(128, 160, type, cv::Scalar::all(100));
    const auto est = etalon::EstimatePsf(flat);
    EXPECT_FALSE(est.edge_found);
    ExpectFinite(est);
    EXPECT_EQ(est.noise_sigma, 0.0);
    EXPECT_EQ(etalon::EstimateNoiseSigma(flat), 0.0);
  }
}

// Overexposed edge: the bright side would be 320 and is clipped at 255 (and the noise with it).
TEST(PsfEstimate, SaturatedEdge) {
  for (double bright : {320.0, 255.0}) {
    EdgeSpec spec;
    spec.angle_deg = 7.0;
    spec.sigma = 1.5;
    spec.noise = 2.0;
    spec.dark = bright > 300 ? 40.0 : 0.0;
    spec.bright = bright;
    spec.seed = 555 + static_cast<std::uint64_t>(bright);
    SCOPED_TRACE(Describe(spec));
    const auto est = etalon::EstimatePsf(RenderEdge(spec));
    ASSERT_TRUE(est.edge_found);
    ExpectFinite(est);
    EXPECT_LE(std::abs(est.gaussian_sigma_px - 1.5), 0.15) << est.gaussian_sigma_px;
    EXPECT_LE(AngleError(est.edge_angle_deg, 7.0), 0.3);
    EXPECT_LE(std::abs(est.noise_sigma - 2.0), 0.3) << est.noise_sigma;
    std::printf("saturated %.0f/%.0f: sigma 1.5 -> %.4f, noise 2 -> %.4f\n", spec.dark, spec.bright,
                est.gaussian_sigma_px, est.noise_sigma);
  }
}

// The same photo in 16-bit, float and colour: sigma unchanged, noise in the photo's own units.
TEST(PsfEstimate, DepthsAndChannels) {
  EdgeSpec spec;
  spec.angle_deg = 33.0;
  spec.sigma = 1.6;
  spec.noise = 2.0;
  spec.seed = 909;
  SCOPED_TRACE(Describe(spec));
  const cv::Mat p8 = RenderEdge(spec);
  cv::Mat p16, p32, pc;
  p8.convertTo(p16, CV_16U, 257.0);
  p8.convertTo(p32, CV_32F, 1.0 / 255.0);
  cv::cvtColor(p8, pc, cv::COLOR_GRAY2BGR);
  const auto e8 = etalon::EstimatePsf(p8);
  const auto e16 = etalon::EstimatePsf(p16);
  const auto e32 = etalon::EstimatePsf(p32);
  const auto ec = etalon::EstimatePsf(pc);
  for (const auto* e : {&e8, &e16, &e32, &ec}) {
    ASSERT_TRUE(e->edge_found);
    ExpectFinite(*e);
    EXPECT_NEAR(e->gaussian_sigma_px, e8.gaussian_sigma_px, 1e-3);
    EXPECT_LE(std::abs(e->gaussian_sigma_px - 1.6), 0.16);
  }
  EXPECT_NEAR(e16.noise_sigma, 257.0 * e8.noise_sigma, 1e-3 * e16.noise_sigma);
  EXPECT_NEAR(e32.noise_sigma, e8.noise_sigma / 255.0, 1e-3 * e32.noise_sigma);
  EXPECT_NEAR(ec.noise_sigma, e8.noise_sigma, 1e-3 * e8.noise_sigma);
}

// A bright rectangle: four edges. Automatic mode must pick one and stay clear of the others; an ROI
// around one chosen edge must measure that one.
TEST(PsfEstimate, ObjectWithSeveralEdgesAndRoi) {
  const double sigma = 1.4;
  std::mt19937_64 rng(31337);
  SCOPED_TRACE("seed=31337");
  // Rotated rectangle rendered as the intersection of four half-planes, supersampled 16x16.
  const int size = 256, pad = 12, n = size + 2 * pad;
  const double rot = 4.0 * kPi / 180.0, c0 = 127.3, c1 = 129.1, hx = 70.0, hy = 50.0;
  cv::Mat cov(n, n, CV_32F);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      int in = 0;
      for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) {
          const double sx = x - pad - 0.5 + (j + 0.5) / 16.0 - c0, sy = y - pad - 0.5 + (i + 0.5) / 16.0 - c1;
          const double u = std::cos(rot) * sx + std::sin(rot) * sy, v = -std::sin(rot) * sx + std::cos(rot) * sy;
          if (std::abs(u) < hx && std::abs(v) < hy) ++in;
        }
      cov.at<float>(y, x) = static_cast<float>(in / 256.0);
    }
  cv::Mat blurred;
  cv::GaussianBlur(cov, blurred, cv::Size(13, 13), sigma, sigma, cv::BORDER_REPLICATE);
  const cv::Mat photo = Quantise8(blurred(cv::Rect(pad, pad, size, size)).clone(), 50.0, 200.0, 2.0, rng);
  const auto est = etalon::EstimatePsf(photo);
  ASSERT_TRUE(est.edge_found);
  ExpectFinite(est);
  EXPECT_LE(std::abs(est.gaussian_sigma_px - sigma), 0.10 * sigma) << est.gaussian_sigma_px;
  EXPECT_TRUE(AngleError(est.edge_angle_deg, 4.0) < 0.5 || AngleError(est.edge_angle_deg, 94.0) < 0.5)
      << est.edge_angle_deg;
  // ROI around the left (near-vertical) side: x ~ 127.3 - 70 = 57.
  const auto er = etalon::EstimatePsf(photo, cv::Rect(35, 90, 45, 80));
  ASSERT_TRUE(er.edge_found);
  ExpectFinite(er);
  EXPECT_LE(std::abs(er.gaussian_sigma_px - sigma), 0.10 * sigma) << er.gaussian_sigma_px;
  EXPECT_LT(AngleError(er.edge_angle_deg, 94.0), 0.7) << er.edge_angle_deg;
  EXPECT_TRUE((er.edge_roi & cv::Rect(35, 90, 45, 80)) == er.edge_roi);
}

// A defocus (pillbox) blur is not Gaussian: the measured, Abel-inverted PSF must win and look like a disc.
TEST(PsfEstimate, PillboxBlurPicksMeasuredPsf) {
  const double radius = 3.0;
  std::mt19937_64 rng(8080);
  SCOPED_TRACE("seed=8080");
  // Optical defocus: each of the pixel's 16x16 subsamples sees the step blurred by a uniform disc, whose
  // edge response is the disc's area left of the subsample: (R^2 acos(-d/R) + d sqrt(R^2 - d^2)) / (pi R^2).
  const int size = 256;
  const double a = 8.0 * kPi / 180.0, nx = -std::sin(a), ny = std::cos(a), cx = 127.8, cy = 127.3;
  cv::Mat cov(size, size, CV_32F);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double v = 0;
      for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) {
          const double d = nx * (x - 0.5 + (j + 0.5) / 16.0 - cx) + ny * (y - 0.5 + (i + 0.5) / 16.0 - cy);
          if (d >= radius) {
            v += 1.0;
          } else if (d > -radius) {
            v += (radius * radius * std::acos(-d / radius) + d * std::sqrt(radius * radius - d * d)) /
                 (kPi * radius * radius);
          }
        }
      cov.at<float>(y, x) = static_cast<float>(v / 256.0);
    }
  const cv::Mat photo = Quantise8(cov, 60.0, 190.0, 1.0, rng);
  const auto est = etalon::EstimatePsf(photo);
  ASSERT_TRUE(est.edge_found);
  ExpectFinite(est);
  EXPECT_EQ(est.psf.kind, etalon::PsfModel::Kind::Measured);
  EXPECT_LT(est.fit_residual_measured, 0.5 * est.fit_residual_gaussian);
  const cv::Mat& k = est.psf.kernel;
  const int c = k.rows / 2;
  double inside = 0;
  for (int i = 0; i < k.rows; ++i)
    for (int j = 0; j < k.cols; ++j)
      if (std::hypot(i - c, j - c) <= radius + 0.5) inside += static_cast<double>(k.at<float>(i, j));
  EXPECT_GT(inside, 0.9);
  // Flat top: the value 2 px from the centre is close to the centre value (a Gaussian of the same
  // second moment, sigma 1.5, would drop to 41%).
  const double ratio = static_cast<double>(k.at<float>(c, c + 2)) / static_cast<double>(k.at<float>(c, c));
  EXPECT_GT(ratio, 0.75) << ratio;
  EXPECT_LT(ratio, 1.3) << ratio;
  // Nothing beyond the rim: mass farther than R + 1.5 px is small.
  double outside = 0;
  for (int i = 0; i < k.rows; ++i)
    for (int j = 0; j < k.cols; ++j)
      if (std::hypot(i - c, j - c) > radius + 1.5) outside += static_cast<double>(k.at<float>(i, j));
  EXPECT_LT(outside, 0.03);
  std::printf("pillbox r=3: sigma_g=%.3f res_g=%.3f res_m=%.3f kernel %dx%d, k(2)/k(0)=%.3f, mass(r<=3.5)=%.3f\n",
              est.gaussian_sigma_px, est.fit_residual_gaussian, est.fit_residual_measured, k.rows, k.cols, ratio,
              inside);
}

// Noise estimation must not be fooled by texture and edges filling most of the picture.
TEST(NoiseSigma, RobustToTextureAndEdges) {
  std::mt19937_64 rng(2718);
  SCOPED_TRACE("seed=2718");
  std::normal_distribution<double> nd(0.0, 1.0);
  cv::Mat img(256, 256, CV_32F);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      double v = 100.0 + 0.1 * x - 0.05 * y;                            // shading: the plane fit absorbs it
      if (x < 200) v += 40.0 * std::sin(0.7 * x) * std::cos(0.45 * y);  // texture over 78% of the picture
      if ((x / 23 + y / 31) % 2 == 0 && x < 200) v += 60.0;             // and a checkerboard of edges
      img.at<float>(y, x) = static_cast<float>(v + 3.0 * nd(rng));
    }
  cv::Rect where;
  const double s = etalon::EstimateNoiseSigma(img, &where);
  EXPECT_NEAR(s, 3.0, 0.3);
  EXPECT_GE(where.x, 192);
  // Noise-only picture: essentially unbiased (pooled over all tiles).
  cv::Mat pure(256, 256, CV_32F);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) pure.at<float>(y, x) = static_cast<float>(5.0 * nd(rng));
  EXPECT_NEAR(etalon::EstimateNoiseSigma(pure), 5.0, 0.1);
}

// ---------------------------------------------------------------------------------------------------------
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
    const cv::Mat g = Outer(etalon::MakeGaussianKernel(s));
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

// ---------------------------------------------------------------------------------------------------------
TEST(Kernels, SumToOneOddSizeAndRadius) {
  for (double s : {0.0, 0.1, 0.3, 0.7, 1.0, 2.5, 10.0}) {
    SCOPED_TRACE(s);
    const cv::Mat k = etalon::MakeGaussianKernel(s);
    EXPECT_EQ(k.type(), CV_32F);
    EXPECT_EQ(k.cols, 1);
    const int r = std::max(1, static_cast<int>(std::ceil(3.5 * s)));
    EXPECT_EQ(k.rows, 2 * r + 1);
    EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-6);
    const auto psf = etalon::MakeGaussianPsf(s);
    EXPECT_EQ(psf.kernel.rows, 2 * r + 1);
    EXPECT_EQ(psf.kernel.cols, 2 * r + 1);
    EXPECT_NEAR(cv::sum(psf.kernel)[0], 1.0, 1e-5);
  }
  // The discrete kernel's variance is sigma^2 (for small sigma, plain point samples would fall far short);
  // the truncation at 3.5 sigma costs up to 0.4% of it.
  for (double s : {0.2, 0.3, 0.5, 0.7, 1.0, 2.0, 4.0}) {
    const cv::Mat k = etalon::MakeGaussianKernel(s);
    double var = 0;
    for (int i = 0; i < k.rows; ++i) var += static_cast<double>(k.at<float>(i, 0)) * std::pow(i - k.rows / 2, 2.0);
    EXPECT_NEAR(var, s * s, 5e-3 * s * s + 1e-6) << s;
  }
  const cv::Mat kr = etalon::KernelFromRadialProfile({1.0, 0.8, 0.4, 0.1}, 0.5);
  EXPECT_EQ(kr.rows % 2, 1);
  EXPECT_NEAR(cv::sum(kr)[0], 1.0, 1e-6);
  EXPECT_NEAR(cv::sum(etalon::MakeGaussianKernel(std::nan("")))[0], 1.0, 1e-6);
}

TEST(Blur, ConstantImageStaysConstant) {
  const cv::Mat img(64, 80, CV_32F, cv::Scalar(123.25));
  etalon::PsfModel m = etalon::MakeGaussianPsf(2.3);
  for (int pass = 0; pass < 2; ++pass) {
    const cv::Mat out = etalon::BlurWithPsf(img, m);
    ASSERT_EQ(out.size(), img.size());
    ASSERT_EQ(out.type(), CV_32F);
    double mn, mx;
    cv::minMaxLoc(out, &mn, &mx);
    EXPECT_NEAR(mn, 123.25, 1e-3);
    EXPECT_NEAR(mx, 123.25, 1e-3);
    m.kind = etalon::PsfModel::Kind::Measured;
    m.kernel = etalon::KernelFromRadialProfile({1.0, 0.9, 0.5, 0.2, 0.05}, 0.7);
  }
}

TEST(Blur, SeparableMatchesFullKernelAndConvolutionOrientation) {
  cv::Mat img(96, 128, CV_32F);
  cv::RNG rng(1234);
  rng.fill(img, cv::RNG::UNIFORM, 0.0, 255.0);
  const etalon::PsfModel g = etalon::MakeGaussianPsf(1.7);
  etalon::PsfModel full = g;
  full.kind = etalon::PsfModel::Kind::Measured;
  const cv::Mat a = etalon::BlurWithPsf(img, g), b = etalon::BlurWithPsf(img, full);
  double maxdiff;
  cv::minMaxLoc(cv::abs(a - b), nullptr, &maxdiff);
  EXPECT_LT(maxdiff, 1e-3);
  // Convolution, not correlation: a delta reproduces an asymmetric kernel unflipped.
  cv::Mat delta = cv::Mat::zeros(15, 15, CV_32F);
  delta.at<float>(7, 7) = 1.0f;
  etalon::PsfModel asym;
  asym.kind = etalon::PsfModel::Kind::Measured;
  asym.kernel = (cv::Mat_<float>(3, 3) << 0.0f, 0.5f, 0.0f, 0.0f, 0.2f, 0.3f, 0.0f, 0.0f, 0.0f);
  const cv::Mat out = etalon::BlurWithPsf(delta, asym);
  EXPECT_NEAR(static_cast<double>(out.at<float>(6, 7)), 0.5, 1e-6);
  EXPECT_NEAR(static_cast<double>(out.at<float>(7, 8)), 0.3, 1e-6);
  EXPECT_NEAR(static_cast<double>(out.at<float>(7, 7)), 0.2, 1e-6);
  // Other depths and channels are accepted and come back as float of the same shape.
  const cv::Mat c8(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat oc = etalon::BlurWithPsf(c8, g);
  EXPECT_EQ(oc.type(), CV_32FC3);
  EXPECT_NEAR(oc.at<cv::Vec3f>(10, 15)[2], 30.0f, 1e-3f);
}

// The measured PSF of a Gaussian edge (forced through the same code path as any PSF) must resemble the
// Gaussian kernel: blurring a test pattern by either gives nearly the same picture.
TEST(PsfEstimate, MeasuredKernelOfGaussianEdgeResemblesGaussian) {
  EdgeSpec spec;
  spec.angle_deg = 9.0;
  spec.sigma = 2.0;
  spec.noise = 1.0;
  spec.seed = 4711;
  spec.blur = Blur::Optical;
  SCOPED_TRACE(Describe(spec));
  const auto est = etalon::EstimatePsf(RenderEdge(spec));
  ASSERT_TRUE(est.edge_found);
  EXPECT_EQ(est.psf.kind, etalon::PsfModel::Kind::Gaussian);
  // The measured model has more freedom: its residual is at most the Gaussian one, up to the smoothing.
  EXPECT_LE(est.fit_residual_measured, est.fit_residual_gaussian * 1.2 + 0.05);
  ASSERT_FALSE(est.measured_kernel.empty());
  const cv::Mat g = Outer(etalon::MakeGaussianKernel(spec.sigma));
  const int r = std::min(g.rows, est.measured_kernel.rows) / 2;
  const cv::Mat a = est.measured_kernel(
      cv::Rect(est.measured_kernel.cols / 2 - r, est.measured_kernel.rows / 2 - r, 2 * r + 1, 2 * r + 1));
  const cv::Mat b = g(cv::Rect(g.cols / 2 - r, g.rows / 2 - r, 2 * r + 1, 2 * r + 1));
  double maxdiff = 0, peak = 0;
  cv::minMaxLoc(cv::abs(a - b), nullptr, &maxdiff);
  cv::minMaxLoc(b, nullptr, &peak);
  // Tolerance: 12% of the peak, for a kernel measured from a noisy 8-bit photo.
  EXPECT_LT(maxdiff, 0.12 * peak) << maxdiff << " vs peak " << peak;
  std::printf("measured kernel of sigma=2 edge: max |K_meas - K_gauss| / peak = %.3f\n", maxdiff / peak);
}

TEST(PsfEstimate, RejectsBadInput) {
  EXPECT_THROW(etalon::EstimatePsf(cv::Mat()), std::exception);
  const cv::Mat two(10, 10, CV_8UC2, cv::Scalar(1, 2));
  EXPECT_THROW(etalon::EstimatePsf(two), std::exception);
  const cv::Mat ok(64, 64, CV_8U, cv::Scalar(5));
  EXPECT_THROW(etalon::EstimatePsf(ok, cv::Rect(100, 100, 10, 10)), std::exception);
  const auto small = etalon::EstimatePsf(ok, cv::Rect(0, 0, 5, 5));
  EXPECT_FALSE(small.edge_found);
  EXPECT_EQ(etalon::EstimateNoiseSigma(cv::Mat()), 0.0);
}

// Degenerate sizes and non-finite pixels: no crash, nothing non-finite comes out.
TEST(PsfEstimate, TinyImagesAndNonFinitePixels) {
  for (int n : {1, 2, 3, 5, 11, 17, 24}) {
    SCOPED_TRACE(n);
    cv::Mat img(n, n + 1, CV_8U);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(x < n / 2 ? 40 : 200);
    const auto est = etalon::EstimatePsf(img);
    ExpectFinite(est);
    EXPECT_TRUE(std::isfinite(etalon::EstimateNoiseSigma(img)));
  }
  EdgeSpec spec;
  spec.angle_deg = 21.0;
  spec.sigma = 1.3;
  spec.seed = 6006;
  SCOPED_TRACE(Describe(spec));
  cv::Mat f;
  RenderEdge(spec).convertTo(f, CV_32F);
  f.at<float>(10, 10) = std::numeric_limits<float>::quiet_NaN();
  f.at<float>(200, 30) = std::numeric_limits<float>::infinity();
  const auto est = etalon::EstimatePsf(f);
  ASSERT_TRUE(est.edge_found);
  ExpectFinite(est);
  EXPECT_LE(std::abs(est.gaussian_sigma_px - 1.3), 0.13);
}

}  // namespace
