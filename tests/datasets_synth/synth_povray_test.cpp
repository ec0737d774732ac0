// `etalon synth --povray` (datasets_synth/src/synth.cpp): a photo rendered by the external POV-Ray with
// radiosity (label crosscheck; skipped without povray).
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/core.hpp>

#include "datasets_synth/support/small_options.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/datasets_synth/synth.h"

namespace etalon {
namespace {

using test::Small;

// `synth --povray` smoke test (one small photo): the same case rendered by POV-Ray with radiosity has the
// same truth and conditions and looks like etalon's photo of it — the part where the truth says, grey
// levels within a few steps on average (the shading models differ: interreflections, radiosity sampling).
TEST(Synth, PovrayRadiosityPhotoOfTheSameCase) {
  if (!pov::PovrayAvailable()) GTEST_SKIP() << "povray is not installed (scripts/install_deps.sh installs it)";
  SynthOptions o = Small();
  o.width = 96;
  o.height = 72;
  o.supersample = 1;
  o.keepClean = true;
  SynthOptions p = o;
  p.povray = true;
  const SynthCase e = GenerateCase(o, 0), q = GenerateCase(p, 0);
  EXPECT_EQ(q.truth["renderer"], "povray-radiosity");
  EXPECT_EQ(e.truth["renderer"], "etalon");
  EXPECT_EQ(q.conditionsJson, e.conditionsJson);
  EXPECT_EQ(q.truth["position_px"].dump(), e.truth["position_px"].dump());
  ASSERT_EQ(q.clean.size(), e.clean.size());
  const double meanAbs = cv::norm(q.clean, e.clean, cv::NORM_L1) / static_cast<double>(e.clean.total() * 3);
  EXPECT_LT(meanAbs, 6.0) << "mean |POV-Ray − etalon| in 8-bit steps";
  // Not a blank or saturated image: the part stands out of the belt in both.
  cv::Scalar mean, sd;
  cv::meanStdDev(q.clean, mean, sd);
  EXPECT_GT(sd[1], 3.0);
  EXPECT_LT(mean[1], 250.0);
}

// A scene (several parts and distractors, a textured belt) rendered by POV-Ray: every object is exported, the
// belt as the plain one of the texture's mean albedo; the same truth and conditions as etalon's photo, and a
// photo close to it on average.
TEST(Synth, PovraySceneOnItsPlainBelt) {
  if (!pov::PovrayAvailable()) GTEST_SKIP() << "povray is not installed (scripts/install_deps.sh installs it)";
  const SynthOptions o = test::TinyScenes();
  SynthOptions p = o;
  p.povray = true;
  const SynthCase e = GenerateCase(o, 0), q = GenerateCase(p, 0);
  EXPECT_EQ(q.conditionsJson, e.conditionsJson);
  EXPECT_EQ(q.truth["instances"].dump(), e.truth["instances"].dump());
  EXPECT_GE(q.rendered.objects.size(), 2u);
  ASSERT_EQ(q.clean.size(), e.clean.size());
  const double meanAbs = cv::norm(q.clean, e.clean, cv::NORM_L1) / static_cast<double>(e.clean.total() * 3);
  EXPECT_LT(meanAbs, 8.0) << "mean |POV-Ray − etalon| in 8-bit steps (etalon's belt is textured)";
  std::printf("scene %s: %zu objects, mean |POV-Ray - etalon| %.2f steps\n", q.id.c_str(), q.rendered.objects.size(),
              meanAbs);
}

}  // namespace
}  // namespace etalon
