// PSF and noise estimation from the photo itself (Ivanov & Batrakov 1995, §6.2.4) by the slanted-edge
// method (ISO 12233), and blurring by the estimated PSF. See docs/psf.md for the derivations.
#include "etalon/recognition/psf.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>

#include "etalon/core/error.h"

namespace etalon {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309504880;

double NormalCdf(double t) { return 0.5 * std::erfc(-t / kSqrt2); }
double NormalPdf(double t) { return std::exp(-0.5 * t * t) / std::sqrt(2.0 * kPi); }

double Px(const cv::Mat& m, int y, int x) { return static_cast<double>(m.at<float>(y, x)); }

// Grey CV_32F in the photo's own units (no rescaling: the noise sigma must come out in photo units).
cv::Mat ToGreyFloat(const cv::Mat& img, const char* what) {
  if (img.empty()) throw InputError("", "", std::string(what) + " is empty");
  const int ch = img.channels();
  if (ch != 1 && ch != 3 && ch != 4)
    throw InputError("", "", std::string(what) + " has " + std::to_string(ch) + " channels (expected 1, 3 or 4)");
  cv::Mat f;
  img.convertTo(f, CV_32F);
  cv::Mat g;
  if (ch == 3)
    cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
  else if (ch == 4)
    cv::cvtColor(f, g, cv::COLOR_BGRA2GRAY);
  else
    g = f;
  // A NaN or infinite pixel must not poison every sum it touches.
  for (int y = 0; y < g.rows; ++y) {
    float* row = g.ptr<float>(y);
    for (int x = 0; x < g.cols; ++x)
      if (!std::isfinite(row[x])) row[x] = 0.0f;
  }
  return g;
}

// ---------------------------------------------------------------------------------------------------------
// Edge-spread model. A pixel integrates the blurred scene over its unit square; projected onto the edge
// normal n = (nx, ny) the square becomes the convolution of two boxes of widths p = |nx| and q = |ny| (a
// trapezoid). The ESF of a Gaussian PSF seen through that aperture is Phi(x/sigma) convolved with both
// boxes, which has a closed form through the antiderivatives of Phi:
//   F1(x) = s [t Phi(t) + phi(t)],  F2(x) = s^2 [ (t^2+1)/2 Phi(t) + t/2 phi(t) ],  t = x/s,
// F1' = Phi(x/s), F2' = F1. Modelling the aperture is what lets sigma be the blur beyond the pixel
// (the variance the aperture adds, 1/12 px^2, would otherwise bias sigma = 0.7 px by 8%).
double F1(double x, double s) {
  const double t = x / s;
  return s * (t * NormalCdf(t) + NormalPdf(t));
}
double F2(double x, double s) {
  const double t = x / s;
  return s * s * (0.5 * (t * t + 1.0) * NormalCdf(t) + 0.5 * t * NormalPdf(t));
}

struct Aperture {
  double p = 1.0, q = 0.0;  // box widths along the normal, p >= q, p^2 + q^2 = 1
};

Aperture MakeAperture(double nx, double ny) {
  Aperture a;
  a.p = std::max(std::abs(nx), std::abs(ny));
  a.q = std::min(std::abs(nx), std::abs(ny));
  return a;
}

// Unit step (0 -> 1) blurred by a Gaussian of sigma s and the pixel aperture, at distance x from the edge.
double EdgeModel(double x, double s, const Aperture& ap) {
  const double p = ap.p, q = ap.q;
  if (q < 1e-4) return (F1(x + 0.5 * p, s) - F1(x - 0.5 * p, s)) / p;
  const double a = 0.5 * (p + q), b = 0.5 * (p - q);
  return (F2(x + a, s) - F2(x + b, s) - F2(x - b, s) + F2(x - a, s)) / (p * q);
}

// Clipping (saturation) of a pixel whose unclipped value is Gaussian with mean mu and std s: the exact
// expectation of min(max(X, lo), hi). Used so that a saturated edge is not mistaken for a sharp one.
struct Clip {
  bool has_lo = false, has_hi = false;
  double lo = 0.0, hi = 0.0;
  double s = 1.0;  // per-pixel noise std used for the censoring
  double Apply(double mu) const {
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
};

// ---------------------------------------------------------------------------------------------------------
// Edge geometry. Line: n . p = rho with unit normal n pointing from the dark to the bright side;
// along-edge coordinate t = e . p with e = (-ny, nx). The usable segment is t in [t0, t1].
struct EdgeLine {
  double nx = 1.0, ny = 0.0, rho = 0.0;
  double t0 = 0.0, t1 = 0.0;
  double D(double x, double y) const { return nx * x + ny * y - rho; }
  double T(double x, double y) const { return -ny * x + nx * y; }
};

struct Detection {
  EdgeLine line;
  std::vector<double> other_d;  // |distance| to the line of strong gradient points beside it (sorted)
  size_t support = 0;

  // Largest band half-width that keeps the ESF clear of other edges, given the current blur estimate:
  // a point farther than 3 sigma + 4 px is not part of this edge's own (noisy) gradient ridge, and the
  // band must also stay 3 sigma away from it. A few stray points (5% of the support) are tolerated.
  double WMax(double sigma) const {
    std::vector<double> far;
    for (double d : other_d)
      if (d > 3.0 * sigma + 4.0) far.push_back(d);
    if (far.empty()) return 64.0;
    const size_t k = std::min(far.size() - 1, std::max<size_t>(2, support / 20));
    if (k >= far.size()) return 64.0;
    return std::clamp(far[k] - 3.0 * sigma - 1.0, 6.0, 64.0);
  }
};

struct EdgePoint {
  double x, y, gx, gy, mag;
};

// Dominant straight edge: gradient of the lightly smoothed image, non-maximum suppression, a Hough
// transform voted by gradient magnitude around each point's own gradient direction, then the longest
// contiguous run of supporting points on the peak line.
std::optional<Detection> DetectEdge(const cv::Mat& g, const cv::Rect& region, double noise) {
  if (region.width < 12 || region.height < 12) return std::nullopt;
  constexpr double kSmooth = 1.5;
  cv::Mat sm, gx, gy;
  cv::GaussianBlur(g(region), sm, cv::Size(0, 0), kSmooth, kSmooth, cv::BORDER_REPLICATE);
  cv::Sobel(sm, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(sm, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Mat mag;
  cv::magnitude(gx, gy, mag);
  const int w = region.width, h = region.height;
  constexpr int kBorder = 3;  // smoothing and Sobel see the replicated border there
  double max_mag = 0.0;
  for (int y = kBorder; y < h - kBorder; ++y)
    for (int x = kBorder; x < w - kBorder; ++x) max_mag = std::max(max_mag, Px(mag, y, x));
  // Std of one derivative component of white noise after Gaussian smoothing: noise / sqrt(8 pi s^4).
  const double grad_noise = noise / std::sqrt(8.0 * kPi * std::pow(kSmooth, 4.0));
  if (!(max_mag > 1e-9) || max_mag < 6.0 * grad_noise) return std::nullopt;
  const double thr = std::max(0.2 * max_mag, 4.0 * grad_noise);

  std::vector<EdgePoint> pts;
  for (int y = kBorder; y < h - kBorder; ++y) {
    for (int x = kBorder; x < w - kBorder; ++x) {
      const double m = Px(mag, y, x);
      if (m < thr) continue;
      const double ax = Px(gx, y, x), ay = Px(gy, y, x);
      // Quantised gradient direction for the non-maximum suppression.
      double ang = std::atan2(ay, ax) * 180.0 / kPi;
      if (ang < 0) ang += 180.0;
      int dx = 1, dy = 0;
      if (ang >= 22.5 && ang < 67.5) {
        dx = 1;
        dy = 1;
      } else if (ang >= 67.5 && ang < 112.5) {
        dx = 0;
        dy = 1;
      } else if (ang >= 112.5 && ang < 157.5) {
        dx = -1;
        dy = 1;
      }
      if (m < Px(mag, y + dy, x + dx) || m < Px(mag, y - dy, x - dx)) continue;
      pts.push_back({static_cast<double>(x + region.x), static_cast<double>(y + region.y), ax, ay, m});
    }
  }
  if (pts.size() < 10) return std::nullopt;

  // Hough accumulator over theta in [0, 180) (0.5 deg) and rho (1 px), relative to the region centre.
  const double cx = region.x + 0.5 * (region.width - 1), cy = region.y + 0.5 * (region.height - 1);
  constexpr int kNTheta = 360;
  constexpr double kDTheta = kPi / kNTheta;
  constexpr int kSpread = 6;  // +-3 deg around the point's gradient direction
  const int rmax = static_cast<int>(std::ceil(0.5 * std::hypot(region.width, region.height))) + 2;
  const int nrho = 2 * rmax + 1;
  std::vector<double> acc(static_cast<size_t>(kNTheta) * static_cast<size_t>(nrho), 0.0);
  std::array<double, kNTheta> cos_t{}, sin_t{};
  for (int i = 0; i < kNTheta; ++i) {
    cos_t[static_cast<size_t>(i)] = std::cos(i * kDTheta);
    sin_t[static_cast<size_t>(i)] = std::sin(i * kDTheta);
  }
  for (const auto& pt : pts) {
    double th = std::atan2(pt.gy, pt.gx);
    if (th < 0) th += kPi;
    if (th >= kPi) th -= kPi;
    const int ic = static_cast<int>(std::lround(th / kDTheta));
    for (int j = -kSpread; j <= kSpread; ++j) {
      int it = ic + j;
      double sign = 1.0;
      if (it < 0) {
        it += kNTheta;
        sign = -1.0;
      } else if (it >= kNTheta) {
        it -= kNTheta;
        sign = -1.0;
      }
      const size_t its = static_cast<size_t>(it);
      const double rho = sign * ((pt.x - cx) * cos_t[its] + (pt.y - cy) * sin_t[its]);
      const int ir = static_cast<int>(std::lround(rho)) + rmax;
      if (ir < 0 || ir >= nrho) continue;
      acc[its * static_cast<size_t>(nrho) + static_cast<size_t>(ir)] += pt.mag * (1.0 - std::abs(j) / (kSpread + 1.0));
    }
  }
  // Peak of the 3x3-summed accumulator (theta wraps with rho mirrored; ignored at the seam for simplicity).
  double best = -1.0;
  int bt = 0, br = 0;
  for (int it = 0; it < kNTheta; ++it) {
    for (int ir = 1; ir + 1 < nrho; ++ir) {
      double s = 0.0;
      for (int dt = -1; dt <= 1; ++dt) {
        const int jt = (it + dt + kNTheta) % kNTheta;
        const size_t row = static_cast<size_t>(jt) * static_cast<size_t>(nrho);
        for (int dr = -1; dr <= 1; ++dr) s += acc[row + static_cast<size_t>(ir + dr)];
      }
      if (s > best) {
        best = s;
        bt = it;
        br = ir;
      }
    }
  }
  if (!(best > 0.0)) return std::nullopt;
  double nx = cos_t[static_cast<size_t>(bt)], ny = sin_t[static_cast<size_t>(bt)];
  double rho = static_cast<double>(br - rmax) + nx * cx + ny * cy;

  // Supporting points: near the line, gradient along its normal. Polarity: make n point to the bright side.
  auto support = [&](double sx, double sy, double srho, std::vector<const EdgePoint*>& out) {
    out.clear();
    const double cos_tol = std::cos(10.0 * kPi / 180.0);
    for (const auto& pt : pts) {
      if (std::abs(sx * pt.x + sy * pt.y - srho) > 2.0) continue;
      if (std::abs(pt.gx * sx + pt.gy * sy) < cos_tol * pt.mag) continue;
      out.push_back(&pt);
    }
  };
  std::vector<const EdgePoint*> sup;
  support(nx, ny, rho, sup);
  double pol = 0.0;
  for (const auto* pt : sup) pol += pt->gx * nx + pt->gy * ny;
  if (pol < 0.0) {
    nx = -nx;
    ny = -ny;
    rho = -rho;
  }
  EdgeLine line;
  line.nx = nx;
  line.ny = ny;
  line.rho = rho;
  std::vector<double> ts;
  for (const auto* pt : sup)
    if (pt->gx * nx + pt->gy * ny > 0.0) ts.push_back(line.T(pt->x, pt->y));
  if (ts.size() < 10) return std::nullopt;
  std::sort(ts.begin(), ts.end());
  // Longest run with gaps of at most 4 px: one straight edge of one object, not two collinear ones.
  size_t run_start = 0, best_start = 0, best_end = 0;
  for (size_t i = 1; i <= ts.size(); ++i) {
    if (i == ts.size() || ts[i] - ts[i - 1] > 4.0) {
      if (ts[i - 1] - ts[run_start] > ts[best_end] - ts[best_start]) {
        best_start = run_start;
        best_end = i - 1;
      }
      run_start = i;
    }
  }
  line.t0 = ts[best_start];
  line.t1 = ts[best_end];
  if (line.t1 - line.t0 < 20.0) return std::nullopt;

  // Other strong edges beside this one limit the band half-width: the ESF must see flat plateaus only.
  Detection det;
  det.line = line;
  det.support = ts.size();
  for (const auto& pt : pts) {
    const double t = line.T(pt.x, pt.y);
    if (t < line.t0 || t > line.t1) continue;
    det.other_d.push_back(std::abs(line.D(pt.x, pt.y)));
  }
  std::sort(det.other_d.begin(), det.other_d.end());
  // The ends of the segment touch whatever the edge meets (a corner, another object): trim them.
  if (line.t1 - line.t0 > 40.0) {
    const double trim = std::min(0.1 * (line.t1 - line.t0), 8.0);
    det.line.t0 += trim;
    det.line.t1 -= trim;
  }
  return det;
}

// ISO 12233 per-line edge location: along each row (edge closer to vertical) or column, the centroid of
// the Hamming-windowed derivative; then a robust least-squares line through the centroids.
// Returns the number of lines used (the line is left unchanged when too few).
int RefineLine(const cv::Mat& g, const cv::Rect& region, EdgeLine& line, double half_width) {
  const bool rows = std::abs(line.nx) >= std::abs(line.ny);
  // Scan coordinate u (y for rows, x for columns), edge coordinate c (x for rows, y for columns).
  const double nu = rows ? line.ny : line.nx;  // component of n along the scan coordinate
  const double nc = rows ? line.nx : line.ny;  // component of n along the edge coordinate
  const double sgn = nc > 0 ? 1.0 : -1.0;      // brightness increases with c when nc > 0
  const double ex = -line.ny, ey = line.nx;
  auto u_of_t = [&](double t) { return rows ? line.rho * line.ny + t * ey : line.rho * line.nx + t * ex; };
  const double ua = u_of_t(line.t0), ub = u_of_t(line.t1);
  const int u_lo_reg = rows ? region.y : region.x;
  const int u_hi_reg = rows ? region.y + region.height - 1 : region.x + region.width - 1;
  const int c_lo_reg = rows ? region.x : region.y;
  const int c_hi_reg = rows ? region.x + region.width - 1 : region.y + region.height - 1;
  const int u0 = std::max(u_lo_reg, static_cast<int>(std::ceil(std::min(ua, ub))));
  const int u1 = std::min(u_hi_reg, static_cast<int>(std::floor(std::max(ua, ub))));
  const double hw = half_width / std::abs(nc);
  std::vector<double> us, cs;
  for (int u = u0; u <= u1; ++u) {
    const double cp = (line.rho - nu * u) / nc;
    const int lo = static_cast<int>(std::floor(cp - hw)), hi = static_cast<int>(std::ceil(cp + hw));
    if (lo - 1 < c_lo_reg || hi + 1 > c_hi_reg) continue;  // a truncated window would bias the centroid
    double sw = 0.0, swc = 0.0;
    for (int c = lo; c <= hi; ++c) {
      const double vp = rows ? Px(g, u, c + 1) : Px(g, c + 1, u);
      const double vm = rows ? Px(g, u, c - 1) : Px(g, c - 1, u);
      const double der = sgn * 0.5 * (vp - vm);
      const double rel = (c - cp) / (hw + 1.0);
      const double win = 0.54 + 0.46 * std::cos(kPi * rel);
      sw += win * der;
      swc += win * der * c;
    }
    if (!(sw > 0.0)) continue;
    const double cc = swc / sw;
    if (std::abs(cc - cp) > hw) continue;
    us.push_back(u);
    cs.push_back(cc);
  }
  if (us.size() < 10) return static_cast<int>(us.size());
  // c = a + b u, least squares, twice re-fitted without outliers beyond 3.5 robust sigmas.
  std::vector<char> keep(us.size(), 1);
  double a = 0.0, b = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    double n = 0, su = 0, sc = 0, suu = 0, suc = 0;
    for (size_t i = 0; i < us.size(); ++i) {
      if (!keep[i]) continue;
      n += 1;
      su += us[i];
      sc += cs[i];
    }
    if (n < 10) break;
    const double mu = su / n, mc = sc / n;
    for (size_t i = 0; i < us.size(); ++i) {
      if (!keep[i]) continue;
      suu += (us[i] - mu) * (us[i] - mu);
      suc += (us[i] - mu) * (cs[i] - mc);
    }
    if (!(suu > 0.0)) break;
    b = suc / suu;
    a = mc - b * mu;
    std::vector<double> res;
    for (size_t i = 0; i < us.size(); ++i) res.push_back(std::abs(cs[i] - a - b * us[i]));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double mad = 1.4826 * sorted[sorted.size() / 2];
    const double lim = std::max(3.5 * mad, 0.05);
    for (size_t i = 0; i < us.size(); ++i) keep[i] = res[i] <= lim ? 1 : 0;
  }
  if (!std::isfinite(a) || !std::isfinite(b)) return 0;
  // c - b u - a = 0  ->  normal (c-component 1, u-component -b) / sqrt(1 + b^2).
  const double norm = std::sqrt(1.0 + b * b);
  double nnx = rows ? 1.0 / norm : -b / norm;
  double nny = rows ? -b / norm : 1.0 / norm;
  double nrho = a / norm;
  if (nnx * line.nx + nny * line.ny < 0.0) {
    nnx = -nnx;
    nny = -nny;
    nrho = -nrho;
  }
  // Keep the segment's end points: re-express t0, t1 for the new direction.
  const double pxa = line.rho * line.nx + line.t0 * ex, pya = line.rho * line.ny + line.t0 * ey;
  const double pxb = line.rho * line.nx + line.t1 * ex, pyb = line.rho * line.ny + line.t1 * ey;
  line.nx = nnx;
  line.ny = nny;
  line.rho = nrho;
  line.t0 = line.T(pxa, pya);
  line.t1 = line.T(pxb, pyb);
  if (line.t0 > line.t1) std::swap(line.t0, line.t1);
  return static_cast<int>(us.size());
}

// 4x oversampled ESF: every band pixel projected onto the normal and binned at 1/4 px (ISO 12233).
// Each bin keeps its mean distance, so the models are evaluated where the data really are.
struct Esf {
  std::vector<double> d, v, n;
  Clip clip;
  cv::Rect bbox;
  double half_width = 0.0;
};

constexpr double kBin = 0.25;

Esf BuildEsf(const cv::Mat& g, const cv::Rect& region, const EdgeLine& line, double half_width) {
  Esf esf;
  esf.half_width = half_width;
  const double ex = -line.ny, ey = line.nx;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (double t : {line.t0, line.t1})
    for (double d : {-half_width, half_width}) {
      const double x = (line.rho + d) * line.nx + t * ex, y = (line.rho + d) * line.ny + t * ey;
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  const int x0 = std::max(region.x, static_cast<int>(std::floor(xmin)));
  const int x1 = std::min(region.x + region.width - 1, static_cast<int>(std::ceil(xmax)));
  const int y0 = std::max(region.y, static_cast<int>(std::floor(ymin)));
  const int y1 = std::min(region.y + region.height - 1, static_cast<int>(std::ceil(ymax)));
  const int nbins = static_cast<int>(std::ceil(2.0 * half_width / kBin));
  std::vector<double> sv(static_cast<size_t>(nbins), 0.0), sd(sv), sn(sv);
  std::vector<double> vals;
  int bx0 = x1, bx1 = x0, by0 = y1, by1 = y0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d = line.D(x, y);
      if (std::abs(d) >= half_width) continue;
      const double t = line.T(x, y);
      if (t < line.t0 || t > line.t1) continue;
      const int b = std::clamp(static_cast<int>(std::floor((d + half_width) / kBin)), 0, nbins - 1);
      const double v = Px(g, y, x);
      const size_t bs = static_cast<size_t>(b);
      sv[bs] += v;
      sd[bs] += d;
      sn[bs] += 1.0;
      vals.push_back(v);
      bx0 = std::min(bx0, x);
      bx1 = std::max(bx1, x);
      by0 = std::min(by0, y);
      by1 = std::max(by1, y);
    }
  }
  if (vals.empty()) return esf;
  esf.bbox = cv::Rect(bx0, by0, bx1 - bx0 + 1, by1 - by0 + 1);
  for (size_t b = 0; b < sv.size(); ++b) {
    if (sn[b] < 1.0) continue;  // exactly axis-aligned edges leave bins empty: they are simply absent
    esf.d.push_back(sd[b] / sn[b]);
    esf.v.push_back(sv[b] / sn[b]);
    esf.n.push_back(sn[b]);
  }
  // Saturation: a sizeable share of the band sitting exactly on its extreme value.
  const auto [mn, mx] = std::minmax_element(vals.begin(), vals.end());
  if (*mx > *mn) {
    const double lim = std::max(3.0, 0.02 * static_cast<double>(vals.size()));
    const double cmx = static_cast<double>(std::count(vals.begin(), vals.end(), *mx));
    const double cmn = static_cast<double>(std::count(vals.begin(), vals.end(), *mn));
    if (cmx >= lim) {
      esf.clip.has_hi = true;
      esf.clip.hi = *mx;
    }
    if (cmn >= lim) {
      esf.clip.has_lo = true;
      esf.clip.lo = *mn;
    }
  }
  return esf;
}

// ---------------------------------------------------------------------------------------------------------
// Gaussian fit on the ESF itself (more robust than fitting the noisy LSF): parameters a (dark level),
// c (contrast), x0 (edge offset), log sigma; Levenberg-Marquardt with a numeric Jacobian, weighted by the
// bin's noise variance.
struct GaussFit {
  double a = 0, c = 0, x0 = 0, sigma = 0;
  double chi2 = 0, rms = 0;
  int used = 0;
  bool ok = false;
};

std::vector<double> BinWeights(const Esf& esf, double noise, double contrast) {
  // Per-bin variance: noise / n plus a small model floor (0.02% of the contrast) so that a noise-free
  // photo does not make the fit infinitely picky about sub-per-mille modelling approximations.
  const double floor_v = std::pow(2e-4 * std::max(contrast, 1e-9), 2.0);
  std::vector<double> w(esf.n.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = 1.0 / (noise * noise / esf.n[i] + floor_v);
  return w;
}

GaussFit FitGaussian(const Esf& esf, const Aperture& ap, double noise) {
  GaussFit best;
  const size_t nb = esf.d.size();
  if (nb < 8) return best;
  const double hw = esf.half_width;
  // Start: plateaus from the outer thirds, midpoint crossing, 10-90% rise.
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
  if (na <= 0 || nbr <= 0) return best;
  const double a0 = sa / na, b0 = sb / nbr;
  const double c0 = b0 - a0;
  if (!(std::abs(c0) > 0.0)) return best;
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
  const std::vector<double> w = BinWeights(esf, noise, std::abs(c0));
  Clip clip = esf.clip;
  clip.s = std::max(noise, 1e-3 * std::abs(c0));
  const double smin = 0.02, smax = 2.0 * hw;

  auto model = [&](const std::array<double, 4>& p, double d) {
    return clip.Apply(p[0] + p[1] * EdgeModel(d - p[2], std::exp(p[3]), ap));
  };
  auto cost = [&](const std::array<double, 4>& p) {
    double s = 0;
    for (size_t i = 0; i < nb; ++i) {
      const double r = model(p, esf.d[i]) - esf.v[i];
      s += w[i] * r * r;
    }
    return s;
  };
  for (double start : {s0, 0.5 * s0, 2.0 * s0}) {
    std::array<double, 4> p{a0, c0, xm, std::log(std::clamp(start, smin, smax))};
    double f = cost(p);
    double lambda = 1e-3;
    const std::array<double, 4> steps{1e-4 * std::abs(c0) + 1e-9, 1e-4 * std::abs(c0) + 1e-9, 1e-4, 1e-4};
    for (int iter = 0; iter < 100; ++iter) {
      Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
      Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
      for (size_t i = 0; i < nb; ++i) {
        Eigen::Vector4d jrow;
        for (int k = 0; k < 4; ++k) {
          std::array<double, 4> pp = p, pm = p;
          pp[static_cast<size_t>(k)] += steps[static_cast<size_t>(k)];
          pm[static_cast<size_t>(k)] -= steps[static_cast<size_t>(k)];
          jrow[k] = (model(pp, esf.d[i]) - model(pm, esf.d[i])) / (2.0 * steps[static_cast<size_t>(k)]);
        }
        const double r = model(p, esf.d[i]) - esf.v[i];
        jtj += w[i] * jrow * jrow.transpose();
        jtr += w[i] * r * jrow;
      }
      bool improved = false;
      for (int tries = 0; tries < 12 && !improved; ++tries) {
        Eigen::Matrix4d aug = jtj;
        for (int k = 0; k < 4; ++k) aug(k, k) += lambda * std::max(jtj(k, k), 1e-12);
        const Eigen::Vector4d step = aug.ldlt().solve(-jtr);
        if (!step.allFinite()) {
          lambda *= 10;
          continue;
        }
        std::array<double, 4> q = p;
        for (int k = 0; k < 4; ++k) q[static_cast<size_t>(k)] += step[k];
        q[3] = std::clamp(q[3], std::log(smin), std::log(smax));
        q[2] = std::clamp(q[2], -hw, hw);
        const double fq = cost(q);
        if (fq < f) {
          const double rel = (f - fq) / std::max(f, 1e-300);
          p = q;
          f = fq;
          lambda = std::max(lambda / 3.0, 1e-9);
          improved = true;
          if (rel < 1e-10) iter = 1000;  // converged
        } else {
          lambda *= 4.0;
        }
      }
      if (!improved) break;
    }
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
  const std::array<double, 4> pb{best.a, best.c, best.x0, std::log(best.sigma)};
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

// ---------------------------------------------------------------------------------------------------------
// Measured PSF: the regularised inverse Abel transform solved on the ESF. h(r) is piecewise constant on
// rings [(k-1/2) dr, (k+1/2) dr) (ring 0 a disc); the ESF of a uniform disc of radius R has the closed form
//   D_R(x) = x sqrt(R^2 - x^2) + R^2 asin(x/R) + pi R^2 / 2   for |x| < R,
// (the area of the disc left of x), so the forward operator "Abel projection, integration to the ESF, pixel
// aperture" is exact and linear in the ring values. Fitting it to the ESF with a smoothness penalty is the
// Abel inversion of the LSF without differentiating noisy data twice; see docs/psf.md.
double DiscEsf(double x, double r) {
  if (r <= 0.0 || x <= -r) return 0.0;
  if (x >= r) return kPi * r * r;
  return x * std::sqrt(std::max(0.0, r * r - x * x)) + r * r * std::asin(std::clamp(x / r, -1.0, 1.0)) +
         0.5 * kPi * r * r;
}

struct MeasuredFit {
  std::vector<double> h;     // normalised radial profile at r_k = k dr (volume 1)
  std::vector<size_t> rows;  // ESF bins used (all but those touched by clipping)
  double dr = 0.25;
  double chi2 = 0, rms = 0, dof = 0;
  int used = 0;
  bool ok = false;
};

MeasuredFit FitMeasured(const Esf& esf, const Aperture& ap, double noise, const GaussFit& gf) {
  MeasuredFit out;
  const double hw = esf.half_width;
  const double rmax = std::min(hw - 1.0, std::max(3.0, 4.5 * gf.sigma + 2.0));
  if (rmax < 1.0) return out;
  // Rings finer than a quarter sigma resolve nothing the pixel grid can use and only add unknowns.
  out.dr = std::max({kBin, 0.25 * gf.sigma, rmax / 64.0});
  const double dr = out.dr;
  const int K = static_cast<int>(std::ceil(rmax / dr + 0.5));
  std::vector<double> bound(static_cast<size_t>(K) + 1);  // ring k = [bound[k], bound[k+1])
  for (int k = 0; k <= K; ++k) bound[static_cast<size_t>(k)] = k == 0 ? 0.0 : (k - 0.5) * dr;
  std::vector<double> area(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) {
    const double r0 = bound[static_cast<size_t>(k)], r1 = bound[static_cast<size_t>(k) + 1];
    area[static_cast<size_t>(k)] = kPi * (r1 * r1 - r0 * r0);
  }
  // Bins used: with saturation, those the clipping does not touch (the levels then come from gf).
  const bool clipped = esf.clip.has_lo || esf.clip.has_hi;
  const double s = std::max(noise, 1e-3 * std::abs(gf.c));
  std::vector<size_t> rows;
  for (size_t i = 0; i < esf.d.size(); ++i) {
    const double mu = gf.a + gf.c * EdgeModel(esf.d[i] - gf.x0, gf.sigma, ap);
    if (esf.clip.has_hi && mu > esf.clip.hi - 3.0 * s) continue;
    if (esf.clip.has_lo && mu < esf.clip.lo + 3.0 * s) continue;
    rows.push_back(i);
  }
  const int N = static_cast<int>(rows.size());
  if (N < 8) return out;
  const std::vector<double> wall = BinWeights(esf, noise, std::abs(gf.c));
  // Aperture: 8x8 midpoint samples of the pixel square projected on the normal.
  constexpr int kSub = 8;
  std::vector<double> offs;
  for (int i = 0; i < kSub; ++i)
    for (int j = 0; j < kSub; ++j) offs.push_back(((i + 0.5) / kSub - 0.5) * ap.p + ((j + 0.5) / kSub - 0.5) * ap.q);
  const int nv = K + 1;  // unknowns: [a, c_0 .. c_{K-1}]
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, nv);
  Eigen::VectorXd y(N), w(N);
  std::vector<double> disc(static_cast<size_t>(K) + 1);
  for (int r = 0; r < N; ++r) {
    const size_t i = rows[static_cast<size_t>(r)];
    A(r, 0) = 1.0;
    for (double o : offs) {
      const double x = esf.d[i] - gf.x0 + o;
      for (int k = 0; k <= K; ++k) disc[static_cast<size_t>(k)] = DiscEsf(x, bound[static_cast<size_t>(k)]);
      for (int k = 0; k < K; ++k) A(r, k + 1) += disc[static_cast<size_t>(k) + 1] - disc[static_cast<size_t>(k)];
    }
    A.row(r).tail(K) /= static_cast<double>(offs.size());
    y(r) = esf.v[i];
    w(r) = wall[i];
  }
  Eigen::MatrixXd H = A.transpose() * w.asDiagonal() * A;
  Eigen::VectorXd gvec = A.transpose() * (w.array() * y.array()).matrix();
  // Second differences of the ring values; mirror at r = 0 (h is even), zero beyond the last ring.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(K, nv);
  for (int k = 0; k < K; ++k) {
    const int km = k == 0 ? 1 : k - 1;
    if (km < K) L(k, km + 1) += 1.0;
    L(k, k + 1) -= 2.0;
    if (k + 1 < K) L(k, k + 2) += 1.0;
  }
  Eigen::MatrixXd P = L.transpose() * L;
  const double hscale = H.bottomRightCorner(K, K).trace() / std::max(P.trace(), 1e-300);
  Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(nv, nv);
  Eigen::VectorXd prior_rhs = Eigen::VectorXd::Zero(nv);
  if (clipped) {
    // Levels from the Gaussian fit: the clipped plateaus cannot give them. Strong priors on a and volume.
    const double big = 1e4 * H.diagonal().maxCoeff();
    prior(0, 0) += big;
    prior_rhs(0) += big * gf.a;
    Eigen::VectorXd vol = Eigen::VectorXd::Zero(nv);
    vol.segment(1, K) = Eigen::Map<const Eigen::VectorXd>(area.data(), K);
    const double bigv = big / std::max(vol.squaredNorm(), 1e-300);
    prior += bigv * vol * vol.transpose();
    prior_rhs += bigv * gf.c * vol;
  }
  auto chi2_of = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd r = A * x - y;
    return (w.array() * r.array().square()).sum();
  };
  auto solve = [&](double lambda, std::vector<char>* zeroed) -> Eigen::VectorXd {
    Eigen::MatrixXd M = H + lambda * hscale * P + prior;
    const double pin = 1e8 * std::max(M.diagonal().maxCoeff(), 1e-300);
    if (zeroed)
      for (int k = 0; k < K; ++k)
        if ((*zeroed)[static_cast<size_t>(k)]) M(k + 1, k + 1) += pin;
    return M.ldlt().solve(gvec + prior_rhs);
  };
  auto dof_of = [&](double lambda, const std::vector<char>* zeroed) {
    Eigen::MatrixXd M = H + lambda * hscale * P + prior;
    const double pin = 1e8 * std::max(M.diagonal().maxCoeff(), 1e-300);
    if (zeroed)
      for (int k = 0; k < K; ++k)
        if ((*zeroed)[static_cast<size_t>(k)]) M(k + 1, k + 1) += pin;
    return M.ldlt().solve(H).trace();
  };
  // Amount of smoothing by the discrepancy principle: the smoothest profile whose misfit is still what
  // the noise explains, chi2 <= N + 2 sqrt(2N) (the weights carry the measured noise variance). When no
  // profile gets there (structure no radially symmetric PSF explains: sharpening, demosaicing, a grid
  // blur), 5% above the best achievable misfit, but never tighter than the Gaussian's own misfit: the
  // measured profile need not chase what the Gaussian did not explain either. The Abel inversion amplifies
  // noise; this trades it against resolution without a hand-set knob. (GCV was tried: on these
  // few-hundred-bin ESFs it often falls into the undersmoothed end and returns oscillating rings.)
  std::vector<double> lambdas;
  for (int j = -16; j <= 8; ++j) lambdas.push_back(std::pow(10.0, 0.5 * j));
  const double chi2_min = chi2_of(solve(lambdas.front(), nullptr));
  const double slack = 2.0 * std::sqrt(2.0 * N);
  double target = 1.05 * chi2_min + slack;
  if (!clipped) target = std::min(target, gf.chi2);
  target = std::max(target, static_cast<double>(N) + slack);
  double lambda = lambdas.front();
  for (double l : lambdas) {
    const Eigen::VectorXd x = solve(l, nullptr);
    if (!x.allFinite() || chi2_of(x) > target) break;
    lambda = l;
  }
  // Non-negativity (a PSF is an intensity): pin negative rings to zero and re-solve, a few rounds.
  std::vector<char> zeroed(static_cast<size_t>(K), 0);
  Eigen::VectorXd x = solve(lambda, nullptr);
  for (int round = 0; round < 10; ++round) {
    bool any = false;
    for (int k = 0; k < K; ++k)
      if (!zeroed[static_cast<size_t>(k)] && x(k + 1) < 0.0) {
        zeroed[static_cast<size_t>(k)] = 1;
        any = true;
      }
    if (!any) break;
    x = solve(lambda, &zeroed);
  }
  for (int k = 0; k < K; ++k)
    if (zeroed[static_cast<size_t>(k)] || x(k + 1) < 0.0) x(k + 1) = 0.0;
  if (!x.allFinite()) return out;
  double volume = 0;
  for (int k = 0; k < K; ++k) volume += x(k + 1) * area[static_cast<size_t>(k)];
  if (!(volume > 0.0)) return out;
  out.h.resize(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) out.h[static_cast<size_t>(k)] = x(k + 1) / volume;
  out.chi2 = chi2_of(x);
  // Effective number of parameters of the regularised fit: trace of the influence matrix.
  out.dof = dof_of(lambda, &zeroed);
  const Eigen::VectorXd r = A * x - y;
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

// Unit step seen through the pixel aperture alone (the renderer's antialiasing): the trapezoid CDF, i.e.
// EdgeModel with sigma -> 0, where the antiderivatives of the step are x+ and x+^2 / 2.
double ApertureStep(double x, const Aperture& ap) {
  const double p = ap.p, q = ap.q;
  if (q < 1e-4) return std::clamp((x + 0.5 * p) / p, 0.0, 1.0);
  auto r2 = [](double v) { return v > 0.0 ? 0.5 * v * v : 0.0; };
  const double a = 0.5 * (p + q), b = 0.5 * (p - q);
  return std::clamp((r2(x + a) - r2(x + b) - r2(x - b) + r2(x - a)) / (p * q), 0.0, 1.0);
}

// How well a discrete kernel reproduces the photo's ESF when applied the way etalon applies it: to an
// antialiased rendering, by discrete convolution. The predicted ESF is sum_q K(q) ApertureStep(d - n.q);
// levels a, c by linear least squares. This is the yardstick for choosing between the Gaussian and the
// measured PSF: both are judged as the kernels that will actually be used, on the pixel grid.
struct KernelFit {
  double chi2 = 0, rms = 0;
  bool ok = false;
};

KernelFit FitKernelEsf(const Esf& esf, const std::vector<size_t>& rows, const cv::Mat& kernel, const EdgeLine& line,
                       double x0, const Aperture& ap, const std::vector<double>& w) {
  KernelFit out;
  if (rows.size() < 4 || kernel.empty()) return out;
  double kmax = 0;
  cv::minMaxLoc(kernel, nullptr, &kmax);
  std::vector<std::pair<double, double>> taps;  // (offset along the normal, weight)
  const int cy = kernel.rows / 2, cx = kernel.cols / 2;
  for (int i = 0; i < kernel.rows; ++i)
    for (int j = 0; j < kernel.cols; ++j) {
      const double k = Px(kernel, i, j);
      if (k > 1e-7 * kmax) taps.emplace_back(line.nx * (j - cx) + line.ny * (i - cy), k);
    }
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atb = Eigen::Vector2d::Zero();
  std::vector<double> shape(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const double d = esf.d[rows[r]] - x0;
    double sh = 0;
    for (const auto& [off, k] : taps) sh += k * ApertureStep(d - off, ap);
    shape[r] = sh;
    const Eigen::Vector2d row(1.0, sh);
    ata += w[rows[r]] * row * row.transpose();
    atb += w[rows[r]] * esf.v[rows[r]] * row;
  }
  const Eigen::Vector2d ac = ata.ldlt().solve(atb);
  if (!ac.allFinite()) return out;
  double sr = 0, sn = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    const double res = ac(0) + ac(1) * shape[r] - esf.v[rows[r]];
    out.chi2 += w[rows[r]] * res * res;
    sr += esf.n[rows[r]] * res * res;
    sn += esf.n[rows[r]];
  }
  out.rms = std::sqrt(sr / std::max(sn, 1.0));
  out.ok = std::isfinite(out.chi2) && std::isfinite(out.rms);
  return out;
}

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

cv::Mat IdentityKernel() {
  cv::Mat k = cv::Mat::zeros(3, 3, CV_32F);
  k.at<float>(1, 1) = 1.0f;
  return k;
}

}  // namespace

// ===========================================================================================================
double EstimateNoiseSigma(const cv::Mat& grey_in, cv::Rect* where) {
  if (where) *where = cv::Rect();
  if (grey_in.empty()) return 0.0;
  const cv::Mat g = ToGreyFloat(grey_in, "image");
  const int rows = g.rows, cols = g.cols;
  const int m = std::min(rows, cols);
  const int tile = m >= 64 ? 16 : std::max(std::min(m, 4), m / 4);
  if (tile * tile <= 3) return 0.0;
  const int ntx = cols / tile, nty = rows / tile;
  const int ox = (cols - ntx * tile) / 2, oy = (rows - nty * tile) / 2;
  double gmin = 0, gmax = 0;
  cv::minMaxLoc(g, &gmin, &gmax);
  const double n = static_cast<double>(tile) * tile;
  // Centred plane fit on a full square: the regressors are orthogonal, so a, b, c are closed form.
  double sxx = 0;
  for (int i = 0; i < tile; ++i) sxx += std::pow(i - 0.5 * (tile - 1), 2.0);
  sxx *= tile;
  struct Tile {
    double sigma;
    double delta;  // relative scatter of sigma for pure noise, 1/sqrt(2 dof)
    cv::Rect r;
  };
  const double qstep = gmax > gmin ? QuantisationStep(g) : 0.0;
  std::vector<double> vals;
  std::vector<Tile> all, valid;
  for (int ty = 0; ty < nty; ++ty) {
    for (int tx = 0; tx < ntx; ++tx) {
      const cv::Rect r(ox + tx * tile, oy + ty * tile, tile, tile);
      double sum = 0;
      int clipped = 0;
      for (int y = r.y; y < r.y + tile; ++y)
        for (int x = r.x; x < r.x + tile; ++x) {
          const double v = Px(g, y, x);
          sum += v;
          if (gmax > gmin && (v == gmin || v == gmax)) ++clipped;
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
      const Tile t{std::sqrt(rss / (n - 3.0)), 1.0 / std::sqrt(2.0 * (n - 3.0)), r};
      all.push_back(t);
      if (clipped <= 0.02 * n) {
        valid.push_back(t);
      } else if (clipped <= 0.9 * n) {
        // Partly saturated: the clipped pixels squash the spread, so the sigma comes from a censored-normal
        // fit (flat model: saturated backgrounds are flat) — unless both extremes occur in the tile.
        vals.clear();
        int at_min = 0, at_max = 0;
        for (int y = r.y; y < r.y + tile; ++y)
          for (int x = r.x; x < r.x + tile; ++x) {
            const double v = Px(g, y, x);
            vals.push_back(v);
            at_min += v == gmin ? 1 : 0;
            at_max += v == gmax ? 1 : 0;
          }
        if (at_min > 0 && at_max > 0) continue;
        const bool upper = at_max > 0;
        const double cs = CensoredSigma(vals, upper ? gmax : gmin, upper, qstep);
        const double unclipped = n - (upper ? at_max : at_min);
        if (cs >= 0.0) valid.push_back({cs, 1.0 / std::sqrt(2.0 * std::max(unclipped - 1.0, 1.0)) * 1.3, r});
      }
    }
  }
  if (all.empty()) return 0.0;
  if (valid.empty()) valid = all;
  // Robust choice of the flat tiles. For pure noise a tile's sigma scatters by delta = 1/sqrt(2(n-3)) of
  // itself; edges and texture only ever raise it. Start from the flattest tile corrected for being the
  // minimum of M draws (expected minimum ~ sigma (1 - z_M delta), z_M the Gumbel location), then pool the
  // variance of every tile consistent with that level (sigma_t <= s (1 + 3.5 delta)) and iterate.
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
  if (where) {
    double bestd = std::numeric_limits<double>::infinity();
    for (const auto& t : valid)
      if (std::abs(t.sigma - s) < bestd) {
        bestd = std::abs(t.sigma - s);
        *where = t.r;
      }
  }
  return std::isfinite(s) ? s : 0.0;
}

cv::Mat MakeGaussianKernel(double sigma_px) {
  if (!std::isfinite(sigma_px) || sigma_px <= 1e-6) {
    cv::Mat k = cv::Mat::zeros(3, 1, CV_32F);
    k.at<float>(1, 0) = 1.0f;
    return k;
  }
  // Radius 3.5 sigma keeps 99.95% of the 1-D mass; capped so that absurd sigmas cannot exhaust memory.
  const int r = std::clamp(static_cast<int>(std::ceil(3.5 * sigma_px)), 1, 4096);
  // Variance of the untruncated sampled Gaussian of width s.
  auto sampled_variance = [](double s) {
    const int rr = static_cast<int>(std::ceil(8.0 * s)) + 2;
    double sum = 0, var = 0;
    for (int i = -rr; i <= rr; ++i) {
      const double e = std::exp(-0.5 * (i / s) * (i / s));
      sum += e;
      var += e * i * i;
    }
    return var / sum;
  };
  // Point samples of a Gaussian narrower than ~0.6 px blur far less than sigma (at sigma 0.3 the sampled
  // kernel's variance is that of sigma 0.09): widen the sampled Gaussian until its discrete variance is
  // sigma^2, since sigma is measured as a continuous blur (§6.2.4) and the reference must get the same
  // second moment. Taps differ from the plain sampled Gaussian by < 1e-3 at 0.7 px, < 1e-7 from 1 px.
  double s_use = sigma_px;
  if (sigma_px < 1.5) {
    double lo = 0.5 * sigma_px, hi = 3.0 * sigma_px + 0.5;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (sampled_variance(mid) < sigma_px * sigma_px)
        lo = mid;
      else
        hi = mid;
    }
    s_use = 0.5 * (lo + hi);
  }
  std::vector<double> v(static_cast<size_t>(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) {
    const double e = std::exp(-0.5 * (i / s_use) * (i / s_use));
    v[static_cast<size_t>(i + r)] = e;
    sum += e;
  }
  for (double& e : v) e /= sum;
  cv::Mat k(2 * r + 1, 1, CV_32F);
  for (int i = 0; i < 2 * r + 1; ++i) k.at<float>(i, 0) = static_cast<float>(v[static_cast<size_t>(i)]);
  return k;
}

PsfModel MakeGaussianPsf(double sigma_px) {
  PsfModel m;
  m.kind = PsfModel::Kind::Gaussian;
  m.sigma_px = std::isfinite(sigma_px) && sigma_px > 0 ? sigma_px : 0.0;
  const cv::Mat k = MakeGaussianKernel(m.sigma_px);
  m.kernel = k * k.t();
  return m;
}

cv::Mat BlurWithPsf(const cv::Mat& image, const PsfModel& psf) {
  if (image.empty()) return cv::Mat();
  cv::Mat src;
  image.convertTo(src, CV_32F);
  cv::Mat dst;
  if (psf.kind == PsfModel::Kind::Gaussian || psf.kernel.empty()) {
    const cv::Mat k = MakeGaussianKernel(psf.sigma_px);
    cv::sepFilter2D(src, dst, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    return dst;
  }
  cv::Mat k;
  psf.kernel.convertTo(k, CV_32F);
  if (k.channels() != 1) throw InputError("", "", "PSF kernel must have one channel");
  // Odd size so the PSF centre is a pixel; then flip: filter2D correlates, a PSF convolves.
  if (k.rows % 2 == 0 || k.cols % 2 == 0) {
    cv::Mat padded = cv::Mat::zeros(k.rows | 1, k.cols | 1, CV_32F);
    k.copyTo(padded(cv::Rect(0, 0, k.cols, k.rows)));
    k = padded;
  }
  cv::Mat kf;
  cv::flip(k, kf, -1);
  cv::filter2D(src, dst, CV_32F, kf, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  return dst;
}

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

cv::Mat KernelFromRadialProfile(const std::vector<double>& h, double dr, int radius_px) {
  if (h.empty() || !(dr > 0.0) || !std::isfinite(dr)) return IdentityKernel();
  std::vector<double> hp(h.size());
  for (size_t k = 0; k < h.size(); ++k) hp[k] = std::isfinite(h[k]) ? std::max(0.0, h[k]) : 0.0;
  auto value = [&](double r) {
    const double u = r / dr;
    const size_t k = static_cast<size_t>(u);
    if (k >= hp.size()) return 0.0;
    const double f = u - static_cast<double>(k);
    const double next = k + 1 < hp.size() ? hp[k + 1] : 0.0;
    return hp[k] * (1.0 - f) + next * f;
  };
  if (radius_px < 0) {
    // Radius enclosing 99.9% of the volume 2 pi int h(r) r dr (the central disc r < dr/2 weighs 1/8 of
    // the ring at r = dr).
    std::vector<double> cum(hp.size() + 1, 0.0);
    for (size_t k = 0; k < hp.size(); ++k) cum[k + 1] = cum[k] + hp[k] * (k == 0 ? 0.125 : static_cast<double>(k));
    const double total = cum.back();
    double rr = 1.0;
    if (total > 0.0)
      for (size_t k = 0; k <= hp.size(); ++k)
        if (cum[k] >= 0.999 * total) {
          rr = static_cast<double>(k) * dr;
          break;
        }
    radius_px = std::clamp(static_cast<int>(std::ceil(rr)), 1, 4096);
  }
  radius_px = std::clamp(radius_px, 1, 4096);
  const int size = 2 * radius_px + 1;
  cv::Mat k(size, size, CV_32F);
  double sum = 0;
  std::vector<double> vals(static_cast<size_t>(size) * static_cast<size_t>(size));
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) {
      const double v = value(std::hypot(i - radius_px, j - radius_px));
      vals[static_cast<size_t>(i) * static_cast<size_t>(size) + static_cast<size_t>(j)] = v;
      sum += v;
    }
  if (!(sum > 0.0)) return IdentityKernel();
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j)
      k.at<float>(i, j) =
          static_cast<float>(vals[static_cast<size_t>(i) * static_cast<size_t>(size) + static_cast<size_t>(j)] / sum);
  return k;
}

PsfEstimate EstimatePsf(const cv::Mat& photo, std::optional<cv::Rect> roi) {
  PsfEstimate est;
  est.psf = MakeGaussianPsf(0.0);
  const cv::Mat g = ToGreyFloat(photo, "photo");
  const cv::Rect full(0, 0, g.cols, g.rows);
  cv::Rect region = full;
  if (roi) {
    region = *roi & full;
    if (region.empty()) throw InputError("", "", "PSF region lies outside the photo");
  }
  est.noise_sigma = EstimateNoiseSigma(g, &est.flat_roi);
  const double noise = est.noise_sigma;

  const auto det = DetectEdge(g, region, noise);
  if (!det) return est;
  EdgeLine line = det->line;
  double w_max = det->WMax(1.0);

  // Band half-width: start at 12 px, then 6 sigma + 5 (the ESF must reach both plateaus), re-fitting
  // until it settles. The per-line centroid window narrows to 3 sigma + 2 once sigma is known, which cuts
  // the noise in the centroids (ISO 12233 windows the LSF for the same reason).
  double W = std::min(w_max, 12.0);
  double wc = W;
  Esf esf;
  GaussFit gf;
  Aperture ap;
  bool fitted = false;
  int lines_used = 0;
  for (int pass = 0; pass < 4; ++pass) {
    for (int r = 0; r < 2; ++r) lines_used = RefineLine(g, region, line, wc);
    ap = MakeAperture(line.nx, line.ny);
    fitted = true;
    esf = BuildEsf(g, region, line, W);
    gf = FitGaussian(esf, ap, noise);
    if (!gf.ok) return est;
    w_max = det->WMax(gf.sigma);
    const double w_need = std::clamp(6.0 * gf.sigma + 5.0, 10.0, w_max);
    const double wc_need = std::clamp(3.0 * gf.sigma + 2.0, 3.0, w_need);
    if (pass > 0 && std::abs(w_need - W) < 1.0 && std::abs(wc_need - wc) < 0.5) break;
    W = w_need;
    wc = wc_need;
  }
  if (!fitted || lines_used < 10) return est;
  // A real edge: a contrast well above the noise, and a blur the band can hold.
  const double level = std::abs(gf.a) + std::abs(gf.a + gf.c);
  if (!(gf.c > 5.0 * noise) || !(gf.c > 1e-6 * level) || gf.c <= 0.0) return est;
  if (!(gf.sigma < esf.half_width / 3.0)) return est;

  est.edge_found = true;
  est.gaussian_sigma_px = gf.sigma;
  est.edge_contrast = gf.c;
  est.edge_roi = esf.bbox;
  double ang = std::atan2(line.nx, -line.ny) * 180.0 / kPi;  // direction e = (-ny, nx)
  ang = std::fmod(ang + 360.0, 180.0);
  est.edge_angle_deg = ang >= 180.0 ? 0.0 : ang;
  est.psf = MakeGaussianPsf(gf.sigma);

  const MeasuredFit mf = FitMeasured(esf, ap, noise, gf);
  std::vector<size_t> all_rows(esf.d.size());
  std::iota(all_rows.begin(), all_rows.end(), size_t{0});
  const std::vector<size_t>& rows = mf.ok ? mf.rows : all_rows;
  const std::vector<double> w = BinWeights(esf, noise, gf.c);
  const KernelFit kg = FitKernelEsf(esf, rows, est.psf.kernel, line, gf.x0, ap, w);
  est.fit_residual_gaussian = kg.ok ? kg.rms : gf.rms;
  est.fit_residual_measured = est.fit_residual_gaussian;
  if (mf.ok) {
    est.measured_kernel = KernelFromRadialProfile(mf.h, mf.dr);
    const KernelFit km = FitKernelEsf(esf, rows, est.measured_kernel, line, gf.x0, ap, w);
    if (km.ok && kg.ok) {
      est.fit_residual_measured = km.rms;
      // The measured PSF only when the Gaussian kernel is statistically inadequate (reduced chi^2 above 2)
      // and the measured kernel halves the misfit: a Gaussian is smoother, separable and cheaper.
      const double red_g = kg.chi2 / std::max(1.0, static_cast<double>(rows.size()) - 4.0);
      if (red_g > 2.0 && km.chi2 < 0.5 * kg.chi2) {
        est.psf.kind = PsfModel::Kind::Measured;
        est.psf.kernel = est.measured_kernel;
      }
    }
  }
  return est;
}

}  // namespace etalon
