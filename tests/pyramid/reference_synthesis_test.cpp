#include "etalon/pyramid/reference_synthesis.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "etalon/pyramid/image_pyramid.h"
#include "etalon/renderer/camera_physics.h"
#include "etalon/renderer/render_window.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "pyramid/support/reference_conditions.h"

namespace etalon {
namespace {

using test::ReferenceConditions;

ReferenceRequest Request(const Stage& stage, const Model& m) {
  ReferenceRequest rq;
  rq.stage = &stage;
  rq.model = &m;
  rq.pose = Pose{Vec3(0.01, 0.02, 0), 30};
  rq.psfSigma_px = 1.2;
  rq.margin_px = 6;
  return rq;
}

// Normalised correlation of two equally sized images (1: equal up to gain and offset).
double Ncc(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat r;
  cv::matchTemplate(a, b, r, cv::TM_CCOEFF_NORMED);
  return r.at<float>(0, 0);
}

TEST(NodeLevelSigma, ShrinksThePsfAndRemovesTheCubatureVariance) {
  EXPECT_NEAR(NodeLevelSigma(2.0, 1), std::sqrt(1.0 - 1.0 / 24), 1e-12);
  EXPECT_EQ(NodeLevelSigma(0.1, 2), 0.0);  // the cubature alone is already wider than the PSF there
}

// Reuse without the four-corner rule traces a strict subset of the rays and gives the very same images;
// the four-corner rule saves more rays and stays within a stated tolerance of the fully traced reference.
TEST(ReferenceSynthesizer, ReuseMatchesTheFullyTracedReferenceWithFewerRays) {
  const Stage d = BuildStage(ReferenceConditions());
  for (const char* part : {"bracket", "cube"}) {
    const Model m = LoadModel(std::string(ETALON_SOURCE_DIR "/models/parts/") + part + ".json");
    ReferenceSynthesizer full(Request(d, m), SynthesisOptions{false, false, 0.02});
    ReferenceSynthesizer exact(Request(d, m), SynthesisOptions{true, false, 0.02});
    ReferenceSynthesizer adaptive(Request(d, m), SynthesisOptions{true, true, 0.02});
    for (int level = 3; level >= 0; --level) {
      const Reference f = full.Level(level), e = exact.Level(level), a = adaptive.Level(level);
      ASSERT_TRUE(f.visible) << part << " level " << level;
      ASSERT_EQ(f.rect, e.rect);
      ASSERT_EQ(f.rect, a.rect);
      EXPECT_EQ(cv::norm(f.image, e.image, cv::NORM_INF), 0.0) << part << " level " << level;
      EXPECT_EQ(cv::norm(f.mask, e.mask, cv::NORM_INF), 0.0) << part << " level " << level;
      // Tolerance: RMS difference ≤ 1 % of the mean luminance, correlation ≥ 0.999, mask ≥ 99 % equal.
      const double rms = cv::norm(f.image, a.image, cv::NORM_L2) / std::sqrt(static_cast<double>(f.image.total()));
      const double mean = cv::mean(f.image)[0];
      EXPECT_LE(rms, 0.01 * mean) << part << " level " << level;
      EXPECT_GE(Ncc(f.image, a.image), 0.999) << part << " level " << level;
      cv::Mat diff;
      cv::compare(f.mask, a.mask, diff, cv::CMP_NE);
      EXPECT_LE(cv::countNonZero(diff), static_cast<int>(0.01 * static_cast<double>(f.mask.total())) + 1);
    }
    EXPECT_EQ(full.nodesReused() + full.nodesInterpolated(), 0);
    EXPECT_LT(exact.raysTraced(), full.raysTraced());
    EXPECT_LT(adaptive.raysTraced(), exact.raysTraced());
    // The estimate of the saving (from the traced nodes' mean rays per node) is within 25 % of the measured one.
    const double saved = static_cast<double>(full.raysTraced() - adaptive.raysTraced());
    EXPECT_NEAR(static_cast<double>(adaptive.raysSaved()), saved, 0.25 * saved);
    std::printf(
        "%s: levels 3..0 traced %lld rays from scratch, %lld with reuse (%.0f %%), %lld with reuse + four-corner rule "
        "(%.0f %%)\n",
        part, static_cast<long long>(full.raysTraced()), static_cast<long long>(exact.raysTraced()),
        100.0 * exact.raysTraced() / full.raysTraced(), static_cast<long long>(adaptive.raysTraced()),
        100.0 * adaptive.raysTraced() / full.raysTraced());
  }
}

// The sky-only twin of a synthesised reference: exactly the synthesis on a stage whose sun is dark when every
// node is traced, within the four-corner rule's tolerance when nodes are reused and interpolated; never
// brighter than the sunlit image.
TEST(ReferenceSynthesizer, SkyTwinIsTheSynthesisWithADarkSun) {
  const Stage d = BuildStage(ReferenceConditions());
  Stage dark = d;
  dark.lighting.sun->irradiance = Rgb(0.0);
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/bracket.json");
  ReferenceRequest twin = Request(d, m);
  twin.skyTwin = true;
  for (bool adaptive : {false, true}) {
    ReferenceSynthesizer withTwin(twin, SynthesisOptions{adaptive, adaptive, 0.02});
    ReferenceSynthesizer darkSun(Request(dark, m), SynthesisOptions{false, false, 0.02});
    for (int level = 2; level >= 0; --level) {
      const Reference t = withTwin.Level(level), k = darkSun.Level(level);
      ASSERT_EQ(t.rect, k.rect);
      ASSERT_EQ(t.skyImage.size(), t.image.size());
      const double rms = cv::norm(t.skyImage, k.image, cv::NORM_L2) / std::sqrt(static_cast<double>(k.image.total()));
      if (!adaptive)
        EXPECT_EQ(cv::norm(t.skyImage, k.image, cv::NORM_INF), 0.0) << "level " << level;
      else
        EXPECT_LE(rms, 0.01 * cv::mean(k.image)[0]) << "level " << level;
      cv::Mat excess = t.skyImage - t.image;
      double maxExcess = 0;
      cv::minMaxLoc(excess, nullptr, &maxExcess);
      EXPECT_LE(maxExcess, 1e-6) << "level " << level;
    }
  }
}

// With camera.optics (cos⁴ falloff, strong vignetting) every synthesised pixel is the reference without
// optics times the optics' factor at that pixel (to the factor's variation across one pixel: ≤ 1 %), on an
// off-centre part where the falloff varies across the window — as RenderReference's receptors are.
TEST(ReferenceSynthesizer, CameraOpticsScaleEachNodeAtItsOwnImagePoint) {
  SceneDescription withOptics = test::ReferenceConditions();
  CameraOptics optics;
  optics.fNumber = 4;
  optics.vignetting = 0.8;
  withOptics.optics = optics;
  const Stage plain = BuildStage(test::ReferenceConditions()), lens = BuildStage(withOptics);
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/bracket.json");
  for (int level : {0, 1}) {
    ReferenceRequest rq = Request(plain, m);
    rq.pose.ground = Vec3(0.09, 0.05, 0);  // towards a corner of the image
    rq.psfSigma_px = 0;                    // no blur: the factor is compared pixel by pixel
    ReferenceRequest rl = rq;
    rl.stage = &lens;
    ReferenceSynthesizer a(rq, SynthesisOptions{false, false, 0.02}), b(rl, SynthesisOptions{false, false, 0.02});
    for (int l = 2; l > level; --l) {
      a.Level(l);
      b.Level(l);
    }
    const Reference p = a.Level(level), q = b.Level(level);
    ASSERT_TRUE(p.visible);
    ASSERT_EQ(p.rect, q.rect);
    const Camera& cam = lens.camera;
    const RenderWindow w{p.rect.x, p.rect.y, p.rect.width, p.rect.height, 1 << level};
    double worst = 0, lo = 1e9, hi = 0;
    for (int i = 0; i < p.image.rows; ++i)
      for (int j = 0; j < p.image.cols; ++j) {
        const double f = CameraOpticsFactorAt(cam, optics, w.Receptor(i, j));
        lo = std::min(lo, f);
        hi = std::max(hi, f);
        const double expect = f * static_cast<double>(p.image.at<float>(i, j)), got = q.image.at<float>(i, j);
        worst = std::max(worst, std::fabs(got - expect) / std::max(expect, 1e-12));
      }
    EXPECT_LE(worst, 0.01) << "level " << level;
    EXPECT_GT(hi / lo, 1.05) << "the falloff does not vary across the window: the test proves nothing";
  }
}

// The node-cubature reference matches the photo's pyramid level as well as the block-centre reference of
// RenderReference does: both against a supersampled full-resolution render averaged down.
TEST(ReferenceSynthesizer, LevelMatchesTheAveragedFullResolutionRender) {
  const Stage d = BuildStage(ReferenceConditions());
  const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/bracket.json");
  ReferenceRequest rq = Request(d, m);
  rq.psfSigma_px = 0;
  ReferenceSynthesizer syn(rq);
  rq.level = 0;
  rq.samplesPerSide = 4;
  const Reference fine = RenderReference(rq);  // the "photo": 4×4 sensor-area samples per pixel, no PSF
  for (int level = 2; level >= 1; --level) {
    const Reference r = syn.Level(level);
    rq.level = level;
    rq.samplesPerSide = 1;
    const Reference centre = RenderReference(rq);  // block-centre point samples (the sweep's references)
    ASSERT_TRUE(r.visible);
    ASSERT_EQ(centre.rect, r.rect);
    // The part of the window both cover, its corner on the level's grid.
    const int s = 1 << level;
    cv::Rect in = r.rect & fine.rect;
    const int ax = ((in.x + s - 1) / s) * s, ay = ((in.y + s - 1) / s) * s;
    in = cv::Rect(ax, ay, ((in.x + in.width - ax) / s) * s, ((in.y + in.height - ay) / s) * s);
    const cv::Rect rr((in.x - r.rect.x) / s, (in.y - r.rect.y) / s, in.width / s, in.height / s);
    const std::vector<cv::Mat> pyr = BuildPyramid(fine.image(in - fine.rect.tl()), level + 1);
    const cv::Mat& p = pyr[static_cast<size_t>(level)];
    ASSERT_EQ(p.size(), rr.size());
    const double nodeNcc = Ncc(p, r.image(rr)), centreNcc = Ncc(p, centre.image(rr));
    EXPECT_GE(nodeNcc, 0.98) << "level " << level;
    EXPECT_GE(nodeNcc, centreNcc - 0.005) << "level " << level;
    std::printf(
        "level %d: correlation with the averaged 4x4-supersampled render: node cubature %.4f, block centres %.4f\n",
        level, nodeNcc, centreNcc);
  }
}

}  // namespace
}  // namespace etalon
