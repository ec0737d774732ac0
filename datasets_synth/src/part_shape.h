// A random part before it is written as a model: its CSG node, its symmetry, how thin its bars are, and
// where a feature may break its symmetry. One builder per family (part_families_*.cpp); the generator
// (random_parts.cpp) picks the family, adds the feature and the material, and validates the result.
#pragma once

#include <string>
#include <vector>

#include "etalon/core/rng.h"
#include "part_csg.h"

namespace etalon::parts {

// A place where a small symmetry-breaking feature may go (a hole, a boss or a notch), in a frame turned by
// frame_deg (an exact decimal) about +Z: the feature is built at `at` in that frame and turned with it, so
// no coordinate needs a sine.
struct FeatureSite {
  Vec2 at{0.0};
  double frame_deg = 0;
  double room_m = 0;  // hole or boss: the radius that stays inside the material; notch: the material's depth
  double span_m = 0;  // notch: the widest cut the edge takes
  double topZ_m = 0;  // the height of the top face there
  bool edge = false;  // on the outline, outward along the frame's +X: a notch site
};

struct PartShape {
  explicit PartShape(std::string familyName = "") : family(std::move(familyName)) {}

  Json csg;
  std::string family;  // the name's suffix: "t", "frame", "star", ...
  std::string what;    // the description's noun phrase: "a 6-arm star, arms 4.1 mm wide"
  double symmetry_deg = 360;
  // Its origin is the centre of its rotational symmetry (3- and 5-fold shapes), not of its bounding box.
  bool symmetryCentred = false;
  // The bars' and arms' width over their length, smallest and largest (0: a shape without bars).
  double widthRatioMin = 0, widthRatioMax = 0;
  std::vector<FeatureSite> sites;

  // Records a bar of this width and length in the ratio range.
  void Bar(double width_m, double length_m);
};

// The drawing ranges a builder follows.
struct ShapeLimits {
  double ratioMin = 0.1, ratioMax = 0.35;  // arm or bar width over its length
  bool thin = false;                       // the thin-part bank: bars only, ratio in [0.1, 0.2]
};

// Helpers of the builders.
double Draw(Rng& rng, double lo, double hi);  // uniform, rounded to 0.1 mm (lengths) or left as drawn
double Ratio(Rng& rng, const ShapeLimits& k);
double Mm(double x_m);  // for descriptions: metres → millimetres rounded to 0.1
// The polygon counter-clockwise (reversed when it is clockwise).
std::vector<Vec2> Ccw(std::vector<Vec2> polygon);
// A point of the model frame in the frame turned by quarterTurns × 90° (exact).
Vec2 InQuarterFrame(const Vec2& p, int quarterTurns);
// The triangle that cuts the corner of a box at `corner` with legs `c` along the unit directions e1 and e2
// that run along its edges into the box, reaching past the faces so that no face of the cut coincides.
Json CornerCut(const Vec2& corner, const Vec2& e1, const Vec2& e2, double c, double z0, double z1);
// The four corners of the rectangle [±hx] × [±hy] cut by c.
std::vector<Json> FourCornerCuts(double hx, double hy, double c, double z0, double z1);
// A feature site on a top face at `at` of the frame turned by frame_deg.
FeatureSite TopSite(const Vec2& at, double room_m, double topZ_m, double frame_deg = 0);
// A notch site on the outline at `at` of the frame turned by frame_deg, facing outward along its +X.
FeatureSite OutlineSite(const Vec2& at, double frame_deg, double room_m, double span_m, double topZ_m);
// A notch site on the outline at `world` (model frame), facing outward along the frame turned by
// quarterTurns × 90°.
FeatureSite EdgeSite(const Vec2& world, int quarterTurns, double room_m, double span_m, double topZ_m);
// The thickness of a flat part.
double Thickness(Rng& rng, const ShapeLimits& k);
// A vertical through-hole (with a 45° countersink of depth `sink` when > 0) at `at`, in a plate of top z.
std::vector<Json> Hole(const Vec2& at, double radius, double sink, double topZ);

// Margins of cuts beyond the faces they open, so that no two faces coincide.
constexpr double kOver_m = 0.001;

PartShape BuildT(Rng& rng, const ShapeLimits& k);
PartShape BuildL(Rng& rng, const ShapeLimits& k);
PartShape BuildU(Rng& rng, const ShapeLimits& k);
PartShape BuildH(Rng& rng, const ShapeLimits& k);
PartShape BuildFrame(Rng& rng, const ShapeLimits& k);
PartShape BuildRod(Rng& rng, const ShapeLimits& k);
PartShape BuildPlate(Rng& rng, const ShapeLimits& k);
PartShape BuildCross(Rng& rng, const ShapeLimits& k);
PartShape BuildStar(Rng& rng, const ShapeLimits& k);
PartShape BuildFork(Rng& rng, const ShapeLimits& k);
PartShape BuildHexagon(Rng& rng, const ShapeLimits& k);
PartShape BuildTriangle(Rng& rng, const ShapeLimits& k);
PartShape BuildDisc(Rng& rng, const ShapeLimits& k);

}  // namespace etalon::parts
