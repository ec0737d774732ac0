// Analytic checks of the light, atmosphere, reflectance and camera physics (docs/physics.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "etalon/core/json_interop.h"
#include "etalon/renderer/atmosphere.h"
#include "etalon/renderer/camera_physics.h"
#include "etalon/renderer/lighting.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "support/image_compare.h"
#include "support/scene_json.h"

namespace etalon {
namespace {

using test::CameraJson;
using test::Describe;
using test::PixelVec3;

// Lambert's law on a sphere (1.4.9 with r_s = r_retro = 0): L = r_d E cos i / π on the lit side, 0 beyond the
// terminator n·s = 0, here seen side-on (the sun at 90° to the view) so the terminator is the centre line.
TEST(Physics, LambertSphereRadianceProfileAndTerminator) {
  const nlohmann::json j = {
      {"camera", CameraJson({0, -10, 0}, {0, 0, 0}, 81, 81, 14)},
      {"sun", {{"direction", {1, 0, 0}}}},
      {"sky", {{"diffuse_ratio", 0}}},
      {"ground", nullptr},
      {"objects", {{{"model", {{"material", {{"albedo", 0.8}}}, {"csg", {{"sphere", {{"radius", 1.0}}}}}}}}}}};
  const Scene s = BuildScene(Describe(j));
  const RenderOutput out = Render(s);
  int lit = 0, dark = 0;
  double worst = 0;
  for (int i = 0; i < out.id.rows; ++i)
    for (int jj = 0; jj < out.id.cols; ++jj) {
      if (out.id.at<std::uint16_t>(i, jj) != 2) continue;
      const Vec3 n = PixelVec3(out.normal, i, jj);
      const double expected = 0.8 * std::max(0.0, n.x) / kPi;
      worst = std::max(worst, std::fabs(PixelVec3(out.radiance, i, jj).g - expected));
      if (n.x > 1e-3) {
        ++lit;
        EXPECT_EQ(out.shadow.at<std::uint8_t>(i, jj), 0);
      } else if (n.x < -1e-3) {
        ++dark;
        EXPECT_EQ(out.shadow.at<std::uint8_t>(i, jj), 255);
      }
    }
  EXPECT_LT(worst, 1e-6);  // float output of a double computation
  EXPECT_GT(lit, 1000);
  EXPECT_NEAR(static_cast<double>(lit) / (lit + dark), 0.5, 0.03);
  // The centre row: the terminator lies at the centre column; the profile is the cosine of the normal.
  const int c = 40;
  EXPECT_EQ(PixelVec3(out.radiance, c, c - 2).g, 0.0);
  EXPECT_GT(PixelVec3(out.radiance, c, c + 2).g, 0.0);
  EXPECT_GT(PixelVec3(out.radiance, c, c + 20).g, PixelVec3(out.radiance, c, c + 2).g);
}

// A point source above a white ground: E = I₀ q^m cos α / r² (1.2.12) with q = cos α = h/r below a
// downward axis; L = E/π.
void CheckPointSource(double m) {
  const double h = 2.0, I0 = 5.0;
  const nlohmann::json j = {
      {"camera", CameraJson({0.3, -0.2, 40}, {0.3, 0.1, 0}, 48, 48, 20)},
      {"sky", {{"diffuse_ratio", 0}}},
      {"ground", {{"albedo", 1.0}}},
      {"lights", {{{"position", {0, 0, h}}, {"intensity", I0}, {"axis", {0, 0, -1}}, {"exponent", m}}}}};
  const Scene s = BuildScene(Describe(j));
  const RenderOutput out = Render(s);
  double worst = 0;
  for (int i = 0; i < out.id.rows; i += 3)
    for (int k = 0; k < out.id.cols; k += 3) {
      ASSERT_EQ(out.id.at<std::uint16_t>(i, k), 1);
      const Vec3 d = s.camera.Direction(k, i);
      const Vec3 p = s.camera.position() + d * (-s.camera.position().z / d.z);
      const double r = glm::length(p - Vec3(0, 0, h)), q = h / r;
      const double expected = I0 * std::pow(q, m) * q / (r * r) / kPi;
      worst = std::max(worst, std::fabs(PixelVec3(out.radiance, i, k).g / expected - 1.0));
    }
  EXPECT_LT(worst, 1e-5) << "m = " << m;
}

TEST(Physics, InverseSquarePointSource) { CheckPointSource(0.0); }
TEST(Physics, CosMIndicatrixPointSource) { CheckPointSource(3.0); }

// An extended source sampled as points (§1.2.3): a Lambertian disc (m = 1) of total intensity I₀ and radius
// R gives on its axis at distance h the exact E = I₀ / (h² + R²); the sampled sum converges to it.
TEST(Physics, ExtendedDiscSourceMatchesTheAnalyticIrradiance) {
  const double R = 1.0, h = 1.0, I0 = 3.0;
  const nlohmann::json j = {{"camera", CameraJson({0, 0, 30}, {0, 0, 0}, 9, 9, 1)},
                            {"sky", {{"diffuse_ratio", 0}}},
                            {"ground", {{"albedo", 1.0}}},
                            {"lights",
                             {{{"position", {0, 0, h}},
                               {"intensity", I0},
                               {"axis", {0, 0, -1}},
                               {"exponent", 1},
                               {"samples", 400},
                               {"shape", {{"disc", {{"radius", R}}}}}}}}};
  const SceneDescription d = Describe(j);
  ASSERT_EQ(d.lights.size(), 400u);
  const Scene s = BuildScene(d);
  const RenderOutput out = Render(s);
  const double expected = I0 / (h * h + R * R) / kPi;
  EXPECT_NEAR(PixelVec3(out.radiance, 4, 4).g / expected, 1.0, 0.005);
}

// (1.7.4) on a uniform radiance field (the uniform sky seen directly): E = π τ L / (4 N²) cos⁴ w, with
// tan w = r / f at the image offset r.
TEST(Physics, Cos4FalloffAtKnownFieldAngles) {
  // hfov = 2 atan(50.5 / 50): a focal length of exactly 50 px across 101 px.
  nlohmann::json j = {{"camera", CameraJson({0, 0, 1}, {0, 10, 1}, 101, 61, 2 * Degrees(std::atan(50.5 / 50.0)))},
                      {"sky", {{"diffuse_ratio", 0.5}}},
                      {"ground", nullptr}};
  j["camera"]["optics"] = {{"f_number", 2.8}, {"transmittance", 0.9}};
  const Scene s = BuildScene(Describe(j));
  const RenderOutput out = Render(s);
  const double L = s.lighting.sky.radiance.g;
  const double gain = kPi * 0.9 / (4 * 2.8 * 2.8);
  const double f = s.camera.focal_px();
  ASSERT_NEAR(f, 50.0, 1e-9);
  struct Px {
    int x, y;
  };
  for (const Px p : {Px{50, 30}, Px{100, 30}, Px{50, 0}, Px{100, 60}, Px{0, 0}, Px{75, 45}}) {
    const double r = std::hypot(p.x - 50.0, p.y - 30.0);
    const double w = std::atan(r / f);
    const double expected = gain * L * std::pow(std::cos(w), 4);
    EXPECT_NEAR(PixelVec3(out.radiance, p.y, p.x).g / expected, 1.0, 1e-6) << p.x << "," << p.y;
  }
  // At the edge midpoint r = f, w = 45°: cos⁴ w = 1/4.
  EXPECT_NEAR(PixelVec3(out.radiance, 30, 100).g / (gain * L), 0.25, 1e-6);
}

// The uniform sky on a plane tilted by γ: E_h (1 + cos γ)/2 (1.3.10); the CIE type-5 sky is uniform, so its
// brute-force hemisphere integral must give the same.
TEST(Physics, SkyTermOnTiltedPlanesUniform) {
  const Vec3 sun = glm::normalize(Vec3(0.3, 0.5, 0.7));
  SkyLight sky;
  sky.radiance = Rgb(0.1);
  Material m;
  m.albedo = Rgb(1.0);
  for (double g = 0; g <= 180; g += 15) {
    const Vec3 n(std::sin(Radians(g)), 0, std::cos(Radians(g)));
    const double analytic = 0.5 * (1 + std::cos(Radians(g)));
    EXPECT_NEAR(SkyRadiance(m, n, sky).g, 0.1 * analytic, 1e-15);
    EXPECT_NEAR(SkyDistribution::TiltFactorBruteForce(CieStandardSky(5), sun, n, 200), analytic, 2e-4) << g;
  }
}

// The CIE skies: the tabulated tilt factor against a fine brute-force hemisphere integral (400 × 1600
// cells), over normals of every zenith and azimuth, for overcast, intermediate and clear skies and low and
// high suns. Tolerance 0.01 of E_h (bilinear interpolation over 5° steps).
TEST(Physics, SkyTermOnTiltedPlanesCieTableMatchesBruteForce) {
  double worst = 0;
  std::vector<Vec3> normals;
  for (double zen = 0; zen <= 180; zen += 22.5)
    for (double az = 7; az < 360; az += 41)
      normals.emplace_back(std::sin(Radians(zen)) * std::sin(Radians(az)),
                           std::sin(Radians(zen)) * std::cos(Radians(az)), std::cos(Radians(zen)));
  for (int type : {1, 7, 12, 15})
    for (double elev : {10.0, 45.0, 80.0}) {
      const Vec3 sun(std::sin(Radians(130.0)) * std::cos(Radians(elev)),
                     std::cos(Radians(130.0)) * std::cos(Radians(elev)), std::sin(Radians(elev)));
      const SkyDistribution dist(CieStandardSky(type), sun);
      // The brute-force integral ∫ L max(0, n·ω) dω / ∫ L ω_z dω, sin θ dθ dφ midpoint rule over 300 × 1200
      // cells, all normals in one pass.
      const int nt = 300, np = 1200;
      std::vector<double> e(normals.size(), 0.0);
      double eh = 0;
      for (int i = 0; i < nt; ++i) {
        const double t = (i + 0.5) * kPi / 2 / nt, dw = std::sin(t) * (kPi / 2 / nt) * (2 * kPi / np);
        for (int k = 0; k < np; ++k) {
          const double ph = (k + 0.5) * 2 * kPi / np;
          const Vec3 w(std::sin(t) * std::sin(ph), std::sin(t) * std::cos(ph), std::cos(t));
          const double lw = CieRelativeLuminance(CieStandardSky(type), w, sun) * dw;
          eh += lw * w.z;
          for (size_t q = 0; q < normals.size(); ++q) e[q] += lw * std::max(0.0, glm::dot(normals[q], w));
        }
      }
      for (size_t q = 0; q < normals.size(); ++q) {
        const double err = std::fabs(dist.TiltFactor(normals[q]) - e[q] / eh);
        worst = std::max(worst, err);
        EXPECT_LT(err, 0.01) << "type " << type << " elev " << elev << " normal " << q;
      }
      EXPECT_NEAR(SkyDistribution::TiltFactorBruteForce(CieStandardSky(type), sun, normals[17], 100), e[17] / eh, 2e-3);
      // Horizontal: exactly E_h by construction (up to the table's quadrature).
      EXPECT_NEAR(dist.TiltFactor(Vec3(0, 0, 1)), 1.0, 2e-3);
    }
  std::cout << "CIE tilt table: worst |table - brute force| = " << worst << " of E_h\n";
  // The radiance scale integrates back to the horizontal irradiance: ∫ L cos Z dω = E_h.
  const Vec3 sun = glm::normalize(Vec3(0, 0.6, 0.8));
  const SkyDistribution d12(CieStandardSky(12), sun);
  double e = 0;
  const int nt = 300;
  for (int i = 0; i < nt; ++i)
    for (int k = 0; k < 4 * nt; ++k) {
      const double t = (i + 0.5) * kPi / 2 / nt, ph = (k + 0.5) * 2 * kPi / (4 * nt);
      const double dw = (std::cos(i * kPi / 2 / nt) - std::cos((i + 1) * kPi / 2 / nt)) * 2 * kPi / (4 * nt);
      e += d12.RadianceScale(Vec3(std::sin(t) * std::sin(ph), std::sin(t) * std::cos(ph), std::cos(t))) * std::cos(t) *
           dw;
    }
  EXPECT_NEAR(e / kPi, 1.0, 2e-3);
  // A clear sky is brightest around the sun and darkest opposite it, at a 90° scattering angle.
  EXPECT_GT(d12.RadianceScale(glm::normalize(sun + Vec3(0, 0.05, 0))), 5 * d12.RadianceScale(Vec3(0, -0.6, 0.8)));
}

// A rendered tilted plane under a CIE sky sees albedo × L̄ × the tilt factor.
TEST(Physics, RenderedTiltedPlaneUnderCieSky) {
  const nlohmann::json j = {
      {"camera", CameraJson({0, -10, 3}, {0, 0, 1}, 32, 32, 40)},
      {"sun", {{"azimuth_deg", 200}, {"elevation_deg", 35}}},
      {"sky", {{"diffuse_ratio", 0.3}, {"distribution", "cie_clear"}}},
      {"render", {{"shadows", false}}},
      {"ground", nullptr},
      {"objects",
       {{{"model",
          {{"material", {{"albedo", 1.0}}},
           {"csg", {{"polygon", {{"vertices", {{-2, 0, -1}, {2, 0, -1}, {2, 1.5, 3}, {-2, 1.5, 3}}}}}}}}}}}}};
  const Scene s = BuildScene(Describe(j));
  const RenderOutput out = Render(s);
  ASSERT_EQ(out.id.at<std::uint16_t>(16, 16), 2);
  const Vec3 n = glm::normalize(PixelVec3(out.normal, 16, 16));
  const Vec3 u = s.lighting.sun->dirToSun;
  const double sky = s.lighting.sky.radiance.g * SkyDistribution::TiltFactorBruteForce(CieStandardSky(12), u, n, 200);
  const double sun = std::max(0.0, glm::dot(n, u)) / kPi;
  EXPECT_NEAR(PixelVec3(out.radiance, 16, 16).g / (sky + sun), 1.0, 0.01);
  // The sky behind the plane is the CIE distribution seen directly.
  int skyPixels = 0;
  for (int i = 0; i < out.id.rows; ++i)
    for (int k = 0; k < out.id.cols; ++k) {
      if (out.id.at<std::uint16_t>(i, k) != 0) continue;
      ++skyPixels;
      const Vec3 d = s.camera.Direction(k, i);
      EXPECT_NEAR(PixelVec3(out.radiance, i, k).g,
                  s.lighting.sky.radiance.g * s.lighting.sky.distribution->RadianceScale(d), 1e-6);
    }
  EXPECT_GT(skyPixels, 10);
}

// Ground-reflected light on a vertical wall: r_a ρ_g E_gh/π (1 − cos γ)/2 with γ = 90°, E_gh the sun on the
// horizontal plus the sky.
TEST(Physics, GroundReflectedLightOnAVerticalWall) {
  nlohmann::json j = {
      {"camera", CameraJson({0, -10, 1}, {0, 0, 1}, 16, 16, 5)},
      {"sun", {{"azimuth_deg", 0}, {"elevation_deg", 30}}},  // behind the wall (north): the wall faces south
      {"sky", {{"diffuse_ratio", 0.2}}},
      {"ground", {{"albedo", 0.25}, {"reflected_light", true}}},
      {"objects",
       {{{"model",
          {{"material", {{"albedo", 1.0}}}, {"csg", {{"box", {{"min", {-3, 0, 0}}, {"max", {3, 1, 4}}}}}}}}}}}};
  const Scene s = BuildScene(Describe(j));
  const RenderOutput out = Render(s);
  ASSERT_EQ(out.id.at<std::uint16_t>(8, 8), 2);
  const double eSky = 0.2, eg = std::sin(Radians(30.0)) + eSky;
  const double expected = eSky / kPi * 0.5 + 0.25 * eg / kPi * 0.5;
  EXPECT_NEAR(PixelVec3(out.radiance, 8, 8).g, expected, 1e-6);
  // Without the key the wall sees only the sky.
  j["ground"].erase("reflected_light");
  const RenderOutput plain = Render(BuildScene(Describe(j)));
  EXPECT_NEAR(PixelVec3(plain.radiance, 8, 8).g, eSky / kPi * 0.5, 1e-6);
}

// Extinction and airlight with distance (§1.7): L(R) = L₀ e^(−βR) + L_air (1 − e^(−βR)), per pixel of the
// ground seen at grazing angles (distances from ~10 m to ~2 km).
TEST(Physics, ExtinctionAndAirlightWithDistance) {
  nlohmann::json j = {{"camera", CameraJson({0, 0, 10}, {0, 100, 0}, 32, 64, 30)},
                      {"sun", {{"azimuth_deg", 90}, {"elevation_deg", 40}}},
                      {"sky", {{"diffuse_ratio", 0.25}}},
                      {"ground", {{"albedo", 0.3}}}};
  const RenderOutput clear = Render(BuildScene(Describe(j)));
  j["atmosphere"] = {{"extinction_per_km", 2.0}, {"airlight", {0.2, 0.25, 0.3}}};
  const Scene hazy = BuildScene(Describe(j));
  const RenderOutput out = Render(hazy);
  int checked = 0;
  for (int i = 0; i < out.id.rows; ++i) {
    if (out.id.at<std::uint16_t>(i, 16) != 1) {
      // The sky is not attenuated (it is the haze's own background).
      EXPECT_EQ(PixelVec3(out.radiance, i, 16), PixelVec3(clear.radiance, i, 16));
      continue;
    }
    const double R = out.depth.at<float>(i, 16);
    const Vec3 l0 = PixelVec3(clear.radiance, i, 16);
    const Rgb air(0.2, 0.25, 0.3);
    for (int c = 0; c < 3; ++c) {
      const double t = std::exp(-2.0e-3 * R);
      EXPECT_NEAR(PixelVec3(out.radiance, i, 16)[c], l0[c] * t + air[c] * (1 - t), 1e-6);
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
  // Visibility → β by Koschmieder: 3.912 / V.
  j["atmosphere"] = {{"visibility_km", 3.912}};
  EXPECT_NEAR(BuildScene(Describe(j)).lighting.haze.beta.g, 1e-3, 1e-15);
}

// Energy bound: a white Lambert plane facing the sun never reflects more than the irradiance it receives
// (sun + sky + ground), whatever the sun, turbidity, sky model, clouds and spectral mode: π L ≤ E.
TEST(Physics, WhiteLambertPlaneNeverExceedsTheIncidentIrradiance) {
  const std::uint32_t seed = 20261213;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 24; ++k) {
    const double elev = 2 + 85 * U(rng), az = 360 * U(rng), tau0 = 0.05 + 0.6 * U(rng);
    const Vec3 u(std::sin(Radians(az)) * std::cos(Radians(elev)), std::cos(Radians(az)) * std::cos(Radians(elev)),
                 std::sin(Radians(elev)));
    // A square plate normal to the sun, 5 m above the ground, seen from the sun's side.
    const Vec3 e1 = AnyPerpendicular(u), e2 = glm::cross(u, e1);
    const Vec3 c(0, 0, 5);
    nlohmann::json verts = nlohmann::json::array();
    for (const Vec3& v : {c - e1 - e2, c + e1 - e2, c + e1 + e2, c - e1 + e2}) verts.push_back({v.x, v.y, v.z});
    const Vec3 cam = c + 20.0 * glm::normalize(u + 0.3 * e1);
    nlohmann::json j = {
        {"camera", CameraJson(cam, c, 9, 9, 2)},
        {"sun", {{"azimuth_deg", az}, {"elevation_deg", elev}}},
        {"atmosphere", {{"tau0", tau0}, {"spectral", k % 2 == 0}}},
        {"sky",
         {{"distribution", k % 3 == 0 ? "uniform" : (k % 3 == 1 ? "cie_clear" : "cie_overcast")},
          {"cloud_cover", k % 4 == 0 ? U(rng) : 0.0}}},
        {"ground", {{"albedo", 0.5}, {"reflected_light", true}}},
        {"objects", {{{"model", {{"material", {{"albedo", 1.0}}}, {"csg", {{"polygon", {{"vertices", verts}}}}}}}}}}};
    const Scene s = BuildScene(Describe(j));
    const RenderOutput out = Render(s);
    ASSERT_EQ(out.id.at<std::uint16_t>(4, 4), 2) << "seed " << seed << " case " << k;
    const Vec3 n = glm::normalize(PixelVec3(out.normal, 4, 4));
    const Lighting& L = s.lighting;
    const double tilt = L.sky.distribution ? L.sky.distribution->TiltFactor(n) : 0.5 * (1 + n.z);
    for (int ch = 0; ch < 3; ++ch) {
      const double eSun = L.sun->irradiance[ch] * std::max(0.0, glm::dot(n, u));
      const double eSky = kPi * L.sky.radiance[ch] * tilt;
      const double eGround = kPi * L.groundRadiance[ch] * 0.5 * (1 - n.z);
      const double reflected = kPi * PixelVec3(out.radiance, 4, 4)[ch];
      EXPECT_LE(reflected, (eSun + eSky + eGround) * (1 + 1e-6)) << "seed " << seed << " case " << k;
      EXPECT_GE(reflected, eSun * (1 - 1e-6)) << "seed " << seed << " case " << k;  // the plate is lit
    }
  }
}

TEST(Physics, AirMassOpticalDepthAndDirectBeam) {
  EXPECT_NEAR(KastenYoungAirMass(90), 1.0, 1e-3);
  EXPECT_NEAR(KastenYoungAirMass(0), 37.92, 0.01);
  EXPECT_NEAR(KastenYoungAirMass(30), 1.0 / std::sin(Radians(30.0)), 0.01);  // ≈ cosec h away from the horizon
  const Rgb t = BookOpticalDepth(0.3);
  EXPECT_NEAR(t.g, 0.3, 1e-12);  // τ(550) = τ₀
  EXPECT_GT(t.b, t.g);
  EXPECT_LT(t.r, t.g);  // blue is scattered more: a low sun is red
  const Rgb low = DirectBeamTransmittance(0.3, 5), high = DirectBeamTransmittance(0.3, 60);
  EXPECT_NEAR(high.g, std::exp(-0.3 * KastenYoungAirMass(60)), 1e-12);
  EXPECT_GT(low.r / low.b, high.r / high.b);
  EXPECT_EQ(DirectBeamTransmittance(0.3, -1).g, 0.0);
}

TEST(Physics, PlanckColours) {
  EXPECT_NEAR(PlanckRelative(2.897772e6 / 5770.0, 5770.0), 1.0, 1e-12);  // Wien's peak (1.2.2)
  EXPECT_LT(PlanckRelative(400, 5770), 1.0);
  const Rgb sun = PlanckBandWeights(kSunTemperatureK), warm = PlanckBandWeights(3000), cool = PlanckBandWeights(12000);
  EXPECT_EQ(sun.g, 1.0);
  EXPECT_GT(warm.r, 1.3);
  EXPECT_LT(warm.b, 0.7);
  EXPECT_GT(cool.b, 1.2);
  EXPECT_NEAR(sun.r, 1.0, 0.15);  // the sun is near white
  EXPECT_NEAR(sun.b, 1.0, 0.15);
}

TEST(Physics, ClearSkyModelAndClouds) {
  // Bird & Hulstrom: the diffuse share grows with turbidity and as the sun sinks; energy stays below the top
  // of the atmosphere.
  double prev = 0;
  for (double tau0 : {0.1, 0.2, 0.3, 0.5, 0.8}) {
    const double r = EstimateDiffuseRatio(tau0, 40);
    EXPECT_GT(r, prev);
    prev = r;
  }
  EXPECT_GT(EstimateDiffuseRatio(0.3, 10), EstimateDiffuseRatio(0.3, 60));
  EXPECT_EQ(EstimateDiffuseRatio(0.3, -2), 0.0);
  for (double elev : {5.0, 20.0, 50.0, 89.0}) {
    const ClearSkyIrradiance c = BirdHulstrom(elev, 0.3);
    EXPECT_LT(c.directNormal * std::sin(Radians(elev)) + c.diffuseHorizontal, 1.0);
    EXPECT_GT(c.directNormal, 0.0);
    EXPECT_GT(c.diffuseHorizontal, 0.0);
  }
  // A clean atmosphere at a high sun: the diffuse horizontal irradiance is ~10 % of the direct normal.
  EXPECT_NEAR(EstimateDiffuseRatio(0.2, 60), 0.12, 0.06);
  // Kasten & Czeplak: no cover changes nothing; full cover leaves a quarter of the global irradiance, diffuse.
  const ClearSkyIrradiance clear = BirdHulstrom(40, 0.3);
  const ClearSkyIrradiance same = CloudCorrected(clear, 0, 40);
  EXPECT_EQ(same.directNormal, clear.directNormal);
  const ClearSkyIrradiance overcast = CloudCorrected(clear, 1, 40);
  const double g = clear.directNormal * std::sin(Radians(40.0)) + clear.diffuseHorizontal;
  EXPECT_NEAR(overcast.diffuseHorizontal, 0.25 * g, 1e-12);
  EXPECT_NEAR(overcast.directNormal, 0.0, 1e-12);
  const ClearSkyIrradiance half = CloudCorrected(clear, 0.5, 40);
  EXPECT_LT(half.directNormal, clear.directNormal);
  EXPECT_NEAR(half.directNormal * std::sin(Radians(40.0)) + half.diffuseHorizontal, g * (1 - 0.75 * std::pow(0.5, 3.4)),
              1e-12);
}

TEST(Physics, FresnelLobeAndE2) {
  EXPECT_NEAR(FresnelDielectric(1.0, 1.5), 0.04, 1e-12);
  EXPECT_NEAR(FresnelDielectric(0.0, 1.5), 1.0, 1e-12);
  // Brewster's angle: r_p = 0, so F = r_s²/2.
  const double tb = std::atan(1.5), c = std::cos(tb), ct = std::cos(std::asin(std::sin(tb) / 1.5));
  const double rs = (c - 1.5 * ct) / (c + 1.5 * ct);
  EXPECT_NEAR(FresnelDielectric(c, 1.5), 0.5 * rs * rs, 1e-12);
  for (double cc = 0.05; cc <= 1.0; cc += 0.05) EXPECT_NEAR(FresnelSchlick(cc, 1.5), FresnelDielectric(cc, 1.5), 0.04);
  // (1.4.13): the Fresnel lobe's peak in the mirror direction is ½ (n + 1) ρ_s(θ) E/π.
  Material m;
  m.albedo = Rgb(0.0);
  m.specular = 1.0;
  m.shininess = 50;
  m.fresnel = Fresnel::kDielectric;
  const Vec3 n(0, 0, 1), u = glm::normalize(Vec3(1, 0, 1)), v = glm::normalize(Vec3(-1, 0, 1));
  EXPECT_NEAR(DirectRadiance(m, n, v, u, Rgb(1.0)).g, 0.5 * 51 * FresnelDielectric(u.z, 1.5) / kPi, 1e-12);
  // E2: sun + sky + specular with ed + ez + et = 1; a white horizontal matte plane under a zenith sun gets ed + et.
  EXPECT_NEAR(E2Brightness(1, 0, 10, 1, 1, 0, 0.6, 0.1, 0.3, true), 0.9, 1e-12);
  EXPECT_NEAR(E2Brightness(1, 1, 10, 1, 1, 1, 0.6, 0.1, 0.3, true), 1.0, 1e-12);
  EXPECT_NEAR(E2Brightness(0.5, 0.9, 3, 0, 0.5, 0.2, 0.6, 0.1, 0.3, false), 0.5 * 0.3 * 0.5,
              1e-12);  // shadow: sky only
  EXPECT_NEAR(E2Brightness(0.5, 0.04, 3, 0, 0.5, 0.2, 0.6, 0.1, 0.3, true), 0.5 * 0.3 * 0.5 + 0.6 * 0.5 * 0.5, 1e-12);
}

TEST(Physics, ResponseCurvesAndPsfChain) {
  ResponseCurve lin{ResponseCurve::Kind::kLinear};
  EXPECT_EQ(lin.Apply(0.25), 0.25);
  EXPECT_EQ(lin.Apply(3), 1.0);
  ResponseCurve gam{ResponseCurve::Kind::kGamma};
  gam.gamma = 2.0;
  EXPECT_NEAR(gam.Apply(0.25), 0.5, 1e-12);
  ResponseCurve film{ResponseCurve::Kind::kFilm};
  film.lgHMid = -1;
  EXPECT_NEAR(film.Density(0.1), 0.5 * (film.dFog + film.dMax), 1e-12);
  const double dl = 1e-5;  // the slope dD/d lg H at the midpoint is the film's γ
  EXPECT_NEAR((film.Density(std::pow(10.0, -1 + dl)) - film.Density(std::pow(10.0, -1 - dl))) / (2 * dl),
              film.filmGamma, 1e-6);
  double prev = -1;
  for (double x = 1e-4; x < 100; x *= 1.5) {
    const double v = film.Apply(x);
    EXPECT_GE(v, prev);
    prev = v;
  }
  // (1.8.3): the convolution of Gaussians of σ₁, σ₂ has σ = √(σ₁² + σ₂²) (checked numerically); box and
  // motion smears add ℓ²/12.
  auto kernel = [](double s, int r) {
    std::vector<double> k(2 * r + 1);
    for (int i = -r; i <= r; ++i) k[i + r] = std::exp(-0.5 * i * i / (s * s));
    return k;
  };
  const auto a = kernel(1.5, 12), b = kernel(2.0, 12);
  std::vector<double> conv(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t k = 0; k < b.size(); ++k) conv[i + k] += a[i] * b[k];
  double sw = 0, s2 = 0;
  const int c = static_cast<int>(conv.size() / 2);
  for (int i = 0; i < static_cast<int>(conv.size()); ++i) {
    sw += conv[i];
    s2 += conv[i] * (i - c) * (i - c);
  }
  PsfChain chain;
  chain.opticsSigma_px = 1.5;
  chain.atmosphereSigma_px = 2.0;
  EXPECT_NEAR(std::sqrt(s2 / sw), chain.TotalSigma(), 1e-3);
  chain.motion_px = 3.0;
  chain.sensorWidth_px = 1.0;
  EXPECT_NEAR(chain.TotalSigma(), std::sqrt(1.5 * 1.5 + 4.0 + 10.0 / 12.0), 1e-12);
}

TEST(Physics, SpectralSunAndSkyColour) {
  nlohmann::json j = {{"camera", CameraJson({0, -10, 1}, {0, 0, 0})},
                      {"sun", {{"azimuth_deg", 180}, {"elevation_deg", 8}}},
                      {"atmosphere", {{"tau0", 0.4}, {"spectral", true}}}};
  const Lighting low = MakeLighting(Describe(j));
  j["sun"]["elevation_deg"] = 60;
  const Lighting high = MakeLighting(Describe(j));
  EXPECT_GT(low.sun->irradiance.r / low.sun->irradiance.b, high.sun->irradiance.r / high.sun->irradiance.b);
  EXPECT_LT(low.sun->irradiance.g, high.sun->irradiance.g);
  EXPECT_NEAR(high.sun->irradiance.g, std::exp(-0.4 * KastenYoungAirMass(60)), 1e-12);
  EXPECT_GT(high.sky.radiance.b, high.sky.radiance.r);  // a 12000 K sky is blue
  // Without the key, the sun stays white and of unit irradiance (the file's old meaning).
  j["atmosphere"].erase("spectral");
  EXPECT_EQ(MakeLighting(Describe(j)).sun->irradiance, Rgb(1.0));
}

TEST(Physics, BadPhysicsKeysAreReported) {
  auto message = [](const nlohmann::json& j) {
    try {
      Describe(j);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const nlohmann::json base = {{"camera", CameraJson({0, -10, 1}, {0, 0, 0})}};
  nlohmann::json j = base;
  j["sky"] = {{"distribution", "cie_sunny"}};
  EXPECT_NE(message(j).find("sky.distribution"), std::string::npos) << message(j);
  j = base;
  j["sky"] = {{"distribution", 16}};
  EXPECT_NE(message(j).find("sky.distribution"), std::string::npos) << message(j);
  j = base;
  j["atmosphere"] = {{"extinction_per_km", 1}, {"visibility_km", 10}};
  EXPECT_NE(message(j).find("atmosphere"), std::string::npos) << message(j);
  j = base;
  j["lights"] = {{{"position", {0, 0, 1}}, {"shape", {{"rectangle", {{"u", {1, 0, 0}}, {"v", {2, 0, 0}}}}}}}};
  EXPECT_NE(message(j).find("lights[0].shape.rectangle"), std::string::npos) << message(j);
  j = base;
  j["lights"] = {
      {{"position", {0, 0, 1}}, {"samples", 7}, {"shape", {{"rectangle", {{"u", {1, 0, 0}}, {"v", {0, 1, 0}}}}}}}};
  EXPECT_NE(message(j).find("lights[0].samples"), std::string::npos) << message(j);
  j = base;
  j["camera"]["optics"] = {{"f_number", 0}};
  EXPECT_NE(message(j).find("camera.optics.f_number"), std::string::npos) << message(j);
}

}  // namespace
}  // namespace etalon

namespace etalon {
namespace {

TEST(Physics, RenderResponseKeySelectsTheDisplayCurve) {
  nlohmann::json j = {{"camera", CameraJson({0, -10, 1}, {0, 0, 0})}, {"render", {{"response", {{"gamma", 2.0}}}}}};
  const SceneDescription d = Describe(j);
  ASSERT_TRUE(d.settings.response.has_value());
  cv::Mat img(1, 2, CV_32FC3, cv::Scalar(0.25, 0.25, 0.25));
  const cv::Mat enc = EncodeWithResponse(img, 1.0, 8, *d.settings.response);
  EXPECT_EQ(enc.at<cv::Vec3b>(0, 0)[0], 128);
  j["render"]["response"] = {{"film", {{"d_fog", 0.2}, {"d_max", 3.0}, {"gamma", 1.2}, {"lg_h_mid", -0.5}}}};
  EXPECT_EQ(Describe(j).settings.response->kind, ResponseCurve::Kind::kFilm);
  j["render"]["response"] = "log";
  EXPECT_THROW(Describe(j), InputError);
}

}  // namespace
}  // namespace etalon
