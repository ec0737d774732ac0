// The one sampled Gaussian kernel of etalon, and separable blurring by it. It is the optics' blur of the
// synthetic photo chain, the PSF kernel the estimator reports (recognition's MakeGaussianKernel) and the
// blur of every reference at every pyramid level.
//
// The kernel is variance-matched: its discrete variance is sigma^2. Every sigma etalon blurs with is a
// continuous blur, or a variance budget: the PSF estimator measures sigma as the continuous Gaussian
// beyond the pixel aperture (§6.2.4, docs/psf.md), and a pyramid level's sigma is what is left of the
// photo's variance once the reference's own sampling aperture is counted (LevelSigma, NodeLevelSigma). A
// reference must therefore get the second moment sigma^2. Plain point samples of a narrow Gaussian fall
// far short of it (at sigma 0.3 the sampled kernel's variance is that of sigma 0.09; the coarse pyramid
// levels blur by 0.3-0.6 px), so below 1.5 px the sampled Gaussian's width is widened until the discrete
// variance is sigma^2. From 1.5 px on the taps are the plain sampled Gaussian exp(-i^2 / 2 sigma^2),
// normalised (the widening there would change them by < 1e-7).
#pragma once

#include <opencv2/core.hpp>

namespace etalon {

// Radius r of the kernel: max(1, ceil(3.5 sigma)) (99.95% of the 1-D mass), capped at 4096 so that absurd
// sigmas cannot exhaust memory; 0 (the identity) for sigma <= 1e-6, a blur no image shows, or not finite.
int GaussianKernelRadius(double sigma_px);

// The normalised, symmetric, variance-matched Gaussian: CV_64F column of size 2r+1, taps at the integer
// offsets -r..r. The identity {1} (size 1) when r is 0.
cv::Mat GaussianKernel1D(double sigma_px);

// Separable blur by GaussianKernel1D(sigma_px) (its CV_32F taps) along x and y, border replicated.
// image: any depth and channel count, converted to CV_32F; returns CV_32F of the same size and channels
// (a copy when r is 0; empty for an empty image).
cv::Mat GaussianBlur(const cv::Mat& image, double sigma_px);

}  // namespace etalon
