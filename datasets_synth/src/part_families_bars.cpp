// The families made of bars: T, L, U, H, frame, rod and fork (docs/datasets.md "Random parts"). Each stands
// on z = 0 with its bounding box centred on the origin; lengths in metres.
#include <fmt/format.h>

#include <algorithm>

#include "part_shape.h"

namespace etalon::parts {
namespace {

Json Slab(double x0, double y0, double x1, double y1, double z1) { return Box(Vec3(x0, y0, 0), Vec3(x1, y1, z1)); }

// Holes of one size at (±x, y), and at (±x, −y) too when `both`, if the bar they are in is wide enough.
void EndHoles(Rng& rng, double x, double y, double barWidth, double topZ, std::vector<Json>& cuts, bool both = false) {
  if (barWidth < 0.008) return;
  const double r = barWidth * rng.Uniform(0.18, 0.3);
  for (const double sy : {1.0, -1.0}) {
    if (sy < 0 && !both) break;
    for (const double sx : {1.0, -1.0})
      for (Json& c : Hole({sx * x, sy * y}, r, 0, topZ)) cuts.push_back(std::move(c));
  }
}

}  // namespace

PartShape BuildT(Rng& rng, const ShapeLimits& k) {
  PartShape s("t");
  const double size = Draw(rng, 0.05, 0.12), depth = RoundDimension(size * rng.Uniform(0.6, 1.0));
  const double bar = Ratio(rng, k) * size, stem = Ratio(rng, k) * (depth - bar), t = Thickness(rng, k);
  s.Bar(bar, size);
  s.Bar(stem, depth - bar);
  const Json solid = Union({Slab(-size / 2, depth / 2 - bar, size / 2, depth / 2, t),
                            Slab(-stem / 2, -depth / 2, stem / 2, depth / 2 - bar / 2, t)});
  std::vector<Json> cuts;
  if (rng.Uniform() < 0.5) {
    const double c = bar * rng.Uniform(0.2, 0.45);
    for (const double sx : {1.0, -1.0})
      cuts.push_back(CornerCut({sx * size / 2, depth / 2}, {-sx, 0}, {0, -1}, c, -kOver_m, t + kOver_m));
  }
  if (rng.Uniform() < 0.5) EndHoles(rng, size / 2 - bar, depth / 2 - bar / 2, bar, t, cuts);
  s.csg = Difference(solid, std::move(cuts));
  s.what =
      fmt::format("a T, {} × {} mm, its bar {} mm and its stem {} mm wide", Mm(size), Mm(depth), Mm(bar), Mm(stem));
  return s;
}

namespace {

// An angle bracket: a base plate with an upright wall along one short side and an optional gusset.
PartShape AngleBracket(Rng& rng) {
  PartShape s("l");
  const double size = Draw(rng, 0.05, 0.12), depth = RoundDimension(size * rng.Uniform(0.35, 0.6));
  const double t = Draw(rng, 0.006, 0.012), wall = Draw(rng, 0.005, std::min(0.012, 0.25 * size));
  const double tall = Draw(rng, 0.02, 0.04), x0 = -size / 2 + wall;
  std::vector<Json> solid = {Slab(-size / 2, -depth / 2, size / 2, depth / 2, t),
                             Slab(-size / 2, -depth / 2, x0, depth / 2, tall)};
  const double reach = (size - wall) * rng.Uniform(0.3, 0.6);
  if (rng.Uniform() < 0.6) {
    const double e = Draw(rng, 0.003, 0.008), rise = (tall - t) * rng.Uniform(0.4, 0.8);
    solid.push_back(
        PrismY(Ccw({{x0 - 0.0005, t - 0.0005}, {x0 + reach, t - 0.0005}, {x0 - 0.0005, t + rise}}), -e / 2, e / 2));
  }
  std::vector<Json> cuts;
  const double room = std::min(0.2 * depth, (size / 2 - x0 - reach) / 2 - 0.001);
  if (room >= 0.002 && rng.Uniform() < 0.6) {
    const double r = room * rng.Uniform(0.6, 1.0), xh = (x0 + reach + size / 2) / 2;
    for (const double sy : {1.0, -1.0})
      for (Json& c : Hole({xh, sy * depth / 4}, r, 0, t)) cuts.push_back(std::move(c));
  }
  s.csg = Difference(Union(std::move(solid)), std::move(cuts));
  s.what = fmt::format("an angle bracket, {} × {} mm, its base {} mm thick and its wall {} mm", Mm(size), Mm(depth),
                       Mm(t), Mm(wall));
  return s;
}

}  // namespace

PartShape BuildL(Rng& rng, const ShapeLimits& k) {
  if (!k.thin && rng.Uniform() < 0.35) return AngleBracket(rng);
  PartShape s("l");
  const double size = Draw(rng, 0.05, 0.12), depth = RoundDimension(size * rng.Uniform(0.6, 1.0));
  const double a = Ratio(rng, k) * size, b = Ratio(rng, k) * depth, t = Thickness(rng, k);
  s.Bar(a, size);
  s.Bar(b, depth);
  const Json solid = Union({Slab(-size / 2, -depth / 2, size / 2, -depth / 2 + a, t),
                            Slab(-size / 2, -depth / 2 + a / 2, -size / 2 + b, depth / 2, t)});
  std::vector<Json> cuts;
  if (rng.Uniform() < 0.5)
    cuts.push_back(CornerCut({-size / 2, -depth / 2}, {1, 0}, {0, 1}, std::min(a, b) * rng.Uniform(0.3, 0.6), -kOver_m,
                             t + kOver_m));
  if (a >= 0.008 && rng.Uniform() < 0.5)
    for (Json& c : Hole({size / 2 - a, -depth / 2 + a / 2}, a * rng.Uniform(0.18, 0.3), 0, t))
      cuts.push_back(std::move(c));
  s.csg = Difference(solid, std::move(cuts));
  s.what = fmt::format("an L, {} × {} mm, its legs {} and {} mm wide", Mm(size), Mm(depth), Mm(a), Mm(b));
  return s;
}

PartShape BuildU(Rng& rng, const ShapeLimits& k) {
  PartShape s("u");
  const double size = Draw(rng, 0.05, 0.12), depth = RoundDimension(size * rng.Uniform(0.5, 1.0));
  const double base = Ratio(rng, k) * size, prong = Ratio(rng, k) * depth, t = Thickness(rng, k);
  s.Bar(base, size);
  s.Bar(prong, depth);
  const double y0 = -depth / 2 + base / 2;
  const Json solid =
      Union({Slab(-size / 2, -depth / 2, size / 2, -depth / 2 + base, t),
             Slab(-size / 2, y0, -size / 2 + prong, depth / 2, t), Slab(size / 2 - prong, y0, size / 2, depth / 2, t)});
  std::vector<Json> cuts;
  if (rng.Uniform() < 0.4) EndHoles(rng, size / 2 - prong / 2, depth / 2 - prong, prong, t, cuts);
  if (rng.Uniform() < 0.4) {
    const double c = std::min(base, prong) * rng.Uniform(0.3, 0.6);
    for (const double sx : {1.0, -1.0})
      cuts.push_back(CornerCut({sx * size / 2, -depth / 2}, {-sx, 0}, {0, 1}, c, -kOver_m, t + kOver_m));
  }
  s.csg = Difference(solid, std::move(cuts));
  s.what = fmt::format("a U, {} × {} mm, its base {} mm and its prongs {} mm wide", Mm(size), Mm(depth), Mm(base),
                       Mm(prong));
  return s;
}

PartShape BuildH(Rng& rng, const ShapeLimits& k) {
  PartShape s("h");
  s.symmetry_deg = 180;
  const double size = Draw(rng, 0.05, 0.12), depth = RoundDimension(size * rng.Uniform(0.6, 1.0));
  const double leg = Ratio(rng, k) * depth, span = size - 2 * leg, bar = Ratio(rng, k) * span;
  const double t = Thickness(rng, k), tBar = rng.Uniform() < 0.5 ? t : Draw(rng, 0.5 * t, 0.85 * t);
  s.Bar(leg, depth);
  s.Bar(bar, span);
  const Json solid = Union({Slab(-size / 2, -depth / 2, -size / 2 + leg, depth / 2, t),
                            Slab(size / 2 - leg, -depth / 2, size / 2, depth / 2, t),
                            Slab(-size / 2 + leg / 2, -bar / 2, size / 2 - leg / 2, bar / 2, tBar)});
  std::vector<Json> cuts;
  if (rng.Uniform() < 0.4)
    cuts = FourCornerCuts(size / 2, depth / 2, leg * rng.Uniform(0.2, 0.45), -kOver_m, t + kOver_m);
  if (leg <= 0.2 * depth && rng.Uniform() < 0.3) EndHoles(rng, size / 2 - leg / 2, depth / 2 - leg, leg, t, cuts, true);
  s.csg = Difference(solid, std::move(cuts));
  const double xLeg = size / 2 - leg / 2;
  for (const double sx : {1.0, -1.0}) {
    const double y = depth * rng.Uniform(-0.15, 0.15), x = span * rng.Uniform(0.15, 0.35);
    s.sites.push_back(TopSite({sx * xLeg, y}, leg / 2, t));
    s.sites.push_back(TopSite({sx * x, 0}, bar / 2, tBar));
    s.sites.push_back(EdgeSite({sx * size / 2, y}, sx > 0 ? 0 : 2, leg, 0.3 * depth, t));
    s.sites.push_back(EdgeSite({sx * x, bar / 2}, 1, bar, 0.3 * span, tBar));
  }
  s.what = fmt::format("an H, {} × {} mm, its legs {} mm and its crossbar {} mm wide", Mm(size), Mm(depth), Mm(leg),
                       Mm(bar));
  return s;
}

PartShape BuildFrame(Rng& rng, const ShapeLimits& k) {
  PartShape s("frame");
  const bool square = rng.Uniform() < 0.5;
  s.symmetry_deg = square ? 90 : 180;
  const double size = Draw(rng, 0.05, 0.12), depth = square ? size : RoundDimension(size * rng.Uniform(0.6, 0.85));
  // The long sides' width is kept below 0.35 of the short side, so the hole stays open.
  const double wx = Ratio(rng, k) * depth, wy = square ? wx : std::min(Ratio(rng, k) * size, 0.35 * depth);
  const double t = Thickness(rng, k);
  s.Bar(wx, depth);
  s.Bar(wy, size);
  std::vector<Json> cuts = {BoxAround(0, 0, size / 2 - wx, depth / 2 - wy, -kOver_m, t + kOver_m)};
  if (rng.Uniform() < 0.4)
    for (Json& c : FourCornerCuts(size / 2, depth / 2, std::min(wx, wy) * rng.Uniform(0.3, 0.7), -kOver_m, t + kOver_m))
      cuts.push_back(std::move(c));
  s.csg = Difference(BoxAround(0, 0, size / 2, depth / 2, 0, t), std::move(cuts));
  for (const double sign : {1.0, -1.0}) {
    const double y = depth * rng.Uniform(-0.3, 0.3), x = size * rng.Uniform(-0.3, 0.3);
    s.sites.push_back(TopSite({sign * (size / 2 - wx / 2), y}, wx / 2, t));
    s.sites.push_back(TopSite({x, sign * (depth / 2 - wy / 2)}, wy / 2, t));
    s.sites.push_back(EdgeSite({sign * size / 2, y}, sign > 0 ? 0 : 2, wx, 0.3 * depth, t));
    s.sites.push_back(EdgeSite({x, sign * depth / 2}, sign > 0 ? 1 : 3, wy, 0.3 * size, t));
  }
  s.what = square ? fmt::format("a square frame, {} mm, its sides {} mm wide", Mm(size), Mm(wx))
                  : fmt::format("a rectangular frame, {} × {} mm, its sides {} and {} mm wide", Mm(size), Mm(depth),
                                Mm(wx), Mm(wy));
  return s;
}

namespace {

// A bar lying flat along Y, its top long edges chamfered or not.
PartShape BoxRod(Rng& rng, const ShapeLimits& k, double length) {
  PartShape s;
  const double w = Ratio(rng, k) * length, t = Thickness(rng, k);
  s.Bar(w, length);
  std::vector<Json> cuts;
  double flat = w / 2;  // half the top face's width
  if (rng.Uniform() < 0.5) {
    const double c = std::min(w, t) * rng.Uniform(0.15, 0.35);
    flat -= c;
    for (const double sx : {1.0, -1.0}) {
      const Vec2 a(sx * (w / 2 - c), t), b(sx * w / 2, t - c), along = 0.5 * (a - b);
      cuts.push_back(
          PrismY(Ccw({a + along, b - along, {sx * (w / 2 + c), t + c}}), -length / 2 - kOver_m, length / 2 + kOver_m));
    }
  }
  if (rng.Uniform() < 0.3)
    for (Json& c : FourCornerCuts(w / 2, length / 2, w * rng.Uniform(0.2, 0.4), -kOver_m, t + kOver_m))
      cuts.push_back(std::move(c));
  s.csg = Difference(BoxAround(0, 0, w / 2, length / 2, 0, t), std::move(cuts));
  for (const double sign : {1.0, -1.0}) {
    const double y = length * rng.Uniform(-0.35, 0.35);
    s.sites.push_back(TopSite({0, y}, flat, t));
    s.sites.push_back(EdgeSite({sign * w / 2, y}, sign > 0 ? 0 : 2, w, 0.3 * length, t));
    s.sites.push_back(EdgeSite({0, sign * length / 2}, sign > 0 ? 1 : 3, 0.3 * length, 0.6 * w, t));
  }
  s.what = fmt::format("a bar, {} × {} mm", Mm(length), Mm(w));
  return s;
}

// A round rod lying flat along Y, its ends chamfered by cones or not.
PartShape RoundRod(Rng& rng, const ShapeLimits& k, double length) {
  PartShape s;
  const double d = std::max(Ratio(rng, k) * length, 0.006), r = d / 2;
  s.Bar(d, length);
  if (rng.Uniform() < 0.5) {
    const double c = r * rng.Uniform(0.2, 0.5), y = length / 2 - c;
    s.csg = Union({Cylinder({0, -y, r}, {0, y, r}, r), Cone({0, y, r}, r, {0, length / 2, r}, r - c),
                   Cone({0, -y, r}, r, {0, -length / 2, r}, r - c)});
  } else {
    s.csg = Cylinder({0, -length / 2, r}, {0, length / 2, r}, r);
  }
  for (const double sign : {1.0, -1.0}) {
    const double y = length * rng.Uniform(-0.3, 0.3);
    s.sites.push_back(TopSite({0, y}, 0.5 * r, d));
    s.sites.push_back(EdgeSite({sign * r, y}, sign > 0 ? 0 : 2, r, 0.3 * length, d));
  }
  s.what = fmt::format("a round rod, {} mm long, {} mm across", Mm(length), Mm(d));
  return s;
}

}  // namespace

PartShape BuildRod(Rng& rng, const ShapeLimits& k) {
  const double length = Draw(rng, 0.05, 0.12);
  PartShape s = rng.Uniform() < 0.5 ? BoxRod(rng, k, length) : RoundRod(rng, k, length);
  s.family = "rod";
  s.symmetry_deg = 180;
  return s;
}

PartShape BuildFork(Rng& rng, const ShapeLimits& k) {
  PartShape s("fork");
  const double size = Draw(rng, 0.05, 0.12), t = Thickness(rng, k);
  double handle, depth, yoke, tine, wh, wy, wt;
  do {  // until the tines fit side by side
    handle = size * rng.Uniform(0.3, 0.45);
    depth = RoundDimension(size * rng.Uniform(0.35, 0.8));
    wh = Ratio(rng, k) * handle;
    wy = Ratio(rng, k) * depth;
    tine = size - handle - wy;
    wt = Ratio(rng, k) * tine;
    yoke = -size / 2 + handle;
  } while (2 * wt > 0.6 * depth);
  const int tines = 3 * wt <= 0.6 * depth && rng.Uniform() < 0.5 ? 3 : 2;
  s.Bar(wh, handle);
  s.Bar(wy, depth);
  s.Bar(wt, tine);
  const bool round = rng.Uniform() < 0.4;
  std::vector<Json> solid = {Slab(-size / 2, -wh / 2, yoke + wy / 2, wh / 2, t),
                             Slab(yoke, -depth / 2, yoke + wy, depth / 2, t)};
  for (int i = 0; i < tines; ++i) {
    const double yc = i == 2 ? 0.0 : (i == 0 ? 1 : -1) * (depth / 2 - wt / 2);
    const double tip = round ? size / 2 - wt / 2 : size / 2;
    solid.push_back(Slab(yoke + wy / 2, yc - wt / 2, tip, yc + wt / 2, t));
    if (round) solid.push_back(Cylinder({tip, yc, 0}, {tip, yc, t}, wt / 2));
  }
  std::vector<Json> cuts;
  if (wh >= 0.008 && rng.Uniform() < 0.5) cuts = Hole({-size / 2 + wh, 0}, wh * rng.Uniform(0.2, 0.3), 0, t);
  s.csg = Difference(Union(std::move(solid)), std::move(cuts));
  s.what = fmt::format("a {}-tine fork, {} × {} mm, its tines {} mm wide", tines, Mm(size), Mm(depth), Mm(wt));
  return s;
}

}  // namespace etalon::parts
