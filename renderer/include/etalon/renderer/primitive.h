// Primitives (§3.2.1, §3.4): convex regions bounded by K surfaces f_k(X,Y,Z) = 0, inside where all
// f_k > 0 (the book's sign rule: f⁺ = sign(f(X_in))·f, fixed at construction).
//
// Three shapes of primitive cover the book's list:
//  - a convex polyhedron: K planes (box, prism, tetrahedron, …);
//  - a quadric bounded by planes: ellipsoid/sphere alone, capped cylinder, cone frustum, double cone,
//    or the general 10-coefficient quadric with any bounding planes;
//  - a thin convex planar polygon (§3.4.1): zero thickness, point-in-polygon by in-plane edge functions;
//  - a bicubic patch surface (§3.4.4, patch.h): thin, or the closed boundary of a solid.
// Planes are stored in the frame where they were baked (world); a quadric keeps its own frame and origin
// (see Quadric) so that scenes far from the world origin and rotated thin shapes lose no precision in f.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "etalon/core/math.h"
#include "etalon/renderer/bounds.h"
#include "etalon/renderer/patch.h"
#include "etalon/renderer/span.h"

namespace etalon {

// f(p) = n·p + d with |n| = 1, so f is the signed distance; inside where f ≥ 0; ∇f = n points inside.
struct Plane {
  Vec3 n;
  double d;
  double Eval(const Vec3& p) const { return glm::dot(n, p) + d; }
};

// f(p) = xᵀA x + 2bᵀx + c with x = frame·(p − origin), the quadric's own coordinates; inside where f ≥ 0;
// ∇f = 2 frameᵀ(A x + b) points inside.
//
// The builders put each quadric in its canonical frame (a cylinder's or cone's axis along z, the origin at
// the apex or the narrower end, an ellipsoid's centre) and Transform() composes into `frame` and `origin`
// instead of baking the map into A: A, b, c keep the exact coefficients they were built with. Baking a
// rotation into A rounds every entry to ε·max|A|, which moves a small eigenvalue by that much: a rotated
// ellipsoid of aspect ratio ρ would be misplaced by ~ε ρ² of its size near the rim, and a rotated long
// thin cylinder (axis eigenvalue 0) would bulge or vanish by ε·length²/radius (docs/numerics.md).
struct Quadric {
  Mat3 A{0.0};
  Vec3 b{0.0};
  double c = 0;
  Vec3 origin{0.0};
  Mat3 frame{1.0};

  Vec3 Local(const Vec3& p) const { return frame * (p - origin); }
  double Eval(const Vec3& p) const {
    const Vec3 x = Local(p);
    return glm::dot(x, A * x) + 2.0 * glm::dot(b, x) + c;
  }
  Vec3 Gradient(const Vec3& p) const { return 2.0 * (glm::transpose(frame) * (A * Local(p) + b)); }
};

// An affine map p' = L p + t (the model's transforms and placement, composed).
struct Affine {
  Mat3 L{1.0};
  Vec3 t{0.0};
  Vec3 Apply(const Vec3& p) const { return L * p + t; }
  Affine Then(const Affine& outer) const { return {outer.L * L, outer.L * t + outer.t}; }
};

// Transforms a plane / quadric so that f'(W p) = f(p) (§3.4.1–3.4.3: planes P' = W⁻¹P, quadrics
// P = F⁻¹P′(F⁻¹)ᵀ, here kept factored: frame' = frame·L⁻¹, origin' = W origin). The value of f at
// corresponding points is unchanged, so the inside sign is invariant under any invertible W, mirrors
// included; planes are then renormalised by a positive factor.
Plane TransformPlane(const Plane& pl, const Affine& w);
Quadric TransformQuadric(const Quadric& q, const Affine& w);

enum class PrimitiveKind : std::uint8_t { kPolyhedron, kQuadric, kPolygon, kPatch };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kPolyhedron;
  std::vector<Plane> planes;                  // bounding planes; for a polygon: the in-plane edge planes
  Quadric quadric;                            // kQuadric only; its surface index is planes.size()
  Plane support{};                            // kPolygon only: the polygon's plane (surface index 0)
  std::shared_ptr<const PatchSurface> patch;  // kPatch only (surface index: the patch); shared by copies
  Bounds3 bounds;                             // world-space box around the primitive (may be infinite)
  std::int32_t index = 0;                     // scene-wide id, stored in span ends
  std::int32_t material = 0;                  // index into the scene's material table

  int QuadricSurface() const { return static_cast<int>(planes.size()); }

  // The inside-spans of the ray within [t0, t1] (at most two: a double cone or a hyperboloid can give
  // two). Tangent rays are misses (§3.3.1). A ray lying exactly in a bounding plane is inside that
  // half-space only when the plane's inward normal points to the positive side (first non-zero component
  // > 0): two complementary half-spaces, e.g. the shared face of two abutting boxes, then claim it exactly
  // once, so unions have no see-through cracks (for a lone box: a miss in the planes of its max faces, a
  // grazing hit along its min faces). A polygon is missed by rays in its plane. Any finite direction is
  // accepted (t is in units of |d|; tiny, huge and subnormal directions are rescaled exactly by a power of
  // two); a zero direction gives the whole window when the origin is inside and nothing otherwise; a NaN
  // or infinite origin or direction gives nothing. See docs/numerics.md.
  void Intersect(const Ray& ray, double t0, double t1, SpanList& out) const;

  // The primitive's outward unit normal on surface `surf` at p (−∇f/|∇f|; for a polygon: its plane normal).
  Vec3 OutwardNormal(int surf, const Vec3& p) const;

  // Membership φ of §3.2.4: +1 inside (all f_k > tol), 0 on the surface, −1 outside (some f_k < −tol).
  // `tol` is a distance (the same units as the scene); quadric values are divided by |∇f|.
  int Classify(const Vec3& p, double tol) const;

  // Transforms the primitive (surfaces and bounds) by w.
  void Transform(const Affine& w);

  // Recomputes `bounds` from the surfaces: exact for polyhedra and ellipsoids, the bounding planes'
  // polytope for bounded quadrics; `hint` (a transformed model-space box) is intersected in.
  void ComputeBounds(const std::optional<Bounds3>& hint);

 private:
  void IntersectScaled(const Ray& ray, double t0, double t1, SpanList& out) const;  // |d|∞ in [2⁻²⁰⁰, 2²⁰⁰] or 0
};

// The vertices of the convex polytope ∩{n_k·p + d_k ≥ 0} (duplicates merged with tolerance `tol`).
std::vector<Vec3> PolytopeVertices(const std::vector<Plane>& planes, double tol);

// Robust real roots of a t² + 2 b t + c = 0 (no cancellation: q = −(b + sign(b)√D), t = q/a, c/q).
// Returns the number of distinct roots (0 when the discriminant is ≤ 0: a tangent counts as a miss).
int SolveQuadratic(double a, double b, double c, double& t0, double& t1);

}  // namespace etalon
