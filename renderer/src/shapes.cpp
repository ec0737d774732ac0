#include "etalon/renderer/shapes.h"

#include <fmt/format.h>

#include <cmath>

#include "etalon/core/error.h"

namespace etalon {
namespace {

[[noreturn]] void Bad(const std::string& problem) { throw InputError("", "", problem); }

Plane MakePlane(const Vec3& nIn, double dIn) {
  // Rescale by a power of two first (exact) so that |n|² neither underflows nor overflows.
  const double m = MaxAbsComponent(nIn);
  if (!(m > 0.0) || !std::isfinite(m)) Bad("a plane needs a non-zero normal (a, b, c)");
  const int e = -std::ilogb(m);
  const Vec3 n(std::ldexp(nIn.x, e), std::ldexp(nIn.y, e), std::ldexp(nIn.z, e));
  const double d = std::ldexp(dIn, e);
  const double len = glm::length(n);
  return {n / len, d / len};
}

// The half-space through p whose inside is towards `inward`.
Plane PlaneThrough(const Vec3& p, const Vec3& inward) {
  const Vec3 n = glm::normalize(inward);
  return {n, -glm::dot(n, p)};
}

Bounds3 AxisBox(const Vec3& base, const Vec3& top, double rBase, double rTop) {
  // Exact box of a circular frustum: a disc of radius r with unit normal a extends r·sqrt(1 − a_i²) along i.
  const Vec3 a = glm::normalize(top - base);
  const Vec3 e(std::sqrt(std::fmax(0.0, 1 - a.x * a.x)), std::sqrt(std::fmax(0.0, 1 - a.y * a.y)),
               std::sqrt(std::fmax(0.0, 1 - a.z * a.z)));
  Bounds3 b;
  b.Extend(base - rBase * e);
  b.Extend(base + rBase * e);
  b.Extend(top - rTop * e);
  b.Extend(top + rTop * e);
  return b;
}

// The frame of an axial quadric: rows u, v, a (x = (u·p, v·p, a·p)), a the unit axis.
Mat3 AxisFrame(const Vec3& a) {
  const Vec3 u = AnyPerpendicular(a);
  const Vec3 v = glm::cross(a, u);
  return glm::transpose(Mat3(u, v, a));
}

void CheckAxis(const Vec3& base, const Vec3& top) {
  if (!IsFinite(base) || !IsFinite(top)) Bad("coordinates must be finite");
  if (!(glm::length(top - base) > 0.0)) Bad("base and top must differ (zero-length axis)");
}

}  // namespace

Primitive MakeBox(const Vec3& lo, const Vec3& hi) {
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      Bad(fmt::format("max must exceed min on every axis (axis {}: {} vs {})", "xyz"[a], lo[a], hi[a]));
  Primitive p;
  p.kind = PrimitiveKind::kPolyhedron;
  for (int a = 0; a < 3; ++a) {
    Vec3 n(0.0);
    n[a] = 1;
    p.planes.push_back({n, -lo[a]});
    p.planes.push_back({-n, hi[a]});
  }
  p.ComputeBounds(Bounds3{lo, hi});
  return p;
}

Primitive MakeEllipsoid(const Vec3& center, const Vec3& radii) {
  if (!IsFinite(center)) Bad("center must be finite");
  for (int a = 0; a < 3; ++a)
    if (!(radii[a] > 0.0) || !std::isfinite(radii[a])) Bad("radii must be > 0");
  Primitive p;
  p.kind = PrimitiveKind::kQuadric;
  p.quadric.origin = center;
  p.quadric.A = Mat3(0.0);
  // f = 1 − Σ (x_i/r_i)², scaled by the smallest radius² so that f ≈ distance·2r near the surface.
  const double s = std::fmin(radii.x, std::fmin(radii.y, radii.z));
  for (int a = 0; a < 3; ++a) p.quadric.A[a][a] = -(s * s) / (radii[a] * radii[a]);
  p.quadric.c = s * s;
  p.ComputeBounds(Bounds3{center - radii, center + radii});
  return p;
}

Primitive MakeSphere(const Vec3& center, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) Bad(fmt::format("radius must be > 0, got {}", radius));
  return MakeEllipsoid(center, Vec3(radius));
}

Primitive MakeCone(const Vec3& base, double r0, const Vec3& top, double r1) {
  CheckAxis(base, top);
  if (!(r0 > 0.0) || !std::isfinite(r0)) Bad(fmt::format("base_radius must be > 0, got {}", r0));
  if (!(r1 >= 0.0) || !std::isfinite(r1)) Bad(fmt::format("top_radius must be >= 0, got {}", r1));
  const Vec3 axis = top - base;
  const double h = glm::length(axis);
  const Vec3 a = axis / h;
  const double k = (r1 - r0) / h;  // radius slope along the axis
  // In the quadric's own frame (z along the axis from the origin, see Quadric) the inside is
  //   (ro + k z)² − x² − y² ≥ 0:  A = diag(−1, −1, k²),  b = (0, 0, ro k),  c = ro²,
  // exact whatever the axis direction. The origin is the narrower end (the apex of a pointed cone; the
  // middle of a cylinder), where the surface is closest to the axis: values there are O(ro²), not
  // differences of r0²-sized terms, so the tip keeps full relative precision.
  const Vec3 origin = r0 == r1 ? 0.5 * (base + top) : (r1 < r0 ? top : base);
  const double ro = r1 < r0 ? r1 : r0;
  Primitive p;
  p.kind = PrimitiveKind::kQuadric;
  p.quadric.origin = origin;
  p.quadric.frame = AxisFrame(a);
  p.quadric.A = Mat3(0.0);
  p.quadric.A[0][0] = p.quadric.A[1][1] = -1.0;
  p.quadric.A[2][2] = k * k;
  p.quadric.b = Vec3(0.0, 0.0, ro * k);
  p.quadric.c = ro * ro;
  // The caps cut away the second nappe: its apex is at s = r0/(r0 − r1)·h ≥ h.
  p.planes.push_back(PlaneThrough(base, a));
  p.planes.push_back(PlaneThrough(top, -a));
  p.ComputeBounds(AxisBox(base, top, r0, r1));
  return p;
}

Primitive MakeCylinder(const Vec3& base, const Vec3& top, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) Bad(fmt::format("radius must be > 0, got {}", radius));
  return MakeCone(base, radius, top, radius);
}

Primitive MakeDoubleCone(const Vec3& base, const Vec3& top, double radius) {
  CheckAxis(base, top);
  if (!(radius > 0.0) || !std::isfinite(radius)) Bad(fmt::format("radius must be > 0, got {}", radius));
  const Vec3 mid = 0.5 * (base + top);
  const double half = 0.5 * glm::length(top - base);
  const Vec3 a = glm::normalize(top - base);
  const double k = radius / half;
  Primitive p;
  p.kind = PrimitiveKind::kQuadric;
  p.quadric.origin = mid;  // the apex
  p.quadric.frame = AxisFrame(a);
  p.quadric.A = Mat3(0.0);  // (k z)² − x² − y² ≥ 0 in the axis frame
  p.quadric.A[0][0] = p.quadric.A[1][1] = -1.0;
  p.quadric.A[2][2] = k * k;
  p.planes.push_back(PlaneThrough(base, a));
  p.planes.push_back(PlaneThrough(top, -a));
  p.ComputeBounds(AxisBox(base, top, radius, radius));
  return p;
}

Primitive MakePolyhedron(const std::vector<std::array<double, 4>>& planes) {
  if (planes.size() < 4) Bad(fmt::format("a bounded polyhedron needs at least 4 planes, got {}", planes.size()));
  Primitive p;
  p.kind = PrimitiveKind::kPolyhedron;
  double scale = 1.0;
  for (const auto& q : planes) {
    for (double v : q)
      if (!std::isfinite(v)) Bad("plane coefficients must be finite");
    p.planes.push_back(MakePlane({q[0], q[1], q[2]}, q[3]));
    scale = std::fmax(scale, std::fabs(p.planes.back().d));
  }
  const std::vector<Vec3> v = PolytopeVertices(p.planes, 1e-9 * scale);
  if (v.size() < 4) Bad("the planes enclose no bounded solid (empty, flat or unbounded polyhedron)");
  Bounds3 b;
  Vec3 centroid(0.0);
  for (const Vec3& x : v) {
    b.Extend(x);
    centroid += x;
  }
  centroid /= static_cast<double>(v.size());
  // A solid has an interior: the vertex centroid must be strictly inside every plane.
  for (const Plane& pl : p.planes)
    if (!(pl.Eval(centroid) > 1e-9 * scale)) Bad("the planes enclose no solid (flat polyhedron)");
  p.bounds = b;
  return p;
}

Primitive MakeQuadric(const std::array<double, 10>& k, const std::vector<std::array<double, 4>>& bounds) {
  double mag = 0.0;
  for (double v : k) {
    if (!std::isfinite(v)) Bad("coefficients must be finite");
    mag = std::fmax(mag, std::fabs(v));
  }
  double quadMag = 0.0;
  for (int i = 0; i < 9; ++i) quadMag = std::fmax(quadMag, std::fabs(k[static_cast<size_t>(i)]));
  if (!(quadMag > 0.0)) Bad("all coefficients but K are zero: not a surface");
  Primitive p;
  p.kind = PrimitiveKind::kQuadric;
  // Scale so the largest coefficient is in [1, 2) (the inside sign is unchanged by a positive factor), by
  // a power of two applied to each coefficient: exact, and no overflow (1/mag is inf for 1e-310).
  const int e = -std::ilogb(mag);
  auto sc = [&](size_t i) { return std::ldexp(k[i], e); };
  Mat3 A;
  A[0][0] = sc(0);
  A[1][1] = sc(1);
  A[2][2] = sc(2);
  A[0][1] = A[1][0] = sc(3);
  A[1][2] = A[2][1] = sc(4);
  A[0][2] = A[2][0] = sc(5);
  p.quadric.A = A;
  p.quadric.b = Vec3(sc(6), sc(7), sc(8));
  p.quadric.c = sc(9);
  for (const auto& q : bounds) {
    for (double v : q)
      if (!std::isfinite(v)) Bad("bound coefficients must be finite");
    p.planes.push_back(MakePlane({q[0], q[1], q[2]}, q[3]));
  }
  p.ComputeBounds(std::nullopt);
  if (p.bounds.IsEmpty()) Bad("the quadric and its bounds enclose nothing");
  return p;
}

Primitive MakePolygon(const std::vector<Vec3>& v) {
  const size_t n = v.size();
  if (n < 3) Bad(fmt::format("a polygon needs at least 3 vertices, got {}", n));
  for (const Vec3& x : v)
    if (!IsFinite(x)) Bad("vertices must be finite");
  // Newell's normal is robust for any planar polygon and gives twice the area as its length.
  Vec3 nrm(0.0), centroid(0.0);
  double size = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % n];
    nrm += Vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    centroid += a;
    size = std::fmax(size, glm::length(b - a));
  }
  centroid /= static_cast<double>(n);
  const double area2 = glm::length(nrm);
  if (!(area2 > 1e-12 * size * size)) Bad("the polygon has zero area (collinear or repeated vertices)");
  nrm /= area2;
  const double tol = 1e-9 * std::fmax(size, MaxAbsComponent(centroid));
  for (const Vec3& x : v)
    if (std::fabs(glm::dot(x - centroid, nrm)) > 1e-6 * size + tol)
      Bad(fmt::format("the polygon is not planar (a vertex is {:.3g} off its plane)",
                      std::fabs(glm::dot(x - centroid, nrm))));
  Primitive p;
  p.kind = PrimitiveKind::kPolygon;
  p.support = {nrm, -glm::dot(nrm, centroid)};
  Bounds3 b;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = v[i];
    const Vec3& c = v[(i + 1) % n];
    const Vec3& d = v[(i + 2) % n];
    if (glm::dot(glm::cross(c - a, d - c), nrm) < -1e-12 * size * size)
      Bad("the polygon is not convex (vertices must go round it in one direction)");
    const Vec3 e = c - a;
    if (!(glm::length(e) > 0.0)) Bad("the polygon has repeated vertices");
    p.planes.push_back(PlaneThrough(a, glm::cross(nrm, e)));  // inward for counter-clockwise order about nrm
    b.Extend(a);
  }
  p.bounds = b.Expanded(tol);
  return p;
}

Primitive MakePatchSurface(PatchForm form, const std::vector<PatchGrid>& patches, bool closed) {
  std::vector<PatchGrid> bezier;
  bezier.reserve(patches.size());
  for (const PatchGrid& g : patches) bezier.push_back(ToBezier(form, g));
  Primitive p;
  p.kind = PrimitiveKind::kPatch;
  p.patch = std::make_shared<const PatchSurface>(std::move(bezier), closed);
  p.bounds = p.patch->bounds();
  return p;
}

std::vector<PatchGrid> BSplineGridPatches(const std::vector<std::vector<Vec3>>& grid, bool wrapS, bool wrapT) {
  const int m = static_cast<int>(grid.size());
  const int n = m > 0 ? static_cast<int>(grid[0].size()) : 0;
  for (const auto& row : grid)
    if (static_cast<int>(row.size()) != n) Bad("the control grid's rows differ in length");
  if (m < 4 || n < 4) Bad("a B-spline control grid needs at least 4×4 points");
  const int ps = wrapS ? m : m - 3, pt = wrapT ? n : n - 3;
  std::vector<PatchGrid> out;
  for (int a = 0; a < ps; ++a)
    for (int b = 0; b < pt; ++b) {
      PatchGrid g{};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          g[static_cast<size_t>(i)][static_cast<size_t>(j)] =
              grid[static_cast<size_t>((a + i) % m)][static_cast<size_t>((b + j) % n)];
      out.push_back(g);
    }
  return out;
}

}  // namespace etalon
