// A point-spread function as etalon applies it: a Gaussian or a measured radial profile, sampled into a
// kernel on the image grid, and blurring by it (§6.2.4: the reference is degraded the way the photo was).
//
// Kernels are point samples of the PSF at pixel centres, normalised to sum 1, odd square size. The PSF is
// the blur *in addition to* the pixel's own square aperture (see psf.h).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace etalon {

struct PsfModel {
  enum class Kind { kGaussian, kMeasured };
  Kind kind = Kind::kGaussian;
  // Gaussian: the sigma of the 2-D Gaussian (equal to the sigma of its LSF), in pixels.
  // Measured: the sigma of the best-fitting Gaussian, kept so that callers can always reason in sigma.
  double sigma_px = 0.0;
  // CV_32F, 2-D, odd square size, sums to 1. For Gaussian: outer product of MakeGaussianKernel(sigma_px).
  cv::Mat kernel;
};

// The Gaussian PSF's 1-D kernel: etalon's one Gaussian, GaussianKernel1D of core/gaussian.h, as a CV_32F
// column of size 2r+1, r = max(1, ceil(3.5 sigma)). It is variance-matched (discrete variance sigma^2,
// since sigma is measured as a continuous blur): below 1.5 px the sampled Gaussian is widened (plain point
// samples at sigma 0.3 would only blur by 0.09 px); taps differ from the plain sampled Gaussian by < 1e-3
// at 0.7 px and < 1e-7 from 1 px on. The 2-D Gaussian is separable: its kernel is k * k^T. sigma <= 1e-6
// (or not finite) gives the identity, with 3 taps {0, 1, 0} like every PSF kernel of radius >= 1.
cv::Mat MakeGaussianKernel(double sigma_px);

// A Gaussian PsfModel with its 2-D kernel.
PsfModel MakeGaussianPsf(double sigma_px);

// Blurs by the PSF. image: any depth, any channel count (converted to CV_32F); returns CV_32F of the same
// size and channels. Gaussian: GaussianBlur of core/gaussian.h (separable); Measured: cv::filter2D (true
// convolution).
// Border: replicate.
cv::Mat BlurWithPsf(const cv::Mat& image, const PsfModel& psf);

// Samples a radial profile h(r_k = k*dr) (linear interpolation, zero beyond the last sample) at pixel
// centres into a normalised CV_32F kernel of size 2*radius_px+1. radius_px < 0: the radius enclosing
// 99.9% of the profile's volume, at least 1.
cv::Mat KernelFromRadialProfile(const std::vector<double>& h, double dr, int radius_px = -1);

}  // namespace etalon
