// Noise of a photo from its flattest region (§6.2.4).
#include "etalon/recognition/noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "etalon/core/math.h"
#include "grey_image.h"
#include "normal.h"

namespace etalon {
namespace {

using psf::NormalCdf;
using psf::NormalPdf;
using psf::Px;

// Noise sigma of a flat tile part of which is clipped at `clip` (a saturated background, whose noise is
// cut off): maximum likelihood for a censored normal sample (Tobit) by EM. A clipped pixel only says
// X < clip + q/2 (or X > clip - q/2), q the quantisation step. Returns -1 when not estimable.
double CensoredSigma(const std::vector<double>& v, double clip, bool upper, double q) {
  const double thr = upper ? clip - 0.5 * q : clip + 0.5 * q;
  double su = 0, nu = 0, nc = 0;
  for (double x : v) {
    if (x == clip) {
      nc += 1;
    } else {
      su += x;
      nu += 1;
    }
  }
  if (nu < 8 || nc < 1) return -1.0;
  const double n = nu + nc;
  double mu = su / nu, var = 0;
  for (double x : v)
    if (x != clip) var += (x - mu) * (x - mu);
  double sigma = std::sqrt(var / std::max(nu - 1.0, 1.0));
  if (!(sigma > 0.0)) return -1.0;
  for (int it = 0; it < 200; ++it) {
    const double alpha = upper ? (mu - thr) / sigma : (thr - mu) / sigma;
    const double cdf = NormalCdf(alpha);
    // Inverse Mills ratio phi/Phi, with its asymptote -alpha where Phi underflows.
    const double lam = cdf > 1e-300 ? NormalPdf(alpha) / cdf : -alpha;
    const double e1 = upper ? mu + sigma * lam : mu - sigma * lam;
    const double vc = sigma * sigma * std::max(0.0, 1.0 - alpha * lam - lam * lam);
    const double nmu = (su + nc * e1) / n;
    double ss = nc * (vc + (e1 - nmu) * (e1 - nmu));
    for (double x : v)
      if (x != clip) ss += (x - nmu) * (x - nmu);
    const double nsig = std::sqrt(ss / n);
    const bool done = std::abs(nsig - sigma) < 1e-7 * sigma && std::abs(nmu - mu) < 1e-7 * sigma;
    mu = nmu;
    sigma = nsig;
    if (!(sigma > 0.0) || !std::isfinite(sigma)) return -1.0;
    if (done) break;
  }
  // The EM estimate divides by n; the unbiased version of the pooled variance uses n - 1.
  return sigma * std::sqrt(n / (n - 1.0));
}

// Quantisation step of the photo's values: the smallest gap between distinct values (1 for 8-bit, 257
// for an 8-bit photo stored as 16-bit, ~0 for float renderings). Estimated on a subsample.
double QuantisationStep(const cv::Mat& g) {
  std::vector<float> vals;
  const size_t total = g.total();
  const size_t step = std::max<size_t>(1, total / 20000);
  const cv::Mat c = g.isContinuous() ? g : g.clone();
  const float* p = c.ptr<float>(0);
  for (size_t i = 0; i < total; i += step) vals.push_back(p[i]);
  std::sort(vals.begin(), vals.end());
  double q = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < vals.size(); ++i) {
    const double d = static_cast<double>(vals[i]) - static_cast<double>(vals[i - 1]);
    if (d > 0.0) q = std::min(q, d);
  }
  return std::isfinite(q) ? q : 0.0;
}

// The image's value range (its extremes are where clipping shows) and quantisation step.
struct Levels {
  double gmin = 0, gmax = 0, qstep = 0;
};

struct TileSigma {
  double sigma;
  double delta;  // relative scatter of sigma for pure noise, 1/sqrt(2 dof)
  cv::Rect r;
};

// Centred plane fit on a full square tile: the regressors are orthogonal, so a, b, c are closed form; the
// residual standard deviation has n - 3 degrees of freedom. sxx = sum of the squared centred coordinates
// over the tile. `clipped` receives the count of the tile's pixels at the image's extremes.
TileSigma PlaneFitSigma(const cv::Mat& g, const cv::Rect& r, const Levels& lv, double sxx, int& clipped) {
  const int tile = r.width;
  const double n = static_cast<double>(tile) * tile;
  double sum = 0;
  clipped = 0;
  for (int y = r.y; y < r.y + tile; ++y)
    for (int x = r.x; x < r.x + tile; ++x) {
      const double v = Px(g, y, x);
      sum += v;
      if (lv.gmax > lv.gmin && (v == lv.gmin || v == lv.gmax)) ++clipped;
    }
  const double mean = sum / n;
  double szz = 0, szx = 0, szy = 0;
  for (int y = r.y; y < r.y + tile; ++y)
    for (int x = r.x; x < r.x + tile; ++x) {
      const double z = Px(g, y, x) - mean;
      szz += z * z;
      szx += z * (x - r.x - 0.5 * (tile - 1));
      szy += z * (y - r.y - 0.5 * (tile - 1));
    }
  const double rss = std::max(0.0, szz - szx * szx / sxx - szy * szy / sxx);
  return {std::sqrt(rss / (n - 3.0)), 1.0 / std::sqrt(2.0 * (n - 3.0)), r};
}

// Partly saturated tile: the clipped pixels squash the spread, so the sigma comes from a censored-normal
// fit (flat model: saturated backgrounds are flat) — unless both extremes occur in the tile.
std::optional<TileSigma> CensoredTileSigma(const cv::Mat& g, const cv::Rect& r, const Levels& lv) {
  const int tile = r.width;
  const double n = static_cast<double>(tile) * tile;
  std::vector<double> vals;
  int at_min = 0, at_max = 0;
  for (int y = r.y; y < r.y + tile; ++y)
    for (int x = r.x; x < r.x + tile; ++x) {
      const double v = Px(g, y, x);
      vals.push_back(v);
      at_min += v == lv.gmin ? 1 : 0;
      at_max += v == lv.gmax ? 1 : 0;
    }
  if (at_min > 0 && at_max > 0) return std::nullopt;
  const bool upper = at_max > 0;
  const double cs = CensoredSigma(vals, upper ? lv.gmax : lv.gmin, upper, lv.qstep);
  const double unclipped = n - (upper ? at_max : at_min);
  if (!(cs >= 0.0)) return std::nullopt;
  return TileSigma{cs, 1.0 / std::sqrt(2.0 * std::max(unclipped - 1.0, 1.0)) * 1.3, r};
}

// Robust choice of the flat tiles. For pure noise a tile's sigma scatters by delta = 1/sqrt(2(n-3)) of
// itself; edges and texture only ever raise it. Start from the flattest tile corrected for being the
// minimum of M draws (expected minimum ~ sigma (1 - z_M delta), z_M the Gumbel location), then pool the
// variance of every tile consistent with that level (sigma_t <= s (1 + 3.5 delta)) and iterate.
double PooledFlatSigma(const std::vector<TileSigma>& valid) {
  const double mcount = static_cast<double>(valid.size());
  double zm = 0.0;
  if (mcount >= 3) {
    const double l = std::sqrt(2.0 * std::log(mcount));
    zm = l - (std::log(std::log(mcount)) + std::log(4.0 * kPi)) / (2.0 * l);
  }
  double s = std::numeric_limits<double>::infinity();
  for (const auto& t : valid) s = std::min(s, t.sigma / std::max(0.3, 1.0 - zm * t.delta));
  for (int iter = 0; iter < 8; ++iter) {
    double sv = 0, cnt = 0;
    for (const auto& t : valid)
      if (t.sigma <= s * (1.0 + 3.5 * t.delta) + 1e-12) {
        sv += t.sigma * t.sigma;
        cnt += 1;
      }
    const double ns = cnt > 0 ? std::sqrt(sv / cnt) : s;
    if (std::abs(ns - s) <= 1e-9 * std::max(s, 1e-300)) {
      s = ns;
      break;
    }
    s = ns;
  }
  return s;
}

// The tile whose sigma is closest to s (empty when none is comparable).
cv::Rect RepresentativeTile(const std::vector<TileSigma>& valid, double s) {
  cv::Rect where;
  double bestd = std::numeric_limits<double>::infinity();
  for (const auto& t : valid)
    if (std::abs(t.sigma - s) < bestd) {
      bestd = std::abs(t.sigma - s);
      where = t.r;
    }
  return where;
}

}  // namespace

double EstimateNoiseSigma(const cv::Mat& grey_in, cv::Rect* where) {
  if (where) *where = cv::Rect();
  if (grey_in.empty()) return 0.0;
  const cv::Mat g = psf::ToGreyFloat(grey_in, "image");
  const int rows = g.rows, cols = g.cols;
  const int m = std::min(rows, cols);
  const int tile = m >= 64 ? 16 : std::max(std::min(m, 4), m / 4);
  if (tile * tile <= 3) return 0.0;
  // Square tiles, the grid centred on the image.
  const int ntx = cols / tile, nty = rows / tile;
  const int ox = (cols - ntx * tile) / 2, oy = (rows - nty * tile) / 2;
  Levels lv;
  cv::minMaxLoc(g, &lv.gmin, &lv.gmax);
  const double n = static_cast<double>(tile) * tile;
  double sxx = 0;
  for (int i = 0; i < tile; ++i) sxx += std::pow(i - 0.5 * (tile - 1), 2.0);
  sxx *= tile;
  lv.qstep = lv.gmax > lv.gmin ? QuantisationStep(g) : 0.0;
  std::vector<TileSigma> all, valid;
  for (int ty = 0; ty < nty; ++ty) {
    for (int tx = 0; tx < ntx; ++tx) {
      const cv::Rect r(ox + tx * tile, oy + ty * tile, tile, tile);
      int clipped = 0;
      const TileSigma t = PlaneFitSigma(g, r, lv, sxx, clipped);
      all.push_back(t);
      if (clipped <= 0.02 * n) {
        valid.push_back(t);
      } else if (clipped <= 0.9 * n) {
        if (const auto c = CensoredTileSigma(g, r, lv)) valid.push_back(*c);
      }
    }
  }
  if (all.empty()) return 0.0;
  if (valid.empty()) valid = all;
  const double s = PooledFlatSigma(valid);
  if (where) *where = RepresentativeTile(valid, s);
  return std::isfinite(s) ? s : 0.0;
}

}  // namespace etalon
