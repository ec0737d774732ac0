#include "etalon/pyramid/reference.h"

#include <gtest/gtest.h>

#include "etalon/core/colour.h"
#include "etalon/core/json_interop.h"
#include "etalon/pyramid/image_pyramid.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "pyramid/support/reference_conditions.h"

namespace etalon {
namespace {

using test::ReferenceConditions;

TEST(LevelSigma, CombinesPsfAndBlockAperture) {
  EXPECT_NEAR(LevelSigma(2.0, 1, 1), std::sqrt(1.0 + 1.0 / 12), 1e-12);
  EXPECT_NEAR(LevelSigma(0.0, 0, 2), std::sqrt(1.0 / 48), 1e-12);
}

TEST(RenderReference, WindowIsAlignedToTheLevelGridAndCoversObjectAndShadow) {
  const Stage stage = BuildStage(ReferenceConditions());
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/cube.json");
  for (int level = 0; level < 3; ++level) {
    ReferenceRequest rq;
    rq.stage = &stage;
    rq.model = &m;
    rq.pose = Pose{Vec3(0.01, 0.02, 0), 30};
    rq.level = level;
    const Reference r = RenderReference(rq);
    ASSERT_TRUE(r.visible);
    EXPECT_EQ(r.rect.x % (1 << level), 0);
    EXPECT_EQ(r.rect.y % (1 << level), 0);
    EXPECT_EQ(r.image.cols, (r.rect.width + (1 << level) - 1) >> level);
    EXPECT_TRUE(r.rect.contains(cv::Point(static_cast<int>(r.origin_px.x), static_cast<int>(r.origin_px.y))));
    // The mask's border rows/columns are ground (the margin): the footprint is not clipped.
    EXPECT_EQ(cv::countNonZero(r.mask.row(0)), 0);
    EXPECT_EQ(cv::countNonZero(r.mask.col(0)), 0);
    EXPECT_TRUE(cv::checkRange(r.image));
  }
}

// The sky-only twin shaded from the reference's own trace is the reference rendered on a stage whose sun is
// dark, and lies below the sunlit image everywhere (the sun only adds light).
// Known fixed content (a stage's objects) is rendered into every reference — it hides the candidate and
// casts its shadow as in the photo — but its pixels are neither the candidate's (objectMask) nor its.
TEST(RenderReference, FixedContentIsInTheImageButNotTheCandidatesMasks) {
  SceneDescription d = ReferenceConditions();
  const Stage bare = BuildStage(d);
  SceneDescription withFixture = d;
  const nlohmann::json fj = ParseJsonText(
      R"({"name": "fixture", "csg": {"box": {"min": [-0.02, -0.02, 0], "max": [0.02, 0.02, 0.05]}}})", "fixture.json");
  auto fixture = std::make_shared<Model>(ParseModel(ReadJson(fj, "fixture.json", "")));
  withFixture.objects.push_back(PlacedModel{fixture, Vec3(0.045, 0.02, 0), 0});
  const Stage fixed = BuildStage(withFixture);
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/cube.json");
  ReferenceRequest rq;
  rq.stage = &bare;
  rq.model = &m;
  rq.pose = Pose{Vec3(0.0, 0.02, 0), 30};
  const Reference a = RenderReference(rq);
  rq.stage = &fixed;
  const Reference b = RenderReference(rq);
  ASSERT_TRUE(a.visible && b.visible);
  ASSERT_EQ(a.rect, b.rect);
  // The fixture is in the image: some pixels change.
  EXPECT_GT(cv::norm(a.image, b.image, cv::NORM_INF), 0.01 * cv::mean(a.image)[0]);
  // Never counted as the candidate: objectMask only loses pixels (those the fixture hides), never gains.
  cv::Mat gained;
  cv::compare(b.objectMask, a.objectMask, gained, cv::CMP_GT);
  EXPECT_EQ(cv::countNonZero(gained), 0);
  EXPECT_GT(cv::countNonZero(b.objectMask), 0);
}

TEST(RenderReference, SkyTwinIsTheReferenceWithADarkSun) {
  const Stage stage = BuildStage(ReferenceConditions());
  ASSERT_TRUE(stage.lighting.sun.has_value());
  Stage dark = stage;
  dark.lighting.sun->irradiance = Rgb(0.0);
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/bracket.json");
  ReferenceRequest rq;
  rq.stage = &stage;
  rq.model = &m;
  rq.pose = Pose{Vec3(0.01, -0.02, 0), 40};
  rq.level = 1;
  rq.psfSigma_px = 1.5;
  rq.skyTwin = true;
  const Reference r = RenderReference(rq);
  ASSERT_TRUE(r.visible);
  ASSERT_EQ(r.skyImage.size(), r.image.size());
  rq.stage = &dark;
  rq.skyTwin = false;
  const Reference d = RenderReference(rq);
  ASSERT_EQ(d.rect, r.rect);  // the dark sun keeps its direction, so its shadow keeps the window
  EXPECT_EQ(cv::norm(r.skyImage, d.image, cv::NORM_INF), 0.0);
  cv::Mat excess = r.skyImage - r.image;
  double maxExcess = 0;
  cv::minMaxLoc(excess, nullptr, &maxExcess);
  EXPECT_LE(maxExcess, 1e-6);
  EXPECT_GT(cv::norm(r.image, r.skyImage, cv::NORM_L1), 0.0);
  // Without skyTwin there is no twin.
  EXPECT_TRUE(d.skyImage.empty());
}

// A level-k reference rendered with 2×2 samples per pixel equals the 2×2 block mean of the level-(k−1)
// point-sampled reference of the same window: the sub-samples are exactly the finer level's receptors.
TEST(RenderReference, SupersampledLevelEqualsAveragedFinerLevel) {
  SceneDescription d = ReferenceConditions();
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/bracket.json");
  Scene s1 = BuildScene(d);
  s1.AddObject(m, Vec3(0, 0, 0), 40);
  s1.Finalize();
  const RenderWindow fine{32, 32, 128, 96, 1};
  const RenderWindow coarse{32, 32, 128, 96, 2};
  const RenderOutput a = Render(s1, fine);
  d.settings.samplesPerPixel = 4;
  Scene s4 = BuildScene(d);
  s4.AddObject(m, Vec3(0, 0, 0), 40);
  s4.Finalize();
  const RenderOutput b = Render(s4, coarse);
  const cv::Mat ya = LuminanceImage(a.radiance), yb = LuminanceImage(b.radiance);
  const cv::Mat avg = Downsample2x2(ya);
  ASSERT_EQ(avg.size(), yb.size());
  double maxDiff = 0;
  for (int i = 0; i < avg.rows; ++i)
    for (int j = 0; j < avg.cols; ++j)
      maxDiff = std::max(maxDiff, std::fabs(double(avg.at<float>(i, j)) - double(yb.at<float>(i, j))));
  EXPECT_LT(maxDiff, 1e-6);
}

// With a strongly distorted camera a reference's footprint still holds every pixel of the object and of its
// shadow: a long bar along the image's top edge (whose straight edges the barrel bows outwards, 2–3 px
// beyond the images of its box's corners) and the cube near the image's corner, on a full render of each.
TEST(ProjectedFootprint, HoldsTheObjectAndItsShadowThroughADistortedLens) {
  SceneDescription d = ReferenceConditions();
  d.camera.distortion = LensDistortion{-0.45, 0.1, 0.001, -0.002, 0};
  d.sun = SunFromAngles(210, 60);  // a shadow that the footprint keeps whole (not capped at the object's size)
  d.camera.position.x = 0;         // the image's rows along +X: the bar's box is tight
  const Model bar = ParseModel(ReadJson(
      ParseJsonText(R"({"name": "bar", "csg": {"box": {"min": [-0.22, -0.006, 0], "max": [0.22, 0.006, 0.012]}}})",
                    "bar.json"),
      "bar.json", ""));
  const Model cube = LoadModel(ETALON_SOURCE_DIR "/models/parts/cube.json");
  struct Case {
    const Model* model;
    Vec3 at;
    double azimuth_deg;
  };
  for (const Case& c : {Case{&bar, Vec3(0.0, 0.13, 0), 0}, Case{&cube, Vec3(0.1, 0.1, 0), 30}}) {
    SCOPED_TRACE(c.model->name);
    SceneDescription one = d;
    one.objects = {PlacedModel{std::make_shared<Model>(*c.model), c.at, c.azimuth_deg}};
    const Scene scene = BuildScene(one);
    const RenderOutput r = Render(scene);
    for (const bool shadow : {false, true}) {
      const cv::Rect fp = ProjectedFootprint(scene, 0, shadow, 0);
      int object = 0;
      for (int i = 0; i < r.id.rows; ++i)
        for (int j = 0; j < r.id.cols; ++j) {
          const bool mine = r.id.at<std::uint16_t>(i, j) == 2 ||
                            (shadow && r.id.at<std::uint16_t>(i, j) == 1 && r.shadow.at<std::uint8_t>(i, j));
          if (!mine) continue;
          ++object;
          ASSERT_TRUE(fp.contains(cv::Point(j, i))) << "pixel (" << j << ", " << i << ") outside " << fp;
        }
      EXPECT_GT(object, 50);
    }
  }
}

}  // namespace
}  // namespace etalon
