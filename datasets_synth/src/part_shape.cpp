#include "part_shape.h"

#include <algorithm>
#include <cmath>

#include "etalon/core/error.h"

namespace etalon::parts {

void PartShape::Bar(double width_m, double length_m) {
  ETALON_CHECK(width_m > 0 && length_m > 0, "a bar needs a positive width and length");
  const double r = width_m / length_m;
  widthRatioMin = widthRatioMin == 0 ? r : std::min(widthRatioMin, r);
  widthRatioMax = std::max(widthRatioMax, r);
}

double Draw(Rng& rng, double lo, double hi) { return RoundDimension(rng.Uniform(lo, hi)); }

double Ratio(Rng& rng, const ShapeLimits& k) { return rng.Uniform(k.ratioMin, k.ratioMax); }

double Mm(double x_m) { return std::round(x_m * 1e4) / 10; }

std::vector<Vec2> Ccw(std::vector<Vec2> polygon) {
  double twiceArea = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
    twiceArea += p.x * q.y - q.x * p.y;
  }
  if (twiceArea < 0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

Vec2 InQuarterFrame(const Vec2& p, int quarterTurns) {
  switch (((quarterTurns % 4) + 4) % 4) {
    case 0:
      return p;
    case 1:
      return {p.y, -p.x};
    case 2:
      return {-p.x, -p.y};
    default:
      return {-p.y, p.x};
  }
}

Json CornerCut(const Vec2& corner, const Vec2& e1, const Vec2& e2, double c, double z0, double z1) {
  // The cut line runs from corner + c·e1 to corner + c·e2; its ends are pushed along it past the faces and
  // the third vertex lies outside the corner.
  const Vec2 a = corner + c * e1, b = corner + c * e2;
  const Vec2 along = 0.5 * (a - b);
  return PrismZ(Ccw({a + along, b - along, corner - c * (e1 + e2)}), z0, z1);
}

std::vector<Json> FourCornerCuts(double hx, double hy, double c, double z0, double z1) {
  std::vector<Json> cuts;
  for (const double sx : {1.0, -1.0})
    for (const double sy : {1.0, -1.0}) cuts.push_back(CornerCut({sx * hx, sy * hy}, {-sx, 0}, {0, -sy}, c, z0, z1));
  return cuts;
}

FeatureSite TopSite(const Vec2& at, double room_m, double topZ_m, double frame_deg) {
  FeatureSite s;
  s.at = at;
  s.frame_deg = frame_deg;
  s.room_m = room_m;
  s.topZ_m = topZ_m;
  return s;
}

FeatureSite OutlineSite(const Vec2& at, double frame_deg, double room_m, double span_m, double topZ_m) {
  FeatureSite s = TopSite(at, room_m, topZ_m, frame_deg);
  s.span_m = span_m;
  s.edge = true;
  return s;
}

FeatureSite EdgeSite(const Vec2& world, int quarterTurns, double room_m, double span_m, double topZ_m) {
  return OutlineSite(InQuarterFrame(world, quarterTurns), 90.0 * (((quarterTurns % 4) + 4) % 4), room_m, span_m,
                     topZ_m);
}

double Thickness(Rng& rng, const ShapeLimits& k) { return Draw(rng, 0.006, k.thin ? 0.015 : 0.020); }

std::vector<Json> Hole(const Vec2& at, double radius, double sink, double topZ) {
  std::vector<Json> cuts = {Cylinder(Vec3(at, -kOver_m), Vec3(at, topZ + kOver_m), radius)};
  if (sink > 0) cuts.push_back(Cone(Vec3(at, topZ - sink), radius, Vec3(at, topZ + kOver_m), radius + sink + kOver_m));
  return cuts;
}

}  // namespace etalon::parts
