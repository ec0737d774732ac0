// `etalon synth --scenes` (datasets_synth/src/synth.cpp, scene_layout.cpp, distractors.cpp): several bank parts
// and distractors per photo on a textured belt, with perturbed conditions, JPEG photos and lens distortion —
// determinism, the counts, the visible fractions against an independent render, no interpenetration, no
// distractor from the bank, what the conditions file states, and what the truth records.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "datasets_synth/support/small_options.h"
#include "etalon/core/geometry2d.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/renderer/model_io.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "etalon/renderer/texture.h"
#include "support/image_compare.h"
#include "support/scene_compare.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

using test::SameBits;

// 6 scenes and 2 distractor-only cases of 160×120, every new option on (seed 7 of the small set).
SynthOptions SmallScenes() {
  SynthOptions o = test::Small();
  o.scenes = true;
  o.count = 6;
  o.objectFree = 2;
  o.supersample = 1;
  o.uncertainty = CaptureUncertainty{0.003, 0.2, 0.003, 2};
  o.jpegFraction = 0.5;
  o.distortionFraction = 0.5;
  return o;
}

const std::vector<SynthCase>& SceneSet() {
  static const std::vector<SynthCase> set = [] {
    SynthOptions o = SmallScenes();
    o.threads = 2;
    return GenerateSet(o);
  }();
  return set;
}

size_t PartCount(const SynthCase& c) { return c.truth["instances"].size(); }

Vec3 ToVec3(const nlohmann::json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }

// The placed model box's footprint, computed here from the model's bounds and the placement.
std::vector<Vec2> FootprintOf(const PlacedModel& m) {
  const double a = Radians(m.azimuth_deg), c = std::cos(a), s = std::sin(a);
  std::vector<Vec2> pts;
  for (int i = 0; i < 4; ++i) {
    const double x = (i & 1) ? m.model->bounds.hi.x : m.model->bounds.lo.x;
    const double y = (i & 2) ? m.model->bounds.hi.y : m.model->bounds.lo.y;
    pts.emplace_back(m.position.x + c * x - s * y, m.position.y + s * x + c * y);
  }
  return ConvexHull(pts);
}

TEST(SynthScenes, IdsKindsAndCountsWithinTheRanges) {
  const SynthOptions o = SmallScenes();
  EXPECT_EQ(CaseId(o, 0), "scene_00000");
  EXPECT_EQ(CaseId(o, 6), "clutter_00000");
  const auto& set = SceneSet();
  ASSERT_EQ(set.size(), 8u);
  std::set<size_t> partCounts;
  for (const SynthCase& c : set) {
    SCOPED_TRACE(c.id + ", seed 7");
    EXPECT_EQ(c.id, CaseId(o, c.index));
    const size_t parts = PartCount(c), distractors = c.truth["distractors"].size();
    EXPECT_EQ(c.rendered.objects.size(), parts + distractors);
    if (c.index < o.count) {
      EXPECT_FALSE(c.truth["object_free"].get<bool>());
      EXPECT_GE(parts, 2u);
      EXPECT_LE(parts, 4u);
      EXPECT_LE(distractors, 3u);
      partCounts.insert(parts);
    } else {
      EXPECT_TRUE(c.truth["object_free"].get<bool>());
      EXPECT_TRUE(c.truth["type"].is_null());
      EXPECT_EQ(parts, 0u);
      EXPECT_GE(distractors, 1u);
      EXPECT_LE(distractors, 3u);
    }
  }
  EXPECT_GE(partCounts.size(), 2u) << "the part count does not vary over 6 scenes";
}

TEST(SynthScenes, DeterministicWhateverTheThreadCountAndOrder) {
  SynthOptions o = SmallScenes();
  o.threads = 1;
  for (int i : {5, 0, 7}) {
    SCOPED_TRACE(CaseId(o, i) + ", seed 7");
    const SynthCase one = GenerateCase(o, i);
    const SynthCase& ref = SceneSet()[static_cast<size_t>(i)];
    EXPECT_TRUE(SameBits(one.photo, ref.photo));
    EXPECT_EQ(one.conditionsJson, ref.conditionsJson);
    EXPECT_EQ(one.truth.dump(), ref.truth.dump());
    EXPECT_EQ(one.photoFile, ref.photoFile);
  }
}

// The top-level part keys of a scene are its first instance's, as in a single-part set.
TEST(SynthScenes, TopLevelKeysAreTheFirstInstance) {
  for (const SynthCase& c : SceneSet()) {
    if (PartCount(c) == 0) continue;
    SCOPED_TRACE(c.id + ", seed 7");
    const auto& first = c.truth["instances"][0];
    for (const char* key : {"type", "model_file", "azimuth_deg", "symmetry_deg", "position_world", "position_px",
                            "span_px", "visible_px", "bbox_px"})
      EXPECT_EQ(c.truth[key], first[key]) << key;
    EXPECT_EQ(c.rendered.objects[0].model->name, first["type"].get<std::string>());
  }
}

// visible_fraction against an independent count: the id image of the rendered scene (one sample per pixel, at
// its centre) against each part rendered alone.
TEST(SynthScenes, EveryPartIsAtLeastSixtyPercentVisibleAsRecorded) {
  int hidden = 0;
  for (const SynthCase& c : SceneSet()) {
    SCOPED_TRACE(c.id + ", seed 7");
    SceneDescription all = c.rendered;
    all.settings.samplesPerPixel = 1;
    all.settings.shadows = false;
    const RenderOutput full = Render(BuildScene(all));
    for (size_t i = 0; i < PartCount(c); ++i) {
      const auto& inst = c.truth["instances"][i];
      const double recorded = inst["visible_fraction"].get<double>();
      EXPECT_GE(recorded, 0.6);
      EXPECT_LE(recorded, 1.0);
      SceneDescription alone = all;
      alone.objects = {c.rendered.objects[i]};
      const RenderOutput solo = Render(BuildScene(alone));
      int n = 0, seen = 0;
      for (int y = 0; y < solo.id.rows; ++y)
        for (int x = 0; x < solo.id.cols; ++x)
          if (solo.id.at<std::uint16_t>(y, x) == 2) {
            ++n;
            seen += full.id.at<std::uint16_t>(y, x) == 2 + static_cast<int>(i);
          }
      ASSERT_GT(n, 0);
      EXPECT_NEAR(static_cast<double>(seen) / n, recorded, 0.02) << "instance " << i;
      EXPECT_NEAR(inst["visible_px"].get<int>(), seen, 2 + 0.05 * seen) << "instance " << i;
      hidden += recorded < 1.0;
    }
  }
  EXPECT_GT(hidden, 0) << "no part of the set is partly hidden";
}

TEST(SynthScenes, NoTwoObjectsInterpenetrateAndTouchingPartsTouch) {
  int touching = 0, overlapping = 0;
  for (const SynthCase& c : SceneSet()) {
    SCOPED_TRACE(c.id + ", seed 7");
    const auto& objects = c.rendered.objects;
    for (size_t i = 0; i < objects.size(); ++i) {
      EXPECT_EQ(objects[i].position.z, 0.0);
      for (size_t j = i + 1; j < objects.size(); ++j)
        EXPECT_GT(ConvexSeparation(FootprintOf(objects[i]), FootprintOf(objects[j])), 0.0) << i << " and " << j;
    }
    for (size_t i = 0; i < PartCount(c); ++i) {
      const auto& inst = c.truth["instances"][i];
      if (!inst.contains("close_to")) continue;
      const size_t a = inst["close_to"].get<size_t>();
      if (inst["placement"] == "overlapping") {
        ++overlapping;
        continue;
      }
      ASSERT_EQ(inst["placement"], "touching");
      ++touching;
      const double gap = ConvexSeparation(FootprintOf(objects[i]), FootprintOf(objects[a]));
      EXPECT_LE(gap, 1e-3) << "instance " << i << " against " << a;
    }
    const auto& list = c.truth["instances"];
    const bool close =
        std::any_of(list.begin(), list.end(), [](const nlohmann::json& k) { return k.contains("close_to"); });
    EXPECT_EQ(c.truth["close"].get<bool>(), close);
  }
  EXPECT_GT(touching + overlapping, 0) << "no scene of the set puts a part close to another";
}

TEST(SynthScenes, DistractorsAreNotBankModels) {
  std::vector<Model> bank;
  for (const std::string& f : test::Bank()) bank.push_back(LoadModel(f));
  std::set<std::string> kinds;
  for (const SynthCase& c : SceneSet()) {
    SCOPED_TRACE(c.id + ", seed 7");
    const auto& list = c.truth["distractors"];
    for (size_t j = 0; j < list.size(); ++j) {
      const PlacedModel& d = c.rendered.objects[PartCount(c) + j];
      EXPECT_EQ(d.model->name, list[j]["name"].get<std::string>());
      kinds.insert(list[j]["kind"].get<std::string>());
      for (const Model& b : bank) {
        EXPECT_NE(d.model->name, b.name);
        EXPECT_NE(d.model->source, b.source) << b.name;
        EXPECT_FALSE(d.model->bounds.lo == b.bounds.lo && d.model->bounds.hi == b.bounds.hi) << b.name;
      }
    }
  }
  EXPECT_GE(kinds.size(), 2u);
  // A bank generated with the distractors' own seed moves them to another one.
  const SynthGenerator plain(SmallScenes());
  SynthOptions clash = SmallScenes();
  clash.randomBank = RandomBankOptions{plain.distractorBankSeed(), 2, false};
  EXPECT_NE(SynthGenerator(clash).distractorBankSeed(), plain.distractorBankSeed());
}

// The conditions file: a plain belt of the texture's mean albedo, max_instances, the stated uncertainty, and
// the perturbed camera and sun — off the true ones by the recorded errors.
TEST(SynthScenes, ConditionsStateAPlainBeltAndThePerturbedCapture) {
  for (const SynthCase& c : SceneSet()) {
    SCOPED_TRACE(c.id + ", seed 7");
    const nlohmann::json j = ParseJsonText(c.conditionsJson, c.id + ".conditions.json");
    EXPECT_EQ(j["search"]["max_instances"], 6);
    EXPECT_EQ(j["uncertainty"], ParseJsonText(R"({"camera_position_m": 0.003, "camera_angle_deg": 0.2,
                                                  "focal_rel": 0.003, "sun_angle_deg": 2})",
                                              "u"));
    const SceneDescription d =
        ParseSceneDescription(ReadJson(j, c.id, ""), {"search", "psf", "camera_response", "uncertainty"}, false);
    ASSERT_TRUE(d.ground.has_value());
    EXPECT_FALSE(d.ground->texture);
    ASSERT_TRUE(c.rendered.ground->texture);
    EXPECT_EQ(d.ground->material.albedo.x, c.truth["ground_albedo"].get<double>());
    EXPECT_NEAR(c.rendered.ground->texture->mean.x, c.truth["ground_albedo"].get<double>(), 1e-5);
    EXPECT_EQ(c.truth["belt_texture"]["type"], "noise");
    // The stated camera is the true one moved by the recorded shift (to the file's 10 µm rounding).
    const auto& p = c.truth["perturbation"];
    const Vec3 shift = ToVec3(p["camera_shift_m"]);
    EXPECT_LT(glm::length(d.camera.position - c.rendered.camera.position - shift), 2e-5);
    EXPECT_EQ(ToVec3(p["true_camera"]["position"]), c.rendered.camera.position);
    const Vec3 trueAxis = glm::normalize(c.rendered.camera.lookAt - c.rendered.camera.position);
    const Vec3 statedAxis = glm::normalize(d.camera.lookAt - d.camera.position);
    const double axisTurn = Degrees(std::acos(std::clamp(glm::dot(trueAxis, statedAxis), -1.0, 1.0)));
    EXPECT_LE(axisTurn, p["camera_angle_deg"].get<double>() + 5e-3);
    const double f = 0.5 * 160 / std::tan(0.5 * Radians(*d.camera.hfov_deg));
    const double f0 = 0.5 * 160 / std::tan(0.5 * Radians(*c.rendered.camera.hfov_deg));
    EXPECT_NEAR(f / f0, p["focal_factor"].get<double>(), 1e-6);
    const double sunTurn =
        Degrees(std::acos(std::clamp(glm::dot(d.sun->dirToSun, c.rendered.sun->dirToSun), -1.0, 1.0)));
    EXPECT_NEAR(sunTurn, p["sun_angle_deg"].get<double>(), 2e-3);
    // The conditions carried by the case are what the file says, value for value.
    const std::vector<std::string> diff = test::SceneDifferences(d, c.conditions);
    EXPECT_TRUE(diff.empty()) << diff.front();
  }
}

// Lens distortion: drawn for a share of the cases, in the ranges, the same in the render and the conditions,
// and recorded in the truth.
TEST(SynthScenes, LensDistortionIsDrawnAndRecorded) {
  int distorted = 0;
  for (const SynthCase& c : SceneSet()) {
    SCOPED_TRACE(c.id + ", seed 7");
    const auto& d = c.rendered.camera.distortion;
    ASSERT_EQ(d.has_value(), c.truth.contains("distortion"));
    ASSERT_EQ(c.conditions.camera.distortion.has_value(), d.has_value());
    if (!d) continue;
    ++distorted;
    const auto& t = c.truth["distortion"];
    EXPECT_EQ(t["k1"].get<double>(), d->k1);
    EXPECT_EQ(t["k2"].get<double>(), d->k2);
    EXPECT_EQ(t["p1"].get<double>(), d->p1);
    EXPECT_EQ(t["p2"].get<double>(), d->p2);
    EXPECT_EQ(t["k3"].get<double>(), 0.0);
    EXPECT_EQ(c.conditions.camera.distortion->k1, d->k1);
    EXPECT_EQ(c.conditions.camera.distortion->p2, d->p2);
    EXPECT_GE(d->k1, -0.25);
    EXPECT_LE(d->k1, 0.15);
    EXPECT_LE(std::fabs(d->k2), 0.05);
    EXPECT_LE(std::fabs(d->p1), 0.002);
    EXPECT_LE(std::fabs(d->p2), 0.002);
  }
  EXPECT_GT(distorted, 0);
  EXPECT_LT(distorted, 8);
}

// JPEG photos: written under the name the truth and the index give, readable, close to the photo.
TEST(SynthScenes, JpegPhotosAreWrittenAndReadBack) {
  const test::TempDir tmp("synth_scenes");
  int jpegs = 0;
  for (const SynthCase& c : SceneSet()) {
    SCOPED_TRACE(c.id + ", seed 7");
    EXPECT_EQ(c.truth["photo"].get<std::string>(), c.photoFile);
    WriteCase(c, tmp.path().string());
    if (c.jpegQuality == 0) {
      EXPECT_EQ(c.photoFile, c.id + ".png");
      continue;
    }
    ++jpegs;
    EXPECT_EQ(c.photoFile, c.id + ".jpg");
    EXPECT_GE(c.jpegQuality, 80);
    EXPECT_LE(c.jpegQuality, 95);
    EXPECT_EQ(c.truth["jpeg_quality"].get<int>(), c.jpegQuality);
    EXPECT_FALSE(std::filesystem::exists(tmp.path() / (c.id + ".png")));
    int bits = 0;
    const cv::Mat back = ReadImage((tmp.path() / c.photoFile).string(), &bits);
    EXPECT_EQ(bits, 8);
    ASSERT_EQ(back.size(), c.photo.size());
    cv::Mat photo;
    c.photo.convertTo(photo, CV_32F);
    EXPECT_LT(cv::norm(photo, back, cv::NORM_L1) / static_cast<double>(photo.total() * 3), 4.0);
  }
  EXPECT_GT(jpegs, 0);
  EXPECT_LT(jpegs, 8);
}

}  // namespace
}  // namespace etalon
