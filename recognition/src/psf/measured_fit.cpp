#include "measured_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "etalon/core/math.h"

namespace etalon::psf {
namespace {

// The area of the disc of radius r left of x (D_R above).
double DiscEsf(double x, double r) {
  if (r <= 0.0 || x <= -r) return 0.0;
  if (x >= r) return kPi * r * r;
  return x * std::sqrt(std::max(0.0, r * r - x * x)) + r * r * std::asin(std::clamp(x / r, -1.0, 1.0)) +
         0.5 * kPi * r * r;
}

// The rings of the profile: ring k = [bound[k], bound[k+1]), of area area[k], k < K.
struct Rings {
  int K = 0;
  std::vector<double> bound, area;
};

Rings MakeRings(double dr, double rmax) {
  Rings rg;
  const int K = static_cast<int>(std::ceil(rmax / dr + 0.5));
  rg.K = K;
  rg.bound.resize(static_cast<size_t>(K) + 1);
  for (int k = 0; k <= K; ++k) rg.bound[static_cast<size_t>(k)] = k == 0 ? 0.0 : (k - 0.5) * dr;
  rg.area.resize(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) {
    const double r0 = rg.bound[static_cast<size_t>(k)], r1 = rg.bound[static_cast<size_t>(k) + 1];
    rg.area[static_cast<size_t>(k)] = kPi * (r1 * r1 - r0 * r0);
  }
  return rg;
}

// Bins used: with saturation, those the clipping does not touch (3 noise sigmas clear of it by the
// Gaussian fit's prediction).
std::vector<size_t> UnclippedBins(const Esf& esf, const Aperture& ap, double noise, const GaussFit& gf) {
  const double s = std::max(noise, 1e-3 * std::abs(gf.c));
  std::vector<size_t> rows;
  for (size_t i = 0; i < esf.d.size(); ++i) {
    const double mu = gf.a + gf.c * EdgeModel(esf.d[i] - gf.x0, gf.sigma, ap);
    if (esf.clip.has_hi && mu > esf.clip.hi - 3.0 * s) continue;
    if (esf.clip.has_lo && mu < esf.clip.lo + 3.0 * s) continue;
    rows.push_back(i);
  }
  return rows;
}

// The weighted linear least-squares problem A x ~ y: one row per bin used, unknowns [a, c_0 .. c_{K-1}]
// (dark level and ring values).
struct RingProblem {
  Eigen::MatrixXd A;
  Eigen::VectorXd y, w;
};

// Each row is the ESF of the rings at the bin's distance, averaged over the pixel aperture by 8x8
// midpoint samples of the pixel square projected on the normal.
RingProblem RingDesign(const Esf& esf, const Aperture& ap, const GaussFit& gf, const Rings& rings,
                       const std::vector<size_t>& rows, const std::vector<double>& wall) {
  const int K = rings.K, N = static_cast<int>(rows.size());
  constexpr int kSub = 8;
  std::vector<double> offs;
  for (int i = 0; i < kSub; ++i)
    for (int j = 0; j < kSub; ++j) offs.push_back(((i + 0.5) / kSub - 0.5) * ap.p + ((j + 0.5) / kSub - 0.5) * ap.q);
  const int nv = K + 1;
  RingProblem pb;
  pb.A = Eigen::MatrixXd::Zero(N, nv);
  pb.y.resize(N);
  pb.w.resize(N);
  std::vector<double> disc(static_cast<size_t>(K) + 1);
  for (int r = 0; r < N; ++r) {
    const size_t i = rows[static_cast<size_t>(r)];
    pb.A(r, 0) = 1.0;
    for (double o : offs) {
      const double x = esf.d[i] - gf.x0 + o;
      for (int k = 0; k <= K; ++k) disc[static_cast<size_t>(k)] = DiscEsf(x, rings.bound[static_cast<size_t>(k)]);
      for (int k = 0; k < K; ++k) pb.A(r, k + 1) += disc[static_cast<size_t>(k) + 1] - disc[static_cast<size_t>(k)];
    }
    pb.A.row(r).tail(K) /= static_cast<double>(offs.size());
    pb.y(r) = esf.v[i];
    pb.w(r) = wall[i];
  }
  return pb;
}

double Chi2(const RingProblem& pb, const Eigen::VectorXd& x) {
  const Eigen::VectorXd r = pb.A * x - pb.y;
  return (pb.w.array() * r.array().square()).sum();
}

// The regularised normal equations (H + lambda hscale P + prior) x = g + prior_rhs, H = A^T W A, P the
// second-difference penalty scaled by hscale to H's size; rings flagged in `zeroed` are pinned to zero.
struct RingSolver {
  int K = 0;
  Eigen::MatrixXd H, P, prior;
  Eigen::VectorXd gvec, prior_rhs;
  double hscale = 1.0;

  Eigen::MatrixXd System(double lambda, const std::vector<char>* zeroed) const {
    Eigen::MatrixXd M = H + lambda * hscale * P + prior;
    const double pin = 1e8 * std::max(M.diagonal().maxCoeff(), 1e-300);
    if (zeroed)
      for (int k = 0; k < K; ++k)
        if ((*zeroed)[static_cast<size_t>(k)]) M(k + 1, k + 1) += pin;
    return M;
  }
  Eigen::VectorXd Solve(double lambda, const std::vector<char>* zeroed) const {
    return System(lambda, zeroed).ldlt().solve(gvec + prior_rhs);
  }
  // Effective number of parameters of the regularised fit: trace of the influence matrix.
  double Dof(double lambda, const std::vector<char>* zeroed) const {
    return System(lambda, zeroed).ldlt().solve(H).trace();
  }
};

RingSolver MakeSolver(const RingProblem& pb, const Rings& rings, const GaussFit& gf, bool clipped) {
  const int K = rings.K, nv = K + 1;
  RingSolver sv;
  sv.K = K;
  sv.H = pb.A.transpose() * pb.w.asDiagonal() * pb.A;
  sv.gvec = pb.A.transpose() * (pb.w.array() * pb.y.array()).matrix();
  // Second differences of the ring values; mirror at r = 0 (h is even), zero beyond the last ring.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(K, nv);
  for (int k = 0; k < K; ++k) {
    const int km = k == 0 ? 1 : k - 1;
    if (km < K) L(k, km + 1) += 1.0;
    L(k, k + 1) -= 2.0;
    if (k + 1 < K) L(k, k + 2) += 1.0;
  }
  sv.P = L.transpose() * L;
  sv.hscale = sv.H.bottomRightCorner(K, K).trace() / std::max(sv.P.trace(), 1e-300);
  sv.prior = Eigen::MatrixXd::Zero(nv, nv);
  sv.prior_rhs = Eigen::VectorXd::Zero(nv);
  if (clipped) {
    // Levels from the Gaussian fit: the clipped plateaus cannot give them. Strong priors on a and volume.
    const double big = 1e4 * sv.H.diagonal().maxCoeff();
    sv.prior(0, 0) += big;
    sv.prior_rhs(0) += big * gf.a;
    Eigen::VectorXd vol = Eigen::VectorXd::Zero(nv);
    vol.segment(1, K) = Eigen::Map<const Eigen::VectorXd>(rings.area.data(), K);
    const double bigv = big / std::max(vol.squaredNorm(), 1e-300);
    sv.prior += bigv * vol * vol.transpose();
    sv.prior_rhs += bigv * gf.c * vol;
  }
  return sv;
}

// Amount of smoothing by the discrepancy principle: the smoothest profile whose misfit is still what
// the noise explains, chi2 <= N + 2 sqrt(2N) (the weights carry the measured noise variance). When no
// profile gets there (structure no radially symmetric PSF explains: sharpening, demosaicing, a grid
// blur), 5% above the best achievable misfit, but never tighter than the Gaussian's own misfit: the
// measured profile need not chase what the Gaussian did not explain either. The Abel inversion amplifies
// noise; this trades it against resolution without a hand-set knob. (GCV was tried: on these
// few-hundred-bin ESFs it often falls into the undersmoothed end and returns oscillating rings.)
double ChooseSmoothing(const RingSolver& solver, const RingProblem& pb, bool clipped, double gauss_chi2) {
  const int N = static_cast<int>(pb.y.size());
  std::vector<double> lambdas;
  for (int j = -16; j <= 8; ++j) lambdas.push_back(std::pow(10.0, 0.5 * j));
  const double chi2_min = Chi2(pb, solver.Solve(lambdas.front(), nullptr));
  const double slack = 2.0 * std::sqrt(2.0 * N);
  double target = 1.05 * chi2_min + slack;
  if (!clipped) target = std::min(target, gauss_chi2);
  target = std::max(target, static_cast<double>(N) + slack);
  double lambda = lambdas.front();
  for (double l : lambdas) {
    const Eigen::VectorXd x = solver.Solve(l, nullptr);
    if (!x.allFinite() || Chi2(pb, x) > target) break;
    lambda = l;
  }
  return lambda;
}

// Non-negativity (a PSF is an intensity): pin negative rings to zero and re-solve, a few rounds; the
// rings pinned are flagged in `zeroed` (size K).
Eigen::VectorXd NonNegativeSolution(const RingSolver& solver, double lambda, std::vector<char>& zeroed) {
  const int K = solver.K;
  Eigen::VectorXd x = solver.Solve(lambda, nullptr);
  for (int round = 0; round < 10; ++round) {
    bool any = false;
    for (int k = 0; k < K; ++k)
      if (!zeroed[static_cast<size_t>(k)] && x(k + 1) < 0.0) {
        zeroed[static_cast<size_t>(k)] = 1;
        any = true;
      }
    if (!any) break;
    x = solver.Solve(lambda, &zeroed);
  }
  for (int k = 0; k < K; ++k)
    if (zeroed[static_cast<size_t>(k)] || x(k + 1) < 0.0) x(k + 1) = 0.0;
  return x;
}

}  // namespace

MeasuredFit FitMeasured(const Esf& esf, const Aperture& ap, double noise, const GaussFit& gf) {
  MeasuredFit out;
  const double hw = esf.halfWidth;
  const double rmax = std::min(hw - 1.0, std::max(3.0, 4.5 * gf.sigma + 2.0));
  if (rmax < 1.0) return out;
  // Rings finer than a quarter sigma resolve nothing the pixel grid can use and only add unknowns.
  out.dr = std::max({kBin, 0.25 * gf.sigma, rmax / 64.0});
  const Rings rings = MakeRings(out.dr, rmax);
  const int K = rings.K;
  const bool clipped = esf.clip.has_lo || esf.clip.has_hi;
  const std::vector<size_t> rows = UnclippedBins(esf, ap, noise, gf);
  const int N = static_cast<int>(rows.size());
  if (N < 8) return out;
  const RingProblem pb = RingDesign(esf, ap, gf, rings, rows, BinWeights(esf, noise, std::abs(gf.c)));
  const RingSolver solver = MakeSolver(pb, rings, gf, clipped);
  const double lambda = ChooseSmoothing(solver, pb, clipped, gf.chi2);
  std::vector<char> zeroed(static_cast<size_t>(K), 0);
  const Eigen::VectorXd x = NonNegativeSolution(solver, lambda, zeroed);
  if (!x.allFinite()) return out;
  double volume = 0;
  for (int k = 0; k < K; ++k) volume += x(k + 1) * rings.area[static_cast<size_t>(k)];
  if (!(volume > 0.0)) return out;
  out.h.resize(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) out.h[static_cast<size_t>(k)] = x(k + 1) / volume;
  out.chi2 = Chi2(pb, x);
  out.dof = solver.Dof(lambda, &zeroed);
  const Eigen::VectorXd r = pb.A * x - pb.y;
  double sr = 0, sn = 0;
  for (int i = 0; i < N; ++i) {
    const double n = esf.n[rows[static_cast<size_t>(i)]];
    sr += n * r(i) * r(i);
    sn += n;
  }
  out.rms = std::sqrt(sr / std::max(sn, 1.0));
  out.used = N;
  out.rows = rows;
  out.ok = std::isfinite(out.rms) && std::isfinite(out.chi2) && std::isfinite(out.dof);
  return out;
}

}  // namespace etalon::psf
