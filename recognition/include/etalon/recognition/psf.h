// Point-spread function and noise of a photo, measured from the photo itself.
//
// Ivanov & Batrakov 1995, §6.2.4: a synthesised reference only correlates well with a photo when it is
// degraded the way the photo was, so the PSF is measured across a straight edge in the photo (the
// line-spread function, LSF), turned into the 2-D radially symmetric PSF by an Abel-type inversion and
// sampled on the image grid; the noise variance comes from a region of constant background.
// The edge measurement follows the slanted-edge method of ISO 12233 (per-line derivative centroids,
// line fit, projection onto the edge normal, 4x oversampled edge-spread function, ESF).
// The model and its kernels are in psf_model.h, the noise in noise.h, the Abel inversion in abel.h.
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

#include "etalon/recognition/psf_model.h"

namespace etalon {

struct PsfEstimate {
  PsfModel psf;                   // the chosen model (Gaussian unless the measured one fits clearly better)
  double gaussianSigma_px = 0.0;  // sigma of the Gaussian fitted to the ESF (0 when no edge)
  // RMS residual (photo units) of the photo's oversampled ESF against the ESF that the model's *kernel*
  // produces when applied, as etalon applies it, to an antialiased rendering of the edge. The model with
  // the clearly smaller residual is chosen (the Gaussian unless it is statistically inadequate).
  double fitResidualGaussian = 0.0;
  double fitResidualMeasured = 0.0;
  double noiseSigma = 0.0;     // noise standard deviation in photo units (0-255 for 8-bit)
  cv::Rect edgeRoi;            // bounding box of the pixels used for the ESF (empty when no edge)
  cv::Rect flatRoi;            // tile used as representative of the flat background
  double edgeAngle_deg = 0.0;  // direction of the edge line, degrees in [0,180), from +x towards +y
  double edgeContrast = 0.0;   // bright minus dark level across the edge (> 0), photo units
  cv::Mat measuredKernel;      // the Abel-inverted PSF's kernel even when psf is Gaussian (else empty)
  bool edgeFound = false;      // false: no usable straight edge; psf is then the identity (sigma 0)
};

// Measures the PSF from the dominant straight edge of `photo` (within `roi` when given) and the noise
// from its flattest region (EstimateNoiseSigma). photo: CV_8U, CV_16U or CV_32F; 1, 3 (BGR) or 4 (BGRA)
// channels; it is converted to grey float in the photo's own units. Throws InputError for an empty or
// unsupported photo.
PsfEstimate EstimatePsf(const cv::Mat& photo, std::optional<cv::Rect> roi = std::nullopt);

}  // namespace etalon
