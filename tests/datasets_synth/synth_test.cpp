#include "etalon/datasets_synth/synth.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "datasets_synth/support/small_options.h"
#include "etalon/core/colour.h"
#include "etalon/core/datetime.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/photo_chain.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "support/image_compare.h"
#include "support/scene_compare.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

using test::SameBits;
using test::Small;

// The small set, generated once (other tests reuse it).
const std::vector<SynthCase>& SmallSet() {
  static const std::vector<SynthCase> set = [] {
    SynthOptions o = Small();
    o.keepClean = true;
    o.threads = 2;
    return GenerateSet(o);
  }();
  return set;
}

// The case's conditions file as JSON.
nlohmann::json ConditionsFile(const SynthCase& c) { return ParseJsonText(c.conditionsJson, c.id + ".conditions.json"); }

SceneDescription ParseConditions(const SynthCase& c) {
  const nlohmann::json j = ConditionsFile(c);
  return ParseSceneDescription(ReadJson(j, c.id + ".conditions.json", ""), {"search", "psf", "camera_response"},
                               /*allowObjects=*/false);
}

TEST(Synth, CaseIdsAndKinds) {
  const SynthOptions o = Small();
  EXPECT_EQ(CaseCount(o), 11);
  EXPECT_EQ(CaseId(o, 0), "part_00000");
  EXPECT_EQ(CaseId(o, 7), "part_00007");
  EXPECT_EQ(CaseId(o, 8), "empty_00000");
  EXPECT_EQ(CaseId(o, 10), "empty_00002");
  const auto& set = SmallSet();
  ASSERT_EQ(set.size(), 11u);
  for (size_t i = 0; i < set.size(); ++i) {
    EXPECT_EQ(set[i].index, static_cast<int>(i));
    EXPECT_EQ(set[i].id, CaseId(o, static_cast<int>(i)));
    EXPECT_EQ(set[i].truth["object_free"].get<bool>(), i >= 8);
    EXPECT_EQ(set[i].photo.type(), CV_8UC3);
    EXPECT_EQ(set[i].photo.cols, 160);
    EXPECT_EQ(set[i].photo.rows, 120);
  }
}

TEST(Synth, BitIdenticalWhateverTheThreadCountAndOrder) {
  const auto& reference = SmallSet();  // 2 threads, all cases in parallel
  SynthOptions o = Small();
  o.keepClean = true;
  o.threads = 1;
  const std::vector<SynthCase> serial = GenerateSet(o);
  ASSERT_EQ(serial.size(), reference.size());
  for (size_t i = 0; i < serial.size(); ++i) {
    EXPECT_TRUE(SameBits(serial[i].photo, reference[i].photo)) << serial[i].id;
    EXPECT_EQ(serial[i].conditionsJson, reference[i].conditionsJson);
    EXPECT_EQ(serial[i].truth.dump(), reference[i].truth.dump());
  }
  // One case alone, in reverse order, and with other counts: the same bytes (a case depends on its own
  // kind and number only).
  o.threads = 0;
  for (int i : {10, 5, 0}) {
    const SynthCase c = GenerateCase(o, i);
    EXPECT_TRUE(SameBits(c.photo, reference[static_cast<size_t>(i)].photo)) << c.id;
  }
  SynthOptions fewer = o;
  fewer.count = 2;
  fewer.objectFree = 1;
  EXPECT_TRUE(SameBits(GenerateCase(fewer, 1).photo, reference[1].photo));
  EXPECT_TRUE(SameBits(GenerateCase(fewer, 2).photo, reference[8].photo));  // empty_00000 in both sets
  // Another seed: another photo.
  SynthOptions other = o;
  other.seed = 8;
  EXPECT_FALSE(SameBits(GenerateCase(other, 0).photo, reference[0].photo));
}

TEST(Synth, ConditionsAreARecognizeConditionsFile) {
  for (const SynthCase& c : SmallSet()) {
    SCOPED_TRACE(c.id);
    EXPECT_FALSE(ConditionsFile(c).contains("objects"));
    EXPECT_FALSE(ConditionsFile(c).contains("psf"));  // the recogniser must estimate it
    ASSERT_TRUE(ConditionsFile(c).contains("search"));
    EXPECT_EQ(ConditionsFile(c)["search"]["azimuth_step_deg"].get<double>(), 5.0);
    SceneDescription d;
    ASSERT_NO_THROW(d = ParseConditions(c));
    // The values the photo was rendered from are what the file says, bit for bit.
    const std::vector<std::string> diff = test::SceneDifferences(d, c.conditions);
    EXPECT_TRUE(diff.empty()) << diff.front();
    EXPECT_EQ(d.camera.width, 160);
    EXPECT_EQ(d.camera.height, 120);
    ASSERT_TRUE(d.sun.has_value());
    ASSERT_TRUE(d.diffuseRatio.has_value());
    ASSERT_TRUE(d.ground.has_value());
    EXPECT_EQ(*d.diffuseRatio, c.truth["diffuse_ratio"].get<double>());
    EXPECT_EQ(d.tau0, c.truth["tau0"].get<double>());
    EXPECT_EQ(d.ground->height, 0.0);
    EXPECT_EQ(d.ground->material.albedo.r, c.truth["ground_albedo"].get<double>());
    EXPECT_DOUBLE_EQ(d.sun->elevation_deg, c.truth["sun_elevation_deg"].get<double>());
    EXPECT_DOUBLE_EQ(d.sun->azimuth_deg, c.truth["sun_azimuth_deg"].get<double>());
    const bool placeTime = c.truth["sun_given_as"] == "place_time";
    EXPECT_EQ(ConditionsFile(c)["sun"].contains("time"), placeTime);
    EXPECT_EQ(ConditionsFile(c)["sun"].contains("elevation_deg"), !placeTime);
  }
}

TEST(Synth, SunGivenBothWays) {
  SynthOptions o = Small();
  o.count = 4;
  o.objectFree = 0;
  o.width = 64;
  o.height = 48;
  o.supersample = 1;
  o.placeTimeSunFraction = 1.0;
  for (int i = 0; i < 4; ++i) {
    const SynthCase c = GenerateCase(o, i);
    const nlohmann::json sun = ConditionsFile(c)["sun"];
    ASSERT_TRUE(sun.contains("latitude_deg") && sun.contains("longitude_deg") && sun.contains("time")) << sun.dump();
    EXPECT_NO_THROW(ParseIso8601(sun["time"].get<std::string>()));
    const std::string t = sun["time"].get<std::string>();
    EXPECT_TRUE(t.back() != 'Z' && (t[t.size() - 6] == '+' || t[t.size() - 6] == '-')) << t;  // local time + offset
    const double h = c.truth["sun_elevation_deg"].get<double>();
    EXPECT_GE(h, 15.0 - 0.01);
    EXPECT_LE(h, 75.0 + 0.01);
  }
  o.placeTimeSunFraction = 0.0;
  const SynthCase c = GenerateCase(o, 0);
  EXPECT_TRUE(ConditionsFile(c)["sun"].contains("azimuth_deg"));
  EXPECT_TRUE(ConditionsFile(c)["sun"].contains("elevation_deg"));
}

TEST(Synth, TruthPositionIsTheProjectionOfTheWorldPosition) {
  for (const SynthCase& c : SmallSet()) {
    if (c.truth["object_free"].get<bool>()) continue;
    SCOPED_TRACE(c.id);
    const SceneDescription d = ParseConditions(c);
    const Camera cam(d.camera);
    const auto& w = c.truth["position_world"];
    const Vec3 X(w[0].get<double>(), w[1].get<double>(), w[2].get<double>());
    EXPECT_EQ(X.z, 0.0);  // on the belt
    const auto px = cam.Project(X);
    ASSERT_TRUE(px.has_value());
    EXPECT_DOUBLE_EQ(px->x, c.truth["position_px"][0].get<double>());
    EXPECT_DOUBLE_EQ(px->y, c.truth["position_px"][1].get<double>());
    const double margin = 0.05 * 120;
    EXPECT_GE(px->x, margin);
    EXPECT_LE(px->x, 159 - margin);
    EXPECT_GE(px->y, margin);
    EXPECT_LE(px->y, 119 - margin);
    const double az = c.truth["azimuth_deg"].get<double>();
    EXPECT_GE(az, 0.0);
    EXPECT_LT(az, 360.0);
  }
}

TEST(Synth, PartIsVisibleInTheIdImageOfItsConditions) {
  for (const SynthCase& c : SmallSet()) {
    if (c.truth["object_free"].get<bool>()) continue;
    SCOPED_TRACE(c.id);
    // Render the id image independently: the conditions file plus the true model and pose.
    SceneDescription d = ParseConditions(c);
    PlacedModel pm;
    pm.model = std::make_shared<Model>(LoadModel(c.truth["model_file"].get<std::string>()));
    EXPECT_EQ(pm.model->name, c.truth["type"].get<std::string>());
    EXPECT_EQ(pm.model->symmetry_deg, c.truth["symmetry_deg"].get<double>());
    const auto& w = c.truth["position_world"];
    pm.position = Vec3(w[0].get<double>(), w[1].get<double>(), w[2].get<double>());
    pm.azimuth_deg = c.truth["azimuth_deg"].get<double>();
    d.objects.push_back(pm);
    d.settings.samplesPerPixel = 1;
    const Scene s = BuildScene(d);
    const RenderOutput r = Render(s);
    int n = 0, x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1;
    for (int y = 0; y < r.id.rows; ++y)
      for (int x = 0; x < r.id.cols; ++x)
        if (r.id.at<std::uint16_t>(y, x) == 2) {
          ++n;
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        }
    EXPECT_GE(n, 40);  // spans are 15–35 px at 160×120
    const int visible = c.truth["visible_px"].get<int>();
    EXPECT_NEAR(n, visible, 2 + 0.02 * visible);
    // Fully inside, off the border.
    EXPECT_GE(x0, 1);
    EXPECT_GE(y0, 1);
    EXPECT_LE(x1, 158);
    EXPECT_LE(y1, 118);
    const int span = std::max(x1 - x0 + 1, y1 - y0 + 1);
    EXPECT_GE(span, 0.5 * 60 * 0.25);
    EXPECT_LE(span, 1.1 * 140 * 0.25);
  }
}

TEST(Synth, RangesAreRespected) {
  const SynthOptions o = Small();
  for (const SynthCase& c : SmallSet()) {
    SCOPED_TRACE(c.id);
    const nlohmann::json& t = c.truth;
    EXPECT_GE(t["psf_sigma_px"].get<double>(), o.psfSigmaMin);
    EXPECT_LE(t["psf_sigma_px"].get<double>(), o.psfSigmaMax);
    EXPECT_GE(t["noise_sigma"].get<double>(), o.noiseMin);
    EXPECT_LE(t["noise_sigma"].get<double>(), o.noiseMax);
    EXPECT_GE(t["sun_elevation_deg"].get<double>(), 15.0 - 0.01);
    EXPECT_LE(t["sun_elevation_deg"].get<double>(), 75.0 + 0.01);
    EXPECT_GE(t["camera_tilt_deg"].get<double>(), 0.0);
    EXPECT_LE(t["camera_tilt_deg"].get<double>(), 60.0 + 0.01);  // drawn in [0, 60], then the eye is rounded
    EXPECT_GE(t["diffuse_ratio"].get<double>(), 0.1);
    EXPECT_LE(t["diffuse_ratio"].get<double>(), 0.4);
    EXPECT_GE(t["tau0"].get<double>(), 0.2);
    EXPECT_LE(t["tau0"].get<double>(), 0.5);
    EXPECT_GE(t["ground_albedo"].get<double>(), 0.2);
    EXPECT_LE(t["ground_albedo"].get<double>(), 0.5);
    const nlohmann::json cam = ConditionsFile(c)["camera"];
    const Vec3 eye(cam["position"][0].get<double>(), cam["position"][1].get<double>(),
                   cam["position"][2].get<double>());
    const Vec3 aim(cam["look_at"][0].get<double>(), cam["look_at"][1].get<double>(), cam["look_at"][2].get<double>());
    EXPECT_GE(glm::length(eye - aim), 0.4 - 1e-4);
    EXPECT_LE(glm::length(eye - aim), 0.8 + 1e-4);
    EXPECT_EQ(aim.z, 0.0);
    const double tilt = Degrees(std::acos((eye.z - aim.z) / glm::length(eye - aim)));
    EXPECT_NEAR(tilt, t["camera_tilt_deg"].get<double>(), 1e-9);
  }
}

TEST(Synth, NoiseIsWhatTheTruthSays) {
  for (const SynthCase& c : SmallSet()) {
    SCOPED_TRACE(c.id);
    ASSERT_EQ(c.clean.type(), CV_32FC3);
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int y = 0; y < c.photo.rows; ++y)
      for (int x = 0; x < c.photo.cols * 3; ++x) {
        const double e = c.clean.ptr<float>(y)[x];
        if (e < 12 || e > 243) continue;  // away from clipping
        const double r = c.photo.ptr<std::uint8_t>(y)[x] - e;
        sum += r, sum2 += r * r, ++n;
      }
    ASSERT_GT(n, 10000);
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    const double s = c.truth["noise_sigma"].get<double>();
    EXPECT_NEAR(mean, 0.0, 0.1);
    EXPECT_NEAR(sd, std::sqrt(s * s + 1.0 / 12.0), 0.04 * s + 0.02);  // + the quantisation step's 1/12
    // The grey image's noise: what the truth's noise_sigma_grey says.
    double g1 = 0, g2 = 0;
    int m = 0;
    for (int y = 0; y < c.photo.rows; ++y)
      for (int x = 0; x < c.photo.cols; ++x) {
        const cv::Vec3f e = c.clean.at<cv::Vec3f>(y, x);
        const cv::Vec3b p = c.photo.at<cv::Vec3b>(y, x);
        if (std::min({e[0], e[1], e[2]}) < 12 || std::max({e[0], e[1], e[2]}) > 243) continue;
        auto d = [&](int ch) { return static_cast<double>(p[ch]) - static_cast<double>(e[ch]); };
        const double r = 0.299 * d(0) + 0.587 * d(1) + 0.114 * d(2);
        g1 += r, g2 += r * r, ++m;
      }
    const double sg = c.truth["noise_sigma_grey"].get<double>();
    const double quant = (0.299 * 0.299 + 0.587 * 0.587 + 0.114 * 0.114) / 12.0;
    EXPECT_NEAR(std::sqrt(g2 / m - (g1 / m) * (g1 / m)), std::sqrt(sg * sg + quant), 0.05 * sg + 0.02);
  }
}

TEST(Synth, NoiseAndBlurChangeNothingElse) {
  SynthOptions a = Small();
  a.keepClean = true;
  a.psfSigmaMin = a.psfSigmaMax = 0.5;
  a.noiseMin = a.noiseMax = 1.0;
  SynthOptions b = a;
  b.noiseMin = b.noiseMax = 2.5;
  SynthOptions blurred = a;
  blurred.psfSigmaMin = blurred.psfSigmaMax = 2.5;
  for (int i : {0, 3}) {
    const SynthCase ca = GenerateCase(a, i), cb = GenerateCase(b, i), cc = GenerateCase(blurred, i);
    EXPECT_EQ(ca.truth["psf_sigma_px"].get<double>(), 0.5);
    EXPECT_EQ(cb.truth["noise_sigma"].get<double>(), 2.5);
    EXPECT_TRUE(SameBits(ca.clean, cb.clean));  // the noise level is drawn, but changes only the noise
    EXPECT_EQ(ConditionsFile(ca)["camera"].dump(), ConditionsFile(cc)["camera"].dump());
    EXPECT_EQ(ca.truth["position_px"].dump(), cc.truth["position_px"].dump());
    // A wider PSF: less gradient energy in the clean image.
    auto energy = [](const cv::Mat& m) {
      double e = 0;
      for (int y = 0; y < m.rows; ++y)
        for (int x = 3; x < m.cols * 3; ++x) {
          const double d = m.ptr<float>(y)[x] - m.ptr<float>(y)[x - 3];
          e += d * d;
        }
      return e;
    };
    EXPECT_LT(energy(cc.clean), 0.7 * energy(ca.clean));
  }
}

TEST(Synth, ObjectFreeCasesShowOnlyTheBelt) {
  for (const SynthCase& c : SmallSet()) {
    if (!c.truth["object_free"].get<bool>()) continue;
    SCOPED_TRACE(c.id);
    EXPECT_TRUE(c.truth["type"].is_null());
    EXPECT_FALSE(c.truth.contains("position_px"));
    const SceneDescription d = ParseConditions(c);
    EXPECT_TRUE(d.objects.empty());
    // A Lambert belt under a parallel sun and a uniform sky has one radiance: the clean photo is flat.
    for (int ch = 0; ch < 3; ++ch) {
      double lo = 1e9, hi = -1e9;
      for (int y = 0; y < c.clean.rows; ++y)
        for (int x = 0; x < c.clean.cols; ++x) {
          const double v = c.clean.at<cv::Vec3f>(y, x)[ch];
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
      EXPECT_LT(hi - lo, 0.01);
      EXPECT_GT(lo, 20.0);  // exposed, not black
    }
    cv::Scalar mean, sd;
    cv::meanStdDev(c.photo, mean, sd);
    const double s = c.truth["noise_sigma"].get<double>();
    EXPECT_NEAR(sd[1], std::sqrt(s * s + 1.0 / 12.0), 0.1 * s + 0.05);
  }
}

TEST(Synth, ExposureMapsThePartNearTheWhiteLevel) {
  for (const SynthCase& c : SmallSet()) {
    SCOPED_TRACE(c.id);
    // A surface of the part's albedo facing the sun (plus the full sky) maps to 200/255, within ±20 %.
    const SceneDescription d = ParseConditions(c);
    const double albedo = c.truth["object_free"].get<bool>()
                              ? -1
                              : LoadModel(c.truth["model_file"].get<std::string>()).materials[0].albedo.g;
    if (albedo > 0) {
      const double nominal = AutoExposure(MakeLighting(d)) * SrgbDecode(200.0 / 255.0) / albedo;
      EXPECT_GE(c.truth["exposure"].get<double>(), 0.8 * nominal * (1 - 1e-12));
      EXPECT_LE(c.truth["exposure"].get<double>(), 1.2 * nominal * (1 + 1e-12));
    }
    // Neither black nor blown out.
    double hi = 0;
    int clipped = 0;
    for (int y = 0; y < c.clean.rows; ++y)
      for (int x = 0; x < c.clean.cols; ++x) {
        const double v = c.clean.at<cv::Vec3f>(y, x)[1];
        hi = std::max(hi, v);
        clipped += v >= 254.5;
      }
    EXPECT_GT(hi, 60.0);
    EXPECT_LT(clipped, 0.01 * c.clean.total());
  }
}

using test::TempDir;

TEST(Synth, WriteCaseAndSet) {
  const TempDir tmp("synth");
  const SynthCase& c = SmallSet()[2];
  WriteCase(c, tmp.path().string());
  const auto base = tmp.path() / c.id;
  int depth = 0;
  const cv::Mat back = ReadImage(base.string() + ".png", &depth);
  EXPECT_EQ(depth, 8);
  ASSERT_EQ(back.size(), c.photo.size());
  cv::Mat back8;
  back.convertTo(back8, CV_8UC3);
  EXPECT_TRUE(SameBits(back8, c.photo));
  EXPECT_EQ(LoadJsonFile(base.string() + ".conditions.json"), ConditionsFile(c));
  EXPECT_EQ(LoadJsonFile(base.string() + ".truth.json"), c.truth);
  // The file as written is a valid conditions file.
  EXPECT_NO_THROW(
      ParseSceneDescription(ReadJson(LoadJsonFile(base.string() + ".conditions.json"), "c", ""), {"search"}, false));

  SynthOptions o = Small();
  o.count = 2;
  o.objectFree = 1;
  o.width = 64;
  o.height = 48;
  o.supersample = 1;
  const auto dir = tmp.path() / "set";
  const nlohmann::json index = WriteSet(o, dir.string());
  EXPECT_EQ(LoadJsonFile((dir / "index.json").string()), index);
  ASSERT_EQ(index["cases"].size(), 3u);
  EXPECT_EQ(index["cases"][2]["id"], "empty_00000");
  EXPECT_EQ(index["cases"][2]["object_free"], true);
  EXPECT_EQ(index["models"].size(), 6u);
  for (const auto& e : index["cases"]) {
    for (const char* k : {"photo", "conditions", "truth"})
      EXPECT_TRUE(std::filesystem::is_regular_file(dir / e[k].get<std::string>())) << e.dump();
  }
  // Nothing but the cases and the index (no temporaries left behind).
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    EXPECT_NE(f.path().filename().string()[0], '.') << f.path();
    ++files;
  }
  EXPECT_EQ(files, 3 * 3 + 1);
  // And the set written equals the cases generated one by one.
  const SynthCase one = GenerateCase(o, 1);
  cv::Mat p;
  ReadImage((dir / "part_00001.png").string()).convertTo(p, CV_8UC3);
  EXPECT_TRUE(SameBits(p, one.photo));
}

TEST(Synth, BadOptionsAreInputErrors) {
  auto expectBad = [](const SynthOptions& o, const std::string& path) {
    try {
      ValidateSynthOptions(o);
      ADD_FAILURE() << "accepted; expected an error at " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(e.jsonPath(), path) << e.what();
    }
  };
  SynthOptions o = Small();
  EXPECT_NO_THROW(ValidateSynthOptions(o));
  o.count = -1;
  expectBad(o, "count");
  o = Small(), o.objectFree = -3, expectBad(o, "object_free");
  o = Small(), o.width = 10, expectBad(o, "width");
  o = Small(), o.height = 100000, expectBad(o, "height");
  o = Small(), o.psfSigmaMin = 3, o.psfSigmaMax = 1, expectBad(o, "psf_sigma_min");
  o = Small(), o.noiseMin = -1, expectBad(o, "noise_min");
  o = Small(), o.supersample = 0, expectBad(o, "supersample");
  o = Small(), o.sunElevationMax_deg = 95, expectBad(o, "sun_elevation_max_deg");
  o = Small(), o.placeTimeSunFraction = 1.5, expectBad(o, "place_time_sun_fraction");
  o = Small();
  o.modelFiles = {std::string(ETALON_SOURCE_DIR) + "/models/parts/no_such_part.json"};
  EXPECT_THROW(SynthGenerator{o}, InputError);
  EXPECT_THROW(GenerateCase(o, 0), InputError);
}

TEST(Synth, DefaultBankIsTheModelsDirectory) {
  SynthOptions o;
  const auto files = ResolveModelFiles(o);
  ASSERT_GE(files.size(), 6u);  // the book's cube, cone, prism, sphere, and the bracket and flange
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
  EXPECT_TRUE(std::any_of(files.begin(), files.end(),
                          [](const std::string& f) { return std::filesystem::path(f).filename() == "cube.json"; }));
}

}  // namespace
}  // namespace etalon
