#include "etalon/renderer/render.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "etalon/core/json_interop.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/shapes.h"
#include "etalon/renderer/stage.h"
#include "support/image_compare.h"
#include "support/scene_json.h"

namespace etalon {
namespace {

Scene DemoScene(int w = 160, int h = 120, const std::optional<LensDistortion>& lens = std::nullopt) {
  SceneDescription d = LoadSceneDescription(ETALON_SOURCE_DIR "/models/scenes/demo.json");
  d.camera.width = w;
  d.camera.height = h;
  d.camera.hfov_deg = 60;
  d.camera.distortion = lens;
  d.settings.samplesPerPixel = 1;
  return BuildScene(d);
}

using test::SameBits;

// With and without lens distortion (a strong barrel).
TEST(Render, BitIdenticalWhateverTheThreadCount) {
  for (const auto& lens : {std::optional<LensDistortion>(), std::optional(LensDistortion{-0.2, 0.03, 0.0012, 0, 0})}) {
    const Scene s = DemoScene(160, 120, lens);
    RenderOptions one, many;
    one.threads = 1;
    many.threads = 7;
    const RenderOutput a = Render(s, RenderWindow::Full(s.camera), one);
    const RenderOutput b = Render(s, RenderWindow::Full(s.camera), many);
    EXPECT_TRUE(SameBits(a.radiance, b.radiance));
    EXPECT_TRUE(SameBits(a.id, b.id));
    EXPECT_TRUE(SameBits(a.shadow, b.shadow));
    EXPECT_TRUE(SameBits(a.depth, b.depth));
    EXPECT_TRUE(cv::checkRange(a.radiance));
  }
}

TEST(Render, WindowAndStepSampleTheSameReceptors) {
  const Scene s = DemoScene();
  const RenderOutput full = Render(s);
  // A window renders exactly the matching crop.
  const RenderWindow w{40, 30, 64, 48, 1};
  const RenderOutput crop = Render(s, w);
  EXPECT_TRUE(SameBits(crop.radiance, full.radiance(cv::Rect(40, 30, 64, 48)).clone()));
  // Step 1 with an odd... step 2 samples block centres (x + 0.5): compare with a camera shifted by half
  // a pixel is not needed — check the id image against the 2×2 block it summarises instead.
  const RenderOutput half = Render(s, RenderWindow{0, 0, 160, 120, 2});
  ASSERT_EQ(half.id.cols, 80);
  ASSERT_EQ(half.id.rows, 60);
  int agree = 0, total = 0;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 80; ++j) {
      const auto v = half.id.at<std::uint16_t>(i, j);
      bool inBlock = false;
      for (int di = 0; di < 2; ++di)
        for (int dj = 0; dj < 2; ++dj) inBlock = inBlock || full.id.at<std::uint16_t>(2 * i + di, 2 * j + dj) == v;
      agree += inBlock;
      ++total;
    }
  EXPECT_EQ(agree, total);
}

TEST(Render, ReshadingForANewSunEqualsAFullRender) {
  Scene s = DemoScene();
  const VisibleSurfaces vs = TraceVisible(s, RenderWindow::Full(s.camera));
  Lighting other = s.lighting;
  const double A = Radians(100), h = Radians(55);
  other.sun->dirToSun = Vec3(std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h));
  const ShadedImage re = Shade(s, other, vs);
  s.lighting = other;
  const RenderOutput full = Render(s);
  EXPECT_TRUE(SameBits(re.radiance, full.radiance));
  EXPECT_TRUE(SameBits(re.shadow, full.shadow));
}

TEST(Render, NoNanOrInfInRadiance) {
  const RenderOutput r = Render(DemoScene());
  EXPECT_TRUE(cv::checkRange(r.radiance));
}

TEST(Render, LambertPlaneFacingTheSunHasRadianceEOverPi) {
  Scene s;
  CameraSpec c;
  c.position = {0, 0, 5};
  c.lookAt = {0, 0, 0};
  c.width = 9;
  c.height = 9;
  c.hfov_deg = 10;
  s.camera = Camera(c);
  s.ground = Ground{};
  s.ground->material.albedo = Rgb(1.0);
  s.lighting.sun = SunLight{{0, 0, 1}, Rgb(1.0)};
  s.Finalize();
  const RenderOutput r = Render(s);
  EXPECT_NEAR(r.radiance.at<cv::Vec3f>(4, 4)[0], 1.0 / kPi, 1e-6);
  EXPECT_EQ(r.shadow.at<std::uint8_t>(4, 4), 0);
}

// --- lens distortion (camera.distortion) -------------------------------------------------------------------

const LensDistortion kBarrel{-0.2, 0.03, 0.0012, -0.0015, -0.004};

// The ground lit by the sun and by a point light 0.3 m above it (a smooth but steep radiance falloff), and a
// ball, without shadows: a scene whose radiance is smooth everywhere but on the ball's outline.
Scene LensScene(const std::optional<LensDistortion>& d, int samplesPerPixel) {
  nlohmann::json j = {{"camera", test::CameraJson(Vec3(0.2, -1.4, 0.9), Vec3(0, 0, 0.1), 320, 240, 60)},
                      {"sun", {{"azimuth_deg", 150}, {"elevation_deg", 40}}},
                      {"lights", {{{"position", {0.25, 0.1, 0.3}}, {"intensity", 0.15}}}},
                      {"ground", {{"height", 0}, {"albedo", 0.5}}},
                      {"render", {{"samples_per_pixel", samplesPerPixel}, {"shadows", false}}}};  // no shadow outlines
  const nlohmann::json ball = {{"name", "ball"}, {"csg", {{"sphere", {{"center", {0, 0, 0.15}}, {"radius", 0.15}}}}}};
  j["objects"] = nlohmann::json::array({{{"model", ball}, {"position", {-0.3, 0.05, 0}}}});
  if (d) j["camera"]["distortion"] = {{"k1", d->k1}, {"k2", d->k2}, {"p1", d->p1}, {"p2", d->p2}, {"k3", d->k3}};
  return BuildScene(test::Describe(j));
}

// The distorted render, undistorted by OpenCV (cv::initUndistortRectifyMap gives, for each pixel of the
// ideal image, where the lens puts it in the distorted one; cv::remap samples it there bilinearly), is the
// undistorted render. Both average 4×4 samples a pixel. Where the radiance is smooth the two differ only by
// the second-order terms of the bilinear interpolation and of the pixels' footprints (a distorted pixel
// covers another patch of the ideal image): measured ≤ 0.02 % on the ground and ≤ 0.4 % on the ball, whose
// shading turns fastest at its limb; the tolerances are 0.1 % and 1 % of the radiance. The ball's outline
// (and 3 px around it, the reach of a bilinear sample through the lens's scale) is left out, where a pixel
// mixes ball and ground in proportions the resampling moves; the id image agrees after nearest-neighbour
// remapping everywhere else.
TEST(RenderDistortion, AnUndistortedDistortedRenderIsThePinholeRender) {
  const Scene bent = LensScene(kBarrel, 16), straight = LensScene(std::nullopt, 16);
  const RenderOutput b = Render(bent), p = Render(straight);
  ASSERT_TRUE(cv::checkRange(b.radiance));
  const double f = bent.camera.focal_px();
  const cv::Matx33d K(f, 0, 159.5, 0, f, 119.5, 0, 0, 1);
  const std::vector<double> coeffs{kBarrel.k1, kBarrel.k2, kBarrel.p1, kBarrel.p2, kBarrel.k3};
  cv::Mat mapX, mapY;
  cv::initUndistortRectifyMap(K, coeffs, cv::Mat(), K, b.radiance.size(), CV_32FC1, mapX, mapY);
  cv::Mat undistorted, ids, bentIds;
  cv::remap(b.radiance, undistorted, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(-1));
  b.id.convertTo(bentIds, CV_32F);
  cv::remap(bentIds, ids, mapX, mapY, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar::all(-1));
  // The ball's outline in the pinhole image, widened by 3 px.
  cv::Mat ball = p.id == 2, edge;
  cv::morphologyEx(ball, edge, cv::MORPH_GRADIENT, cv::Mat::ones(7, 7, CV_8U));
  double worstGround = 0, worstBall = 0, mean = 0;
  int compared = 0, idsDiffer = 0;
  for (int i = 0; i < 240; ++i)
    for (int j = 0; j < 320; ++j) {
      const float x = mapX.at<float>(i, j), y = mapY.at<float>(i, j);
      // Barrel distortion pulls the image inwards: every ideal pixel has its distorted one inside the image.
      ASSERT_TRUE(x > -0.5f && x < 319.5f && y > -0.5f && y < 239.5f) << i << " " << j;
      if (edge.at<std::uint8_t>(i, j) || x < 0.0f || y < 0.0f || x > 319.0f || y > 239.0f)
        continue;  // the outline, and the half pixel at the border that bilinear sampling cannot reach
      const double ref = test::PixelVec3(p.radiance, i, j).g, got = test::PixelVec3(undistorted, i, j).g;
      const double rel = std::fabs(got - ref) / ref;
      double& worst = p.id.at<std::uint16_t>(i, j) == 2 ? worstBall : worstGround;
      worst = std::max(worst, rel);
      mean += rel;
      ++compared;
      idsDiffer += ids.at<float>(i, j) != static_cast<float>(p.id.at<std::uint16_t>(i, j));
    }
  mean /= compared;
  EXPECT_GT(compared, 70000);
  EXPECT_LT(worstGround, 0.001);
  EXPECT_LT(worstBall, 0.01);
  EXPECT_EQ(idsDiffer, 0);
  // Not a vacuous agreement: the distorted render itself differs from the pinhole render by far more.
  cv::Mat diff;
  cv::absdiff(b.radiance, p.radiance, diff);
  EXPECT_GT(cv::mean(diff)[1], 20 * mean * cv::mean(p.radiance)[1]);
}

// The screen shells (§5.3) with a strongly distorted camera: what the tracer finds for every pixel through
// them is what a ray through that pixel finds against every object (TraceRay uses no shell), id for id —
// for posts spread over the image and past its edges, and for long rails near its borders, whose straight
// edges barrel distortion bows outwards by up to 8 px beyond the images of their corners.
TEST(RenderDistortion, ScreenShellsLoseNoPixelOfAnObject) {
  nlohmann::json j = {{"camera", test::CameraJson(Vec3(0, -1.0, 0.3), Vec3(0, 0, 0.3), 240, 180, 75)},
                      {"sun", {{"azimuth_deg", 200}, {"elevation_deg", 35}}},
                      {"ground", {{"height", 0}, {"albedo", 0.4}}},
                      {"render", {{"samples_per_pixel", 1}}}};
  j["camera"]["distortion"] = {{"k1", -0.3}, {"k2", 0.08}, {"p1", 0.002}, {"p2", -0.003}};
  auto box = [](const std::string& name, const Vec3& lo, const Vec3& hi) {
    return nlohmann::json{{"name", name},
                          {"csg", {{"box", {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}}}}}};
  };
  nlohmann::json objects = nlohmann::json::array();
  for (int gy = -4; gy <= 4; ++gy)
    for (int gx = -5; gx <= 5; ++gx)
      objects.push_back({{"model", box("post", Vec3(-0.012, -0.012, 0), Vec3(0.012, 0.012, 0.05))},
                         {"position", {0.085 * gx, 0.09 * gy + 0.05, 0}},
                         {"azimuth_deg", 17 * (gx + gy)}});
  // Rails in the plane 1 m ahead: along x at 87 % of the half-height, along z at 85 % of the half-width.
  for (double z : {-0.2, 0.8})
    objects.push_back(
        {{"model", box("rail", Vec3(-0.6, 0, z - 0.01), Vec3(0.6, 0.02, z + 0.01))}, {"position", {0, 0, 0}}});
  for (double x : {-0.65, 0.65})
    objects.push_back(
        {{"model", box("rail", Vec3(x - 0.01, 0, -0.15), Vec3(x + 0.01, 0.02, 0.75))}, {"position", {0, 0, 0}}});
  j["objects"] = objects;
  const Scene s = BuildScene(test::Describe(j));
  const RenderOutput r = Render(s);
  int onObjects = 0;
  for (int i = 0; i < s.camera.height(); ++i)
    for (int k = 0; k < s.camera.width(); ++k) {
      const SurfaceSample t = TraceRay(s, s.camera.PrimaryRay(k, i));
      ASSERT_EQ(r.id.at<std::uint16_t>(i, k), t.id) << "pixel (" << k << ", " << i << ")";
      onObjects += t.id >= 2;
    }
  EXPECT_GT(onObjects, 1000);
  // With a pyramid level's step the shells still cover every sampled receptor.
  const RenderWindow level2{0, 0, 240, 180, 4};
  const RenderOutput coarse = Render(s, level2);
  for (int i = 0; i < coarse.id.rows; ++i)
    for (int k = 0; k < coarse.id.cols; ++k) {
      const Vec2 c = level2.Receptor(i, k);
      ASSERT_EQ(coarse.id.at<std::uint16_t>(i, k), TraceRay(s, s.camera.PrimaryRay(c.x, c.y)).id);
    }
}

}  // namespace
}  // namespace etalon
