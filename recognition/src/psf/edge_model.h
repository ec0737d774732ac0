// The edge-spread model: a unit step seen through the pixel's square aperture, blurred by a Gaussian
// (EdgeModel) or not at all (ApertureStep), and the expected value of a clipped (saturated) pixel.
//
// A pixel integrates the blurred scene over its unit square; projected onto the edge normal n = (nx, ny)
// the square becomes the convolution of two boxes of widths p = |nx| and q = |ny| (a trapezoid). The ESF
// of a Gaussian PSF seen through that aperture is Phi(x/sigma) convolved with both boxes, which has a
// closed form through the antiderivatives of Phi (edge_model.cpp). Modelling the aperture is what lets
// sigma be the blur beyond the pixel (the variance the aperture adds, 1/12 px^2, would otherwise bias
// sigma = 0.7 px by 8%).
#pragma once

namespace etalon::psf {

// The pixel's square aperture projected on the edge normal: two boxes of widths p >= q, p^2 + q^2 = 1.
struct Aperture {
  double p = 1.0, q = 0.0;
};

Aperture MakeAperture(double nx, double ny);

// Unit step (0 -> 1) blurred by a Gaussian of sigma s and the pixel aperture, at distance x from the edge.
double EdgeModel(double x, double s, const Aperture& ap);

// Unit step seen through the pixel aperture alone (the renderer's antialiasing): the trapezoid CDF, i.e.
// EdgeModel with sigma -> 0.
double ApertureStep(double x, const Aperture& ap);

// Clipping (saturation) of a pixel whose unclipped value is Gaussian with mean mu and std s: the exact
// expectation of min(max(X, lo), hi). Used so that a saturated edge is not mistaken for a sharp one.
struct Clip {
  bool has_lo = false, has_hi = false;
  double lo = 0.0, hi = 0.0;
  double s = 1.0;  // per-pixel noise std used for the censoring
  double Apply(double mu) const;
};

}  // namespace etalon::psf
