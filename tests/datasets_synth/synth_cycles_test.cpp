// `etalon synth --cycles` (datasets_synth/src/synth.cpp): a photo path traced by the external Blender Cycles
// (label crosscheck; skipped, with the reason printed, without blender).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "datasets_synth/support/small_options.h"
#include "etalon/core/error.h"
#include "etalon/datasets_synth/cycles_export.h"
#include "etalon/datasets_synth/synth.h"

namespace etalon {
namespace {

using test::Small;

// One small photo: the same case as etalon's, with the same truth and conditions, metered to a mid-grey frame,
// the part standing out of the belt.
TEST(Synth, CyclesPhotoOfTheSameCase) {
  if (!cycles::BlenderAvailable()) GTEST_SKIP() << "blender is not installed (scripts/install_deps.sh installs it)";
  SynthOptions o = Small();
  o.width = 96;
  o.height = 72;
  o.keepClean = true;
  SynthOptions c = o;
  c.cycles = true;
  c.cyclesSamples = 8;
  const SynthCase e = GenerateCase(o, 0), q = GenerateCase(c, 0);
  EXPECT_EQ(q.truth["renderer"], "cycles");
  EXPECT_EQ(q.truth["cycles_samples"], 8);
  EXPECT_EQ(q.conditionsJson, e.conditionsJson);
  EXPECT_EQ(q.truth["position_px"].dump(), e.truth["position_px"].dump());
  ASSERT_EQ(q.clean.size(), e.clean.size());
  cv::Scalar mean, sd;
  cv::meanStdDev(q.clean, mean, sd);
  // The meter puts the mean luminance at 10/78 of full scale (≈ 100/255 in sRGB), times the exposure jitter.
  EXPECT_GT(mean[1], 60.0);
  EXPECT_LT(mean[1], 160.0);
  EXPECT_GT(sd[1], 3.0);
}

// A scene path traced by Cycles: every object is exported (the belt plain, of the texture's mean albedo; the
// exporter refuses textures), with the same truth and conditions as etalon's photo, and the same picture up
// to the exposure and the shading (their normalised cross-correlation).
TEST(Synth, CyclesSceneOnItsPlainBelt) {
  if (!cycles::BlenderAvailable()) GTEST_SKIP() << "blender is not installed (scripts/install_deps.sh installs it)";
  const SynthOptions o = test::TinyScenes();
  SynthOptions c = o;
  c.cycles = true;
  c.cyclesSamples = 8;
  const SynthCase e = GenerateCase(o, 0), q = GenerateCase(c, 0);
  EXPECT_EQ(q.conditionsJson, e.conditionsJson);
  EXPECT_EQ(q.truth["instances"].dump(), e.truth["instances"].dump());
  EXPECT_GE(q.rendered.objects.size(), 2u);
  const cv::Scalar frame = cv::mean(q.clean);
  EXPECT_GT(frame[1], 60.0);
  EXPECT_LT(frame[1], 160.0);
  cv::Mat a, b;
  cv::extractChannel(q.clean, a, 1);
  cv::extractChannel(e.clean, b, 1);
  a -= cv::mean(a);
  b -= cv::mean(b);
  const double ncc = a.dot(b) / std::sqrt(a.dot(a) * b.dot(b));
  EXPECT_GT(ncc, 0.5);
  std::printf("scene %s: %zu objects, Cycles/etalon NCC %.3f\n", q.id.c_str(), q.rendered.objects.size(), ncc);
}

TEST(Synth, CyclesAndPovrayExcludeEachOther) {
  SynthOptions o = Small();
  o.cycles = o.povray = true;
  EXPECT_THROW(ValidateSynthOptions(o), InputError);
}

}  // namespace
}  // namespace etalon
