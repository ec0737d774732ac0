// Builders of the book's primitives (§3.2.1), in the frame they are given in. Each validates its input
// and throws InputError("", "", problem) for degenerate geometry; callers add the file and JSON path.
#pragma once

#include <array>
#include <vector>

#include "etalon/renderer/primitive.h"

namespace etalon {

Primitive MakeBox(const Vec3& lo, const Vec3& hi);
Primitive MakeSphere(const Vec3& center, double radius);
Primitive MakeEllipsoid(const Vec3& center, const Vec3& radii);
// A capped circular cylinder: the quadric |x|² − (x·a)² ≤ R² (x from the base, a the unit axis) between
// the cap planes through `base` and `top`.
Primitive MakeCylinder(const Vec3& base, const Vec3& top, double radius);
// A closed cone frustum, radius r0 at `base` and r1 (≥ 0) at `top`.
Primitive MakeCone(const Vec3& base, double r0, const Vec3& top, double r1);
// The double cone ("bantik", §3.2.1): two cones with apexes meeting midway, radius r at both ends.
Primitive MakeDoubleCone(const Vec3& base, const Vec3& top, double radius);
// Inside where every a·x + b·y + c·z + d ≥ 0; must be bounded and non-empty.
Primitive MakePolyhedron(const std::vector<std::array<double, 4>>& planes);
// f = A x² + B y² + C z² + 2D xy + 2E yz + 2F zx + 2G x + 2H y + 2J z + K, inside where f ≥ 0 and every
// bound plane ≥ 0.
Primitive MakeQuadric(const std::array<double, 10>& k, const std::vector<std::array<double, 4>>& bounds);
// A planar convex polygon of zero thickness (§3.4.1).
Primitive MakePolygon(const std::vector<Vec3>& vertices);
// A bicubic patch surface (§3.4.4): the patches' 16 values in `form`, a thin surface or (closed) the
// boundary of a solid.
Primitive MakePatchSurface(PatchForm form, const std::vector<PatchGrid>& patches, bool closed);
// The patches of a uniform bicubic B-spline surface over an m×n grid of control points (rows along s): (m − 3)
// × (n − 3) patches, C² across their seams; a wrapped direction (a closed tube, a torus) gives m (or n)
// patches along it.
std::vector<PatchGrid> BSplineGridPatches(const std::vector<std::vector<Vec3>>& grid, bool wrapS, bool wrapT);

}  // namespace etalon
