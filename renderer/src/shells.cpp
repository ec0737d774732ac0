#include "shells.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "etalon/core/geometry2d.h"

namespace etalon::detail {

ScreenShell ProjectShell(const Camera& cam, const RenderWindow& w, const Bounds3& b) {
  const int W = w.OutWidth(), H = w.OutHeight();
  if (!b.IsBounded()) return {0, 0, W - 1, H - 1};
  Vec3 corners[8];
  for (int i = 0; i < 8; ++i) corners[i] = b.Corner(i);
  // nullopt: the box reaches behind the camera, or the camera has no cheap bound (panoramic).
  const std::optional<PixelBounds> image = cam.HullImageBounds(corners);
  if (!image) return {0, 0, W - 1, H - 1};
  if (image->IsEmpty()) return {0, 0, -1, -1};  // outside every ray of a distorted camera
  const double lx = image->lo.x, ly = image->lo.y, hx = image->hi.x, hy = image->hi.y;
  // Camera pixel → output pixel, padded by one output pixel and the sub-sample footprint.
  auto toOut = [&](double v, int origin) { return (v - origin - 0.5 * (w.step - 1)) / w.step; };
  const double pad = 1.0 + 0.5;
  auto clampi = [](double v, int lo, int hi) {
    if (!(v > lo)) return lo;
    if (!(v < hi)) return hi;
    return static_cast<int>(v);
  };
  ScreenShell s;
  s.x0 = clampi(std::floor(toOut(lx, w.x0) - pad), 0, W);
  s.y0 = clampi(std::floor(toOut(ly, w.y0) - pad), 0, H);
  s.x1 = clampi(std::ceil(toOut(hx, w.x0) + pad), -1, W - 1);
  s.y1 = clampi(std::ceil(toOut(hy, w.y0) + pad), -1, H - 1);
  if (toOut(hx, w.x0) + pad < 0) s.x1 = -1;
  if (toOut(hy, w.y0) + pad < 0) s.y1 = -1;
  return s;
}

ShadowShell MakeShadowShell(const Bounds3& b, const Vec3& toSun, double groundZ) {
  ShadowShell s;
  if (!b.IsBounded() || !(toSun.z > 1e-6)) {
    s.everywhere = true;
    return s;
  }
  std::vector<Vec2> pts;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c = b.Corner(i);
    pts.emplace_back(c.x, c.y);
    const double h = std::max(0.0, c.z - groundZ);
    pts.emplace_back(c.x - toSun.x * h / toSun.z, c.y - toSun.y * h / toSun.z);
  }
  s.top = b.hi.z;
  const std::vector<Vec2> hull = ConvexHull(pts);  // counter-clockwise: inside is on the left
  for (size_t i = 0; i < hull.size(); ++i) {
    const Vec2& a = hull[i];
    const Vec2 e = hull[(i + 1) % hull.size()] - a;
    const double len = glm::length(e);
    if (!(len > 0.0)) continue;
    const Vec2 m(-e.y / len, e.x / len);
    s.edges.emplace_back(m.x, m.y, -glm::dot(m, a));
    s.lo = glm::min(s.lo, a);
    s.hi = glm::max(s.hi, a);
  }
  return s;
}

std::vector<PrimaryItem> PrimaryItems(const Scene& scene, bool splitUnions) {
  std::vector<PrimaryItem> items;
  const Vec3 eye = scene.camera.position();
  for (size_t k = 0; k < scene.objects().size(); ++k) {
    const SceneObject& o = scene.objects()[k];
    const CsgNode& root = o.csg.nodes()[static_cast<size_t>(o.csg.root())];
    bool split = splitUnions && scene.camera.SingleCentre() && root.op == CsgOp::kUnion && !root.empty &&
                 o.bounds.IsBounded() && !o.bounds.Expanded(scene.OffsetAt(eye) + scene.joinGap()).Contains(eye);
    if (split)
      for (std::int32_t c : root.children) split = split && o.csg.nodes()[static_cast<size_t>(c)].bounds.IsBounded();
    if (!split) {
      items.push_back({static_cast<int>(k), o.csg.root(), true, o.bounds});
      continue;
    }
    for (std::int32_t c : root.children)
      items.push_back({static_cast<int>(k), c, false, o.csg.nodes()[static_cast<size_t>(c)].bounds});
  }
  return items;
}

std::optional<std::vector<int>> Cover(const CsgTree& tree, const std::vector<Primitive>& prims, std::int32_t ni) {
  const CsgNode& n = tree.nodes()[static_cast<size_t>(ni)];
  if (n.empty) return std::vector<int>{};
  switch (n.op) {
    case CsgOp::kPrimitive:
      if (!prims[static_cast<size_t>(n.prim)].bounds.IsBounded()) return std::nullopt;
      return std::vector<int>{n.prim};
    case CsgOp::kUnion: {
      std::vector<int> all;
      for (std::int32_t c : n.children) {
        auto cc = Cover(tree, prims, c);
        if (!cc) return std::nullopt;
        all.insert(all.end(), cc->begin(), cc->end());
      }
      return all;
    }
    case CsgOp::kIntersection: {
      std::optional<std::vector<int>> best;
      for (std::int32_t c : n.children) {
        auto cc = Cover(tree, prims, c);
        if (cc && (!best || cc->size() < best->size())) best = std::move(cc);
      }
      return best;
    }
    case CsgOp::kDifference:
      return Cover(tree, prims, n.children[0]);
    case CsgOp::kComplement:
      return std::nullopt;
  }
  return std::nullopt;
}

bool NeverReentered(const Primitive& p) {
  if (p.kind == PrimitiveKind::kPatch) return false;  // a curved free-form surface may fold back
  if (p.kind != PrimitiveKind::kQuadric) return true;
  const Mat3& A = p.quadric.A;
  double scale = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) scale = std::max(scale, std::fabs(A[i][j]));
  const double tol = 1e-9 * scale;
  // −A positive semidefinite: every principal minor ≥ 0.
  for (int i = 0; i < 3; ++i)
    if (-A[i][i] < -tol) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (A[i][i] * A[j][j] - A[i][j] * A[j][i] < -tol * scale) return false;
  return -glm::determinant(A) >= -tol * scale * scale;
}

}  // namespace etalon::detail
