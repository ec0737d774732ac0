// Cumulus clouds (§6.5.2; docs/optics.md): the transparency and texture functions, the ray–ellipsoid
// crossing, the blending over what lies behind, the soft shadows on the ground, finiteness, determinism.
#include "etalon/renderer/clouds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "etalon/core/json_interop.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "support/scene_json.h"

namespace etalon {
namespace {

using json = nlohmann::json;

using test::Describe;

TEST(Clouds, TransparencyFunctionIsTheBooks) {
  Cloud c;
  c.thresholdCentre = 0.1;
  c.thresholdEdge = 0.6;
  c.range = 0.4;
  // a = 1 − {T − T1 − (T2 − T1)(1 − g)}/D, clamped to [0, 1].
  for (double T : {0.0, 0.2, 0.5, 0.8, 1.0})
    for (double g : {0.05, 0.3, 0.7, 1.0}) {
      const double a = 1.0 - (T - 0.1 - 0.5 * (1.0 - g)) / 0.4;
      EXPECT_NEAR(c.Transparency(T, g), std::clamp(a, 0.0, 1.0), 1e-15) << T << " " << g;
    }
  EXPECT_EQ(c.Transparency(1.0, 0.0), 1.0);  // on and beyond the surface: clear
  EXPECT_EQ(c.Transparency(1.0, -0.5), 1.0);
  // At fixed texture the transparency rises towards the edge (g → 0).
  EXPECT_LT(c.Transparency(0.4, 0.9), c.Transparency(0.4, 0.5));
}

TEST(Clouds, TextureIsGardnersFunctionNormalisedToOne) {
  Cloud c;
  c.terms = 1;
  c.frequency = 0.7;
  c.contrast = 1.2;
  const Vec3 p(0.3, -1.1, 2.0);
  const double f = 0.7;
  const double phx = 0.5 * kPi * std::sin(0.5 * f * p.y) + kPi * std::sin(0.5 * f * p.z);
  const double phy = 0.5 * kPi * std::sin(0.5 * f * p.x) + kPi * std::sin(0.5 * f * p.z);
  const double expected = (std::sin(f * p.x + phx) + 1.2) * (std::sin(f * p.y + phy) + 1.2) / (2.2 * 2.2);
  EXPECT_NEAR(c.Texture(p), expected, 1e-15);
  // Four octaves: T in [0, 1] everywhere, and it uses most of that range.
  Cloud d;
  const unsigned seed = 42;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-50, 50);
  double lo = 1, hi = 0;
  for (int k = 0; k < 20000; ++k) {
    const double T = d.Texture(Vec3(u(rng), u(rng), u(rng)));
    ASSERT_TRUE(T >= 0.0 && T <= 1.0) << "seed " << seed;
    lo = std::min(lo, T);
    hi = std::max(hi, T);
  }
  EXPECT_LT(lo, 0.1);
  EXPECT_GT(hi, 0.6);
}

TEST(Clouds, CrossingOfAnEllipsoid) {
  const CloudEllipsoid e{Vec3(0, 0, 0), Vec3(2, 2, 2)};
  auto c = CrossCloud(e, Vec3(-5, 1, 0), Vec3(1, 0, 0));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->tEntry, 5 - std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c->tDeep, 5, 1e-12);
  EXPECT_NEAR(c->g, 0.75, 1e-12);
  EXPECT_FALSE(CrossCloud(e, Vec3(-5, 2.5, 0), Vec3(1, 0, 0)));  // misses
  EXPECT_FALSE(CrossCloud(e, Vec3(5, 1, 0), Vec3(1, 0, 0)));     // behind
  // From inside: entry at the origin; the deepest point ahead of it.
  c = CrossCloud(e, Vec3(0.5, 0, 0), Vec3(1, 0, 0));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->tEntry, 0.0);
  EXPECT_EQ(c->tDeep, 0.0);
  EXPECT_NEAR(c->g, 1 - 0.0625, 1e-12);
  // An elongated ellipsoid: the deepest point in its normalised frame.
  const CloudEllipsoid f{Vec3(0, 0, 10), Vec3(4, 1, 1)};
  c = CrossCloud(f, Vec3(-8, 0.5, 10), Vec3(1, 0, 0));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->tDeep, 8, 1e-12);
  EXPECT_NEAR(c->g, 0.75, 1e-12);
}

json CloudScene(double albedo) {
  return json::parse(R"({
    "camera": {"position": [0, -20, 1], "look_at": [0, 0, 0], "width": 48, "height": 36, "hfov_deg": 40},
    "ground": {"height": 0, "albedo": 0.5},
    "objects": [],
    "clouds": [{"ellipsoids": [{"center": [0, 0, 6], "radii": [5, 4, 2]}, {"center": [3, 1, 7], "radii": [3, 3, 2]}],
                "frequency": 0.6, "threshold_centre": -0.2, "threshold_edge": 0.6, "range": 0.8,
                "albedo": )" +
                     std::to_string(albedo) + R"(}]})");
}

// The product of the transparencies along a ray, from the public functions.
double Transmittance(const std::vector<Cloud>& clouds, const Vec3& o, const Vec3& d) {
  double T = 1.0;
  for (const Cloud& c : clouds)
    for (const CloudEllipsoid& e : c.ellipsoids)
      if (auto x = CrossCloud(e, o, d)) T *= c.Transparency(c.Texture(o + x->tDeep * d), x->g);
  return T;
}

TEST(Clouds, SoftShadowOnTheGroundIsTheSunTransmittance) {
  // The sun overhead, no sky: a ground point's radiance is r_d E/π times the clouds' transmittance a of
  // the vertical sun ray through it.
  json desc = CloudScene(0.9);
  // Below the clouds' bottom (z = 4): no line of sight crosses them.
  desc["camera"] = {{"position", {0, -14, 3}}, {"look_at", {0, 0, 0}}, {"width", 64}, {"height", 48}, {"hfov_deg", 60}};
  Scene s = BuildScene(Describe(desc));
  s.lighting = Lighting{};
  s.lighting.sun = SunLight{Vec3(0, 0, 1), Rgb(2.0)};
  const RenderOutput out = Render(s);
  int ground = 0, partial = 0;
  double worst = 0;
  for (int i = 0; i < out.id.rows; ++i)
    for (int j = 0; j < out.id.cols; ++j) {
      if (out.id.at<std::uint16_t>(i, j) != 1) continue;
      const Ray r = s.camera.PrimaryRay(j, i);
      const Vec3 p = r.o + r.d * (-r.o.z / r.d.z);
      // Skip points whose line of sight crosses a cloud (none here: the camera looks below them).
      if (Transmittance(s.clouds, r.o, glm::normalize(r.d)) < 1.0) continue;
      const double a = Transmittance(s.clouds, p, Vec3(0, 0, 1));
      ++ground;
      partial += a > 0.05 && a < 0.95;
      worst =
          std::max(worst, std::fabs(static_cast<double>(out.radiance.at<cv::Vec3f>(i, j)[1]) - 0.5 * 2.0 / kPi * a));
    }
  EXPECT_GT(ground, 500);
  EXPECT_GT(partial, 100);  // soft: many partial values
  EXPECT_LT(worst, 1e-5);   // float output; the offset origin moves a by far less
}

TEST(Clouds, BlendedOverTheSkyAndNoIds) {
  // A black cloud (albedo 0) in a uniform sky: the sky is seen with weight a.
  json j = CloudScene(0.0);
  j["camera"] = {{"position", {0, -25, 6}}, {"look_at", {0, 0, 6.5}}, {"width", 40}, {"height", 30}, {"hfov_deg", 40}};
  j["ground"] = nullptr;
  Scene s = BuildScene(Describe(j));
  s.lighting = Lighting{};
  s.lighting.sky.radiance = Rgb(1.0);
  const RenderOutput out = Render(s);
  int cloudy = 0;
  for (int i = 0; i < out.id.rows; ++i)
    for (int k = 0; k < out.id.cols; ++k) {
      EXPECT_EQ(out.id.at<std::uint16_t>(i, k), 0);  // clouds are not objects
      const Ray r = s.camera.PrimaryRay(k, i);
      const double a = Transmittance(s.clouds, r.o, glm::normalize(r.d));
      cloudy += a < 0.9;
      EXPECT_NEAR(out.radiance.at<cv::Vec3f>(i, k)[1], a, 1e-6);
    }
  EXPECT_GT(cloudy, 100);
}

TEST(Clouds, FiniteAndDeterministicWithMirrorsAndShadows) {
  json j = CloudScene(0.9);
  j["sun"] = {{"azimuth_deg", 150}, {"elevation_deg", 50}};
  j["sky"] = {{"diffuse_ratio", 0.3}};
  j["camera"] = {{"position", {2, -22, 5}}, {"look_at", {0, 0, 3}}, {"width", 64}, {"height", 48}, {"hfov_deg", 50}};
  j["objects"] = json::parse(R"([
    {"model": {"material": {"albedo": 0.0, "mirror": 1.0}, "csg": {"sphere": {"radius": 1.5}}}, "position": [-2, 0, 1.5]},
    {"model": {"material": {"albedo": 0.0, "transparency": 1.0, "ior": 1.5}, "csg": {"sphere": {"radius": 1.5}}}, "position": [2, 0, 1.5]}])");
  const Scene s = BuildScene(Describe(j));
  const RenderOutput a = Render(s, RenderWindow::Full(s.camera), RenderOptions{1});
  const RenderOutput b = Render(s, RenderWindow::Full(s.camera), RenderOptions{2});
  EXPECT_TRUE(cv::checkRange(a.radiance));
  EXPECT_EQ(cv::norm(a.radiance, b.radiance, cv::NORM_INF), 0.0);
  // The same ids, depths and normals as without the clouds.
  json k = j;
  k.erase("clouds");
  const RenderOutput c = Render(BuildScene(Describe(k)));
  EXPECT_EQ(cv::countNonZero(a.id != c.id), 0);
  EXPECT_GT(cv::norm(a.radiance, c.radiance, cv::NORM_INF), 0.01);  // the clouds do show
}

TEST(Clouds, BadInputIsReported) {
  auto parse = [](const char* clouds) {
    json j = CloudScene(0.5);
    j["clouds"] = json::parse(clouds);
    return Describe(j);
  };
  EXPECT_THROW(parse(R"([{"ellipsoids": []}])"), InputError);
  EXPECT_THROW(parse(R"([{"ellipsoids": [{"center": [0, 0, 5], "radii": [1, 0, 1]}]}])"), InputError);
  EXPECT_THROW(parse(R"([{"ellipsoids": [{"center": [0, 0, 5], "radii": [1, 1, 1]}], "contrast": 0.1}])"), InputError);
  EXPECT_THROW(parse(R"([{"ellipsoids": [{"center": [0, 0, 5], "radii": [1, 1, 1]}], "range": 0}])"), InputError);
  EXPECT_THROW(parse(R"([{"ellipsoids": [{"center": [0, 0, 5], "radii": [1, 1, 1]}], "colour": 1}])"), InputError);
  EXPECT_NO_THROW(parse(R"([{"ellipsoids": [{"center": [0, 0, 5], "radii": [1, 1, 1]}]}])"));
}

}  // namespace
}  // namespace etalon
