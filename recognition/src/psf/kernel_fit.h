// The yardstick for choosing between the Gaussian and the measured PSF: how well a discrete kernel
// reproduces the photo's ESF when applied the way etalon applies it, to an antialiased rendering, by
// discrete convolution. Both models are judged as the kernels that will actually be used, on the pixel
// grid.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "edge_detection.h"
#include "edge_model.h"
#include "esf.h"

namespace etalon::psf {

struct KernelFit {
  double chi2 = 0, rms = 0;  // weighted misfit; pixel-weighted RMS residual, photo units
  bool ok = false;
};

// The predicted ESF is sum_q K(q) ApertureStep(d - x0 - n.q) over the kernel's taps q (those above 1e-7
// of its peak); the levels a, c come by linear least squares. Only the bins `rows` count, weighted by w.
KernelFit FitKernelEsf(const Esf& esf, const std::vector<size_t>& rows, const cv::Mat& kernel, const EdgeLine& line,
                       double x0, const Aperture& ap, const std::vector<double>& w);

}  // namespace etalon::psf
