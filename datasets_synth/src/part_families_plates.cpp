// The flat and round families: plate with holes, hexagon, triangle and disc (docs/datasets.md "Random
// parts"). Lengths in metres; every part stands on z = 0.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "etalon/core/error.h"
#include "part_shape.h"

namespace etalon::parts {
namespace {

struct Bore {
  Vec2 at{0.0};
  double radius = 0;
};

constexpr double kGap_m = 0.002;  // material left between a hole and an edge or another hole

// The holes of a plate that no rotation by 180° maps onto themselves: one of them turned by 180° lands on
// material, clear of every hole.
bool BreaksHalfTurn(const std::vector<Bore>& holes) {
  for (const Bore& a : holes) {
    bool clear = true;
    for (const Bore& b : holes) clear = clear && glm::length(-a.at - b.at) >= a.radius + b.radius + 0.001;
    if (clear) return true;
  }
  return false;
}

// 1-4 holes at random places of the plate [±hx] × [±hy] with corners cut by c, none in a symmetric pattern.
std::vector<Bore> RandomHoles(Rng& rng, double hx, double hy, double c) {
  const int n = rng.UniformInt(1, 4);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::vector<Bore> holes;
    for (int i = 0; i < n; ++i) {
      Bore h;
      h.radius = std::max(0.0015, 2 * hy * rng.Uniform(0.05, 0.13));
      const double mx = hx - h.radius - kGap_m, my = hy - h.radius - kGap_m;
      h.at = {rng.Uniform(-mx, mx), rng.Uniform(-my, my)};
      bool fits =
          mx > 0 && my > 0 && (hx - std::fabs(h.at.x)) + (hy - std::fabs(h.at.y)) >= c + 1.5 * h.radius + kGap_m;
      for (const Bore& o : holes) fits = fits && glm::length(o.at - h.at) >= o.radius + h.radius + kGap_m;
      if (fits) holes.push_back(h);
    }
    if (static_cast<int>(holes.size()) == n && BreaksHalfTurn(holes)) return holes;
  }
  ETALON_CHECK(false, "no asymmetric hole pattern found in 1000 attempts");
  return {};
}

// A pattern that a half turn maps onto itself: one centred hole, two opposite ones or four at the corners.
std::vector<Bore> SymmetricHoles(Rng& rng, double hx, double hy, double c) {
  const int pattern = rng.UniformInt(0, 2);
  if (pattern == 0) return {{{0, 0}, hy * rng.Uniform(0.2, 0.5)}};
  const double r = std::max(0.0015, 2 * hy * rng.Uniform(0.06, 0.12));
  if (pattern == 1) {
    const Vec2 at(hx * rng.Uniform(0.3, 0.7), rng.Uniform() < 0.5 ? 0.0 : (hy - r - kGap_m) * rng.Uniform(-0.8, 0.8));
    return {{at, r}, {-at, r}};
  }
  const double m = std::max(r + kGap_m, c / 2 + r + kGap_m);
  std::vector<Bore> holes;
  for (const double sx : {1.0, -1.0})
    for (const double sy : {1.0, -1.0}) holes.push_back({{sx * (hx - m), sy * (hy - m)}, r});
  return holes;
}

// Sites of a plate: a few points of its top clear of the holes, and points of its sides.
void PlateSites(Rng& rng, double hx, double hy, double t, const std::vector<Bore>& holes, PartShape& s) {
  auto holeRoom = [&](const Vec2& p) {
    double room = 1;
    for (const Bore& h : holes) room = std::min(room, glm::length(p - h.at) - h.radius);
    return room - 0.001;
  };
  for (int i = 0; i < 8; ++i) {
    const Vec2 p(rng.Uniform(-0.8, 0.8) * hx, rng.Uniform(-0.8, 0.8) * hy);
    const double room = std::min(holeRoom(p), std::min(hx - std::fabs(p.x), hy - std::fabs(p.y)) - 0.001);
    if (room >= 0.002 && glm::length(p) >= 0.3 * hx) s.sites.push_back(TopSite(p, room, t));
  }
  for (int q = 0; q < 4; ++q) {
    const double along = rng.Uniform(-0.35, 0.35), sign = q < 2 ? 1 : -1;
    const Vec2 p = q % 2 == 0 ? Vec2(sign * hx, along * 2 * hy) : Vec2(along * 2 * hx, sign * hy);
    s.sites.push_back(EdgeSite(p, q, std::min(2 * hy / 3, holeRoom(p)), 0.3 * (q % 2 == 0 ? 2 * hy : 2 * hx), t));
  }
}

}  // namespace

PartShape BuildPlate(Rng& rng, const ShapeLimits&) {
  PartShape s("plate");
  const double size = Draw(rng, 0.05, 0.12), depth = RoundDimension(size * rng.Uniform(0.4, 0.85));
  const double t = Draw(rng, 0.006, 0.015), hx = size / 2, hy = depth / 2;
  const double c = rng.Uniform() < 0.5 ? depth * rng.Uniform(0.05, 0.15) : 0;
  const bool symmetric = rng.Uniform() < 0.5;
  s.symmetry_deg = symmetric ? 180 : 360;
  const std::vector<Bore> holes = symmetric ? SymmetricHoles(rng, hx, hy, c) : RandomHoles(rng, hx, hy, c);
  const double sink = rng.Uniform() < 0.4 ? std::min(0.4 * t, 0.6 * holes[0].radius) : 0;
  std::vector<Json> cuts = c > 0 ? FourCornerCuts(hx, hy, c, -kOver_m, t + kOver_m) : std::vector<Json>{};
  for (const Bore& h : holes)
    for (Json& cut : Hole(h.at, h.radius, sink, t)) cuts.push_back(std::move(cut));
  s.csg = Difference(BoxAround(0, 0, hx, hy, 0, t), std::move(cuts));
  if (symmetric) PlateSites(rng, hx, hy, t, holes, s);
  s.what = fmt::format("a {} plate, {} × {} mm, with {} {}hole{}", symmetric ? "centred" : "rectangular", Mm(size),
                       Mm(depth), holes.size(), sink > 0 ? "countersunk " : "", holes.size() > 1 ? "s" : "");
  if (symmetric) s.what += holes.size() == 1 ? " in its centre" : " in a pattern symmetric about its centre";
  return s;
}

PartShape BuildHexagon(Rng& rng, const ShapeLimits&) {
  PartShape s("hexagon");
  s.symmetry_deg = 60;
  const double r = Draw(rng, 0.025, 0.06), apothem = r * std::sqrt(3.0) / 2, t = Draw(rng, 0.006, 0.025);
  double inner = 0;
  std::vector<Json> solid = {RegularPrism(6, r, 0, t)}, cuts;
  std::string extra;
  if (rng.Uniform() < 0.5) {
    inner = apothem * rng.Uniform(0.2, 0.5);
    cuts = Hole({0, 0}, inner, rng.Uniform() < 0.4 ? 0.4 * std::min(t, inner) : 0, t);
    extra = fmt::format(", bored {} mm", Mm(2 * inner));
  } else if (rng.Uniform() < 0.5) {
    inner = apothem * rng.Uniform(0.3, 0.6);
    const double boss = Draw(rng, 0.003, 0.01);
    solid.push_back(Cylinder({0, 0, t - 0.0005}, {0, 0, t + boss}, inner));
    extra = fmt::format(", with a round boss {} mm across", Mm(2 * inner));
  }
  s.csg = Difference(Union(std::move(solid)), std::move(cuts));
  for (int i = 0; i < 3; ++i)
    s.sites.push_back(
        TopSite({(inner + apothem) / 2, 0}, (apothem - inner) / 2 - 0.001, t, 30.0 * rng.UniformInt(0, 11)));
  s.sites.push_back(OutlineSite({apothem, 0}, 30.0 + 60.0 * rng.UniformInt(0, 5), apothem - inner - 0.001, 0.5 * r, t));
  s.what = fmt::format("a hexagon, {} mm across its corners{}", Mm(2 * r), extra);
  return s;
}

PartShape BuildTriangle(Rng& rng, const ShapeLimits&) {
  PartShape s("triangle");
  s.symmetry_deg = 120;
  s.symmetryCentred = true;
  const double h = std::sqrt(3.0) / 2, r = Draw(rng, 0.05, 0.12) / std::sqrt(3.0), t = Draw(rng, 0.006, 0.025);
  const Vec2 corners[] = {{r, 0}, {-r / 2, h * r}, {-r / 2, -h * r}};
  const double side = std::sqrt(3.0) * r, c = rng.Uniform() < 0.5 ? side * rng.Uniform(0.08, 0.2) : 0;
  std::vector<Vec2> outline;
  for (int i = 0; i < 3; ++i) {
    const Vec2 v = corners[i], prev = corners[(i + 2) % 3], next = corners[(i + 1) % 3];
    if (c == 0) {
      outline.push_back(v);
    } else {
      outline.push_back(v + c / side * (prev - v));
      outline.push_back(v + c / side * (next - v));
    }
  }
  std::vector<Json> cuts;
  double inner = 0;
  const double pattern = rng.Uniform();
  if (pattern < 0.35) {
    inner = r / 2 * rng.Uniform(0.25, 0.55);
    cuts = Hole({0, 0}, inner, 0, t);
  } else if (pattern < 0.7) {
    const double at = r * rng.Uniform(0.4, 0.5), hole = 0.3 * (r - at);
    for (const Vec2& v : corners)
      for (Json& cut : Hole(at / r * v, hole, 0, t)) cuts.push_back(std::move(cut));
    inner = 0.5 * at;  // the sites below stay between the corner holes
  }
  s.csg = Difference(PrismZ(Ccw(outline), 0, t), std::move(cuts));
  // Sites point at the middles of the sides (60°, 180°, 300°), between any corner holes.
  const double frame = 60.0 + 120.0 * rng.UniformInt(0, 2);
  s.sites.push_back(TopSite({(inner + r / 2) / 2, 0}, (r / 2 - inner) / 2 - 0.001, t, frame));
  s.sites.push_back(OutlineSite({r / 2, 0}, 60.0 + 120.0 * rng.UniformInt(0, 2), r / 2 - inner - 0.001, 0.4 * side, t));
  s.what = fmt::format("an equilateral triangle, {} mm a side{}", Mm(side), c > 0 ? ", its corners cut" : "");
  return s;
}

PartShape BuildDisc(Rng& rng, const ShapeLimits&) {
  PartShape s("disc");
  s.symmetry_deg = 0;
  const double r = Draw(rng, 0.025, 0.06), t = Draw(rng, 0.006, 0.02);
  const int variant = rng.UniformInt(0, 2);
  std::vector<Json> solid = {Cylinder({0, 0, 0}, {0, 0, t}, r)}, cuts;
  double inner = 0;
  if (variant == 0) {  // a washer
    inner = r * rng.Uniform(0.2, 0.55);
    cuts = Hole({0, 0}, inner, rng.Uniform() < 0.4 ? 0.4 * std::min(t, inner) : 0, t);
    s.what = fmt::format("a washer, {} mm across, bored {} mm", Mm(2 * r), Mm(2 * inner));
  } else if (variant == 1) {  // a disc with a hub
    inner = r * rng.Uniform(0.3, 0.6);
    const double top = t + Draw(rng, 0.004, std::min(0.02, 0.04 - t));
    solid.push_back(Cylinder({0, 0, t - 0.0005}, {0, 0, top}, inner));
    if (rng.Uniform() < 0.5) cuts = Hole({0, 0}, inner * rng.Uniform(0.3, 0.6), 0, top);
    s.what =
        fmt::format("a disc {} mm across and {} mm thick with a hub {} mm across", Mm(2 * r), Mm(t), Mm(2 * inner));
  } else {  // a disc under a cone
    inner = r * rng.Uniform(0.5, 0.85);
    const double top = t + Draw(rng, 0.005, std::min(0.02, 0.04 - t));
    solid.push_back(Cone({0, 0, t - 0.0005}, inner, {0, 0, top}, inner * rng.Uniform(0.2, 0.6)));
    s.what = fmt::format("a disc {} mm across and {} mm thick under a cone", Mm(2 * r), Mm(t));
  }
  s.csg = Difference(Union(std::move(solid)), std::move(cuts));
  for (int i = 0; i < 2; ++i)
    s.sites.push_back(TopSite({(inner + r) / 2, 0}, (r - inner) / 2 - 0.001, t, 30.0 * rng.UniformInt(0, 11)));
  s.sites.push_back(OutlineSite({r, 0}, 15.0 * rng.UniformInt(0, 23), r - inner - 0.001, 0.3 * r, t));
  return s;
}

}  // namespace etalon::parts
