// The Gaussian PSF fitted to the ESF itself (more robust than fitting the noisy, differentiated LSF).
#pragma once

#include "edge_model.h"
#include "esf.h"

namespace etalon::psf {

// a + c T(d - x0; sigma), T the unit step blurred by the Gaussian and the pixel aperture (EdgeModel),
// seen through the ESF's clipping.
struct GaussFit {
  double a = 0, c = 0, x0 = 0, sigma = 0;  // dark level, contrast, edge offset along the normal, blur px
  double chi2 = 0, rms = 0;                // weighted misfit; pixel-weighted RMS residual, photo units
  int used = 0;                            // bins fitted
  bool ok = false;
};

// Parameters a, c, x0, log sigma by Levenberg-Marquardt with a numeric Jacobian, weighted by the bins'
// noise variance (BinWeights), from three starting widths. ok is false with fewer than 8 bins or no
// contrast between the plateaus.
GaussFit FitGaussian(const Esf& esf, const Aperture& ap, double noise);

}  // namespace etalon::psf
