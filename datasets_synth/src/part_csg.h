// The CSG node language of model files (docs/file-formats.md "CSG nodes") as JSON values, for the random-part
// generator. Every value is made with exactly rounded arithmetic only (+, −, ×, ÷, √) and lengths are rounded
// to 0.1 µm, so the text of a generated model is the same on every platform; rotations are written as
// `rotate_deg` transforms (exact decimal angles) and left to the parser.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "etalon/core/math.h"

namespace etalon::parts {

using Json = nlohmann::json;

// A length in metres rounded to 0.1 µm (round(-x) = -round(x), so a symmetric shape stays symmetric).
double RoundLength(double x_m);
// A drawn dimension rounded to 0.1 mm.
double RoundDimension(double x_m);

Json Box(const Vec3& lo, const Vec3& hi);
// The box [cx ± hx] × [cy ± hy] × [z0, z1].
Json BoxAround(double cx, double cy, double hx, double hy, double z0, double z1);
Json Cylinder(const Vec3& base, const Vec3& top, double radius);
Json Cone(const Vec3& base, double baseRadius, const Vec3& top, double topRadius);
// A convex polygon of the XY plane (counter-clockwise) extruded from z0 to z1, as a polyhedron.
Json PrismZ(const std::vector<Vec2>& ccw, double z0, double z1);
// A convex polygon of the XZ plane, given as (x, z) points counter-clockwise seen from −Y (x right, z up),
// extruded from y0 to y1: wedges and chamfers along an edge parallel to Y.
Json PrismY(const std::vector<Vec2>& ccwXz, double y0, double y1);
// The regular n-gon prism of circumradius r about the z axis, a vertex on +X; n is 3 or 6 (planes from √3).
Json RegularPrism(int n, double r, double z0, double z1);

Json Union(std::vector<Json> operands);
// `first` minus every one of `cuts` (just `first` when there is none).
Json Difference(Json first, std::vector<Json> cuts);
// The node turned by `deg` (an exact decimal) about +Z through the origin, then moved by `by` (z = 0 for none).
Json Placed(Json node, double deg, const Vec2& by = Vec2(0.0));

}  // namespace etalon::parts
