#include "edge_model.h"

#include <algorithm>
#include <cmath>

#include "normal.h"

namespace etalon::psf {
namespace {

// Antiderivatives of the Gaussian ESF Phi(x/s):
//   F1(x) = s [t Phi(t) + phi(t)],  F2(x) = s^2 [ (t^2+1)/2 Phi(t) + t/2 phi(t) ],  t = x/s,
// F1' = Phi(x/s), F2' = F1: the box convolutions of the aperture become differences of them.
double F1(double x, double s) {
  const double t = x / s;
  return s * (t * NormalCdf(t) + NormalPdf(t));
}
double F2(double x, double s) {
  const double t = x / s;
  return s * s * (0.5 * (t * t + 1.0) * NormalCdf(t) + 0.5 * t * NormalPdf(t));
}

}  // namespace

Aperture MakeAperture(double nx, double ny) {
  Aperture a;
  a.p = std::max(std::abs(nx), std::abs(ny));
  a.q = std::min(std::abs(nx), std::abs(ny));
  return a;
}

double EdgeModel(double x, double s, const Aperture& ap) {
  const double p = ap.p, q = ap.q;
  if (q < 1e-4) return (F1(x + 0.5 * p, s) - F1(x - 0.5 * p, s)) / p;
  const double a = 0.5 * (p + q), b = 0.5 * (p - q);
  return (F2(x + a, s) - F2(x + b, s) - F2(x - b, s) + F2(x - a, s)) / (p * q);
}

// The antiderivatives of the unit step are x+ and x+^2 / 2.
double ApertureStep(double x, const Aperture& ap) {
  const double p = ap.p, q = ap.q;
  if (q < 1e-4) return std::clamp((x + 0.5 * p) / p, 0.0, 1.0);
  auto r2 = [](double v) { return v > 0.0 ? 0.5 * v * v : 0.0; };
  const double a = 0.5 * (p + q), b = 0.5 * (p - q);
  return std::clamp((r2(x + a) - r2(x + b) - r2(x - b) + r2(x - a)) / (p * q), 0.0, 1.0);
}

double Clip::Apply(double mu) const {
  if (has_hi) {
    const double z = (mu - hi) / s;
    mu = mu - (mu - hi) * NormalCdf(z) - s * NormalPdf(z);
  }
  if (has_lo) {
    const double z = (lo - mu) / s;
    mu = mu + (lo - mu) * NormalCdf(z) + s * NormalPdf(z);
  }
  return mu;
}

}  // namespace etalon::psf
