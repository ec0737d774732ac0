#include "etalon/renderer/lens_distortion.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace etalon {

namespace {

double MaxAbs(const Vec2& v) { return std::fmax(std::fabs(v.x), std::fabs(v.y)); }

// The image's half-size in normalised coordinates: its border (pixel edges at −0.5 and W − 0.5) is at
// x' = ±W/(2f), y' = ±H/(2f).
Vec2 HalfSize(int width, int height, double focal_px) { return {0.5 * width / focal_px, 0.5 * height / focal_px}; }

// 4·n points around the rectangle [−h, h], in order (each side from one corner to the next, its end left out).
std::vector<Vec2> BorderPoints(const Vec2& h, int n) {
  const Vec2 corners[4] = {{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}};
  std::vector<Vec2> pts;
  pts.reserve(static_cast<size_t>(4 * n));
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < n; ++i) pts.push_back(glm::mix(corners[s], corners[(s + 1) % 4], double(i) / n));
  return pts;
}

// The map and its Jacobian at one point, sharing their terms (the inverse needs both at every iterate).
struct MapAndJacobian {
  Vec2 distorted;
  LensDistortion::Jacobian j;
};

MapAndJacobian Evaluate(const LensDistortion& d, const Vec2& ideal) {
  const double x = ideal.x, y = ideal.y, r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double dRadial = 2 * d.k1 + r2 * (4 * d.k2 + r2 * 6 * d.k3);  // ∂radial/∂x = dRadial·x, ∂/∂y = dRadial·y
  const Vec2 q(x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x),
               y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y);
  const double xy = dRadial * x * y + 2 * d.p1 * x + 2 * d.p2 * y;
  return {q,
          {radial + dRadial * x * x + 2 * d.p1 * y + 6 * d.p2 * x, xy,
           radial + dRadial * y * y + 6 * d.p1 * y + 2 * d.p2 * x}};
}

}  // namespace

LensDistortion::Jacobian LensDistortion::JacobianAt(const Vec2& ideal) const { return Evaluate(*this, ideal).j; }

LensDistortion::Inverse LensDistortion::Undistort(const Vec2& distorted) const {
  Vec2 p = distorted;
  MapAndJacobian m = Evaluate(*this, p);
  Vec2 e = m.distorted - distorted;
  double err = MaxAbs(e);
  for (int it = 0; it < kUndistortIterations && err > kUndistortTolerance; ++it) {
    const double det = m.j.Det();
    if (!(det > 0)) break;  // a fold under the iterate: no step to trust
    const Vec2 step((m.j.yy * e.x - m.j.xy * e.y) / det, (m.j.xx * e.y - m.j.xy * e.x) / det);
    // Damped: the full step unless it fails to reduce the residual (far from the root, strong distortion).
    double lambda = 1;
    Vec2 pn = p;
    MapAndJacobian mn = m;
    double errN = err;
    for (int halve = 0; halve < 30; ++halve, lambda *= 0.5) {
      pn = p - lambda * step;
      mn = Evaluate(*this, pn);
      errN = MaxAbs(mn.distorted - distorted);
      if (errN < err) break;
    }
    if (!(errN < err)) break;  // no progress: the residual is at its rounding floor, or there is no root
    p = pn;
    m = mn;
    e = m.distorted - distorted;
    err = errN;
  }
  return {p, err <= kUndistortTolerance};
}

std::optional<IdealExtent> IdealImageExtent(const LensDistortion& d, int width, int height, double focal_px) {
  const std::vector<Vec2> border = BorderPoints(HalfSize(width, height, focal_px), 64);
  Vec2 lo(kInf), hi(-kInf), prev(0.0);
  double step = 0;
  for (size_t i = 0; i <= border.size(); ++i) {
    const LensDistortion::Inverse u = d.Undistort(border[i % border.size()]);
    if (!u.converged) return std::nullopt;
    lo = glm::min(lo, u.ideal);
    hi = glm::max(hi, u.ideal);
    if (i > 0) step = std::max(step, glm::length(u.ideal - prev));
    prev = u.ideal;
  }
  // The inverse image of the border is a closed curve around every ray of the image; between two of its
  // points it bows out by less than their distance. The 1/32 margin makes DistortionProblem's rules hold a
  // little beyond the image, not just up to its last pixel.
  const double grow = std::max(step, std::max(hi.x - lo.x, hi.y - lo.y) / 32);
  return IdealExtent{lo - Vec2(grow), hi + Vec2(grow)};
}

std::string DistortionProblem(const LensDistortion& d, int width, int height, double focal_px) {
  const Vec2 h = HalfSize(width, height, focal_px);
  const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
  auto pixel = [&](const Vec2& q) { return fmt::format("({:.1f}, {:.1f})", cx + focal_px * q.x, cy + focal_px * q.y); };
  // The inverse everywhere on the border (the points the extent needs) and over the image.
  std::vector<Vec2> probes = BorderPoints(h, 64);
  for (int i = 0; i <= 32; ++i)
    for (int k = 0; k <= 32; ++k) probes.emplace_back(h.x * (k / 16.0 - 1), h.y * (i / 16.0 - 1));
  for (const Vec2& q : probes)
    if (!d.Undistort(q).converged)
      return fmt::format(
          "folds the image: no ray reaches image point {} px (the inverse of the distortion does not converge); "
          "lens distortion must map the image one-to-one",
          pixel(q));
  const std::optional<IdealExtent> e = IdealImageExtent(d, width, height, focal_px);
  if (!e) return "folds the image: the inverse of the distortion does not converge on the image's border";
  const double rMax = glm::length(glm::max(glm::abs(e->lo), glm::abs(e->hi)));
  for (int i = 0; i <= 1024; ++i) {
    const double r = rMax * i / 1024;
    const double slope = d.RadialSlope(r);
    if (!(slope > 0))
      return fmt::format(
          "folds the image: d(r (1 + k1 r^2 + k2 r^4 + k3 r^6))/dr = {:.4g} <= 0 at r = {:.4g}, in the image's extent "
          "(which reaches r = {:.4g}); lens distortion must map the image one-to-one",
          slope, r, rMax);
  }
  for (int i = 0; i <= 128; ++i)
    for (int k = 0; k <= 128; ++k) {
      const Vec2 p = glm::mix(e->lo, e->hi, Vec2(k / 128.0, i / 128.0));
      // The Jacobian is symmetric: its eigenvalues are mean ± spread, both > 0 (positive definite, so the
      // determinant > 0) where the map does not fold.
      const LensDistortion::Jacobian j = d.JacobianAt(p);
      const double mean = 0.5 * (j.xx + j.yy), spread = std::hypot(0.5 * (j.xx - j.yy), j.xy);
      const double big = mean + spread, small = mean - spread;
      if (!(small > 0))
        return fmt::format(
            "folds the image: the Jacobian of the distortion has the eigenvalue {:.4g} <= 0 (determinant {:.4g}) "
            "at ideal point ({:.4g}, {:.4g}) (normalised), in the image's extent; lens distortion must map the image "
            "one-to-one",
            small, j.Det(), p.x, p.y);
      if (big > kMaxDistortionScale || small < 1 / kMaxDistortionScale)
        return fmt::format(
            "{} the image {:.3g} times at ideal point ({:.4g}, {:.4g}) (normalised), in the image's extent: no lens "
            "distorts by more than a factor of {:g}",
            big > kMaxDistortionScale ? "stretches" : "shrinks", big > kMaxDistortionScale ? big : 1 / small, p.x, p.y,
            kMaxDistortionScale);
    }
  return "";
}

}  // namespace etalon
