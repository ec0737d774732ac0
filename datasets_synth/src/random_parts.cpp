// The random-part generator: picks a family, builds the shape (part_families_*.cpp), breaks its symmetry by a
// feature in half of the symmetric cases (part_features.cpp), adds a material and a description, and keeps
// the part only when it passes RandomPartProblem.
#include "etalon/datasets_synth/random_parts.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/core/rng.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/top_view.h"
#include "part_features.h"
#include "part_shape.h"

namespace etalon {
namespace {

using parts::PartShape;
using parts::ShapeLimits;

// Random streams of a part: one per concern, so that e.g. a redrawn feature never shifts the material.
enum Stream : std::uint64_t { kPick = 0, kShape = 1, kFeature = 2, kMaterial = 3 };

constexpr double kSizeMin_m = 0.05, kSizeMax_m = 0.12, kHeightMin_m = 0.006, kHeightMax_m = 0.04;
constexpr double kTolerance_m = 1e-9;  // the limits hold to rounding

struct Family {
  const char* name;
  PartShape (*build)(Rng&, const ShapeLimits&);
};

const std::vector<Family>& Families(bool thin) {
  using namespace parts;
  static const std::vector<Family> all = {{"t", BuildT},
                                          {"l", BuildL},
                                          {"u", BuildU},
                                          {"h", BuildH},
                                          {"frame", BuildFrame},
                                          {"rod", BuildRod},
                                          {"plate", BuildPlate},
                                          {"cross", BuildCross},
                                          {"star", BuildStar},
                                          {"fork", BuildFork},
                                          {"hexagon", BuildHexagon},
                                          {"triangle", BuildTriangle},
                                          {"disc", BuildDisc}};
  static const std::vector<Family> bars = {{"t", BuildT},         {"l", BuildL},         {"u", BuildU},
                                           {"h", BuildH},         {"frame", BuildFrame}, {"rod", BuildRod},
                                           {"cross", BuildCross}, {"star", BuildStar},   {"fork", BuildFork}};
  return thin ? bars : all;
}

double Round2(double x) { return std::round(x * 100) / 100; }

nlohmann::json DrawMaterial(Rng& rng) {
  return {{"albedo", Round2(rng.Uniform(0.3, 0.85))},
          {"specular", Round2(rng.Uniform(0.0, 0.4))},
          {"shininess", std::round(rng.Uniform(10.0, 80.0))}};
}

std::optional<Model> TryParse(const nlohmann::json& model, const std::string& name, std::string* problem = nullptr) {
  try {
    return ParseModel(ReadJson(model, name + ".json", ""));
  } catch (const InputError& e) {
    if (problem) *problem = std::string("its model does not parse: ") + e.what();
    return std::nullopt;
  }
}

std::string SymmetryPhrase(double symmetry_deg) {
  if (symmetry_deg == 0) return "a body of revolution";
  return fmt::format("symmetric under a turn of {}°", symmetry_deg);
}

// The part from its shape (and feature): name, description, material and the model object.
RandomPart Assemble(const RandomBankOptions& o, int index, const char* family, const PartShape& shape,
                    const std::optional<parts::Feature>& feature, const nlohmann::json& material, double height_m) {
  RandomPart p;
  p.index = index;
  p.family = family;
  p.name = fmt::format("rnd_{}{}_{}_{}", o.thinParts ? "thin_" : "", o.seed, index, family);
  p.nearSymmetric = feature.has_value();
  p.symmetry_deg = feature ? 360 : shape.symmetry_deg;
  p.symmetryCentred = shape.symmetryCentred;
  p.thin = o.thinParts;
  p.widthRatioMin = shape.widthRatioMin;
  p.widthRatioMax = shape.widthRatioMax;
  std::string description = fmt::format("Random part {} of bank seed {}{}: {}, {} mm tall", index, o.seed,
                                        o.thinParts ? " (thin-part bank)" : "", shape.what, parts::Mm(height_m));
  if (feature)
    description += fmt::format(", with {} that breaks the symmetry its shape has without it ({})", feature->what,
                               SymmetryPhrase(shape.symmetry_deg));
  else if (shape.symmetry_deg < 360)
    description += "; " + SymmetryPhrase(shape.symmetry_deg);
  else
    description += "; no rotational symmetry";
  p.model = {{"name", p.name},
             {"description", description + "."},
             {"symmetry_deg", p.symmetry_deg},
             {"material", material},
             {"csg", feature ? feature->csg : shape.csg}};
  return p;
}

std::string CheckedBounds(const RandomPart& p, const Bounds3& b) {
  if (!b.IsBounded() || b.IsEmpty()) return "its solid is unbounded or empty";
  if (std::fabs(b.lo.z) > kTolerance_m)
    return fmt::format("it does not stand on z = 0: its lowest point is at {} m", b.lo.z);
  if (b.hi.z < kHeightMin_m - kTolerance_m || b.hi.z > kHeightMax_m + kTolerance_m)
    return fmt::format("its height {} m is outside [{}, {}] m", b.hi.z, kHeightMin_m, kHeightMax_m);
  const double size = std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
  if (size < kSizeMin_m - kTolerance_m || size > kSizeMax_m + kTolerance_m)
    return fmt::format("its footprint's longer side {} m is outside [{}, {}] m", size, kSizeMin_m, kSizeMax_m);
  const Vec3 c = b.Center();
  if (!p.symmetryCentred && (std::fabs(c.x) > 1e-6 || std::fabs(c.y) > 1e-6))
    return fmt::format("its footprint is centred on ({}, {}) m, not on the origin", c.x, c.y);
  if (p.symmetryCentred && !b.Contains(Vec3(0, 0, b.lo.z))) return "its centre of symmetry lies outside it";
  return "";
}

std::string CheckedClaims(const RandomPart& p, const Model& m) {
  static constexpr double kPeriods[] = {0, 60, 72, 90, 120, 180, 360};
  if (std::find(std::begin(kPeriods), std::end(kPeriods), m.symmetry_deg) == std::end(kPeriods) ||
      m.symmetry_deg != p.symmetry_deg || (p.nearSymmetric && p.symmetry_deg != 360))
    return fmt::format("its symmetry_deg {} is not one the generator makes", m.symmetry_deg);
  if (m.name != p.name || p.name.rfind("rnd_", 0) != 0) return "its name is not " + p.name;
  if (!p.model.contains("description") || p.model["description"].get<std::string>().empty())
    return "it has no description";
  const Material& mat = m.materials[0];
  if (mat.albedo.x < 0.3 || mat.albedo.x > 0.85 || mat.specular < 0 || mat.specular > 0.4 || mat.shininess < 10 ||
      mat.shininess > 80)
    return "its material is outside the ranges";
  if (p.thin && !(p.widthRatioMin >= 0.1 - 1e-9 && p.widthRatioMax <= 0.2 + 1e-9))
    return fmt::format("its bars' width ratios [{}, {}] leave [0.1, 0.2]", p.widthRatioMin, p.widthRatioMax);
  return "";
}

// One draw of a part; nullopt when it is rejected: its feature found no site or moved its footprint's box,
// or the part misses a limit (RandomPartProblem).
std::optional<RandomPart> DrawPart(const RandomBankOptions& o, int index, const Family& family, bool breakSymmetry,
                                   const ShapeLimits& limits, const nlohmann::json& material, Rng& shapes,
                                   Rng& features) {
  const PartShape shape = family.build(shapes, limits);
  std::string problem;
  const std::optional<Model> base = TryParse(nlohmann::json{{"csg", shape.csg}}, "shape", &problem);
  ETALON_CHECK(base.has_value(), fmt::format("the {} builder made a part that {}", family.name, problem));
  const Bounds3 box = base->bounds;
  std::optional<parts::Feature> feature;
  double top = box.hi.z;
  if (breakSymmetry && shape.symmetry_deg < 360) {
    const double size = parts::RoundDimension(std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y));
    feature = parts::DrawFeature(shape, size, features);
    if (!feature) return std::nullopt;
    const std::optional<Model> featured = TryParse(nlohmann::json{{"csg", feature->csg}}, "feature", &problem);
    ETALON_CHECK(featured.has_value(), fmt::format("a feature made a {} part that {}", family.name, problem));
    // A boss may rise above the part, but no feature may move its footprint's box.
    const Bounds3& f = featured->bounds;
    if (glm::length(Vec2(f.lo) - Vec2(box.lo)) > kTolerance_m || glm::length(Vec2(f.hi) - Vec2(box.hi)) > kTolerance_m)
      return std::nullopt;
    top = f.hi.z;
  }
  RandomPart part = Assemble(o, index, family.name, shape, feature, material, top);
  if (!RandomPartProblem(part).empty()) return std::nullopt;
  return part;
}

}  // namespace

const std::vector<std::string>& RandomPartFamilies(bool thinParts) {
  static const auto names = [](bool thin) {
    std::vector<std::string> v;
    for (const Family& f : Families(thin)) v.push_back(f.name);
    return v;
  };
  static const std::vector<std::string> all = names(false), bars = names(true);
  return thinParts ? bars : all;
}

void ValidateRandomBankOptions(const RandomBankOptions& o) {
  if (o.count < 1 || o.count > 10000)
    throw InputError("", "random_bank", fmt::format("must be in [1, 10000] parts, got {}", o.count));
}

std::string RandomPartProblem(const RandomPart& p) {
  std::string problem;
  const std::optional<Model> m = TryParse(p.model, p.name, &problem);
  if (!m) return problem;
  problem = CheckedBounds(p, m->bounds);
  if (problem.empty()) problem = CheckedClaims(p, *m);
  if (!problem.empty()) return problem;
  // Non-empty for real: vertical rays meet it, and its top is where its bounds say.
  const Bounds3& b = m->bounds;
  const double reach = std::max({-b.lo.x, b.hi.x, -b.lo.y, b.hi.y});
  const TopView top = RenderTopView(*m, 0, 2 * reach + 0.004, 0.001, 1);
  double tallest = 0;
  cv::minMaxLoc(top.height_m, nullptr, &tallest);
  if (cv::countNonZero(top.height_m > 0) == 0) return "rays from above meet nothing";
  if (tallest < kHeightMin_m - 1e-6 || tallest > m->bounds.hi.z + 1e-6)
    return fmt::format("seen from above its top is at {} m, its bounds say {} m", tallest, m->bounds.hi.z);
  return "";
}

RandomPart GenerateRandomPart(const RandomBankOptions& o, int index) {
  ETALON_CHECK(index >= 0, fmt::format("part index {} is negative", index));
  const std::uint64_t kind = o.thinParts ? 1 : 0, k = static_cast<std::uint64_t>(index);
  Rng pick(StreamSeed(o.seed, kind, k, kPick)), shapes(StreamSeed(o.seed, kind, k, kShape));
  Rng features(StreamSeed(o.seed, kind, k, kFeature)), materials(StreamSeed(o.seed, kind, k, kMaterial));
  const std::vector<Family>& families = Families(o.thinParts);
  const Family& family = families[static_cast<size_t>(pick.UniformInt(0, int(families.size()) - 1))];
  const bool breakSymmetry = pick.Uniform() < 0.5;
  const ShapeLimits limits = o.thinParts ? ShapeLimits{0.1, 0.2, true} : ShapeLimits{0.1, 0.35, false};
  const nlohmann::json material = DrawMaterial(materials);
  // Rejection sampling: a rejected draw is drawn again from the same streams.
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::optional<RandomPart> part = DrawPart(o, index, family, breakSymmetry, limits, material, shapes, features);
    if (part) return std::move(*part);
  }
  ETALON_CHECK(false, fmt::format("no valid {} part in 200 attempts (seed {}, index {})", family.name, o.seed, index));
  return {};
}

std::vector<RandomPart> GenerateRandomBank(const RandomBankOptions& o) {
  ValidateRandomBankOptions(o);
  std::vector<RandomPart> bank(static_cast<size_t>(o.count));
  tbb::parallel_for(0, o.count, [&](int i) { bank[static_cast<size_t>(i)] = GenerateRandomPart(o, i); });
  return bank;
}

std::vector<std::string> WriteRandomBank(const RandomBankOptions& o, const std::string& dir) {
  const std::vector<RandomPart> bank = GenerateRandomBank(o);
  PrepareOutputDirectory(dir);
  std::vector<std::string> files;
  for (const RandomPart& p : bank) {
    const std::filesystem::path file = std::filesystem::absolute(std::filesystem::path(dir) / (p.name + ".json"));
    WriteFileAtomically(file.string(), p.model.dump(2) + "\n");
    files.push_back(file.lexically_normal().string());
  }
  return files;
}

}  // namespace etalon
