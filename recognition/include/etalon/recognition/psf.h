// Point-spread function and noise of a photo, measured from the photo itself, and blurring by that PSF.
//
// Ivanov & Batrakov 1995, §6.2.4: a synthesised reference only correlates well with a photo when it is
// degraded the way the photo was, so the PSF is measured across a straight edge in the photo (the
// line-spread function, LSF), turned into the 2-D radially symmetric PSF by an Abel-type inversion and
// sampled on the image grid; the noise variance comes from a region of constant background.
// The edge measurement follows the slanted-edge method of ISO 12233 (per-line derivative centroids,
// line fit, projection onto the edge normal, 4x oversampled edge-spread function, ESF).
//
// Conventions used throughout:
//  - Pixel (x = column, y = row) has its centre at (x, y) and covers [x-1/2, x+1/2] x [y-1/2, y+1/2].
//  - The PSF reported here is the blur *in addition to* the pixel's own square aperture: the estimator
//    models the aperture explicitly, because the renderer's supersampling already integrates over the
//    pixel, and a reference blurred by this PSF then matches the photo.
//  - Kernels are point samples of the PSF at pixel centres, normalised to sum 1, odd square size.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace etalon {

struct PsfModel {
  enum class Kind { Gaussian, Measured };
  Kind kind = Kind::Gaussian;
  // Gaussian: the sigma of the 2-D Gaussian (equal to the sigma of its LSF), in pixels.
  // Measured: the sigma of the best-fitting Gaussian, kept so that callers can always reason in sigma.
  double sigma_px = 0.0;
  // CV_32F, 2-D, odd square size, sums to 1. For Gaussian: outer product of MakeGaussianKernel(sigma_px).
  cv::Mat kernel;
};

struct PsfEstimate {
  PsfModel psf;                    // the chosen model (Gaussian unless the measured one fits clearly better)
  double gaussian_sigma_px = 0.0;  // sigma of the Gaussian fitted to the ESF (0 when no edge)
  // RMS residual (photo units) of the photo's oversampled ESF against the ESF that the model's *kernel*
  // produces when applied, as etalon applies it, to an antialiased rendering of the edge. The model with
  // the clearly smaller residual is chosen (the Gaussian unless it is statistically inadequate).
  double fit_residual_gaussian = 0.0;
  double fit_residual_measured = 0.0;
  double noise_sigma = 0.0;     // noise standard deviation in photo units (0-255 for 8-bit)
  cv::Rect edge_roi;            // bounding box of the pixels used for the ESF (empty when no edge)
  cv::Rect flat_roi;            // tile used as representative of the flat background
  double edge_angle_deg = 0.0;  // direction of the edge line, degrees in [0,180), from +x towards +y
  double edge_contrast = 0.0;   // bright minus dark level across the edge (> 0), photo units
  cv::Mat measured_kernel;      // the Abel-inverted PSF's kernel even when psf is Gaussian (else empty)
  bool edge_found = false;      // false: no usable straight edge; psf is then the identity (sigma 0)
};

// Measures the PSF from the dominant straight edge of `photo` (within `roi` when given) and the noise
// from its flattest region. photo: CV_8U, CV_16U or CV_32F; 1, 3 (BGR) or 4 (BGRA) channels; it is
// converted to grey float in the photo's own units. Throws InputError for an empty or unsupported photo.
PsfEstimate EstimatePsf(const cv::Mat& photo, std::optional<cv::Rect> roi = std::nullopt);

// Noise standard deviation of the flattest region: the image is tiled, a plane is fitted per tile and
// the residual standard deviation taken; the flat tiles are then selected robustly (see psf.cpp) so that
// edges, texture and clipped regions do not count. `where` (optional) receives a representative tile.
double EstimateNoiseSigma(const cv::Mat& grey, cv::Rect* where = nullptr);

// Sampled, normalised 1-D Gaussian: CV_32F column vector of size 2r+1, r = max(1, ceil(3.5 sigma)).
// Below ~0.7 px the sampled Gaussian is widened so that the discrete kernel's variance is sigma^2 (plain
// point samples at sigma 0.3 would only blur by 0.09 px); taps differ from the plain sampled Gaussian by
// < 1e-3 at 0.7 px and < 1e-7 from 1 px on. The 2-D Gaussian is separable: its kernel is k * k^T. sigma <= 0 (or not
// finite) gives the identity.
cv::Mat MakeGaussianKernel(double sigma_px);

// A Gaussian PsfModel with its 2-D kernel.
PsfModel MakeGaussianPsf(double sigma_px);

// Blurs by the PSF. image: any depth, any channel count (converted to CV_32F); returns CV_32F of the same
// size and channels. Gaussian: separable cv::sepFilter2D; Measured: cv::filter2D (true convolution).
// Border: replicate.
cv::Mat BlurWithPsf(const cv::Mat& image, const PsfModel& psf);

// Inverse Abel transform (§6.2.4's "Abel-type transformation"): radially symmetric profile h(r_k),
// r_k = k*dx, from the one-sided samples L(x_i), x_i = i*dx, of an even LSF that is zero beyond the last
// sample. h is taken piecewise linear in r; its exact Abel projection is matched at every x_i
// (upper-triangular system, "onion peeling" with linear shells). smoothing > 0 adds a Tikhonov penalty
// on second differences of h (regularised inversion for noisy LSFs). Returns an empty vector on bad input.
std::vector<double> InverseAbel(const std::vector<double>& lsf_half, double dx, double smoothing = 0.0);

// Samples a radial profile h(r_k = k*dr) (linear interpolation, zero beyond the last sample) at pixel
// centres into a normalised CV_32F kernel of size 2*radius_px+1. radius_px < 0: the radius enclosing
// 99.9% of the profile's volume, at least 1.
cv::Mat KernelFromRadialProfile(const std::vector<double>& h, double dr, int radius_px = -1);

}  // namespace etalon
