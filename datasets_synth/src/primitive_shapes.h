// The primitives that are exactly one of the classic solids (private to datasets_synth): an axis-aligned box, a
// sphere, an ellipsoid, a circular cylinder or cone frustum. The POV-Ray export writes the first three of these
// as POV's own objects; the Cycles export meshes them.
#pragma once

#include <optional>

#include "etalon/renderer/primitive.h"

namespace etalon::synth {

// A quadric as f = xᵀA x + 2bᵀx + c with x = p − origin in world axes: the Quadric's own frame
// (x = frame·(p − origin)) expanded, Fᵀ A F and Fᵀ b.
struct WorldQuadric {
  Mat3 A;
  Vec3 b;
  double c;
  Vec3 origin;
};
WorldQuadric ToWorld(const Quadric& q);

struct AxisBox {
  Vec3 lo, hi;
};
// Six planes with normals ±x, ±y, ±z.
std::optional<AxisBox> AsAxisBox(const Primitive& p);

struct SphereShape {
  Vec3 centre;
  double radius;
};
// A quadric −s|x|² + 2b·x + c with no bounding planes.
std::optional<SphereShape> AsSphere(const Primitive& p);

// The solid p = centre + T u, |u| ≤ 1.
struct EllipsoidShape {
  Vec3 centre;
  Mat3 T;
};
// A quadric with a negative definite A and inside points (any bounding planes are ignored: the caller
// intersects them in).
std::optional<EllipsoidShape> AsEllipsoid(const Primitive& p);

struct ConeFrustum {
  Vec3 base, top;  // the cap centres
  double baseRadius, topRadius;
};
// The quadric λ[(R(s))² − |y⊥|²] with R(s) = ρ + k s between two caps perpendicular to the axis (the form
// MakeCone bakes, under any rigid motion and uniform scale); a cylinder when the radii are equal.
std::optional<ConeFrustum> AsConeFrustum(const Primitive& p);

}  // namespace etalon::synth
