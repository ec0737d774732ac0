#include "framing.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "case_values.h"
#include "etalon/core/error.h"
#include "etalon/core/geometry2d.h"
#include "etalon/renderer/render.h"

namespace etalon::synth {
namespace {

constexpr int kMaxFramingAttempts = 5000;

// The larger side of the part's silhouette box in the image: rays on a grid over the projected model box
// (cheap: a few thousand rays against one object, no ground).
double SilhouetteSpan(const Model& model, const Vec3& position, double azimuth_deg, const Camera& cam, double x0,
                      double y0, double x1, double y1) {
  constexpr int kGrid = 48;
  Scene s;
  s.camera = cam;
  s.ground.reset();
  s.AddObject(model, position, azimuth_deg);
  s.Finalize();
  const double dx = (x1 - x0) / kGrid, dy = (y1 - y0) / kGrid;
  double lx = kInf, ly = kInf, hx = -kInf, hy = -kInf;
  for (int i = 0; i <= kGrid; ++i)
    for (int j = 0; j <= kGrid; ++j) {
      const double x = x0 + j * dx, y = y0 + i * dy;
      if (TraceRay(s, cam.PrimaryRay(x, y)).id != 2) continue;
      lx = std::min(lx, x), hx = std::max(hx, x), ly = std::min(ly, y), hy = std::max(hy, y);
    }
  if (!(hx >= lx)) return 0.0;
  return std::max(hx - lx + dx, hy - ly + dy);  // + one cell: the sampled extent under-estimates by ~a cell
}

// Fraction of the part's shadow shell (its box and the box swept along the sun onto the belt, §5.3) that
// projects inside the image.
double ShadowInsideFraction(const Camera& cam, const std::array<Vec3, 8>& box, const Vec3& toSun) {
  std::vector<Vec2> ground;
  for (const Vec3& c : box) {
    const double h = std::max(0.0, c.z);
    ground.emplace_back(c.x, c.y);
    ground.emplace_back(c.x - toSun.x * h / toSun.z, c.y - toSun.y * h / toSun.z);
  }
  std::vector<Vec2> image;
  for (const Vec2& g : ConvexHull(ground)) {
    const auto q = cam.Project(Vec3(g.x, g.y, 0.0));
    if (!q) return 0.0;
    image.push_back(*q);
  }
  // A projective map keeps straight lines straight, so the projected hull is the hull of the projections.
  const std::vector<Vec2> poly = ConvexHull(image);
  const double total = PolygonArea(poly);
  if (!(total > 0)) return 1.0;
  const double inside = PolygonArea(ClipToRect(poly, -0.5, -0.5, cam.width() - 0.5, cam.height() - 0.5));
  return inside / total;
}

}  // namespace

std::array<Vec3, 8> PlacedCorners(const Bounds3& b, const Vec3& position, double azimuth_deg) {
  const Affine w = PlacementTransform(position, azimuth_deg);
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) c[static_cast<size_t>(i)] = w.Apply(b.Corner(i));
  return c;
}

std::optional<Vec3> OnBelt(const Camera& cam, double x, double y) {
  const Vec3 d = cam.Direction(x, y);
  if (!(d.z < -1e-9)) return std::nullopt;
  return cam.position() + d * (-cam.position().z / d.z);
}

bool ProjectBox(const Camera& cam, const std::array<Vec3, 8>& pts, double& x0, double& y0, double& x1, double& y1) {
  x0 = y0 = kInf;
  x1 = y1 = -kInf;
  for (const Vec3& p : pts) {
    const auto q = cam.Project(p);
    if (!q) return false;
    x0 = std::min(x0, q->x);
    y0 = std::min(y0, q->y);
    x1 = std::max(x1, q->x);
    y1 = std::max(y1, q->y);
  }
  return true;
}

// Draws the camera pose, focal length and the part's position until the framing constraints hold.
Framing DrawFraming(const SynthOptions& o, const Model& model, double azimuth_deg, const Vec3& toSun, Rng& rng,
                    int index) {
  const int W = o.width, H = o.height;
  const double spanScale = std::min(W / 640.0, H / 480.0);
  const double margin = std::max(2.0, o.marginFraction * std::min(W, H));
  const double diameter = std::max(glm::length(model.bounds.Diagonal()), 1e-9);
  const double horizonLimit = -std::sin(Radians(o.horizonMargin_deg));
  for (int attempt = 0; attempt < kMaxFramingAttempts; ++attempt) {
    const double R = rng.Uniform(o.distanceMin_m, o.distanceMax_m);
    const double tilt = rng.Uniform(0.0, o.tiltMax_deg);
    const double phi = rng.Uniform(0.0, 360.0);
    const Vec3 aim(Quantize(rng.Uniform(-o.beltOffsetMax_m, o.beltOffsetMax_m), 5),
                   Quantize(rng.Uniform(-o.beltOffsetMax_m, o.beltOffsetMax_m), 5), 0.0);
    const double span = rng.Uniform(o.spanMin_px, o.spanMax_px) * spanScale;
    const double px = rng.Uniform(margin, W - 1 - margin);
    const double py = rng.Uniform(margin, H - 1 - margin);
    const double t = Radians(tilt), p = Radians(phi);
    const Vec3 forward(std::sin(t) * std::sin(p), std::sin(t) * std::cos(p), -std::cos(t));
    Vec3 eye = aim - R * forward;
    eye = Vec3(Quantize(eye.x, 5), Quantize(eye.y, 5), Quantize(eye.z, 5));

    // Focal length so that the part's silhouette spans `span` pixels (the larger side of its image box).
    // The image size is nearly proportional to f, so fixed-point steps converge: first on the projected model
    // box (cheap), then on the silhouette itself.
    double f = span * R / diameter;
    std::optional<Vec3> X;
    double bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;
    bool ok = true;
    for (int it = 0; it < 6 && ok; ++it) {
      const Camera cam(MakeCameraSpec(eye, aim, W, H, f));
      X = OnBelt(cam, px, py);
      if (!X || !ProjectBox(cam, PlacedCorners(model.bounds, *X, azimuth_deg), bx0, by0, bx1, by1)) {
        ok = false;
        break;
      }
      const double s =
          it < 4 ? std::max(bx1 - bx0, by1 - by0) : SilhouetteSpan(model, *X, azimuth_deg, cam, bx0, by0, bx1, by1);
      if (!(s > 0)) {
        ok = false;
        break;
      }
      f *= span / s;
    }
    if (!ok) continue;
    // The field of view as written in the conditions file (6 decimals), and the camera it makes.
    const double hfov = Quantize(Degrees(2.0 * std::atan(0.5 * W / f)), 6);
    CameraSpec spec = MakeCameraSpec(eye, aim, W, H, f);
    spec.hfov_deg = hfov;
    const Camera cam(spec);
    X = OnBelt(cam, px, py);
    if (!X) continue;
    const Vec3 position(Quantize(X->x, 5), Quantize(X->y, 5), 0.0);
    const auto box = PlacedCorners(model.bounds, position, azimuth_deg);
    if (!ProjectBox(cam, box, bx0, by0, bx1, by1)) continue;
    // The whole frame shows the belt, well below the horizon.
    bool belowHorizon = true;
    for (int c = 0; c < 4; ++c)
      belowHorizon = belowHorizon && cam.Direction((c & 1) ? W - 0.5 : -0.5, (c & 2) ? H - 0.5 : -0.5).z < horizonLimit;
    if (!belowHorizon) continue;
    // The part (its box) inside the image with the margin, and most of its shadow inside the image.
    if (bx0 < margin || by0 < margin || bx1 > W - 1 - margin || by1 > H - 1 - margin) continue;
    if (ShadowInsideFraction(cam, box, toSun) < o.shadowInsideMin) continue;
    Framing fr;
    fr.eye = eye;
    fr.aim = aim;
    fr.position = position;
    fr.hfov_deg = hfov;
    // The pose as written (after rounding the eye), not as drawn.
    const Vec3 axis = aim - eye;
    fr.tilt_deg = Degrees(std::acos(std::clamp(-axis.z / glm::length(axis), -1.0, 1.0)));
    fr.cameraAzimuth_deg = std::hypot(axis.x, axis.y) > 0 ? WrapDeg(Degrees(std::atan2(axis.x, axis.y))) : 0.0;
    fr.span_px = SilhouetteSpan(model, position, azimuth_deg, cam, bx0, by0, bx1, by1);
    return fr;
  }
  throw InputError("", "",
                   fmt::format("case {}: no framing satisfies the constraints after {} attempts (the image "
                               "is too small for the part, its margin and its shadow; widen the ranges)",
                               index, kMaxFramingAttempts));
}

}  // namespace etalon::synth
