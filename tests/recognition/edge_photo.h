// Test support: synthetic photos of a straight edge, blurred by a known Gaussian, with noise and 8-bit
// quantisation, for the PSF estimator's tests. Every photo comes from a fixed seed (EdgeSpec::seed).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>

namespace etalon::test {

// How the blur is applied to the synthetic photo.
//  Discrete: the 16x16-supersampled (antialiased) step is blurred on the pixel grid by cv::GaussianBlur,
//            the plain sampled Gaussian: a grid blur like the one etalon gives a rendered reference (its
//            own kernel, core/gaussian.h, is the same from 1.5 px on and has the full variance below).
//  Optical:  the blur acts before the pixel integrates: each of the 16x16 subsamples takes the
//            analytically blurred step Phi(d / sigma), i.e. a continuous Gaussian optic, then the pixel.
enum class Blur { kDiscrete, kOptical };

struct EdgeSpec {
  double angle_deg = 5.0;  // direction of the edge line, from +x towards +y
  double sigma = 1.0;      // Gaussian blur, px
  double noise = 2.0;      // additive Gaussian noise, 8-bit units
  bool flip = false;       // polarity
  std::uint64_t seed = 1;
  double dark = 60.0, bright = 190.0;
  int size = 256;
  Blur blur = Blur::kDiscrete;
};

// The spec in one line, for SCOPED_TRACE.
std::string Describe(const EdgeSpec& s);

// Coverage (0..1) of the bright half-plane over each pixel of a size x size photo, the edge through
// (cx, cy), supersampled 16x16, blurred as `blur` says (Discrete: on a padded canvas so that the blur sees
// the edge continue past the photo's border, then cropped).
cv::Mat RenderCoverage(int size, double angle_deg, double cx, double cy, bool flip, double sigma,
                       Blur blur = Blur::kDiscrete);

// Levels + noise, rounded and saturated to 8 bits (CV_8U).
cv::Mat Quantise8(const cv::Mat& cov, double dark, double bright, double noise, std::mt19937_64& rng);

// The photo of the spec: the edge within 3 px of the centre, at an offset drawn from the seed.
cv::Mat RenderEdge(const EdgeSpec& s);

}  // namespace etalon::test
