#include "etalon/recognition/recognizer.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/recognition/evaluation.h"
#include "etalon/recognition/photometry.h"
#include "etalon/recognition/psf.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

const char* kParts = ETALON_SOURCE_DIR "/models/parts/";

std::vector<LoadedModel> Bank(std::initializer_list<const char*> names) {
  std::vector<LoadedModel> v;
  for (const char* n : names) {
    const std::string f = std::string(kParts) + n + ".json";
    v.push_back({f, std::make_shared<Model>(LoadModel(f))});
  }
  return v;
}

Conditions MakeConditions(int w, int h) {
  const std::string text = R"({ "camera": { "position": [0.08, -0.3, 0.42], "look_at": [0.0, 0.0, 0.0],
      "width": 320, "height": 240, "hfov_deg": 40 },
    "sun": { "azimuth_deg": 200, "elevation_deg": 45 }, "sky": { "diffuse_ratio": 0.25 },
    "ground": { "height": 0, "albedo": 0.3 }, "search": { "azimuth_step_deg": 5 } })";
  const nlohmann::json j = ParseJsonText(text, "conditions.json");
  Conditions c = ParseConditions(ReadJson(j, "conditions.json", ""));
  c.scene.camera.width = w;
  c.scene.camera.height = h;
  return c;
}

// A photo of `model` at a pose: supersampled render, Gaussian PSF, sRGB, noise, 8 bit — as ReadImage
// would return it (CV_32F, 0–255).
cv::Mat Photo(const Conditions& c, const Model& m, const Vec3& at, double az, double sigma, double noise,
              unsigned seed) {
  SceneDescription d = c.scene;
  d.settings.samplesPerPixel = 9;
  Scene s = BuildScene(d);
  s.AddObject(m, at, az);
  s.Finalize();
  const RenderOutput r = Render(s);
  cv::Mat y;
  cv::Mat rad = r.radiance * AutoExposure(s.lighting) * 0.8;
  cv::GaussianBlur(rad, rad, cv::Size(0, 0), sigma);
  cv::Mat enc = EncodeDisplay(rad, 1.0, 8);
  enc.convertTo(y, CV_32FC3);
  cv::Mat n(y.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0.0, noise);
  y += n;
  cv::Mat q;
  y.convertTo(q, CV_8UC3);  // rounds and saturates
  q.convertTo(y, CV_32FC3);
  return y;
}

TEST(FoldAzimuth, IntoOnePeriod) {
  EXPECT_DOUBLE_EQ(FoldAzimuth(370, 360), 10);
  EXPECT_DOUBLE_EQ(FoldAzimuth(-10, 90), 80);
  EXPECT_DOUBLE_EQ(FoldAzimuth(123, 0), 0);
  EXPECT_NEAR(AzimuthError(359, 1, 360), 2, 1e-12);
  EXPECT_NEAR(AzimuthError(89, 1, 90), 2, 1e-12);
  EXPECT_EQ(AzimuthError(10, 100, 0), 0);
}

TEST(Recognize, FindsTypeAzimuthAndPositionOfABracket) {
  const Conditions c = MakeConditions(320, 240);
  const auto bank = Bank({"cube", "prism", "bracket", "cone"});
  const Vec3 at(0.02, 0.015, 0);
  const double az = 63;
  const cv::Mat photo = Photo(c, *bank[2].model, at, az, 1.0, 1.5, 11);
  const RecognitionResult r = Recognize(photo, 8, c, bank);
  for (const Candidate& k : r.candidates) {
    std::string ls;
    for (double v : k.levelScores) ls += std::to_string(v) + " ";
    std::printf("candidate %s az %.2f pos %.2f %.2f score %.4f joint %.4f levels %s\n", k.type.c_str(), k.azimuth_deg,
                k.position_px.x, k.position_px.y, k.score, k.jointScore, ls.c_str());
  }
  ASSERT_TRUE(r.detected);
  EXPECT_EQ(r.best.type, "bracket");
  EXPECT_LT(AzimuthError(r.best.azimuth_deg, az, 360), 2.0);
  const auto truePx = Camera(c.scene.camera).Project(at);
  EXPECT_LT(glm::length(r.best.position_px - *truePx), 1.5);
  EXPECT_NEAR(r.best.ground.x, at.x, 2e-3);
  EXPECT_NEAR(r.best.ground.y, at.y, 2e-3);
  // The photo's only edges are the part's and its shadow's (no test chart): the slanted-edge estimate is
  // looser than on a clean edge (docs/psf.md), but close enough for the references.
  EXPECT_NEAR(r.psfSigma_px, 1.0, 0.5);
}

// A PSF given in the conditions replaces the estimate: it is used as given, not estimated (the edge search
// is skipped), and the noise is still measured — the same figure the estimator gives.
TEST(Recognize, AGivenPsfIsUsedAndOnlyTheNoiseIsMeasured) {
  Conditions c = MakeConditions(320, 240);
  const auto bank = Bank({"cube", "bracket"});
  const Vec3 at(0.02, 0.015, 0);
  const cv::Mat photo = Photo(c, *bank[1].model, at, 63, 1.0, 1.5, 11);
  c.psfSigma_px = 1.0;
  const RecognitionResult r = Recognize(photo, 8, c, bank);
  ASSERT_TRUE(r.detected);
  EXPECT_EQ(r.best.type, "bracket");
  EXPECT_FALSE(r.psfEstimated);
  EXPECT_EQ(r.psfSigma_px, 1.0);
  EXPECT_NEAR(r.noiseSigma, EstimatePsf(GreyInPhotoUnits(photo)).noiseSigma, 1e-9);
  EXPECT_GT(r.noiseSigma, 0.5);
}

TEST(Recognize, RejectsAnObjectFreePhoto) {
  const Conditions c = MakeConditions(320, 240);
  const auto bank = Bank({"cube", "prism", "bracket"});
  SceneDescription d = c.scene;
  Scene s = BuildScene(d);
  const RenderOutput r = Render(s);
  cv::Mat enc = EncodeDisplay(r.radiance * AutoExposure(s.lighting) * 0.8, 1.0, 8), y, n(r.radiance.size(), CV_32FC3);
  enc.convertTo(y, CV_32FC3);
  cv::RNG rng(3);
  rng.fill(n, cv::RNG::NORMAL, 0.0, 2.0);
  y += n;
  const RecognitionResult res = Recognize(y, 8, c, bank);
  EXPECT_FALSE(res.detected) << "score " << res.best.score;
}

TEST(Recognize, SunBelowTheHorizonStillWorksOnSkyLight) {
  Conditions c = MakeConditions(320, 240);
  c.scene.sun->elevation_deg = -10;
  c.scene.sun->dirToSun = Vec3(0, -std::cos(Radians(10)), -std::sin(Radians(10)));
  c.scene.diffuseRatio.reset();
  const auto bank = Bank({"cube", "bracket"});
  const cv::Mat photo = Photo(c, *bank[1].model, Vec3(0, 0, 0), 120, 1.0, 1.0, 5);
  const RecognitionResult r = Recognize(photo, 8, c, bank);
  ASSERT_TRUE(r.detected);
  EXPECT_EQ(r.best.type, "bracket");
  EXPECT_LT(AzimuthError(r.best.azimuth_deg, 120, 360), 3.0);
}

TEST(Recognize, BadInputsAreInputErrors) {
  const Conditions c = MakeConditions(320, 240);
  const auto bank = Bank({"cube"});
  EXPECT_THROW(Recognize(cv::Mat(100, 100, CV_32F, cv::Scalar(0)), 8, c, bank), InputError);  // size mismatch
  EXPECT_THROW(Recognize(cv::Mat(240, 320, CV_32F, cv::Scalar(0)), 8, c, {}), InputError);    // no models
  Conditions noGround = c;
  noGround.scene.ground.reset();
  EXPECT_THROW(Recognize(cv::Mat(240, 320, CV_32F, cv::Scalar(0)), 8, noGround, bank), InputError);
}

TEST(Recognize, FixedAzimuthRangeIsHonoured) {
  Conditions c = MakeConditions(320, 240);
  c.search.fullCircle = false;
  c.search.azimuthFrom_deg = c.search.azimuthTo_deg = 30;
  const auto bank = Bank({"bracket"});
  const cv::Mat photo = Photo(c, *bank[0].model, Vec3(0, 0, 0), 30, 1.0, 1.0, 9);
  const RecognitionResult r = Recognize(photo, 8, c, bank);
  ASSERT_TRUE(r.detected);
  EXPECT_DOUBLE_EQ(r.best.azimuth_deg, 30);
}

}  // namespace
}  // namespace etalon
