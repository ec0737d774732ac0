#include "etalon/renderer/render.h"

#include <gtest/gtest.h>

#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/shapes.h"
#include "etalon/renderer/stage.h"
#include "support/image_compare.h"

namespace etalon {
namespace {

Scene DemoScene(int w = 160, int h = 120) {
  SceneDescription d = LoadSceneDescription(ETALON_SOURCE_DIR "/models/scenes/demo.json");
  d.camera.width = w;
  d.camera.height = h;
  d.camera.hfov_deg = 60;
  d.settings.samplesPerPixel = 1;
  return BuildScene(d);
}

using test::SameBits;

TEST(Render, BitIdenticalWhateverTheThreadCount) {
  const Scene s = DemoScene();
  RenderOptions one, many;
  one.threads = 1;
  many.threads = 7;
  const RenderOutput a = Render(s, RenderWindow::Full(s.camera), one);
  const RenderOutput b = Render(s, RenderWindow::Full(s.camera), many);
  EXPECT_TRUE(SameBits(a.radiance, b.radiance));
  EXPECT_TRUE(SameBits(a.id, b.id));
  EXPECT_TRUE(SameBits(a.shadow, b.shadow));
  EXPECT_TRUE(SameBits(a.depth, b.depth));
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

}  // namespace
}  // namespace etalon
