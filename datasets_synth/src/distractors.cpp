#include "distractors.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/renderer/model_io.h"
#include "part_csg.h"

namespace etalon::synth {
namespace {

using parts::Json;

constexpr int kRandomPartIndices = 10000;  // a distractor is part k < this of the distractor bank

double Round2(double x) { return std::round(x * 100) / 100; }

Json DrawMaterial(Rng& rng, bool coloured) {
  Json albedo;
  if (coloured) {  // a glove: any colour
    Json rgb = Json::array();
    for (int i = 0; i < 3; ++i) rgb.push_back(Round2(rng.Uniform(0.1, 0.8)));
    albedo = rgb;
  } else {
    albedo = Round2(rng.Uniform(0.25, 0.8));
  }
  const double specular = Round2(rng.Uniform(0.0, 0.3));
  const double shininess = std::round(rng.Uniform(10.0, 60.0));
  return {{"albedo", albedo}, {"specular", specular}, {"shininess", shininess}};
}

// A flat washer: a disc minus its hole, lying flat.
Json Washer(Rng& rng) {
  const double R = parts::RoundDimension(rng.Uniform(0.012, 0.03));
  const double r = parts::RoundDimension(R * rng.Uniform(0.35, 0.6));
  const double t = parts::RoundDimension(rng.Uniform(0.002, 0.005));
  return parts::Difference(parts::Cylinder(Vec3(0, 0, 0), Vec3(0, 0, t), R),
                           {parts::Cylinder(Vec3(0, 0, -t), Vec3(0, 0, 2 * t), r)});
}

// A hex bolt lying on a flat of its head, its shank along y, centred on its length.
Json Bolt(Rng& rng) {
  const double rs = parts::RoundDimension(rng.Uniform(0.003, 0.008));
  const double length = parts::RoundDimension(rng.Uniform(0.025, 0.08));
  const double R = parts::RoundDimension(rs * rng.Uniform(1.6, 2.0));  // the head's circumradius
  const double head = parts::RoundDimension(rs * rng.Uniform(1.2, 1.6));
  const double a = R * std::sqrt(3.0) / 2;  // the head's apothem: the height of its axis
  const double y0 = -(head + length) / 2;
  // The hexagon in the (x, z) plane, counter-clockwise seen from −Y, a flat down on the belt.
  const std::vector<Vec2> hex = {{R, a}, {R / 2, 2 * a}, {-R / 2, 2 * a}, {-R, a}, {-R / 2, 0}, {R / 2, 0}};
  return parts::Union(
      {parts::PrismY(hex, y0, y0 + head), parts::Cylinder(Vec3(0, y0 + head, a), Vec3(0, y0 + head + length, a), rs)});
}

// The ellipsoid of semi-axes `radii` about the origin, turned by rotate_deg about z, then centred on `at` (z = 0).
Json Ellipsoid(const Vec3& radii, double rotate_deg, const Vec2& at) {
  return parts::Placed({{"ellipsoid",
                         {{"radii", Json::array({parts::RoundLength(radii.x), parts::RoundLength(radii.y),
                                                 parts::RoundLength(radii.z)})}}}},
                       rotate_deg, at);
}

// A glove dropped flat, of the parts' size (a larger one could not lie beside them in a photo framed for
// them): a palm and five fingers, the upper halves of ellipsoids centred on the belt.
Json Glove(Rng& rng) {
  const double a = rng.Uniform(0.02, 0.028), b = rng.Uniform(0.025, 0.032), h = rng.Uniform(0.008, 0.014);
  const double finger = rng.Uniform(0.015, 0.022), spread = rng.Uniform(0.0, 8.0);
  std::vector<Json> pieces = {Ellipsoid(Vec3(a, b, h), 0, Vec2(0.0))};
  for (int k = 0; k < 4; ++k)  // fanned out by whole degrees, their bases at the palm's far edge
    pieces.push_back(Ellipsoid(Vec3(0.2 * a, finger, 0.7 * h), std::round(spread * (1.5 - k)),
                               Vec2(a * (-0.75 + 0.5 * k), 0.85 * b + 0.8 * finger)));
  pieces.push_back(Ellipsoid(Vec3(0.25 * a, 0.8 * finger, 0.7 * h), -50, Vec2(1.25 * a, -0.1 * b)));
  return {{"intersection",
           Json::array({parts::Union(std::move(pieces)), parts::Box(Vec3(-0.3, -0.3, 0.0), Vec3(0.3, 0.3, 0.3))})}};
}

std::shared_ptr<const Model> ParsedModel(const Json& model, const std::string& name) {
  return std::make_shared<const Model>(ParseModel(ReadJson(model, name + ".json", "")));
}

bool UsesSeed(const std::vector<std::shared_ptr<const Model>>& bank, std::uint64_t seed) {
  const std::string plain = fmt::format("rnd_{}_", seed), thin = fmt::format("rnd_thin_{}_", seed);
  return std::any_of(bank.begin(), bank.end(), [&](const std::shared_ptr<const Model>& m) {
    return m->name.rfind(plain, 0) == 0 || m->name.rfind(thin, 0) == 0;
  });
}

}  // namespace

std::uint64_t DistractorBankSeed(std::uint64_t setSeed, const std::vector<std::shared_ptr<const Model>>& bank,
                                 const std::optional<RandomBankOptions>& randomBank) {
  // Below 2^53, so that the seed reads back exactly from the JSON of index.json.
  std::uint64_t seed = SplitMix64(setSeed ^ 0x64697374726163ull) >> 11;
  while ((randomBank && randomBank->seed == seed) || UsesSeed(bank, seed)) ++seed;
  return seed;
}

Distractor DrawDistractor(Rng& rng, std::uint64_t distractorBankSeed) {
  static const char* const kKinds[] = {"washer", "bolt", "glove", "random_part"};
  Distractor d;
  d.kind = kKinds[rng.UniformInt(0, 3)];
  if (d.kind == "random_part") {
    RandomBankOptions bank;
    bank.seed = distractorBankSeed;
    const RandomPart part = GenerateRandomPart(bank, rng.UniformInt(0, kRandomPartIndices - 1));
    d.model = ParsedModel(part.model, part.name);
    return d;
  }
  const Json csg = d.kind == "washer" ? Washer(rng) : d.kind == "bolt" ? Bolt(rng) : Glove(rng);
  const std::string name = "distractor_" + d.kind;
  const Json model = {
      {"name", name}, {"symmetry_deg", 360}, {"material", DrawMaterial(rng, d.kind == "glove")}, {"csg", csg}};
  d.model = ParsedModel(model, name);
  return d;
}

}  // namespace etalon::synth
