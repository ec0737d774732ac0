// The hierarchy of shells (§5.3): screen shells decide which receptors trace an object ("working
// receptors"), shadow shells which sun rays need a shadow test, and the covers of a CSG node nest the
// shadow shells of its primitives inside the object's.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "etalon/renderer/render_window.h"
#include "etalon/renderer/scene.h"

namespace etalon::detail {

// Screen-space shell of an object (§5.3 "working receptors"): the window-output pixel rectangle that
// contains the projection of its box. Receptors outside it never trace the object.
struct ScreenShell {
  int x0, y0, x1, y1;  // inclusive output-pixel bounds (may be empty)
};

ScreenShell ProjectShell(const Camera& cam, const RenderWindow& w, const Bounds3& b);

// Shadow shell (§5.3): the object's box and its projection along the sun onto the ground, as a convex
// polygon on the ground plane. A ground point outside every object's shadow shell is lit without a ray.
// More generally, projecting along the sun maps a whole sun ray to one ground point, π(o) = o_xy −
// u_xy (o_z − g)/u_z: a sun ray from any point o can only meet the objects whose shell holds π(o) and
// whose box reaches above o. The hull is kept as normalised edge lines (inside: m·p + c ≥ −pad on every
// edge) behind a box test.
struct ShadowShell {
  std::vector<Vec3> edges;  // (m.x, m.y, c) per hull edge
  Vec2 lo{kInf, kInf}, hi{-kInf, -kInf};
  double top = kInf;  // the box's highest z
  bool everywhere = false;

  bool Inside(const Vec2& p, double pad) const {
    if (p.x < lo.x - pad || p.x > hi.x + pad || p.y < lo.y - pad || p.y > hi.y + pad) return false;
    if (edges.size() < 3) return false;
    for (const Vec3& e : edges)
      if (e.x * p.x + e.y * p.y + e.z < -pad) return false;
    return true;
  }
  bool Overlaps(const Vec2& qlo, const Vec2& qhi, double pad) const {
    return !(qhi.x < lo.x - pad || qlo.x > hi.x + pad || qhi.y < lo.y - pad || qlo.y > hi.y + pad);
  }
};

ShadowShell MakeShadowShell(const Bounds3& b, const Vec3& toSun, double groundZ);

// What a primary ray is traced against: a whole object, or one top-level part of an object that is a
// union seen from outside its box (its first surface point is then the nearest first point of any part,
// so the parts can be searched — and culled on the screen — one by one).
struct PrimaryItem {
  int object;
  std::int32_t node;  // the CSG node (the tree's root for a whole object)
  bool whole;
  Bounds3 box;
};

// The scene's primary items; `splitUnions` false: whole objects only (rays from any origin).
std::vector<PrimaryItem> PrimaryItems(const Scene& scene, bool splitUnions);

// The primitives whose union contains a CSG node's solid (nullopt: none bounded, e.g. a complement): a
// union's parts together, an intersection's smallest cover, a difference's first operand.
std::optional<std::vector<int>> Cover(const CsgTree& tree, const std::vector<Primitive>& prims, std::int32_t ni);

// True when a sun ray leaving the primitive's own surface outwards can never re-enter it: a convex
// primitive (a polyhedron; a quadric with f concave, A negative semidefinite: ellipsoids, cylinders) or a
// polygon (a ray leaving its plane does not return).
bool NeverReentered(const Primitive& p);

}  // namespace etalon::detail
