// The measured PSF: the regularised inverse Abel transform solved on the ESF (§6.2.4's "Abel-type
// transformation", without differentiating noisy data twice).
//
// h(r) is piecewise constant on rings [(k-1/2) dr, (k+1/2) dr) (ring 0 a disc); the ESF of a uniform disc
// of radius R has the closed form
//   D_R(x) = x sqrt(R^2 - x^2) + R^2 asin(x/R) + pi R^2 / 2   for |x| < R,
// (the area of the disc left of x), so the forward operator "Abel projection, integration to the ESF, pixel
// aperture" is exact and linear in the ring values. Fitting it to the ESF with a smoothness penalty is the
// Abel inversion of the LSF; see docs/psf.md.
#pragma once

#include <cstddef>
#include <vector>

#include "edge_model.h"
#include "esf.h"
#include "gaussian_fit.h"

namespace etalon::psf {

struct MeasuredFit {
  std::vector<double> h;     // normalised radial profile at r_k = k dr (volume 1)
  std::vector<size_t> rows;  // ESF bins used (all but those touched by clipping)
  double dr = 0.25;
  double chi2 = 0, rms = 0, dof = 0;  // weighted misfit, pixel-weighted RMS residual, effective parameters
  int used = 0;
  bool ok = false;
};

// The ring profile fitted to the ESF, centred at the Gaussian fit's edge offset; with saturation the
// levels come from the Gaussian fit `gf`. The smoothing follows the discrepancy principle, negative rings
// are pinned to zero. ok is false when the band is too narrow, too few bins are unclipped or the
// profile has no volume.
MeasuredFit FitMeasured(const Esf& esf, const Aperture& ap, double noise, const GaussFit& gf);

}  // namespace etalon::psf
