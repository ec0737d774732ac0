// Tests of PSF estimation (Ivanov & Batrakov 1995, §6.2.4; slanted edge after ISO 12233).
// Every synthetic photo comes from a fixed seed, printed through SCOPED_TRACE when an assertion fails.
#include "etalon/recognition/psf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "edge_photo.h"
#include "etalon/core/math.h"
#include "etalon/recognition/noise.h"

namespace {

using etalon::kPi;
using etalon::test::Blur;
using etalon::test::Describe;
using etalon::test::EdgeSpec;
using etalon::test::Quantise8;
using etalon::test::RenderEdge;

double AngleError(double a, double b) {
  double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

void ExpectFinite(const etalon::PsfEstimate& e) {
  EXPECT_TRUE(std::isfinite(e.gaussianSigma_px));
  EXPECT_TRUE(std::isfinite(e.fitResidualGaussian));
  EXPECT_TRUE(std::isfinite(e.fitResidualMeasured));
  EXPECT_TRUE(std::isfinite(e.noiseSigma));
  EXPECT_TRUE(std::isfinite(e.edgeAngle_deg));
  EXPECT_TRUE(std::isfinite(e.edgeContrast));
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
  if (est.measuredKernel.empty()) return -1.0;
  const cv::Mat g = Outer(etalon::MakeGaussianKernel(sigma));
  const cv::Mat& m = est.measuredKernel;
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
      blur == Blur::kDiscrete ? "Discrete (antialiased step, then cv::GaussianBlur)"
                              : "Optical (continuous Gaussian, then 16x16 pixel integration)");
  double worst_s = 0, worst_n = 0;
  for (const auto& r : rows) {
    const double es = 100.0 * (r.est.gaussianSigma_px - r.spec.sigma) / r.spec.sigma;
    const double en = 100.0 * (r.est.noiseSigma - r.spec.noise) / r.spec.noise;
    worst_s = std::max(worst_s, std::abs(es));
    worst_n = std::max(worst_n, std::abs(en));
    std::printf("%6.1f %6.2f %5.1f %4d | %8.4f %+6.2f | %8.4f %+6.2f | %8.3f  %-8s %7.3f %7.3f %7.3f\n",
                r.spec.angle_deg, r.spec.sigma, r.spec.noise, r.spec.flip ? 1 : 0, r.est.gaussianSigma_px, es,
                r.est.noiseSigma, en, AngleError(r.est.edgeAngle_deg, r.spec.angle_deg),
                r.est.psf.kind == etalon::PsfModel::Kind::kGaussian ? "Gaussian" : "Measured",
                r.est.fitResidualGaussian, r.est.fitResidualMeasured, MeasuredDeviation(r.est, r.spec.sigma));
  }
  std::printf("worst |sigma error| = %.2f%%, worst |noise error| = %.2f%%\n", worst_s, worst_n);
  for (const auto& r : rows) {
    SCOPED_TRACE(Describe(r.spec));
    ASSERT_TRUE(r.est.edgeFound);
    ExpectFinite(r.est);
    ASSERT_LE(std::abs(r.est.gaussianSigma_px - r.spec.sigma), 0.10 * r.spec.sigma);
    ASSERT_LE(std::abs(r.est.noiseSigma - r.spec.noise), 0.15 * r.spec.noise);
    EXPECT_LE(AngleError(r.est.edgeAngle_deg, r.spec.angle_deg), 0.3);
    EXPECT_NEAR(r.est.edgeContrast, r.spec.bright - r.spec.dark, 3.0);
    // A Gaussian blur must be recognised as Gaussian.
    EXPECT_EQ(r.est.psf.kind, etalon::PsfModel::Kind::kGaussian);
    EXPECT_NEAR(r.est.psf.sigma_px, r.est.gaussianSigma_px, 1e-12);
    EXPECT_FALSE(r.est.edgeRoi.empty());
    EXPECT_FALSE(r.est.flatRoi.empty());
  }
}

TEST(PsfEstimate, SlantedEdgeAccuracyTableDiscreteBlur) { RunAccuracyTable(Blur::kDiscrete, 20240601); }
TEST(PsfEstimate, SlantedEdgeAccuracyTableOpticalBlur) { RunAccuracyTable(Blur::kOptical, 20250601); }

// Exactly axis-aligned edges give no sub-pixel phase diversity (only 1 of 4 bins fills) but must still work.
TEST(PsfEstimate, AxisAlignedEdges) {
  for (Blur blur : {Blur::kDiscrete, Blur::kOptical})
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
        ASSERT_TRUE(est.edgeFound);
        ExpectFinite(est);
        // Discrete blur of an exactly axis-aligned edge: the ESF is seen at one sub-pixel phase only, where the
        // grid blur's piecewise-linear ESF and a continuous one differ; allow 20% at 0.7 px there.
        const double tol = blur == Blur::kDiscrete && s < 1.0 ? 0.20 : 0.10;
        EXPECT_LE(std::abs(est.gaussianSigma_px - s), tol * s) << est.gaussianSigma_px;
        EXPECT_LE(AngleError(est.edgeAngle_deg, a), 0.3);
        std::printf("axis-aligned %s angle %.0f sigma %.2f -> %.4f (%+.1f%%)\n",
                    blur == Blur::kDiscrete ? "discrete" : "optical", a, s, est.gaussianSigma_px,
                    100.0 * (est.gaussianSigma_px - s) / s);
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
    spec.blur = Blur::kOptical;
    SCOPED_TRACE(Describe(spec));
    const auto est = etalon::EstimatePsf(RenderEdge(spec));
    ASSERT_TRUE(est.edgeFound);
    ExpectFinite(est);
    // Below half a pixel the ESF is dominated by the pixel aperture; sigma is still resolved.
    EXPECT_LE(std::abs(est.gaussianSigma_px - 0.3), 0.06) << est.gaussianSigma_px;
    std::printf("tiny: sigma 0.3 -> %.4f\n", est.gaussianSigma_px);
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
    ASSERT_TRUE(est.edgeFound);
    ExpectFinite(est);
    EXPECT_LE(std::abs(est.gaussianSigma_px - 10.0), 0.5) << est.gaussianSigma_px;
    std::printf("huge: sigma 10 -> %.4f\n", est.gaussianSigma_px);
    EXPECT_LE(std::abs(est.noiseSigma - 2.0), 0.3);
  }
}

TEST(PsfEstimate, NoEdgeGivesNoEdge) {
  std::mt19937_64 rng(4242);
  SCOPED_TRACE("seed=4242");
  cv::Mat flat(200, 240, CV_32F, cv::Scalar(120.0));
  const cv::Mat noisy = Quantise8(cv::Mat::zeros(200, 240, CV_32F), 120.0, 120.0, 3.0, rng);
  auto est = etalon::EstimatePsf(noisy);
  EXPECT_FALSE(est.edgeFound);
  ExpectFinite(est);
  EXPECT_NEAR(est.noiseSigma, 3.0, 0.45);
  EXPECT_EQ(est.gaussianSigma_px, 0.0);
  // A smooth illumination ramp with noise is not an edge either.
  cv::Mat ramp(200, 240, CV_32F);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = static_cast<float>(x) / 239.0f;
  est = etalon::EstimatePsf(Quantise8(ramp, 80.0, 160.0, 2.0, rng));
  EXPECT_FALSE(est.edgeFound);
  ExpectFinite(est);
  EXPECT_NEAR(est.noiseSigma, 2.0, 0.3);
}

TEST(PsfEstimate, FlatPhoto) {
  for (int type : {CV_8UC1, CV_16UC1, CV_32FC1, CV_8UC3}) {
    SCOPED_TRACE(type);
    const cv::Mat flat(128, 160, type, cv::Scalar::all(100));
    const auto est = etalon::EstimatePsf(flat);
    EXPECT_FALSE(est.edgeFound);
    ExpectFinite(est);
    EXPECT_EQ(est.noiseSigma, 0.0);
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
    ASSERT_TRUE(est.edgeFound);
    ExpectFinite(est);
    EXPECT_LE(std::abs(est.gaussianSigma_px - 1.5), 0.15) << est.gaussianSigma_px;
    EXPECT_LE(AngleError(est.edgeAngle_deg, 7.0), 0.3);
    EXPECT_LE(std::abs(est.noiseSigma - 2.0), 0.3) << est.noiseSigma;
    std::printf("saturated %.0f/%.0f: sigma 1.5 -> %.4f, noise 2 -> %.4f\n", spec.dark, spec.bright,
                est.gaussianSigma_px, est.noiseSigma);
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
    ASSERT_TRUE(e->edgeFound);
    ExpectFinite(*e);
    EXPECT_NEAR(e->gaussianSigma_px, e8.gaussianSigma_px, 1e-3);
    EXPECT_LE(std::abs(e->gaussianSigma_px - 1.6), 0.16);
  }
  EXPECT_NEAR(e16.noiseSigma, 257.0 * e8.noiseSigma, 1e-3 * e16.noiseSigma);
  EXPECT_NEAR(e32.noiseSigma, e8.noiseSigma / 255.0, 1e-3 * e32.noiseSigma);
  EXPECT_NEAR(ec.noiseSigma, e8.noiseSigma, 1e-3 * e8.noiseSigma);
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
  ASSERT_TRUE(est.edgeFound);
  ExpectFinite(est);
  EXPECT_LE(std::abs(est.gaussianSigma_px - sigma), 0.10 * sigma) << est.gaussianSigma_px;
  EXPECT_TRUE(AngleError(est.edgeAngle_deg, 4.0) < 0.5 || AngleError(est.edgeAngle_deg, 94.0) < 0.5)
      << est.edgeAngle_deg;
  // ROI around the left (near-vertical) side: x ~ 127.3 - 70 = 57.
  const auto er = etalon::EstimatePsf(photo, cv::Rect(35, 90, 45, 80));
  ASSERT_TRUE(er.edgeFound);
  ExpectFinite(er);
  EXPECT_LE(std::abs(er.gaussianSigma_px - sigma), 0.10 * sigma) << er.gaussianSigma_px;
  EXPECT_LT(AngleError(er.edgeAngle_deg, 94.0), 0.7) << er.edgeAngle_deg;
  EXPECT_TRUE((er.edgeRoi & cv::Rect(35, 90, 45, 80)) == er.edgeRoi);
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
  ASSERT_TRUE(est.edgeFound);
  ExpectFinite(est);
  EXPECT_EQ(est.psf.kind, etalon::PsfModel::Kind::kMeasured);
  EXPECT_LT(est.fitResidualMeasured, 0.5 * est.fitResidualGaussian);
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
              est.gaussianSigma_px, est.fitResidualGaussian, est.fitResidualMeasured, k.rows, k.cols, ratio, inside);
}

// The measured PSF of a Gaussian edge (forced through the same code path as any PSF) must resemble the
// Gaussian kernel: blurring a test pattern by either gives nearly the same picture.
TEST(PsfEstimate, MeasuredKernelOfGaussianEdgeResemblesGaussian) {
  EdgeSpec spec;
  spec.angle_deg = 9.0;
  spec.sigma = 2.0;
  spec.noise = 1.0;
  spec.seed = 4711;
  spec.blur = Blur::kOptical;
  SCOPED_TRACE(Describe(spec));
  const auto est = etalon::EstimatePsf(RenderEdge(spec));
  ASSERT_TRUE(est.edgeFound);
  EXPECT_EQ(est.psf.kind, etalon::PsfModel::Kind::kGaussian);
  // The measured model has more freedom: its residual is at most the Gaussian one, up to the smoothing.
  EXPECT_LE(est.fitResidualMeasured, est.fitResidualGaussian * 1.2 + 0.05);
  ASSERT_FALSE(est.measuredKernel.empty());
  const cv::Mat g = Outer(etalon::MakeGaussianKernel(spec.sigma));
  const int r = std::min(g.rows, est.measuredKernel.rows) / 2;
  const cv::Mat a = est.measuredKernel(
      cv::Rect(est.measuredKernel.cols / 2 - r, est.measuredKernel.rows / 2 - r, 2 * r + 1, 2 * r + 1));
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
  EXPECT_FALSE(small.edgeFound);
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
  ASSERT_TRUE(est.edgeFound);
  ExpectFinite(est);
  EXPECT_LE(std::abs(est.gaussianSigma_px - 1.3), 0.13);
}

}  // namespace
