#include "gaussian_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace etalon::psf {
namespace {

using Params = std::array<double, 4>;  // a, c, x0, log sigma

struct StartValues {
  double a0, c0, xm, s0;  // dark level, contrast, edge offset, sigma
};

// Start: plateaus from the outer thirds, midpoint crossing, 10-90% rise. nullopt when a plateau is
// missing or the plateaus do not differ.
std::optional<StartValues> StartFromPlateaus(const Esf& esf) {
  const size_t nb = esf.d.size();
  const double hw = esf.halfWidth;
  double sa = 0, na = 0, sb = 0, nbr = 0;
  for (size_t i = 0; i < nb; ++i) {
    if (esf.d[i] < -hw / 3) {
      sa += esf.v[i] * esf.n[i];
      na += esf.n[i];
    } else if (esf.d[i] > hw / 3) {
      sb += esf.v[i] * esf.n[i];
      nbr += esf.n[i];
    }
  }
  if (na <= 0 || nbr <= 0) return std::nullopt;
  const double a0 = sa / na, b0 = sb / nbr;
  const double c0 = b0 - a0;
  if (!(std::abs(c0) > 0.0)) return std::nullopt;
  auto crossing = [&](double frac) {
    const double level = a0 + frac * c0;
    for (size_t i = 1; i < nb; ++i) {
      const double v0 = esf.v[i - 1], v1 = esf.v[i];
      if ((v0 - level) * (v1 - level) <= 0.0 && v1 != v0)
        return esf.d[i - 1] + (level - v0) / (v1 - v0) * (esf.d[i] - esf.d[i - 1]);
    }
    return 0.0;
  };
  const double xm = std::clamp(crossing(0.5), -hw / 2, hw / 2);
  const double s0 = std::clamp((crossing(0.9) - crossing(0.1)) / 2.563, 0.3, hw / 3);
  return StartValues{a0, c0, xm, s0};
}

// The model of the ESF's bins and its weighted misfit.
struct EsfModel {
  const Esf& esf;
  const Aperture& ap;
  Clip clip;              // the ESF's clipping, with the censoring std set
  std::vector<double> w;  // bin weights

  double operator()(const Params& p, double d) const {
    return clip.Apply(p[0] + p[1] * EdgeModel(d - p[2], std::exp(p[3]), ap));
  }
  double Cost(const Params& p) const {
    double s = 0;
    for (size_t i = 0; i < esf.d.size(); ++i) {
      const double r = (*this)(p, esf.d[i]) - esf.v[i];
      s += w[i] * r * r;
    }
    return s;
  }
};

// J^T W J and J^T W r at p, with the Jacobian by central differences of step `steps`.
void NormalEquations(const EsfModel& model, const Params& p, const Params& steps, Eigen::Matrix4d& jtj,
                     Eigen::Vector4d& jtr) {
  jtj = Eigen::Matrix4d::Zero();
  jtr = Eigen::Vector4d::Zero();
  const Esf& esf = model.esf;
  for (size_t i = 0; i < esf.d.size(); ++i) {
    Eigen::Vector4d jrow;
    for (int k = 0; k < 4; ++k) {
      Params pp = p, pm = p;
      pp[static_cast<size_t>(k)] += steps[static_cast<size_t>(k)];
      pm[static_cast<size_t>(k)] -= steps[static_cast<size_t>(k)];
      jrow[k] = (model(pp, esf.d[i]) - model(pm, esf.d[i])) / (2.0 * steps[static_cast<size_t>(k)]);
    }
    const double r = model(p, esf.d[i]) - esf.v[i];
    jtj += model.w[i] * jrow * jrow.transpose();
    jtr += model.w[i] * r * jrow;
  }
}

// Levenberg-Marquardt from p, log sigma kept in [log smin, log smax] and x0 in [-hw, hw]; at most 100
// iterations, stopping when no damped step improves or the relative improvement falls below 1e-10.
// Updates p and returns its cost.
double LevenbergMarquardt(const EsfModel& model, Params& p, double smin, double smax) {
  const double hw = model.esf.halfWidth;
  const double c0 = p[1];  // the starting contrast sets the Jacobian's steps for the levels
  double f = model.Cost(p);
  double lambda = 1e-3;
  const Params steps{1e-4 * std::abs(c0) + 1e-9, 1e-4 * std::abs(c0) + 1e-9, 1e-4, 1e-4};
  for (int iter = 0; iter < 100; ++iter) {
    Eigen::Matrix4d jtj;
    Eigen::Vector4d jtr;
    NormalEquations(model, p, steps, jtj, jtr);
    bool improved = false, converged = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Eigen::Matrix4d aug = jtj;
      for (int k = 0; k < 4; ++k) aug(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      const Eigen::Vector4d step = aug.ldlt().solve(-jtr);
      if (!step.allFinite()) {
        lambda *= 10;
        continue;
      }
      Params q = p;
      for (int k = 0; k < 4; ++k) q[static_cast<size_t>(k)] += step[k];
      q[3] = std::clamp(q[3], std::log(smin), std::log(smax));
      q[2] = std::clamp(q[2], -hw, hw);
      const double fq = model.Cost(q);
      if (fq < f) {
        const double rel = (f - fq) / std::max(f, 1e-300);
        p = q;
        f = fq;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        converged = rel < 1e-10;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved || converged) break;
  }
  return f;
}

}  // namespace

GaussFit FitGaussian(const Esf& esf, const Aperture& ap, double noise) {
  GaussFit best;
  const size_t nb = esf.d.size();
  if (nb < 8) return best;
  const std::optional<StartValues> st = StartFromPlateaus(esf);
  if (!st) return best;
  const double c0 = st->c0;
  EsfModel model{esf, ap, esf.clip, BinWeights(esf, noise, std::abs(c0))};
  model.clip.s = std::max(noise, 1e-3 * std::abs(c0));
  const double smin = 0.02, smax = 2.0 * esf.halfWidth;
  for (double start : {st->s0, 0.5 * st->s0, 2.0 * st->s0}) {
    Params p{st->a0, c0, st->xm, std::log(std::clamp(start, smin, smax))};
    const double f = LevenbergMarquardt(model, p, smin, smax);
    if (!best.ok || f < best.chi2) {
      best.ok = true;
      best.a = p[0];
      best.c = p[1];
      best.x0 = p[2];
      best.sigma = std::exp(p[3]);
      best.chi2 = f;
    }
  }
  double sr = 0, sn = 0;
  const Params pb{best.a, best.c, best.x0, std::log(best.sigma)};
  for (size_t i = 0; i < nb; ++i) {
    const double r = model(pb, esf.d[i]) - esf.v[i];
    sr += esf.n[i] * r * r;
    sn += esf.n[i];
  }
  best.rms = std::sqrt(sr / std::max(sn, 1.0));
  best.used = static_cast<int>(nb);
  best.ok = best.ok && std::isfinite(best.sigma) && std::isfinite(best.c) && std::isfinite(best.rms);
  return best;
}

}  // namespace etalon::psf
