// The inverse Abel transform: the radially symmetric profile whose projection is a given even profile
// (§6.2.4's "Abel-type transformation" from the line-spread function to the 2-D PSF).
#pragma once

#include <vector>

namespace etalon {

// Inverse Abel transform: radially symmetric profile h(r_k), r_k = k*dx, from the one-sided samples
// L(x_i), x_i = i*dx, of an even LSF that is zero beyond the last sample. h is taken piecewise linear in
// r; its exact Abel projection is matched at every x_i (upper-triangular system, "onion peeling" with
// linear shells). smoothing > 0 adds a Tikhonov penalty on second differences of h (regularised inversion
// for noisy LSFs). Returns an empty vector on bad input.
std::vector<double> InverseAbel(const std::vector<double>& lsf_half, double dx, double smoothing = 0.0);

}  // namespace etalon
