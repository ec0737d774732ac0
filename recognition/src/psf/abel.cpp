// The inverse Abel transform by onion peeling with linear shells (§6.2.4's "Abel-type transformation").
#include "etalon/recognition/abel.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace etalon {
namespace {

// Forward Abel transform of h(r) = alpha + beta r on [ra, rb], at x >= 0:
//   2 * int_{max(x,ra)}^{rb} (alpha + beta r) r / sqrt(r^2 - x^2) dr, with the antiderivatives
//   int r / sqrt(r^2-x^2) = S(r) = sqrt(r^2 - x^2),  int r^2 / sqrt(r^2-x^2) = r S / 2 + x^2/2 ln(r + S).
double AbelLinearPiece(double x, double ra, double rb, double alpha, double beta) {
  const double lo = std::max(x, ra);
  if (lo >= rb) return 0.0;
  auto S = [&](double r) { return std::sqrt(std::max(0.0, r * r - x * x)); };
  auto F = [&](double r) {
    const double sr = S(r);
    double f = 0.5 * r * sr;
    if (x > 0.0) f += 0.5 * x * x * std::log(r + sr);
    return f;
  };
  return 2.0 * (alpha * (S(rb) - S(lo)) + beta * (F(rb) - F(lo)));
}

}  // namespace

std::vector<double> InverseAbel(const std::vector<double>& lsf_half, double dx, double smoothing) {
  const int n = static_cast<int>(lsf_half.size());
  if (n == 0 || !(dx > 0.0) || !std::isfinite(dx) || !(smoothing >= 0.0)) return {};
  for (double v : lsf_half)
    if (!std::isfinite(v)) return {};
  // A(i,k) = Abel projection at x_i = i dx of the hat centred at r_k = k dx (half-width dx). The hat
  // k < i lies inside radius x_i and does not project there, so A is upper triangular ("onion peeling").
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const double x = i * dx;
    for (int k = i; k < n; ++k) {
      const double rk = k * dx, rm = (k - 1) * dx, rp = (k + 1) * dx;
      double v = AbelLinearPiece(x, rk, rp, rp / dx, -1.0 / dx);        // falling side
      if (k >= 1) v += AbelLinearPiece(x, rm, rk, -rm / dx, 1.0 / dx);  // rising side
      A(i, k) = v;
    }
  }
  Eigen::VectorXd L(n);
  for (int i = 0; i < n; ++i) L(i) = lsf_half[static_cast<size_t>(i)];
  Eigen::VectorXd h(n);
  if (smoothing == 0.0) {
    for (int i = n - 1; i >= 0; --i) {
      if (!(A(i, i) > 0.0)) return {};
      double s = L(i);
      for (int k = i + 1; k < n; ++k) s -= A(i, k) * h(k);
      h(i) = s / A(i, i);
    }
  } else {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < n; ++k) {
      const int km = k == 0 ? 1 : k - 1;
      if (km < n) D(k, km) += 1.0;
      D(k, k) -= 2.0;
      if (k + 1 < n) D(k, k + 1) += 1.0;
    }
    const Eigen::MatrixXd ata = A.transpose() * A;
    const Eigen::MatrixXd dtd = D.transpose() * D;
    const double lam = smoothing * ata.trace() / std::max(dtd.trace(), 1e-300);
    h = (ata + lam * dtd).ldlt().solve(A.transpose() * L);
  }
  if (!h.allFinite()) return {};
  return std::vector<double>(h.data(), h.data() + n);
}

}  // namespace etalon
