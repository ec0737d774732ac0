// The thin-arm families: cross and star (docs/datasets.md "Random parts"). Arms are measured from the centre
// to the tip; an arm is built along +X from the centre and turned into place by an exact decimal angle.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "part_shape.h"

namespace etalon::parts {
namespace {

struct Arm {
  double length = 0, root = 0, tip = 0;  // along the arm; widths at the centre and at the tip
  double angle_deg = 0;
};

// An arm from `start` (≤ 0, inside the hub or the other arms) to its tip, rounded by a cylinder or square.
Json ArmSolid(const Arm& a, double start, bool round, double t) {
  const double end = round ? a.length - a.tip / 2 : a.length;
  std::vector<Json> parts;
  if (a.root == a.tip)
    parts.push_back(BoxAround((start + end) / 2, 0, (end - start) / 2, a.root / 2, 0, t));
  else
    parts.push_back(PrismZ({{start, -a.root / 2}, {end, -a.tip / 2}, {end, a.tip / 2}, {start, a.root / 2}}, 0, t));
  if (round) parts.push_back(Cylinder({end, 0, 0}, {end, 0, t}, a.tip / 2));
  return Placed(Union(std::move(parts)), a.angle_deg);
}

// Where a feature may go on an arm: on its top, at its tip, and on its sides when they are parallel.
void ArmSites(Rng& rng, const Arm& a, double t, std::vector<FeatureSite>& sites) {
  const double at = a.length * rng.Uniform(0.45, 0.8);
  const double width = a.root + (a.tip - a.root) * at / a.length;
  sites.push_back(TopSite({at, 0}, width / 2, t, a.angle_deg));
  sites.push_back(OutlineSite({a.length, 0}, a.angle_deg, 0.25 * a.length, 0.6 * a.tip, t));
  if (a.root == a.tip)
    sites.push_back(OutlineSite({a.root / 2, -at}, std::fmod(a.angle_deg + 90, 360.0), a.root, 0.3 * a.length, t));
}

}  // namespace

PartShape BuildCross(Rng& rng, const ShapeLimits& k) {
  PartShape s("cross");
  const double size = Draw(rng, 0.05, 0.12), t = Thickness(rng, k), variant = rng.Uniform();
  std::vector<Arm> arms(4);  // east, north, west, south
  for (int i = 0; i < 4; ++i) arms[static_cast<size_t>(i)].angle_deg = 90.0 * i;
  double east = size / 2, west = size / 2, north = size / 2;
  if (variant < 0.4) {
    s.symmetry_deg = 90;
  } else if (variant < 0.7) {
    s.symmetry_deg = 180;
    north = RoundDimension(size * rng.Uniform(0.22, 0.4));
  } else {  // a Latin cross: one long arm, mirror-symmetric only
    west = RoundDimension(size * rng.Uniform(0.25, 0.42));
    east = size - west;
    north = RoundDimension(size * rng.Uniform(0.25, 0.45));
  }
  arms[0].length = east;
  arms[1].length = arms[3].length = north;
  arms[2].length = west;
  // Arms that a symmetry maps onto each other share their width, so the symmetry is exact.
  const double wEast = Ratio(rng, k) * east;
  const double wNorthSouth = s.symmetry_deg == 90 ? wEast : Ratio(rng, k) * north;
  const double wWest = s.symmetry_deg < 360 ? wEast : Ratio(rng, k) * west;
  const double widths[] = {wEast, wNorthSouth, wWest, wNorthSouth};
  for (size_t i = 0; i < 4; ++i) {
    arms[i].root = arms[i].tip = widths[i];
    s.Bar(widths[i], arms[i].length);
  }
  const double wMin = std::min({wEast, wWest, wNorthSouth}), wMax = std::max({wEast, wWest, wNorthSouth});
  const double overlap = 0.5 * wMin, hubX = (west - east) / 2;
  const bool round = rng.Uniform() < 0.4;
  std::vector<Json> solid;
  for (const Arm& a : arms) solid.push_back(ArmSolid(a, -overlap, round, t));
  if (rng.Uniform() < 0.5) {
    const double hub = std::min(wMax * rng.Uniform(0.7, 1.3), 0.4 * std::min({east, west, north}));
    const double hubTop = rng.Uniform() < 0.5 ? t : t + Draw(rng, 0.002, 0.008);
    solid.push_back(Cylinder({0, 0, 0}, {0, 0, hubTop}, std::max(hub, 0.6 * wMax)));
  }
  s.csg = Placed(Union(std::move(solid)), 0, {hubX, 0});
  if (s.symmetry_deg < 360)
    for (const Arm& a : arms) ArmSites(rng, a, t, s.sites);
  const char* kind = s.symmetry_deg == 90 ? "an equal cross" : s.symmetry_deg == 180 ? "a cross" : "a Latin cross";
  s.what = fmt::format("{}, {} × {} mm, its arms {} to {} mm wide", kind, Mm(east + west), Mm(2 * north), Mm(wMin),
                       Mm(wMax));
  return s;
}

PartShape BuildStar(Rng& rng, const ShapeLimits& k) {
  PartShape s("star");
  static constexpr int kArms[] = {3, 5, 6};
  // The footprint's longest side over the arm length, near enough: the bounds are checked afterwards.
  static constexpr double kSpan[] = {1.76, 1.91, 2.0};
  const int pick = rng.UniformInt(0, 2), n = kArms[pick];
  s.symmetry_deg = 360.0 / n;
  s.symmetryCentred = n % 2 == 1;
  const double length = Draw(rng, 0.055, 0.115) / kSpan[pick], t = Thickness(rng, k);
  const double root = Ratio(rng, k) * length;
  const double tip = rng.Uniform() < 0.4 ? root * rng.Uniform(0.45, 0.75) : root;
  const bool round = rng.Uniform() < 0.35;
  s.Bar(root, length);
  std::vector<Json> solid;
  for (int i = 0; i < n; ++i) {
    const Arm a{length, root, tip, s.symmetry_deg * i};
    solid.push_back(ArmSolid(a, 0, round, t));
    ArmSites(rng, a, t, s.sites);
  }
  const double hub = std::min(root * rng.Uniform(0.7, 1.3), 0.4 * length);
  const double hubTop = rng.Uniform() < 0.6 ? t : t + Draw(rng, 0.002, 0.008);
  solid.push_back(Cylinder({0, 0, 0}, {0, 0, hubTop}, std::max(hub, 0.6 * root)));
  s.csg = Union(std::move(solid));
  s.what = fmt::format("a {}-arm star, its arms {} mm long and {} mm wide{}", n, Mm(length), Mm(root),
                       tip < root ? fmt::format(" tapering to {} mm", Mm(tip)) : "");
  return s;
}

}  // namespace etalon::parts
