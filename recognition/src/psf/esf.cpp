#include "esf.h"

#include <algorithm>
#include <cmath>

#include "grey_image.h"

namespace etalon::psf {
namespace {

// Saturation: a sizeable share (2%, at least 3 pixels) of the band sitting exactly on its extreme value.
Clip DetectClip(const std::vector<double>& vals) {
  Clip clip;
  const auto [mn, mx] = std::minmax_element(vals.begin(), vals.end());
  if (*mx > *mn) {
    const double lim = std::max(3.0, 0.02 * static_cast<double>(vals.size()));
    const double cmx = static_cast<double>(std::count(vals.begin(), vals.end(), *mx));
    const double cmn = static_cast<double>(std::count(vals.begin(), vals.end(), *mn));
    if (cmx >= lim) {
      clip.has_hi = true;
      clip.hi = *mx;
    }
    if (cmn >= lim) {
      clip.has_lo = true;
      clip.lo = *mn;
    }
  }
  return clip;
}

// Inclusive pixel bounds of the band's four corners, clipped to the region (empty when x1 < x0 or y1 < y0).
struct PixelBounds {
  int x0, x1, y0, y1;
};

PixelBounds BandBounds(const cv::Rect& region, const EdgeLine& line, double halfWidth) {
  const double ex = -line.ny, ey = line.nx;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (double t : {line.t0, line.t1})
    for (double d : {-halfWidth, halfWidth}) {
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
  return {x0, x1, y0, y1};
}

}  // namespace

Esf BuildEsf(const cv::Mat& g, const cv::Rect& region, const EdgeLine& line, double halfWidth) {
  Esf esf;
  esf.halfWidth = halfWidth;
  const auto [x0, x1, y0, y1] = BandBounds(region, line, halfWidth);
  const int nbins = static_cast<int>(std::ceil(2.0 * halfWidth / kBin));
  std::vector<double> sv(static_cast<size_t>(nbins), 0.0), sd(sv), sn(sv);
  std::vector<double> vals;
  int bx0 = x1, bx1 = x0, by0 = y1, by1 = y0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d = line.D(x, y);
      if (std::abs(d) >= halfWidth) continue;
      const double t = line.T(x, y);
      if (t < line.t0 || t > line.t1) continue;
      const int b = std::clamp(static_cast<int>(std::floor((d + halfWidth) / kBin)), 0, nbins - 1);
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
  esf.clip = DetectClip(vals);
  return esf;
}

std::vector<double> BinWeights(const Esf& esf, double noise, double contrast) {
  // Per-bin variance: noise / n plus a small model floor (0.02% of the contrast) so that a noise-free
  // photo does not make the fit infinitely picky about sub-per-mille modelling approximations.
  const double floorV = std::pow(2e-4 * std::max(contrast, 1e-9), 2.0);
  std::vector<double> w(esf.n.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = 1.0 / (noise * noise / esf.n[i] + floorV);
  return w;
}

}  // namespace etalon::psf
