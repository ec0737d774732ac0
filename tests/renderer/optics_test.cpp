// The ray tree of mirror and refracting surfaces (§3.5, §3.6; docs/optics.md): the Snell vector form, total
// internal reflection, the Fresnel energy split, Bouguer–Lambert decay, termination, rays starting inside
// solids, shadows of transparent bodies, determinism and finiteness.
#include "etalon/renderer/optics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "etalon/core/json_interop.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "support/image_compare.h"
#include "support/scene_json.h"

namespace etalon {
namespace {

using json = nlohmann::json;

using test::CameraJson;
using test::Describe;
using test::PixelVec3;

json Object(const json& material, const json& csg, const Vec3& pos = Vec3(0.0), double azimuth = 0) {
  return {
      {"model", {{"material", material}, {"csg", csg}}}, {"position", {pos.x, pos.y, pos.z}}, {"azimuth_deg", azimuth}};
}

json Box(const Vec3& lo, const Vec3& hi) {
  return {{"box", {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}}}};
}

// A uniform sky of radiance `sky` and (optionally) a sun, set directly so that the expected radiances are
// exact multiples of them.
void SetLights(Scene& s, const Rgb& sky, std::optional<Vec3> toSun = std::nullopt, double sunE = 1.0) {
  s.lighting = Lighting{};
  s.lighting.sky.radiance = sky;
  if (toSun) s.lighting.sun = SunLight{glm::normalize(*toSun), Rgb(sunE)};
}

Vec3 RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return glm::normalize(Vec3(g(rng), g(rng), g(rng)));
}

// --- The optics formulas -----------------------------------------------------------------------------------

TEST(Optics, SnellVectorFormIsUnitCoplanarAndObeysSnell) {
  const unsigned seed = 20261214;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ior(1.0, 2.5);
  int refracted = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec3 n = RandomUnit(rng), d = RandomUnit(rng);
    if (glm::dot(d, n) > 0.0) d = -d;  // n faces the incoming ray
    const double n1 = ior(rng), n2 = ior(rng);
    const auto t = RefractDir(d, n, n1, n2);
    const double sin1 = glm::length(glm::cross(d, n));
    if (!t) {
      EXPECT_GT(n1 * sin1, n2 * (1 - 1e-12)) << "seed " << seed << " k " << k;  // only beyond the critical angle
      continue;
    }
    ++refracted;
    EXPECT_NEAR(glm::length(*t), 1.0, 1e-12) << "seed " << seed << " k " << k;
    EXPECT_NEAR(n1 * sin1, n2 * glm::length(glm::cross(*t, n)), 1e-9) << "seed " << seed << " k " << k;
    EXPECT_NEAR(glm::dot(*t, glm::cross(d, n)), 0.0, 1e-12) << "seed " << seed << " k " << k;  // coplanar
    EXPECT_LT(glm::dot(*t, n), 0.0) << "seed " << seed << " k " << k;                          // it crosses the surface
  }
  EXPECT_GT(refracted, 12000);  // TIR takes a part of the n1 > n2 half
  // Normal incidence goes straight on; n1 = n2 leaves any direction unchanged.
  const Vec3 n(0, 0, 1);
  EXPECT_NEAR(glm::distance(*RefractDir(Vec3(0, 0, -1), n, 1.0, 1.5), Vec3(0, 0, -1)), 0.0, 1e-15);
  const Vec3 d = glm::normalize(Vec3(1, 2, -3));
  EXPECT_NEAR(glm::distance(*RefractDir(d, n, 1.33, 1.33), d), 0.0, 1e-15);
  // Mirror direction: the angle of incidence equals the angle of reflection.
  const Vec3 r = ReflectDir(d, n);
  EXPECT_NEAR(r.z, -d.z, 1e-15);
  EXPECT_NEAR(r.x, d.x, 1e-15);
}

TEST(Optics, TotalInternalReflectionAtTheCriticalAngle) {
  const double n1 = 1.5, n2 = 1.0, crit = std::asin(n2 / n1);
  const Vec3 n(0, 0, 1);
  auto dirAt = [&](double theta) { return Vec3(std::sin(theta), 0, -std::cos(theta)); };
  const double eps = 1e-9;
  ASSERT_TRUE(RefractDir(dirAt(crit - eps), n, n1, n2));
  EXPECT_GT(RefractDir(dirAt(crit - eps), n, n1, n2)->x, 0.9999);  // grazing just below the critical angle
  EXPECT_FALSE(RefractDir(dirAt(crit + eps), n, n1, n2));
  EXPECT_DOUBLE_EQ(FresnelReflectance(std::cos(crit + eps), n1, n2), 1.0);
  EXPECT_LT(FresnelReflectance(std::cos(crit - 1e-3), n1, n2), 1.0);
  // From the rarer medium there is no critical angle.
  for (double th = 0; th < kPi / 2; th += 0.01) EXPECT_TRUE(RefractDir(dirAt(th), n, n2, n1));
}

TEST(Optics, FresnelSplitConservesEnergyAndIsReciprocal) {
  // R at normal incidence ((n − 1)/(n + 1))²; R + T = 1 with T the same both ways across the interface
  // (Stokes reciprocity: T(1→n, θ1) = T(n→1, θ2)).
  EXPECT_NEAR(FresnelReflectance(1.0, 1.0, 1.5), 0.04, 1e-12);
  for (double th = 0.0; th < 1.55; th += 0.05) {
    const double c1 = std::cos(th);
    const double s2 = std::sin(th) / 1.5, c2 = std::sqrt(1 - s2 * s2);
    const double R12 = FresnelReflectance(c1, 1.0, 1.5), R21 = FresnelReflectance(c2, 1.5, 1.0);
    EXPECT_GE(R12, 0.0);
    EXPECT_LE(R12, 1.0);
    EXPECT_NEAR(R12, R21, 1e-12) << th;
  }
  const Rgb a = BouguerLambert(Rgb(0.0, 1.0, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(a.r, 1.0);
  EXPECT_NEAR(a.g, std::exp(-0.5), 1e-15);
  EXPECT_NEAR(a.b, std::exp(-1.0), 1e-15);
}

// --- The ray tree in renders ----------------------------------------------------------------------------------

// A slab z ∈ [0, h] seen straight down its normal against a uniform sky (no ground): every branch ends in
// the sky, so the radiance is L_sky times the slab's total reflectance + transmittance. With
// R = ((n − 1)/(n + 1))² and one pass e^(−αh):
//   R + (1 − R)² e^(−αh) (1 + R e^(−αh)) / (1 − R² e^(−2αh))
// (reflected at the top; transmitted after 2k inner reflections; back out of the top after 2k + 1).
double SlabSeenRadiance(double ior, double alpha, double h, int maxDepth, double minWeight) {
  const json j = {{"camera", CameraJson({0, 0, 5}, {0, 0, 0}, 9, 9, 2, {0, 1, 0})},
                  {"ground", nullptr},
                  {"render", {{"max_depth", maxDepth}, {"min_weight", minWeight}}},
                  {"objects",
                   {Object({{"albedo", 0.0}, {"transparency", 1.0}, {"ior", ior}, {"absorption", alpha}},
                           Box({-10, -10, 0}, {10, 10, h}))}}};
  Scene s = BuildScene(Describe(j));
  SetLights(s, Rgb(1.0));
  const RenderOutput out = Render(s);
  EXPECT_EQ(out.id.at<std::uint16_t>(4, 4), 2);
  return PixelVec3(out.radiance, 4, 4).g;
}

TEST(OpticsRender, SlabReflectanceAndTransmittanceSumToOne) {
  // No absorption: R + T = 1 at every split, so the slab shows the sky itself (to the weight cut away).
  EXPECT_NEAR(SlabSeenRadiance(1.5, 0.0, 0.3, 30, 1e-9), 1.0, 1e-6);
  EXPECT_NEAR(SlabSeenRadiance(2.4, 0.0, 0.3, 30, 1e-9), 1.0, 1e-6);
}

TEST(OpticsRender, BouguerLambertDecayThroughASlab) {
  const double h = 0.3;
  // ior 1: no interface reflection, the decay alone.
  for (double alpha : {0.5, 2.0, 5.0})
    EXPECT_NEAR(SlabSeenRadiance(1.0, alpha, h, 5, 1e-9), std::exp(-alpha * h), 1e-6);
  // A dielectric slab: the series of inner reflections, cosine 1 (the central pixel is on the axis to 1e-6).
  const double R = 0.04, alpha = 2.0, e = std::exp(-alpha * h);
  const double expected = R + (1 - R) * (1 - R) * e * (1 + R * e) / (1 - R * R * e * e);
  EXPECT_NEAR(SlabSeenRadiance(1.5, alpha, h, 30, 1e-12), expected, 1e-6);
}

TEST(OpticsRender, AbsorptionPerChannel) {
  const json j = {{"camera", CameraJson({0, 0, 5}, {0, 0, 0}, 9, 9, 2, {0, 1, 0})},
                  {"ground", nullptr},
                  {"objects",
                   {Object({{"albedo", 0.0}, {"transparency", 1.0}, {"ior", 1.0}, {"absorption", {0.0, 1.0, 3.0}}},
                           Box({-10, -10, 0}, {10, 10, 0.5}))}}};
  Scene s = BuildScene(Describe(j));
  SetLights(s, Rgb(1.0));
  const Vec3 L = PixelVec3(Render(s).radiance, 4, 4);
  EXPECT_NEAR(L.x, 1.0, 1e-6);
  EXPECT_NEAR(L.y, std::exp(-0.5), 1e-6);
  EXPECT_NEAR(L.z, std::exp(-1.5), 1e-6);
}

// A thin mirror at 45° about z at the origin turns the camera's +y view towards +x, where a red box's face
// (normal −x, away from the sun) has radiance ½ r_d L_sky.
json MirrorRoom(double mirror, double albedo, int maxDepth, double minWeight, bool secondMirror) {
  json objects = json::array();
  // The mirror: thin along y in the model, turned by 45° (normal (−1, 1, 0)/√2).
  objects.push_back(Object({{"albedo", albedo}, {"mirror", mirror}}, Box({-1, -0.02, 0}, {1, 0.02, 2}), {0, 0, 0}, 45));
  if (secondMirror) {
    // A second mirror at x = 5, parallel to the first, turning +x into +y.
    objects.push_back(Object({{"albedo", 0.0}, {"mirror", 1.0}}, Box({-1, -0.02, 0}, {1, 0.02, 2}), {5, 0, 0}, 45));
    objects.push_back(Object({{"albedo", {0.9, 0.1, 0.1}}}, Box({4, 4, -1}, {6, 6, 3})));  // seen via both
  } else {
    objects.push_back(Object({{"albedo", {0.9, 0.1, 0.1}}}, Box({4, -2, -1}, {6, 2, 3})));
  }
  return {{"camera", CameraJson({0, -6, 1}, {0, 0, 1}, 15, 15, 4)},
          {"ground", nullptr},
          {"render", {{"max_depth", maxDepth}, {"min_weight", minWeight}}},
          {"objects", objects}};
}

Vec3 CentreOf(const json& j, std::uint16_t* id = nullptr) {
  Scene s = BuildScene(Describe(j));
  SetLights(s, Rgb(1.0), Vec3(1, 0.2, 0.5));  // the sun lights the mirror's front, not the red face
  const RenderOutput out = Render(s);
  if (id) *id = out.id.at<std::uint16_t>(7, 7);
  return PixelVec3(out.radiance, 7, 7);
}

TEST(OpticsRender, MirrorAt45DegreesShowsTheObjectBesideIt) {
  std::uint16_t id = 0;
  const Vec3 L = CentreOf(MirrorRoom(1.0, 0.0, 5, 1e-3, false), &id);
  EXPECT_EQ(id, 2);  // the id (and depth, normal) outputs are the primary hit's: the mirror
  EXPECT_NEAR(L.x, 0.5 * 0.9, 1e-6);
  EXPECT_NEAR(L.y, 0.5 * 0.1, 1e-6);
  EXPECT_NEAR(L.z, 0.5 * 0.1, 1e-6);
  // A partial mirror: (1 − ρ) of its own (diffuse) shading plus ρ of the reflection.
  const Vec3 diffuse = CentreOf(MirrorRoom(0.0, 0.5, 5, 1e-3, false));
  const Vec3 mixed = CentreOf(MirrorRoom(0.7, 0.5, 5, 1e-3, false));
  EXPECT_NEAR(mixed.x, 0.3 * diffuse.x + 0.7 * 0.45, 1e-6);
  EXPECT_NEAR(mixed.y, 0.3 * diffuse.y + 0.7 * 0.05, 1e-6);
}

TEST(OpticsRender, MaxDepthAndMinWeightEndTheTree) {
  // Depth 0: no secondary rays, the reflected part is dropped.
  EXPECT_NEAR(CentreOf(MirrorRoom(1.0, 0.0, 0, 1e-3, false)).x, 0.0, 1e-12);
  // Two mirrors in a row: the object needs two generations of secondary rays.
  EXPECT_NEAR(CentreOf(MirrorRoom(1.0, 0.0, 1, 1e-3, true)).x, 0.0, 1e-12);
  EXPECT_NEAR(CentreOf(MirrorRoom(1.0, 0.0, 2, 1e-3, true)).x, 0.45, 1e-6);
  // A branch of weight 0.5 is traced above min_weight 0.4, dropped below 0.6.
  EXPECT_NEAR(CentreOf(MirrorRoom(0.5, 0.0, 5, 0.4, false)).x, 0.5 * 0.45, 1e-6);
  EXPECT_NEAR(CentreOf(MirrorRoom(0.5, 0.0, 5, 0.6, false)).x, 0.0, 1e-12);
}

TEST(OpticsRender, RayStartingInsideASolidExitsAtTheRightT) {
  // A sphere (radius 1 at z = 1.5) and a CSG union of two overlapping spheres: from inside, the first
  // surface point is the exit.
  json j = json::parse(R"({
    "ground": null,
    "objects": [
      {"model": {"csg": {"sphere": {"radius": 1.0}}}, "position": [0, 0, 1.5]},
      {"model": {"csg": {"union": [{"sphere": {"radius": 1.0}}, {"sphere": {"radius": 1.0, "center": [1.5, 0, 0]}}]}},
       "position": [10, 0, 0]}]})");
  j["camera"] = CameraJson({0, -10, 1.5}, {0, 0, 1.5}, 8, 8, 10);
  const Scene s = BuildScene(Describe(j));
  const SurfaceSample a = TraceRay(s, Ray{Vec3(0.3, 0, 1.5), Vec3(1, 0, 0)});
  EXPECT_EQ(a.id, 2);
  EXPECT_NEAR(a.depth, 0.7, 1e-6);  // (depth is a float)
  const SurfaceSample b = TraceRay(s, Ray{Vec3(0, 0, 1.5), glm::normalize(Vec3(1, 1, 0))});
  EXPECT_NEAR(b.depth, 1.0, 1e-6);
  // In the union's left sphere, heading +x: out through the right sphere's far side at x = 10 + 2.5.
  const SurfaceSample c = TraceRay(s, Ray{Vec3(9.8, 0, 0), Vec3(1, 0, 0)});
  EXPECT_EQ(c.id, 3);
  EXPECT_NEAR(c.depth, 2.7, 1e-6);
  // Heading −x: the left sphere's far side at x = 9.
  EXPECT_NEAR(TraceRay(s, Ray{Vec3(9.8, 0, 0), Vec3(-1, 0, 0)}).depth, 0.8, 1e-6);
}

TEST(OpticsRender, GlassSphereInAUniformSkyShowsTheSky) {
  // No absorption, no ground: every branch ends in the sky, R + T = 1 at each split, so every pixel of
  // the sphere (refractions, inner reflections) sees L_sky to the weight cut away. (Each inner hit's
  // refracted branch ends in the sky at once: the tree is a chain, 64 generations are cheap.)
  const json j = {
      {"camera", CameraJson({0, -4, 0}, {0, 0, 0}, 24, 24, 32)},
      {"ground", nullptr},
      {"render", {{"max_depth", 64}, {"min_weight", 1e-9}}},
      {"objects", {Object({{"albedo", 0.0}, {"transparency", 1.0}, {"ior", 1.5}}, {{"sphere", {{"radius", 1.0}}}})}}};
  Scene s = BuildScene(Describe(j));
  SetLights(s, Rgb(1.0));
  const RenderOutput out = Render(s);
  int onSphere = 0;
  double worst = 0;
  for (int i = 0; i < out.id.rows; ++i)
    for (int k = 0; k < out.id.cols; ++k) {
      if (out.id.at<std::uint16_t>(i, k) != 2) continue;
      ++onSphere;
      worst = std::max(worst, std::fabs(PixelVec3(out.radiance, i, k).y - 1.0));
    }
  EXPECT_GT(onSphere, 200);
  EXPECT_LT(worst, 1e-4);
}

TEST(OpticsRender, TransparentBodiesCastAttenuatedShadows) {
  // The sun overhead; a floating slab z ∈ [1, 1.5] of transparency τ and absorption α shades the ground
  // below by τ² e^(−α·0.5) (two surfaces, one path inside; no refraction of sun rays: no caustics).
  const double tau = 0.8, alpha = 1.2;
  const json j = {{"camera", CameraJson({0, -6, 0.5}, {0, 0, 0}, 31, 31, 20)},
                  {"ground", {{"height", 0}, {"albedo", 0.5}}},
                  {"objects",
                   {Object({{"albedo", 0.2}, {"transparency", tau}, {"ior", 1.5}, {"absorption", alpha}},
                           Box({-1, -1, 1}, {1, 1, 1.5}))}}};
  Scene s = BuildScene(Describe(j));
  SetLights(s, Rgb(0.0), Vec3(0, 0, 1), 2.0);
  const RenderOutput out = Render(s);
  ASSERT_EQ(out.id.at<std::uint16_t>(15, 15), 1);  // the ground under the slab, seen below it
  const double lit = 0.5 * 2.0 / kPi;              // r_d E / π
  EXPECT_NEAR(PixelVec3(out.radiance, 15, 15).y, lit * tau * tau * std::exp(-alpha * 0.5), 1e-6);
  // The --shadow output marks points whose sun transmittance (luminance) is below ½: here 0.35.
  EXPECT_EQ(out.shadow.at<std::uint8_t>(15, 15), 255);
  EXPECT_EQ(out.shadow.at<std::uint8_t>(30, 15), 0);  // nearer the camera, outside the shadow
  EXPECT_NEAR(PixelVec3(out.radiance, 30, 15).y, lit, 1e-6);
}

TEST(OpticsRender, DeterministicAndFiniteWhateverTheThreads) {
  const unsigned seed = 777;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2), r(0.3, 1.0), f(0, 1);
  json objects = json::array();
  for (int k = 0; k < 8; ++k) {
    const double m = f(rng), t = (1 - m) * f(rng);
    json mat = {
        {"albedo", f(rng)}, {"mirror", m}, {"transparency", t}, {"ior", 1 + 1.5 * f(rng)}, {"absorption", 2 * f(rng)}};
    if (k % 2)
      objects.push_back(Object(mat, {{"sphere", {{"radius", r(rng)}}}}, {u(rng), u(rng), r(rng)}));
    else
      objects.push_back(Object(mat, Box({0, 0, 0}, {r(rng), r(rng), r(rng)}), {u(rng), u(rng), 0}, 360 * f(rng)));
  }
  const json j = {{"camera", CameraJson({1, -7, 3}, {0, 0, 0.5}, 64, 48, 50)},
                  {"sun", {{"azimuth_deg", 200}, {"elevation_deg", 40}}},
                  {"sky", {{"diffuse_ratio", 0.3}}},
                  {"ground", {{"height", 0}, {"albedo", 0.3}}},
                  {"render", {{"max_depth", 8}, {"samples_per_pixel", 4}}},
                  {"objects", objects}};
  const Scene s = BuildScene(Describe(j));
  const RenderOutput one = Render(s, RenderWindow::Full(s.camera), RenderOptions{1});
  const RenderOutput two = Render(s, RenderWindow::Full(s.camera), RenderOptions{2});
  const RenderOutput all = Render(s, RenderWindow::Full(s.camera), RenderOptions{0});
  EXPECT_EQ(cv::norm(one.radiance, two.radiance, cv::NORM_INF), 0.0) << "seed " << seed;
  EXPECT_EQ(cv::norm(one.radiance, all.radiance, cv::NORM_INF), 0.0) << "seed " << seed;
  EXPECT_TRUE(cv::checkRange(one.radiance)) << "seed " << seed;  // no NaN or infinity
  int optical = 0;
  for (int i = 0; i < one.id.rows; ++i)
    for (int k = 0; k < one.id.cols; ++k) optical += one.id.at<std::uint16_t>(i, k) >= 2;
  EXPECT_GT(optical, 300) << "seed " << seed;
}

TEST(OpticsIo, AbsorptionFormsAndLimits) {
  auto material = [](const json& m) { return ParseMaterial(ReadJson(m, "m.json", ""), Material{}); };
  EXPECT_EQ(material({{"absorption", 0.5}}).absorption, Rgb(0.5));
  EXPECT_EQ(material({{"absorption", {0.1, 0.2, 0.3}}}).absorption, Rgb(0.1, 0.2, 0.3));
  EXPECT_THROW(material({{"absorption", -1}}), InputError);
  EXPECT_THROW(material({{"absorption", {0.1, 0.2}}}), InputError);
  EXPECT_THROW(material({{"mirror", 0.7}, {"transparency", 0.5}}), InputError);
  const json j = {{"camera", CameraJson({0, -5, 1}, {0, 0, 0}, 8, 8, 30)}, {"render", {{"max_depth", 65}}}};
  EXPECT_THROW(Describe(j), InputError);
  const json k = {{"camera", CameraJson({0, -5, 1}, {0, 0, 0}, 8, 8, 30)},
                  {"render", {{"max_depth", 3}, {"min_weight", 0.01}}}};
  const SceneDescription d = Describe(k);
  EXPECT_EQ(d.settings.maxDepth, 3);
  EXPECT_EQ(d.settings.minWeight, 0.01);
}

}  // namespace
}  // namespace etalon
