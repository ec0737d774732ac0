// The standard normal distribution's CDF and density, for the edge model and the censored noise fit.
#pragma once

#include <cmath>

#include "etalon/core/math.h"

namespace etalon::psf {

inline constexpr double kSqrt2 = 1.41421356237309504880;

inline double NormalCdf(double t) { return 0.5 * std::erfc(-t / kSqrt2); }
inline double NormalPdf(double t) { return std::exp(-0.5 * t * t) / std::sqrt(2.0 * kPi); }

}  // namespace etalon::psf
