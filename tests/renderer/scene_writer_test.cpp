// The scene writer (renderer/src/scene_writer.cpp): ParseSceneDescription of what it writes gives back the
// description field by field, doubles bit for bit — for random descriptions covering every key (a seeded
// property test), for every bundled scene, and for the forms it keeps (sun, model files, inline models,
// textures, extended lights).
#include "etalon/renderer/scene_writer.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/core/rng.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/texture.h"
#include "support/scene_compare.h"
#include "support/scene_json.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;
using test::SceneDifferences;
using test::SceneFromText;
using test::TempDir;

// Written to `dir`/name and read back from there.
SceneDescription WrittenAndRead(const SceneDescription& d, const fs::path& dir, const std::string& name) {
  const std::string file = (dir / name).string();
  WriteSceneDescription(file, d);
  return LoadSceneDescription(file);
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "\n  " + x;
  return s;
}

const std::string kPart = std::string(ETALON_SOURCE_DIR) + "/models/parts/cube.json";

// Random values covering every key the parser reads, each drawn in its valid range, at full precision.
class RandomScene {
 public:
  RandomScene(std::uint64_t seed, const fs::path& imageDir) : rng_(seed), imageDir_(imageDir) {}

  SceneDescription Draw() {
    SceneDescription d;
    d.camera = Camera();
    if (Coin()) d.optics = Optics();
    if (rng_.Uniform() < 0.9) d.sun = Sun();
    if (Coin()) d.diffuseRatio = rng_.Uniform(0, 2);
    if (Coin()) d.tau0 = rng_.Uniform(0, 5);
    if (Coin()) d.cieSkyType = rng_.UniformInt(1, 15);
    if (Coin()) d.skyTemperatureK = rng_.Uniform(1000, 100000);
    if (Coin()) d.cloudCover = rng_.Uniform();
    d.spectral = Coin();
    if (Coin()) d.sunTemperatureK = rng_.Uniform(1000, 100000);
    if (Coin()) d.clearSky.pressure_hpa = rng_.Uniform(1, 1100);
    if (Coin()) d.clearSky.ozone_cm = rng_.Uniform(0, 1);
    if (Coin()) d.clearSky.water_cm = rng_.Uniform(0, 10);
    if (Coin()) d.extinctionPerKm = Colour(0, 1000);
    if (Coin()) d.airlight = Colour(0, 5);
    if (Coin()) d.lengthUnit_m = rng_.Uniform(1e-3, 10);
    if (rng_.Uniform() < 0.15) {
      d.ground.reset();
    } else {
      d.ground = Ground();
      d.groundReflection = Coin();
    }
    for (int i = rng_.UniformInt(0, 3); i > 0; --i) d.lights.push_back(Light());
    d.settings = Settings();
    for (int i = rng_.UniformInt(0, 2); i > 0; --i) d.clouds.push_back(CloudValue());
    for (int i = rng_.UniformInt(0, 3); i > 0; --i) d.objects.push_back(Object());
    return d;
  }

 private:
  bool Coin() { return rng_.Uniform() < 0.5; }
  Vec3 V(double lo, double hi) { return {rng_.Uniform(lo, hi), rng_.Uniform(lo, hi), rng_.Uniform(lo, hi)}; }
  // Grey half of the time (written as one number), sometimes with a negative zero.
  Rgb Colour(double lo, double hi) {
    if (Coin()) return Rgb(rng_.Uniform(lo, hi));
    Rgb c = V(lo, hi);
    if (lo == 0 && rng_.Uniform() < 0.2) c.g = -0.0;
    return c;
  }

  CameraSpec Camera() {
    CameraSpec c;
    c.position = V(-100, 100);
    c.lookAt = c.position + V(-10, 10) + Vec3(0, 0, -20);
    c.up = Coin() ? Vec3(0, 0, 1) : V(-1, 1) + Vec3(0, 0, 2);
    c.width = rng_.UniformInt(1, 4000);
    c.height = rng_.UniformInt(1, 4000);
    const int model = rng_.UniformInt(0, 3);
    if (model == 1) {
      c.model = CameraModel::kOrthographic;
      c.viewWidth_m = rng_.Uniform(0.1, 100);
      return c;
    }
    if (model == 2) {
      c.model = CameraModel::kPushbroom;
      c.lineSpacing_m = rng_.Uniform(0.01, 3);
    }
    if (model == 3) c.model = CameraModel::kPanoramic;
    if (Coin()) {
      c.hfov_deg = rng_.Uniform(1, 179);
    } else {
      c.focalLength_mm = rng_.Uniform(1, 500);
      c.pixelPitch_um = rng_.Uniform(0.5, 20);
    }
    if (model == 0 && Coin()) c.distortion = Distortion(c);
    return c;
  }

  // A lens for the perspective camera c, scaled to its field (r_c: the normalised corner radius), some terms
  // left at 0 (not written as absent: the writer writes all five); none when the draw is no lens over c's
  // image (a wide view).
  std::optional<LensDistortion> Distortion(const CameraSpec& c) {
    const double rc = 0.5 * std::hypot(c.width, c.height) / etalon::Camera(c).focal_px();
    auto term = [&](double scale, int power) {
      return Coin() ? rng_.Uniform(-scale, scale) / std::pow(rc, power) : 0.0;
    };
    LensDistortion d;
    d.k1 = term(0.2, 2);
    d.k2 = term(0.05, 4);
    d.p1 = term(0.005, 1);
    d.p2 = term(0.005, 1);
    d.k3 = term(0.01, 6);
    CameraSpec withLens = c;
    withLens.distortion = d;
    if (!CameraDistortionProblem(withLens).empty()) return std::nullopt;
    return d;
  }

  CameraOptics Optics() {
    CameraOptics o;
    if (Coin()) o.fNumber = rng_.Uniform(0.5, 64);
    if (Coin()) o.transmittance = rng_.Uniform(0.1, 1);
    if (Coin()) o.exposure_s = rng_.Uniform(0, 2);
    o.cos4 = Coin();
    if (Coin()) o.vignetting = rng_.Uniform(0, 0.99);
    return o;
  }

  SunSpec Sun() {
    switch (rng_.UniformInt(0, 2)) {
      case 0:
        return SunFromAngles(rng_.Uniform(-720, 720), rng_.Uniform(-90, 90));
      case 1:
        return SunFromDirection(V(-3, 3) + Vec3(0, 0, 0.1));
      default: {
        SunObserver o;
        o.latitude_deg = rng_.Uniform(-90, 90);
        o.longitude_deg = rng_.Uniform(-180, 180);
        if (Coin()) o.elevation_m = rng_.Uniform(-400, 8000);
        if (Coin()) o.pressure_hpa = rng_.Uniform(0, 1100);
        if (Coin()) o.temperature_c = rng_.Uniform(-40, 45);
        const int offset = rng_.UniformInt(-12, 14);
        const std::string zone = offset == 0 && Coin() ? "Z" : fmt::format("{:+03d}:{:02d}", offset, 0);
        const std::string time =
            fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:03d}{}", rng_.UniformInt(1900, 2100),
                        rng_.UniformInt(1, 12), rng_.UniformInt(1, 28), rng_.UniformInt(0, 23), rng_.UniformInt(0, 59),
                        rng_.UniformInt(0, 59), rng_.UniformInt(0, 999), zone);
        return SunFromPlaceAndTime(o, time);
      }
    }
  }

  // A ground texture as the parser makes it (its source kept): checker, noise or image, maybe with a bump.
  std::shared_ptr<const Texture> GroundTexture(const Rgb& albedo) {
    nlohmann::json t;
    const int type = rng_.UniformInt(0, 2);
    if (type == 0) t = {{"type", "checker"}, {"size", rng_.Uniform(0.1, 5)}, {"albedo2", rng_.Uniform()}};
    if (type == 1)
      t = {{"type", "noise"},
           {"size", {rng_.Uniform(0.1, 5), rng_.Uniform(0.1, 5)}},
           {"albedo", rng_.Uniform()},
           {"albedo2", rng_.Uniform()},
           {"seed", rng_.UniformInt(0, 1000)},
           {"octaves", rng_.UniformInt(1, 8)}};
    if (type == 2)
      t = {{"type", "image"},
           {"image", "tile.png"},
           {"georef",
            {{"corner", {rng_.Uniform(-50, 0), rng_.Uniform(0, 50)}}, {"pixel_size_m", rng_.Uniform(0.1, 2)}}}};
    if (type != 2) t["rotate_deg"] = rng_.Uniform(0, 90);
    if (Coin()) t["bump"] = {{"type", "noise"}, {"height", rng_.Uniform(0, 0.1)}, {"size", rng_.Uniform(0.1, 1)}};
    // Read as from a file in imageDir_, whose "tile.png" it names.
    return ParseTexture(ReadJson(t, (imageDir_ / "ground.json").string(), "ground.texture"), true, albedo);
  }

  etalon::Ground Ground() {
    etalon::Ground g;
    g.height = rng_.Uniform(-10, 10);
    g.material.albedo = Colour(0, 1);
    if (Coin()) g.material.specular = rng_.Uniform(0, 1);
    if (Coin()) g.material.shininess = rng_.Uniform(1, 200);
    if (Coin()) g.material.retro = rng_.Uniform(0, 1);
    if (Coin()) g.material.retroExponent = rng_.Uniform(1, 50);
    if (Coin()) g.material.mirror = rng_.Uniform(0, 0.5);
    if (Coin()) g.material.transparency = rng_.Uniform(0, 0.5);
    if (Coin()) g.material.ior = rng_.Uniform(1, 3);
    if (Coin()) g.material.absorption = Colour(0, 3);
    g.material.fresnel = static_cast<Fresnel>(rng_.UniformInt(0, 2));
    if (Coin()) g.texture = GroundTexture(g.material.albedo);
    return g;
  }

  PointLight Light() {
    PointLight l;
    l.position = V(-50, 50);
    if (Coin()) l.intensity = Colour(0, 1000);
    if (Coin()) l.axis = glm::normalize(V(-1, 1) + Vec3(0, 0, -1.5));  // as the parser stores a given axis
    if (Coin()) l.exponent = rng_.Uniform(0, 20);
    return l;
  }

  RenderSettings Settings() {
    RenderSettings s;
    s.shadows = Coin();
    if (Coin()) {
      const int n = rng_.UniformInt(1, 32);
      s.samplesPerPixel = n * n;
    }
    if (Coin()) s.exposure = rng_.Uniform(0.01, 10);
    if (Coin()) {
      ResponseCurve c;
      c.kind = static_cast<ResponseCurve::Kind>(rng_.UniformInt(0, 3));
      if (c.kind == ResponseCurve::Kind::kGamma) c.gamma = rng_.Uniform(0.1, 10);
      if (c.kind == ResponseCurve::Kind::kFilm) {
        if (Coin()) c.dFog = rng_.Uniform(0, 1);
        if (Coin()) c.dMax = rng_.Uniform(1.5, 10);
        if (Coin()) c.filmGamma = rng_.Uniform(0.01, 10);
        if (Coin()) c.lgHMid = rng_.Uniform(-20, 20);
      }
      s.response = c;
    }
    if (Coin()) s.maxDepth = rng_.UniformInt(0, 64);
    if (Coin()) s.minWeight = rng_.Uniform(0, 1);
    return s;
  }

  Cloud CloudValue() {
    Cloud c;
    for (int i = rng_.UniformInt(1, 3); i > 0; --i) c.ellipsoids.push_back({V(-100, 100), V(0.5, 20)});
    if (Coin()) c.albedo = Colour(0, 1);
    if (Coin()) c.textureShare = rng_.Uniform(0, 1);
    if (Coin()) c.terms = rng_.UniformInt(1, 12);
    if (Coin()) c.frequency = rng_.Uniform(0.01, 5);
    c.contrast = rng_.Uniform(1.0, 5.0);  // >= the amplitude sum / terms for any number of terms
    if (Coin()) c.thresholdCentre = rng_.Uniform(-1, 1);
    if (Coin()) c.thresholdEdge = rng_.Uniform(-1, 1);
    if (Coin()) c.range = rng_.Uniform(0.01, 2);
    return c;
  }

  PlacedModel Object() {
    PlacedModel pm;
    if (Coin()) {
      pm.model = std::make_shared<const Model>(LoadModel(kPart));
    } else {
      // Inline, without a name (it comes from the file name), with a textured material whose image is
      // named relative to the file.
      const nlohmann::json m = {
          {"symmetry_deg", rng_.Uniform(0, 360)},
          {"material",
           {{"albedo", rng_.Uniform()},
            {"texture", {{"type", "image"}, {"image", "tile.png"}, {"size", rng_.Uniform(0.1, 1)}}}}},
          {"csg",
           {{"difference",
             {{{"sphere", {{"radius", rng_.Uniform(0.5, 1)}}}},
              {{"box", {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}}}, {"material", {{"specular", 0.5}}}}}}}}};
      pm.model = std::make_shared<const Model>(ParseModel(ReadJson(m, (imageDir_ / "inline.json").string(), "")));
    }
    pm.position = V(-10, 10);
    if (Coin()) pm.azimuth_deg = rng_.Uniform(-360, 360);
    return pm;
  }

  Rng rng_;
  fs::path imageDir_;
};

void WriteTile(const fs::path& file) {
  cv::Mat tile(4, 6, CV_8UC3);
  cv::randu(tile, 0, 255);
  WriteImage(file.string(), tile);
}

TEST(SceneWriter, RandomDescriptionsRoundTripExactly) {
  constexpr std::uint64_t kSeed = 20260415;
  TempDir tmp("random");
  // The description's files live in one directory, the written file in another (paths are rebased).
  const fs::path src = tmp.path() / "src", out = tmp.path() / "out" / "deeper";
  fs::create_directories(src);
  fs::create_directories(out);
  WriteTile(src / "tile.png");
  RandomScene gen(kSeed, src);
  int distorted = 0;
  for (int i = 0; i < 300; ++i) {
    SCOPED_TRACE(fmt::format("seed {}, description {}", kSeed, i));
    const SceneDescription d = gen.Draw();
    distorted += d.camera.distortion.has_value();
    const SceneDescription back = WrittenAndRead(d, out, "scene.json");
    const std::vector<std::string> diff = SceneDifferences(d, back);
    ASSERT_TRUE(diff.empty()) << "differences:" << Join(diff) << "\nwritten:\n" << SceneDescriptionToJson(d);
    // Written again from what was read: the same text (the writer is a function of the values).
    EXPECT_EQ(SceneDescriptionToJson(back), SceneDescriptionToJson(d));
  }
  EXPECT_GT(distorted, 10) << "too few cameras with a lens distortion drawn";
}

TEST(SceneWriter, EveryBundledSceneRoundTrips) {
  TempDir tmp("bundled");
  int scenes = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(ETALON_SOURCE_DIR) / "models" / "scenes")) {
    if (!e.is_regular_file() || e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    if (!LoadJsonFile(e.path().string()).contains("camera")) continue;  // a model file that scenes use
    const SceneDescription d = LoadSceneDescription(e.path().string());
    for (const fs::path& dir : {tmp.path(), e.path().parent_path()}) {
      const std::string file = (dir / ".scene_writer_test.json").string();
      WriteSceneDescription(file, d);
      const SceneDescription back = LoadSceneDescription(file);
      fs::remove(file);
      const std::vector<std::string> diff = SceneDifferences(d, back);
      EXPECT_TRUE(diff.empty()) << "written to " << dir << ", differences:" << Join(diff);
    }
    ++scenes;
  }
  EXPECT_GE(scenes, 30);
}

TEST(SceneWriter, KeepsThePlaceAndTimeOfTheSun) {
  const std::string text = R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 64, "height": 48,
      "hfov_deg": 40}, "sun": {"latitude_deg": 55.75, "longitude_deg": 37.62, "time": "2024-06-21T12:00:00+03:00",
      "elevation_m": 150}})";
  const SceneDescription d = SceneFromText(text, "s.json");
  const nlohmann::json w = ParseJsonText(SceneDescriptionToJson(d), "w.json");
  EXPECT_EQ(w["sun"], ParseJsonText(R"({"latitude_deg": 55.75, "longitude_deg": 37.62,
      "time": "2024-06-21T12:00:00+03:00", "elevation_m": 150.0})",
                                    "e.json"));
  const nlohmann::json dir = ParseJsonText(
      SceneDescriptionToJson(SceneFromText(
          R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 8, "height": 8, "hfov_deg": 40},
              "sun": {"direction": [1, 2, 3]}})",
          "s.json")),
      "w.json");
  EXPECT_EQ(dir["sun"], ParseJsonText(R"({"direction": [1.0, 2.0, 3.0]})", "e.json"));
}

TEST(SceneWriter, WritesDefaultsOnlyWhereRequired) {
  SceneDescription d;
  d.camera.hfov_deg = 50;
  const nlohmann::json w = ParseJsonText(SceneDescriptionToJson(d), "w.json");
  const nlohmann::json expected = ParseJsonText(R"({
      "camera": {"position": [0.0, 0.0, 10.0], "look_at": [0.0, 0.0, 0.0], "up": [0.0, 0.0, 1.0], "width": 640,
                 "height": 480, "hfov_deg": 50.0},
      "ground": {"height": 0.0, "albedo": 0.7}})",
                                                "e.json");
  EXPECT_EQ(w, expected);
}

// camera.distortion is written with all five coefficients (an absent key reads as 0, so a written file reads
// back as the same lens), and a camera without one is written without it.
TEST(SceneWriter, WritesTheLensDistortionWithEveryCoefficient) {
  SceneDescription d;
  d.camera.hfov_deg = 50;
  d.camera.distortion = LensDistortion{-0.21, 0.0, 0.0013, -0.0, 0.004};
  const nlohmann::json w = ParseJsonText(SceneDescriptionToJson(d), "w.json");
  EXPECT_EQ(w["camera"]["distortion"],
            ParseJsonText(R"({"k1": -0.21, "k2": 0.0, "p1": 0.0013, "p2": -0.0, "k3": 0.004})", "e.json"));
  TempDir tmp("distortion");
  const SceneDescription back = WrittenAndRead(d, tmp.path(), "scene.json");
  const std::vector<std::string> diff = SceneDifferences(d, back);
  EXPECT_TRUE(diff.empty()) << Join(diff);
  d.camera.distortion.reset();
  EXPECT_FALSE(ParseJsonText(SceneDescriptionToJson(d), "w.json")["camera"].contains("distortion"));
}

TEST(SceneWriter, ModelFilesAreWrittenRelativeToTheFileOrAbsolute) {
  TempDir tmp("paths");
  SceneDescription d;
  d.camera.hfov_deg = 50;
  d.objects.push_back({std::make_shared<const Model>(LoadModel(kPart)), Vec3(1, 2, 0), 30});
  SceneWriteOptions o;
  o.directory = (tmp.path() / "a").string();
  const nlohmann::json rel = ParseJsonText(SceneDescriptionToJson(d, o), "w.json");
  EXPECT_EQ(rel["objects"][0]["model"].get<std::string>(),
            fs::absolute(kPart).lexically_normal().lexically_relative(fs::absolute(o.directory)).string());
  const nlohmann::json abs = ParseJsonText(SceneDescriptionToJson(d), "w.json");
  EXPECT_EQ(abs["objects"][0]["model"].get<std::string>(), fs::absolute(kPart).lexically_normal().string());
  EXPECT_EQ(abs["objects"][0]["azimuth_deg"].get<double>(), 30.0);
}

TEST(SceneWriter, InlineModelsAreWrittenAsParsedWithTheirName) {
  const std::string text = R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 8, "height": 8,
      "hfov_deg": 40}, "objects": [{"model": {"csg": {"sphere": {"radius": 0.5}}}}]})";
  const SceneDescription d = SceneFromText(text, "dir/named_after_me.json");
  const nlohmann::json w = ParseJsonText(SceneDescriptionToJson(d), "w.json");
  EXPECT_EQ(w["objects"][0]["model"],
            ParseJsonText(R"({"name": "named_after_me", "csg": {"sphere": {"radius": 0.5}}})", "e.json"));
  // Read back from a file of another name: the name stays.
  EXPECT_EQ(SceneFromText(SceneDescriptionToJson(d), "other.json").objects[0].model->name, "named_after_me");
}

TEST(SceneWriter, ExtendedSourcesAreWrittenAsTheirPoints) {
  const std::string text = R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 8, "height": 8,
      "hfov_deg": 40}, "lights": [{"position": [0, 0, 3], "intensity": [90, 60, 30], "axis": [0.3, 0.1, -1],
      "exponent": 2, "shape": {"disc": {"radius": 0.4}}, "samples": 7}]})";
  const SceneDescription d = SceneFromText(text, "s.json");
  ASSERT_EQ(d.lights.size(), 7u);
  const std::string written = SceneDescriptionToJson(d);
  EXPECT_EQ(ParseJsonText(written, "w.json")["lights"].size(), 7u);
  const std::vector<std::string> diff = SceneDifferences(d, SceneFromText(written, "w.json"));
  EXPECT_TRUE(diff.empty()) << Join(diff);
}

TEST(SceneWriter, ExtraMembersAreWrittenBesideTheScene) {
  SceneDescription d;
  d.camera.hfov_deg = 50;
  SceneWriteOptions o;
  o.extraMembers = {{"_comment", "\"made by a test\""}, {"search", R"({"azimuth_step_deg": 2.5})"}};
  const nlohmann::json w = ParseJsonText(SceneDescriptionToJson(d, o), "w.json");
  EXPECT_EQ(w["_comment"], "made by a test");
  EXPECT_EQ(w["search"]["azimuth_step_deg"].get<double>(), 2.5);
}

}  // namespace
}  // namespace etalon
