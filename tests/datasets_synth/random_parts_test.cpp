// The random-part generator (datasets_synth/random_parts.h): determinism, validity, and the symmetry each
// model claims, checked numerically on top views of the part turned by the claimed period.
#include "etalon/datasets_synth/random_parts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/core/rng.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/top_view.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

constexpr std::uint64_t kSeed = 20261218;  // the property tests' bank seed
constexpr int kParts = 200, kThinParts = 100;

const std::vector<RandomPart>& Bank(bool thin) {
  static const std::vector<RandomPart> normal = GenerateRandomBank({kSeed, kParts, false});
  static const std::vector<RandomPart> thinBank = GenerateRandomBank({kSeed, kThinParts, true});
  return thin ? thinBank : normal;
}

Model Parse(const RandomPart& p) { return ParseModel(ReadJson(p.model, p.name + ".json", "")); }

std::string Where(const RandomPart& p, std::uint64_t seed = kSeed) {
  return "bank seed " + std::to_string(seed) + (p.thin ? " (thin)" : "") + ", part " + std::to_string(p.index) + " " +
         p.name + ": " + p.model["description"].get<std::string>();
}

TEST(RandomParts, APartIsAFunctionOfSeedAndIndexAlone) {
  const std::vector<RandomPart> small = GenerateRandomBank({7, 5, false});
  const std::vector<RandomPart> large = GenerateRandomBank({7, 12, false});
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(small[i].model.dump(), large[i].model.dump()) << "part " << i;
    EXPECT_EQ(GenerateRandomPart({7, 1, false}, i).model.dump(), small[i].model.dump()) << "part " << i;
  }
  EXPECT_NE(GenerateRandomPart({8, 1, false}, 0).model.dump(), small[0].model.dump());
  EXPECT_NE(GenerateRandomPart({7, 1, true}, 0).model.dump(), small[0].model.dump());
}

// Every part passes the generator's own validation, and the same checks made here independently: it parses,
// rays from below meet it at z = 0 (it stands on the ground), its footprint seen from above is centred on
// the origin to a pixel, and its size and height are within the limits.
TEST(RandomParts, EveryPartIsAValidModelStandingOnTheGround) {
  for (const bool thin : {false, true}) {
    for (const RandomPart& p : Bank(thin)) {
      SCOPED_TRACE(Where(p));
      ASSERT_EQ(RandomPartProblem(p), "");
      const Model m = Parse(p);
      EXPECT_EQ(m.name, p.name);
      EXPECT_EQ(m.symmetry_deg, p.symmetry_deg);
      EXPECT_NEAR(m.bounds.lo.z, 0.0, 1e-9);
      EXPECT_GE(m.bounds.hi.z, 0.006);
      EXPECT_LE(m.bounds.hi.z, 0.04);
      const double pixel = 0.0005, reach = std::max({-m.bounds.lo.x, m.bounds.hi.x, -m.bounds.lo.y, m.bounds.hi.y});
      const TopView top = RenderTopView(m, 0, 2 * reach + 0.004, pixel);
      const cv::Rect box = cv::boundingRect(top.height_m > 0);
      const double c = (top.height_m.cols - 1) / 2.0;
      const double cx = (box.x + (box.width - 1) / 2.0 - c) * pixel, cy = (c - box.y - (box.height - 1) / 2.0) * pixel;
      const double size = std::max(box.width, box.height) * pixel;
      EXPECT_GE(size, 0.05 - 2 * pixel);
      EXPECT_LE(size, 0.12 + 2 * pixel);
      if (!p.symmetryCentred) {
        EXPECT_LE(std::fabs(cx), pixel) << "footprint centre x";
        EXPECT_LE(std::fabs(cy), pixel) << "footprint centre y";
      }
      // The lowest surface, seen by rays going up from below the ground, is the ground plane.
      Scene scene;
      scene.ground.reset();
      scene.AddObject(m, Vec3(0.0), 0);
      scene.Finalize();
      double lowest = 1;
      const int first = (top.height_m.cols - 1) / 2 % 2;  // every other ray, through the origin (a round rod
      for (int i = first; i < top.height_m.rows; i += 2)  // touches the ground along a line)
        for (int j = first; j < top.height_m.cols; j += 2) {
          if (top.height_m.at<float>(i, j) <= 0) continue;
          const SurfaceSample s = TraceRay(scene, Ray{Vec3((j - c) * pixel, (c - i) * pixel, -1), Vec3(0, 0, 1)});
          if (s.id >= 2) lowest = std::min(lowest, s.p.z);
        }
      EXPECT_NEAR(lowest, 0.0, 1e-9) << "the part does not touch the ground";
    }
  }
}

// The claims of symmetry_deg, on top views at 0.5 mm (pixels whose heights differ by more than 0.2 mm count
// as different), at a random azimuth a:
//  - symmetric: the views at a and a + symmetry_deg are the same — at most 0.1 % of the part's pixels differ
//    (edge pixels a rounding puts on the other side: 0.06 % at worst, on the circles of discs);
//  - and no smaller period holds: a + symmetry/2 and a + symmetry/3 differ in at least 0.5 % of them;
//  - a body of revolution (0): the same at a + 37°, + 163°, + 271°;
//  - 360, near-symmetric or not: a + 180°, + 120°, + 90°, + 72° and + 60° differ in at least 0.5 %.
TEST(RandomParts, SymmetryClaimsHoldOnTopViews) {
  constexpr double kPixel = 0.0005, kHeightTolerance = 0.0002, kSame = 0.001, kDifferent = 0.005;
  Rng rng(kSeed);
  std::map<std::string, std::pair<double, double>> spread;  // worst "same", least "different" fraction
  for (const bool thin : {false, true}) {
    for (const RandomPart& p : Bank(thin)) {
      SCOPED_TRACE(Where(p));
      const Model m = Parse(p);
      const Vec2 corner(std::max(-m.bounds.lo.x, m.bounds.hi.x), std::max(-m.bounds.lo.y, m.bounds.hi.y));
      const double side = 2 * glm::length(corner) + 0.004, a = rng.Uniform(0.0, 360.0);
      const TopView base = RenderTopView(m, a, side, kPixel);
      const double area = cv::countNonZero(base.height_m > 0);
      ASSERT_GT(area, 1000);
      auto fraction = [&](double turn) {
        return CountDifferentPixels(base, RenderTopView(m, a + turn, side, kPixel), kHeightTolerance) / area;
      };
      std::vector<double> same, different;
      if (p.symmetry_deg == 0) {
        for (const double turn : {37.0, 163.0, 271.0}) same.push_back(fraction(turn));
      } else if (p.symmetry_deg < 360) {
        same.push_back(fraction(p.symmetry_deg));
        for (const double turn : {p.symmetry_deg / 2, p.symmetry_deg / 3}) different.push_back(fraction(turn));
      } else {
        for (const double turn : {180.0, 120.0, 90.0, 72.0, 60.0}) different.push_back(fraction(turn));
      }
      for (const double f : same) EXPECT_LE(f, kSame) << "not symmetric under its symmetry_deg " << p.symmetry_deg;
      for (const double f : different) EXPECT_GE(f, kDifferent) << "accidentally symmetric";
      const std::string key = p.family + (p.nearSymmetric ? " near" : "") + " " + std::to_string(int(p.symmetry_deg));
      auto& s = spread.try_emplace(key, 0.0, 1.0).first->second;
      for (const double f : same) s.first = std::max(s.first, f);
      for (const double f : different) s.second = std::min(s.second, f);
    }
  }
  std::printf("family, symmetry_deg: worst fraction of pixels differing where the same, least where different\n");
  for (const auto& [k, v] : spread) std::printf("  %-22s %.5f  %.5f\n", k.c_str(), v.first, v.second);
}

// The bank covers what it promises: every family, every symmetry, near-symmetric parts.
TEST(RandomParts, EveryFamilyAndSymmetryOccurs) {
  for (const bool thin : {false, true}) {
    std::set<std::string> families;
    std::set<double> symmetries;
    int near = 0;
    for (const RandomPart& p : Bank(thin)) {
      families.insert(p.family);
      symmetries.insert(p.symmetry_deg);
      near += p.nearSymmetric;
    }
    const std::vector<std::string>& all = RandomPartFamilies(thin);
    EXPECT_EQ(families, std::set<std::string>(all.begin(), all.end())) << (thin ? "thin bank" : "bank");
    // The thin bank has no hexagons, triangles or discs: its 60°, 72° and 120° come from stars alone.
    const std::vector<double> expected =
        thin ? std::vector<double>{90, 180, 360} : std::vector<double>{0, 60, 72, 90, 120, 180, 360};
    for (const double s : expected) EXPECT_TRUE(symmetries.count(s)) << s;
    if (thin) {
      EXPECT_TRUE(symmetries.count(60) + symmetries.count(72) + symmetries.count(120) > 0);
    }
    EXPECT_GE(near, (thin ? kThinParts : kParts) / 8);
  }
}

TEST(RandomParts, ThinBankPartsAreAllBarsOfWidthATenthToAFifthOfTheirLength) {
  const std::vector<std::string>& thin = RandomPartFamilies(true);
  for (const RandomPart& p : Bank(true)) {
    SCOPED_TRACE(Where(p));
    EXPECT_TRUE(std::find(thin.begin(), thin.end(), p.family) != thin.end());
    EXPECT_GE(p.widthRatioMin, 0.1 - 1e-9);
    EXPECT_LE(p.widthRatioMax, 0.2 + 1e-9);
    EXPECT_EQ(p.name.rfind("rnd_thin_", 0), 0u);
  }
  // The ordinary bank's arms reach down to a tenth too.
  double thinnest = 1;
  for (const RandomPart& p : Bank(false))
    if (p.widthRatioMin > 0) thinnest = std::min(thinnest, p.widthRatioMin);
  EXPECT_LT(thinnest, 0.12);
}

TEST(RandomParts, NamesAreUnique) {
  std::set<std::string> names;
  for (const bool thin : {false, true})
    for (const RandomPart& p : Bank(thin)) EXPECT_TRUE(names.insert(p.name).second) << p.name;
}

TEST(RandomParts, WriteRandomBankWritesModelFilesThatLoad) {
  test::TempDir dir("random-bank");
  const std::string out = (dir.path() / "models").string();
  const std::vector<std::string> files = WriteRandomBank({3, 4, false}, out);
  ASSERT_EQ(files.size(), 4u);
  const std::vector<RandomPart> bank = GenerateRandomBank({3, 4, false});
  for (size_t i = 0; i < files.size(); ++i) {
    EXPECT_TRUE(std::filesystem::path(files[i]).is_absolute());
    EXPECT_EQ(std::filesystem::path(files[i]).filename().string(), bank[i].name + ".json");
    const Model m = LoadModel(files[i]);
    EXPECT_EQ(m.name, bank[i].name);
    EXPECT_EQ(test::ReadFile(files[i]), bank[i].model.dump(2) + "\n");
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out), std::filesystem::directory_iterator()), 4);
}

TEST(RandomParts, ACountOutsideTheRangeIsAnInputError) {
  EXPECT_THROW(ValidateRandomBankOptions({1, 0, false}), InputError);
  EXPECT_THROW(ValidateRandomBankOptions({1, 10001, false}), InputError);
  EXPECT_NO_THROW(ValidateRandomBankOptions({1, 1, false}));
}

}  // namespace
}  // namespace etalon
