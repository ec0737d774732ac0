#include "edge_detection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "etalon/core/math.h"
#include "grey_image.h"

namespace etalon::psf {
namespace {

struct EdgePoint {
  double x, y, gx, gy, mag;
};

// Gradient of the region smoothed by a Gaussian of kSmooth px, thresholded at max(0.2 max|grad|,
// 4 sigma_grad) and thinned by non-maximum suppression along the quantised gradient direction. Empty when
// the strongest gradient does not stand out of the noise.
std::vector<EdgePoint> EdgePoints(const cv::Mat& g, const cv::Rect& region, double noise) {
  constexpr double kSmooth = 1.5;
  cv::Mat sm, gx, gy;
  cv::GaussianBlur(g(region), sm, cv::Size(0, 0), kSmooth, kSmooth, cv::BORDER_REPLICATE);
  cv::Sobel(sm, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(sm, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Mat mag;
  cv::magnitude(gx, gy, mag);
  const int w = region.width, h = region.height;
  constexpr int kBorder = 3;  // smoothing and Sobel see the replicated border there
  double maxMag = 0.0;
  for (int y = kBorder; y < h - kBorder; ++y)
    for (int x = kBorder; x < w - kBorder; ++x) maxMag = std::max(maxMag, Px(mag, y, x));
  // Std of one derivative component of white noise after Gaussian smoothing: noise / sqrt(8 pi s^4).
  const double gradNoise = noise / std::sqrt(8.0 * kPi * std::pow(kSmooth, 4.0));
  if (!(maxMag > 1e-9) || maxMag < 6.0 * gradNoise) return {};
  const double thr = std::max(0.2 * maxMag, 4.0 * gradNoise);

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
  return pts;
}

// Hough accumulator over theta in [0, 180) (0.5 deg) and rho (1 px), relative to the region centre.
constexpr int kNTheta = 360;
constexpr double kDTheta = kPi / kNTheta;
constexpr int kSpread = 6;  // +-3 deg around the point's gradient direction

struct Hough {
  double cx = 0.0, cy = 0.0;
  int rmax = 0, nrho = 0;
  std::vector<double> acc;  // [theta][rho]
  std::array<double, kNTheta> cos_t{}, sin_t{};
};

// Each point votes only near its own gradient direction, weighted by gradient magnitude (tapering off
// with the angular distance).
Hough VoteHough(const std::vector<EdgePoint>& pts, const cv::Rect& region) {
  Hough hg;
  hg.cx = region.x + 0.5 * (region.width - 1);
  hg.cy = region.y + 0.5 * (region.height - 1);
  hg.rmax = static_cast<int>(std::ceil(0.5 * std::hypot(region.width, region.height))) + 2;
  hg.nrho = 2 * hg.rmax + 1;
  hg.acc.assign(static_cast<size_t>(kNTheta) * static_cast<size_t>(hg.nrho), 0.0);
  for (int i = 0; i < kNTheta; ++i) {
    hg.cos_t[static_cast<size_t>(i)] = std::cos(i * kDTheta);
    hg.sin_t[static_cast<size_t>(i)] = std::sin(i * kDTheta);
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
      const double rho = sign * ((pt.x - hg.cx) * hg.cos_t[its] + (pt.y - hg.cy) * hg.sin_t[its]);
      const int ir = static_cast<int>(std::lround(rho)) + hg.rmax;
      if (ir < 0 || ir >= hg.nrho) continue;
      hg.acc[its * static_cast<size_t>(hg.nrho) + static_cast<size_t>(ir)] +=
          pt.mag * (1.0 - std::abs(j) / (kSpread + 1.0));
    }
  }
  return hg;
}

// Peak of the 3x3-summed accumulator (theta wraps with rho mirrored; ignored at the seam for simplicity),
// as a line in image coordinates (t0, t1 not set). nullopt when nothing voted.
std::optional<EdgeLine> HoughPeak(const Hough& hg) {
  double best = -1.0;
  int bt = 0, br = 0;
  for (int it = 0; it < kNTheta; ++it) {
    for (int ir = 1; ir + 1 < hg.nrho; ++ir) {
      double s = 0.0;
      for (int dt = -1; dt <= 1; ++dt) {
        const int jt = (it + dt + kNTheta) % kNTheta;
        const size_t row = static_cast<size_t>(jt) * static_cast<size_t>(hg.nrho);
        for (int dr = -1; dr <= 1; ++dr) s += hg.acc[row + static_cast<size_t>(ir + dr)];
      }
      if (s > best) {
        best = s;
        bt = it;
        br = ir;
      }
    }
  }
  if (!(best > 0.0)) return std::nullopt;
  EdgeLine line;
  line.nx = hg.cos_t[static_cast<size_t>(bt)];
  line.ny = hg.sin_t[static_cast<size_t>(bt)];
  line.rho = static_cast<double>(br - hg.rmax) + line.nx * hg.cx + line.ny * hg.cy;
  return line;
}

// Points supporting the line n . p = rho: within 2 px of it, gradient within 10 deg of its normal.
std::vector<const EdgePoint*> SupportingPoints(const std::vector<EdgePoint>& pts, const EdgeLine& line) {
  std::vector<const EdgePoint*> out;
  const double cosTol = std::cos(10.0 * kPi / 180.0);
  for (const auto& pt : pts) {
    if (std::abs(line.nx * pt.x + line.ny * pt.y - line.rho) > 2.0) continue;
    if (std::abs(pt.gx * line.nx + pt.gy * line.ny) < cosTol * pt.mag) continue;
    out.push_back(&pt);
  }
  return out;
}

// Longest run of the sorted positions ts with gaps of at most 4 px, as the indices of its first and last
// element: one straight edge of one object, not two collinear ones.
std::pair<size_t, size_t> LongestRun(const std::vector<double>& ts) {
  size_t runStart = 0, best_start = 0, best_end = 0;
  for (size_t i = 1; i <= ts.size(); ++i) {
    if (i == ts.size() || ts[i] - ts[i - 1] > 4.0) {
      if (ts[i - 1] - ts[runStart] > ts[best_end] - ts[best_start]) {
        best_start = runStart;
        best_end = i - 1;
      }
      runStart = i;
    }
  }
  return {best_start, best_end};
}

// ISO 12233 per-line centroids. Scan coordinate u (y for rows, x for columns), edge coordinate c (x for
// rows, y for columns): on each scan line u crossing the segment, the centroid c of the Hamming-windowed
// central-difference derivative within halfWidth (along the normal) of the line's crossing.
void LineCentroids(const cv::Mat& g, const cv::Rect& region, const EdgeLine& line, double halfWidth,
                   std::vector<double>& us, std::vector<double>& cs) {
  const bool rows = std::abs(line.nx) >= std::abs(line.ny);
  const double nu = rows ? line.ny : line.nx;  // component of n along the scan coordinate
  const double nc = rows ? line.nx : line.ny;  // component of n along the edge coordinate
  const double sgn = nc > 0 ? 1.0 : -1.0;      // brightness increases with c when nc > 0
  const double ex = -line.ny, ey = line.nx;
  auto uOfT = [&](double t) { return rows ? line.rho * line.ny + t * ey : line.rho * line.nx + t * ex; };
  const double ua = uOfT(line.t0), ub = uOfT(line.t1);
  const int uLoReg = rows ? region.y : region.x;
  const int uHiReg = rows ? region.y + region.height - 1 : region.x + region.width - 1;
  const int cLoReg = rows ? region.x : region.y;
  const int cHiReg = rows ? region.x + region.width - 1 : region.y + region.height - 1;
  const int u0 = std::max(uLoReg, static_cast<int>(std::ceil(std::min(ua, ub))));
  const int u1 = std::min(uHiReg, static_cast<int>(std::floor(std::max(ua, ub))));
  const double hw = halfWidth / std::abs(nc);
  for (int u = u0; u <= u1; ++u) {
    const double cp = (line.rho - nu * u) / nc;
    const int lo = static_cast<int>(std::floor(cp - hw)), hi = static_cast<int>(std::ceil(cp + hw));
    if (lo - 1 < cLoReg || hi + 1 > cHiReg) continue;  // a truncated window would bias the centroid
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
}

// c = a + b u by least squares, twice re-fitted without outliers beyond 3.5 robust sigmas (MAD). The
// coefficients stay at the last completed pass (0, 0 before the first) when fewer than 10 points remain.
std::pair<double, double> FitRobustLine(const std::vector<double>& us, const std::vector<double>& cs) {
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
  return {a, b};
}

}  // namespace

double Detection::WMax(double sigma) const {
  std::vector<double> far;
  for (double d : other_d)
    if (d > 3.0 * sigma + 4.0) far.push_back(d);
  if (far.empty()) return 64.0;
  const size_t k = std::min(far.size() - 1, std::max<size_t>(2, support / 20));
  if (k >= far.size()) return 64.0;
  return std::clamp(far[k] - 3.0 * sigma - 1.0, 6.0, 64.0);
}

std::optional<Detection> DetectEdge(const cv::Mat& g, const cv::Rect& region, double noise) {
  if (region.width < 12 || region.height < 12) return std::nullopt;
  const std::vector<EdgePoint> pts = EdgePoints(g, region, noise);
  if (pts.size() < 10) return std::nullopt;
  const std::optional<EdgeLine> peak = HoughPeak(VoteHough(pts, region));
  if (!peak) return std::nullopt;
  EdgeLine line = *peak;

  // Polarity: make n point to the bright side, as the majority of the supporting points say.
  const std::vector<const EdgePoint*> sup = SupportingPoints(pts, line);
  double pol = 0.0;
  for (const auto* pt : sup) pol += pt->gx * line.nx + pt->gy * line.ny;
  if (pol < 0.0) {
    line.nx = -line.nx;
    line.ny = -line.ny;
    line.rho = -line.rho;
  }
  std::vector<double> ts;
  for (const auto* pt : sup)
    if (pt->gx * line.nx + pt->gy * line.ny > 0.0) ts.push_back(line.T(pt->x, pt->y));
  if (ts.size() < 10) return std::nullopt;
  std::sort(ts.begin(), ts.end());
  const auto [run_first, run_last] = LongestRun(ts);
  line.t0 = ts[run_first];
  line.t1 = ts[run_last];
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

int RefineLine(const cv::Mat& g, const cv::Rect& region, EdgeLine& line, double halfWidth) {
  std::vector<double> us, cs;
  LineCentroids(g, region, line, halfWidth, us, cs);
  if (us.size() < 10) return static_cast<int>(us.size());
  const auto [a, b] = FitRobustLine(us, cs);
  if (!std::isfinite(a) || !std::isfinite(b)) return 0;
  const bool rows = std::abs(line.nx) >= std::abs(line.ny);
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
  const double ex = -line.ny, ey = line.nx;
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

}  // namespace etalon::psf
