#include "part_csg.h"

#include <cmath>

#include "etalon/core/error.h"

namespace etalon::parts {
namespace {

Json Vec(const Vec3& v) { return Json::array({RoundLength(v.x), RoundLength(v.y), RoundLength(v.z)}); }

// a·x + b·y + c·z + d ≥ 0 inside.
Json Plane(double a, double b, double c, double d) { return Json::array({a, b, c, RoundLength(d)}); }

// The inward planes of a convex counter-clockwise polygon in the (u, v) plane, written with `axes` mapping
// (u, v) to model coordinates (the normals need no unit length: the parser takes any non-zero normal).
template <class ToModel>
void PolygonPlanes(const std::vector<Vec2>& ccw, ToModel toModel, Json& planes) {
  ETALON_CHECK(ccw.size() >= 3, "a prism needs a polygon of at least 3 vertices");
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Vec2 p = ccw[i], q = ccw[(i + 1) % ccw.size()];
    const Vec2 inward(-(q.y - p.y), q.x - p.x);  // left of the edge: inside a counter-clockwise polygon
    const Vec3 n = toModel(inward);
    planes.push_back(Plane(n.x, n.y, n.z, -(inward.x * p.x + inward.y * p.y)));
  }
}

}  // namespace

double RoundLength(double x_m) { return std::round(x_m * 1e7) / 1e7; }
double RoundDimension(double x_m) { return std::round(x_m * 1e4) / 1e4; }

Json Box(const Vec3& lo, const Vec3& hi) { return {{"box", {{"min", Vec(lo)}, {"max", Vec(hi)}}}}; }

Json BoxAround(double cx, double cy, double hx, double hy, double z0, double z1) {
  return Box(Vec3(cx - hx, cy - hy, z0), Vec3(cx + hx, cy + hy, z1));
}

Json Cylinder(const Vec3& base, const Vec3& top, double radius) {
  return {{"cylinder", {{"base", Vec(base)}, {"top", Vec(top)}, {"radius", RoundLength(radius)}}}};
}

Json Cone(const Vec3& base, double baseRadius, const Vec3& top, double topRadius) {
  return {{"cone",
           {{"base", Vec(base)},
            {"base_radius", RoundLength(baseRadius)},
            {"top", Vec(top)},
            {"top_radius", RoundLength(topRadius)}}}};
}

Json PrismZ(const std::vector<Vec2>& ccw, double z0, double z1) {
  Json planes = Json::array({Plane(0, 0, 1, -z0), Plane(0, 0, -1, z1)});
  PolygonPlanes(
      ccw, [](const Vec2& n) { return Vec3(n.x, n.y, 0); }, planes);
  return {{"polyhedron", {{"planes", planes}}}};
}

Json PrismY(const std::vector<Vec2>& ccwXz, double y0, double y1) {
  Json planes = Json::array({Plane(0, 1, 0, -y0), Plane(0, -1, 0, y1)});
  // Counter-clockwise seen from −Y with x right and z up: (u, v) = (x, z).
  PolygonPlanes(
      ccwXz, [](const Vec2& n) { return Vec3(n.x, 0, n.y); }, planes);
  return {{"polyhedron", {{"planes", planes}}}};
}

Json RegularPrism(int n, double r, double z0, double z1) {
  ETALON_CHECK(n == 3 || n == 6, "RegularPrism: n must be 3 or 6");
  const double h = std::sqrt(3.0) / 2;  // correctly rounded, like every value written here
  // Outward side normals: at 30° + k·60° for the hexagon (apothem r·√3/2), at 180° and ±60° for the
  // triangle (inradius r/2).
  const std::vector<Vec2> normals = n == 6
                                        ? std::vector<Vec2>{{h, 0.5}, {0, 1}, {-h, 0.5}, {-h, -0.5}, {0, -1}, {h, -0.5}}
                                        : std::vector<Vec2>{{-1, 0}, {0.5, h}, {0.5, -h}};
  const double inner = n == 6 ? r * h : r / 2;
  Json planes = Json::array({Plane(0, 0, 1, -z0), Plane(0, 0, -1, z1)});
  for (const Vec2& o : normals) planes.push_back(Plane(-o.x, -o.y, 0, inner));
  return {{"polyhedron", {{"planes", planes}}}};
}

Json Union(std::vector<Json> operands) {
  ETALON_CHECK(!operands.empty(), "a union needs an operand");
  if (operands.size() == 1) return std::move(operands[0]);
  return {{"union", std::move(operands)}};
}

Json Difference(Json first, std::vector<Json> cuts) {
  if (cuts.empty()) return first;
  Json operands = Json::array({std::move(first)});
  for (Json& c : cuts) operands.push_back(std::move(c));
  return {{"difference", std::move(operands)}};
}

Json Placed(Json node, double deg, const Vec2& by) {
  if (deg == 0 && by == Vec2(0.0)) return node;
  Json t = Json::object();
  if (deg != 0) t["rotate_deg"] = Json::array({0, 0, deg});
  if (by != Vec2(0.0)) t["translate"] = Json::array({RoundLength(by.x), RoundLength(by.y), 0});
  if (node.contains("transform")) node = Json{{"union", Json::array({std::move(node)})}};  // keep its own transform
  node["transform"] = std::move(t);
  return node;
}

}  // namespace etalon::parts
