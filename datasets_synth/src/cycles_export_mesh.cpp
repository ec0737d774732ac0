// Meshing the primitives for the Cycles export: polyhedra exactly, curved surfaces with as many segments as the
// silhouette tolerance at the camera's scale needs.
#include <algorithm>
#include <cmath>

#include "etalon/datasets_synth/cycles_export.h"
#include "primitive_shapes.h"

namespace etalon::cycles {
namespace {

constexpr int kMaxCircleSegments = 1024;
constexpr int kMaxSphereSegments = 512;

int RoundUpToFour(double n) { return 4 * static_cast<int>(std::ceil(n / 4.0)); }

// A unit vector perpendicular to a.
Vec3 Perpendicular(const Vec3& a) {
  const Vec3 helper = std::fabs(a.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return glm::normalize(glm::cross(a, helper));
}

// Pixels per scene unit at the point of `box` nearest the eye (the largest scale the primitive is seen at).
double PixelsPerUnit(const Bounds3& box, const MeshView& view) {
  const Vec3 nearest = glm::clamp(view.eye, box.lo, box.hi);
  const double d = glm::length(view.eye - nearest);
  return view.focal_px / std::max(d, 1e-9 * (glm::length(box.Diagonal()) + 1e-300));
}

// The largest semi-axis of the ellipsoid centre + T u: √(largest eigenvalue of TᵀT), by power iteration.
double LargestSemiAxis(const Mat3& T) {
  const Mat3 G = glm::transpose(T) * T;
  Vec3 x(1.0, 0.7, 0.4);
  double lambda = 0;
  for (int i = 0; i < 64; ++i) {
    const Vec3 y = G * x;
    lambda = glm::length(y);
    if (!(lambda > 0)) return 0;
    x = y / lambda;
  }
  return std::sqrt(lambda);
}

std::vector<Plane> DistinctPlanes(const std::vector<Plane>& planes, double tol) {
  std::vector<Plane> out;
  for (const Plane& p : planes) {
    const bool seen = std::any_of(out.begin(), out.end(), [&](const Plane& q) {
      return glm::length(q.n - p.n) < 1e-12 && std::fabs(q.d - p.d) <= tol;
    });
    if (!seen) out.push_back(p);
  }
  return out;
}

std::vector<Plane> BoxPlanes(const Bounds3& b) {
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a) {
    Vec3 n(0.0);
    n[a] = 1;
    planes.push_back({n, -b.lo[a]});  // p_a ≥ lo
    planes.push_back({-n, b.hi[a]});  // p_a ≤ hi
  }
  return planes;
}

// The convex polytope ∩{n·p + d ≥ 0} as a mesh: its vertices, and on every plane the vertices lying in it,
// ordered counter-clockwise about the outward normal −n.
std::optional<PolyMesh> MeshPolytope(const std::vector<Plane>& planesIn, double scale) {
  const double tol = 1e-9 * scale;
  const std::vector<Plane> planes = DistinctPlanes(planesIn, tol);
  PolyMesh m;
  m.vertices = PolytopeVertices(planes, tol);
  if (m.vertices.size() < 4) return std::nullopt;
  for (const Plane& pl : planes) {
    std::vector<int> on;
    Vec3 centre(0.0);
    for (size_t i = 0; i < m.vertices.size(); ++i)
      if (std::fabs(pl.Eval(m.vertices[i])) <= 10 * tol) {
        on.push_back(static_cast<int>(i));
        centre += m.vertices[i];
      }
    if (on.size() < 3) continue;  // a redundant plane: it touches the polytope in an edge or a vertex at most
    centre /= static_cast<double>(on.size());
    const Vec3 out = -pl.n, u = Perpendicular(out), w = glm::cross(out, u);
    auto angle = [&](int i) {
      const Vec3 r = m.vertices[static_cast<size_t>(i)] - centre;
      return std::atan2(glm::dot(r, w), glm::dot(r, u));
    };
    std::sort(on.begin(), on.end(), [&](int a, int b) { return angle(a) < angle(b); });
    m.faces.push_back(on);
  }
  if (m.faces.size() < 4) return std::nullopt;
  return m;
}

// A ring of n vertices (one when r is 0) about `centre` in the plane spanned by u, w.
std::vector<int> Ring(PolyMesh& m, const Vec3& centre, double r, const Vec3& u, const Vec3& w, int n) {
  std::vector<int> ids;
  if (r <= 0) {
    ids.push_back(static_cast<int>(m.vertices.size()));
    m.vertices.push_back(centre);
    return ids;
  }
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    ids.push_back(static_cast<int>(m.vertices.size()));
    m.vertices.push_back(centre + r * (std::cos(t) * u + std::sin(t) * w));
  }
  return ids;
}

// The band between two rings (lower a, upper b, either of them possibly one apex vertex), outward facing when
// both wind counter-clockwise about the axis pointing from a to b.
void Band(PolyMesh& m, const std::vector<int>& a, const std::vector<int>& b, int n) {
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (a.size() == 1)
      m.faces.push_back({a[0], b[static_cast<size_t>(j)], b[static_cast<size_t>(i)]});
    else if (b.size() == 1)
      m.faces.push_back({a[static_cast<size_t>(i)], a[static_cast<size_t>(j)], b[0]});
    else
      m.faces.push_back(
          {a[static_cast<size_t>(i)], a[static_cast<size_t>(j)], b[static_cast<size_t>(j)], b[static_cast<size_t>(i)]});
  }
}

// A cone frustum (a cylinder when the radii are equal). The polygon's vertices lie outside the circle and its
// edge midpoints inside, by the same amount r tan²(π/2n). A pointed end is a ring of radius kApexRing·r, not
// one vertex: Blender's smooth shading averages a vertex's face normals, and one apex vertex shared by all
// the side faces would get the axis as its normal — the sides near the apex shaded as if they faced along
// the axis (a cone lit like a dome). A tiny ring keeps each side's normal along its own generator; its cap
// meets the sides at more than the auto-smooth angle, so it stays sharp and out of their normals.
PolyMesh MeshCone(const synth::ConeFrustum& c, int n) {
  constexpr double kApexRing = 1e-3;
  const Vec3 a = glm::normalize(c.top - c.base), u = Perpendicular(a), w = glm::cross(a, u);
  const double inflate = 2.0 / (1.0 + std::cos(kPi / n));
  const double rMax = std::max(c.baseRadius, c.topRadius);
  auto ringRadius = [&](double r) { return std::max(r, kApexRing * rMax) * inflate; };
  PolyMesh m;
  const std::vector<int> base = Ring(m, c.base, ringRadius(c.baseRadius), u, w, n);
  const std::vector<int> top = Ring(m, c.top, ringRadius(c.topRadius), u, w, n);
  if (base.size() > 1) m.faces.emplace_back(base.rbegin(), base.rend());  // seen from −a
  if (top.size() > 1) m.faces.push_back(top);
  Band(m, base, top, n);
  return m;
}

// An ellipsoid as the image of a UV sphere (n segments, n/2 rings) under p = centre + T u. The sphere's
// vertices lie outside the unit sphere and its face centres inside, by about the same amount (π/n)²/2.
PolyMesh MeshEllipsoid(const synth::EllipsoidShape& e, int n) {
  const int rings = n / 2;
  const double c = std::cos(kPi / n), inflate = 2.0 / (1.0 + c * c);
  PolyMesh m;
  std::vector<std::vector<int>> ring;
  for (int j = 0; j <= rings; ++j) {
    const double phi = kPi * j / rings;  // from the south pole
    ring.push_back(Ring(m, Vec3(0, 0, -std::cos(phi)), j == 0 || j == rings ? 0.0 : std::sin(phi), Vec3(1, 0, 0),
                        Vec3(0, 1, 0), n));
  }
  for (int j = 0; j < rings; ++j) Band(m, ring[static_cast<size_t>(j)], ring[static_cast<size_t>(j + 1)], n);
  for (Vec3& v : m.vertices) v = e.centre + e.T * (inflate * v);
  if (glm::determinant(e.T) < 0)
    for (auto& f : m.faces) std::reverse(f.begin(), f.end());  // a mirror image turns the faces inside out
  return m;
}

}  // namespace

int CircleSegments(double radius_px, double tolerance_px) {
  // Deviation r tan²(π/2n) ≈ r π²/4n² ≤ tolerance.
  const double n = 0.5 * kPi * std::sqrt(std::max(radius_px, 0.0) / tolerance_px);
  return std::clamp(RoundUpToFour(n), 12, kMaxCircleSegments);
}

std::optional<PolyMesh> MeshPrimitive(const Primitive& p, const MeshView& view, std::string& why,
                                      std::optional<PolyMesh>* cut) {
  switch (p.kind) {
    case PrimitiveKind::kPatch:
      why = "a bicubic patch";
      return std::nullopt;
    case PrimitiveKind::kPolygon:
      why = "a polygon (a surface without volume)";
      return std::nullopt;
    case PrimitiveKind::kPolyhedron: {
      std::vector<Plane> planes = p.planes;
      Bounds3 box = p.bounds;
      if (!p.bounds.IsBounded()) {
        if (!view.clip.IsBounded() || view.clip.IsEmpty()) {
          why = "an unbounded polyhedron";
          return std::nullopt;
        }
        const std::vector<Plane> clip = BoxPlanes(view.clip);
        planes.insert(planes.end(), clip.begin(), clip.end());
        box = view.clip;
      }
      auto m = MeshPolytope(planes, glm::length(box.Diagonal()) + MaxAbsComponent(box.hi) + MaxAbsComponent(box.lo));
      if (!m) why = "an empty or flat polyhedron";
      return m;
    }
    case PrimitiveKind::kQuadric:
      break;
  }
  if (const auto cone = synth::AsConeFrustum(p)) {
    const double r_px = std::max(cone->baseRadius, cone->topRadius) * PixelsPerUnit(p.bounds, view);
    return MeshCone(*cone, CircleSegments(r_px, view.tolerance_px));
  }
  if (const auto ellipsoid = synth::AsEllipsoid(p)) {
    if (!p.planes.empty()) {
      if (!cut) {
        why = "an ellipsoid cut by planes";
        return std::nullopt;
      }
      const Vec3 size = Vec3(LargestSemiAxis(ellipsoid->T));
      const Bounds3 box{ellipsoid->centre - size, ellipsoid->centre + size};
      std::vector<Plane> planes = p.planes;
      const std::vector<Plane> clip = BoxPlanes({box.lo - 0.01 * size, box.hi + 0.01 * size});
      planes.insert(planes.end(), clip.begin(), clip.end());
      *cut = MeshPolytope(planes, glm::length(box.Diagonal()) + MaxAbsComponent(box.hi) + MaxAbsComponent(box.lo));
      if (!*cut) {
        why = "an ellipsoid whose planes leave nothing of it";
        return std::nullopt;
      }
    }
    const double r = LargestSemiAxis(ellipsoid->T);
    const Bounds3 box{ellipsoid->centre - Vec3(r), ellipsoid->centre + Vec3(r)};
    const double r_px = r * PixelsPerUnit(box, view);
    // Deviation ≈ r (π/n)²/2 ≤ tolerance.
    const double n = kPi * std::sqrt(r_px / (2 * view.tolerance_px));
    return MeshEllipsoid(*ellipsoid, std::clamp(RoundUpToFour(n), 12, kMaxSphereSegments));
  }
  why = "a quadric other than an ellipsoid or a circular cylinder or cone between two perpendicular caps";
  return std::nullopt;
}

}  // namespace etalon::cycles
