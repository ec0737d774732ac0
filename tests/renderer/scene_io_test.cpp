// Model and scene parsing (renderer/src/scene_io.cpp, json_reader.cpp): the meaning of every construct of
// docs/file-formats.md, checked on its effect (a transformed point, an inherited material, a camera basis,
// a sun direction), and the InputError fields of bad input.
#include "etalon/renderer/scene_io.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include "etalon/core/datetime.h"
#include "etalon/core/json_interop.h"
#include "etalon/core/limits.h"
#include "etalon/renderer/stage.h"
#include "etalon/renderer/sun_position.h"
#include "etalon/renderer/texture.h"
#include "support/input_error.h"
#include "support/scene_json.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;

Model ModelFromText(const std::string& text) {
  const nlohmann::json j = ParseJsonText(text, "m.json");
  return ParseModel(ReadJson(j, "m.json", ""));
}

using test::SceneFromText;

const char* kCamera =
    R"("camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 64, "height": 48, "hfov_deg": 40})";

// The error a parse throws (fails the test when none is thrown).
using test::ErrorOf;

void ExpectNear(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// --- transforms -------------------------------------------------------------------------------------------

TEST(SceneIo, TransformOrderIsScaleRotXRotYRotZTranslate) {
  // A tiny sphere at p = (1, 2, 3). By hand: scale (2,3,4) → (2,6,12); about X by 90° → (2,−12,6);
  // about Y by 90° → (6,−12,−2); about Z by 90° → (12,6,−2); translate (10,20,30) → (22,26,28).
  const Model m = ModelFromText(R"({"csg": {"sphere": {"center": [1, 2, 3], "radius": 0.01},
      "transform": {"scale": [2, 3, 4], "rotate_deg": [90, 90, 90], "translate": [10, 20, 30]}}})");
  ASSERT_EQ(m.primitives.size(), 1u);
  const Primitive& p = m.primitives[0];
  EXPECT_EQ(p.Classify(Vec3(22, 26, 28), 1e-9), 1);
  // Other orders put it elsewhere: rotating about Z, then Y, then X gives (22, 14, 32); no rotation at
  // all (11, 22, 33) - sanity check that the test can fail.
  EXPECT_EQ(p.Classify(Vec3(22, 14, 32), 1e-9), -1);
  EXPECT_EQ(p.Classify(Vec3(11, 22, 33), 1e-9), -1);
  // The scale acts in the model frame, before the rotations: the radii (0.02, 0.03, 0.04) along model
  // x, y, z end up along world −z (x → X: x → Y: −z → Z: −z), +y (y → z → x → y) and +x (z → −y → −y → x).
  EXPECT_NEAR(p.bounds.hi.z - p.bounds.lo.z, 0.04, 1e-9);
  EXPECT_NEAR(p.bounds.hi.y - p.bounds.lo.y, 0.06, 1e-9);
  EXPECT_NEAR(p.bounds.hi.x - p.bounds.lo.x, 0.08, 1e-9);
}

TEST(SceneIo, ParentTransformAppliesAfterTheChild) {
  // The child moves (1,0,0) to (1,1,0); the parent then rotates by 90° about Z: (−1,1,0).
  const Model m = ModelFromText(R"({"csg": {"union": [
      {"sphere": {"center": [1, 0, 0], "radius": 0.01}, "transform": {"translate": [0, 1, 0]}}],
      "transform": {"rotate_deg": [0, 0, 90]}}})");
  EXPECT_EQ(m.primitives[0].Classify(Vec3(-1, 1, 0), 1e-9), 1);
  EXPECT_EQ(m.primitives[0].Classify(Vec3(0, 1, 0) + Vec3(0, 0, 0), 1e-9), -1);
}

TEST(SceneIo, UniformScaleNumber) {
  const Model m = ModelFromText(R"({"csg": {"sphere": {"radius": 1}, "transform": {"scale": 2}}})");
  EXPECT_NEAR(m.bounds.hi.x, 2.0, 1e-9);
  EXPECT_NEAR(m.bounds.lo.z, -2.0, 1e-9);
}

TEST(SceneIo, ObjectAzimuthIsCounterClockwiseFromAbove) {
  // A marker at model +X; azimuth 90° turns it to +Y (north), then the position is added.
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + R"(, "objects": [
      {"model": {"csg": {"sphere": {"center": [1, 0, 0], "radius": 0.01}}}, "position": [5, 5, 0], "azimuth_deg": 90}]})");
  const Scene s = BuildScene(d);
  ASSERT_EQ(s.primitives().size(), 1u);
  EXPECT_EQ(s.primitives()[0].Classify(Vec3(5, 6, 0), 1e-9), 1);
}

// --- materials --------------------------------------------------------------------------------------------

TEST(SceneIo, MaterialsInheritDownTheTree) {
  const Model m = ModelFromText(R"({"material": {"albedo": 0.7, "specular": 0.2, "shininess": 40},
      "csg": {"union": [
          {"sphere": {"radius": 1}},
          {"sphere": {"center": [3, 0, 0], "radius": 1}, "material": {"albedo": [0.1, 0.2, 0.3]}},
          {"union": [{"sphere": {"center": [6, 0, 0], "radius": 1}}], "material": {"shininess": 5}}],
        "material": {"specular": 0.5}}})");
  ASSERT_EQ(m.primitives.size(), 3u);
  const Material& a = m.materials[static_cast<size_t>(m.primitives[0].material)];
  const Material& b = m.materials[static_cast<size_t>(m.primitives[1].material)];
  const Material& c = m.materials[static_cast<size_t>(m.primitives[2].material)];
  // a: the model's albedo and shininess, the union's specular.
  EXPECT_DOUBLE_EQ(a.albedo.r, 0.7);
  EXPECT_DOUBLE_EQ(a.specular, 0.5);
  EXPECT_DOUBLE_EQ(a.shininess, 40);
  // b: its own albedo over the inherited rest.
  EXPECT_DOUBLE_EQ(b.albedo.r, 0.1);
  EXPECT_DOUBLE_EQ(b.albedo.g, 0.2);
  EXPECT_DOUBLE_EQ(b.albedo.b, 0.3);
  EXPECT_DOUBLE_EQ(b.specular, 0.5);
  EXPECT_DOUBLE_EQ(b.shininess, 40);
  // c: two levels down, the inner union's shininess over the outer union's specular over the model's albedo.
  EXPECT_DOUBLE_EQ(c.albedo.r, 0.7);
  EXPECT_DOUBLE_EQ(c.specular, 0.5);
  EXPECT_DOUBLE_EQ(c.shininess, 5);
}

TEST(SceneIo, MaterialDefaults) {
  const Model m = ModelFromText(R"({"csg": {"sphere": {"radius": 1}}})");
  const Material& a = m.materials[static_cast<size_t>(m.primitives[0].material)];
  const Material dflt;
  EXPECT_DOUBLE_EQ(a.albedo.g, dflt.albedo.g);
  EXPECT_DOUBLE_EQ(a.specular, dflt.specular);
  EXPECT_DOUBLE_EQ(m.symmetry_deg, 360);
  EXPECT_EQ(m.name, "m");  // from the file name
}

// --- camera -----------------------------------------------------------------------------------------------

TEST(SceneIo, UpParallelToViewUsesNorth) {
  // Straight down with the default up [0, 0, 1]: north (+Y) is up in the image, east (+X) to the right.
  const SceneDescription d = SceneFromText(
      R"({"camera": {"position": [0, 0, 10], "look_at": [0, 0, 0], "width": 65, "height": 49, "hfov_deg": 60}})");
  const Camera cam(d.camera);
  ExpectNear(cam.up(), Vec3(0, 1, 0), 1e-12);
  ExpectNear(cam.right(), Vec3(1, 0, 0), 1e-12);
  const auto north = cam.Project(Vec3(0, 1, 0));
  const auto east = cam.Project(Vec3(1, 0, 0));
  ASSERT_TRUE(north && east);
  EXPECT_LT(north->y, 24.0);  // above the centre row
  EXPECT_NEAR(north->x, 32.0, 1e-9);
  EXPECT_GT(east->x, 32.0);  // right of the centre column
  EXPECT_NEAR(east->y, 24.0, 1e-9);
}

TEST(SceneIo, UpDefaultsToZ) {
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + "}");
  ExpectNear(d.camera.up, Vec3(0, 0, 1), 0);
  const Camera cam(d.camera);
  EXPECT_GT(cam.up().z, 0.9);
}

TEST(SceneIo, HfovMatchesFocalLengthAndPitch) {
  // 16 mm over 5 µm pixels: f = 3200 px; 640 px across → hfov = 2 atan(320 / 3200).
  const SceneDescription a = SceneFromText(
      R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 640, "height": 480,
                     "focal_length_mm": 16, "pixel_pitch_um": 5}})");
  const double hfov = 2.0 * std::atan(320.0 / 3200.0) * 180.0 / kPi;
  const SceneDescription b = SceneFromText(fmt::format(
      R"({{"camera": {{"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 640, "height": 480, "hfov_deg": {:.17g}}}}})",
      hfov));
  EXPECT_NEAR(Camera(a.camera).focal_px(), 3200.0, 1e-9);
  EXPECT_NEAR(Camera(b.camera).focal_px(), 3200.0, 1e-9);
}

// --- sun --------------------------------------------------------------------------------------------------

TEST(SceneIo, SunFromAzimuthElevation) {
  const SceneDescription d =
      SceneFromText(std::string("{") + kCamera + R"(, "sun": {"azimuth_deg": 135, "elevation_deg": 40}})");
  ASSERT_TRUE(d.sun);
  const double A = Radians(135), h = Radians(40);
  ExpectNear(d.sun->dirToSun, Vec3(std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h)), 1e-15);
  EXPECT_DOUBLE_EQ(d.sun->azimuth_deg, 135);
  EXPECT_DOUBLE_EQ(d.sun->elevation_deg, 40);
}

TEST(SceneIo, SunFromDirectionAgreesWithAngles) {
  const double A = Radians(135), h = Radians(40);
  const Vec3 dir(std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h));
  const SceneDescription d = SceneFromText(fmt::format(
      "{{{}, \"sun\": {{\"direction\": [{:.17g}, {:.17g}, {:.17g}]}}}}", kCamera, 3 * dir.x, 3 * dir.y, 3 * dir.z));
  ASSERT_TRUE(d.sun);
  ExpectNear(d.sun->dirToSun, dir, 1e-15);  // normalised
  EXPECT_NEAR(d.sun->azimuth_deg, 135, 1e-12);
  EXPECT_NEAR(d.sun->elevation_deg, 40, 1e-12);
}

TEST(SceneIo, SunFromPlaceAndTimeAgreesWithSunPositionAndAngles) {
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + R"(, "sun": {"latitude_deg": 39.742476,
      "longitude_deg": -105.1786, "time": "2003-10-17T12:30:30-07:00", "elevation_m": 1830.14,
      "pressure_hpa": 820, "temperature_c": 11}})");
  ASSERT_TRUE(d.sun);
  SunObserver obs;
  obs.latitude_deg = 39.742476;
  obs.longitude_deg = -105.1786;
  obs.elevation_m = 1830.14;
  obs.pressure_hpa = 820;
  obs.temperature_c = 11;
  const SunPosition p = ComputeSunPosition(ParseIso8601("2003-10-17T12:30:30-07:00"), obs);
  EXPECT_NEAR(d.sun->azimuth_deg, p.azimuth_deg, 1e-12);
  EXPECT_NEAR(d.sun->elevation_deg, p.elevation_deg, 1e-12);
  EXPECT_NEAR(d.sun->azimuth_deg, 194.34, 0.01);  // the NREL test case
  // The same angles in the azimuth/elevation form give the same direction.
  const SceneDescription e =
      SceneFromText(fmt::format("{{{}, \"sun\": {{\"azimuth_deg\": {:.17g}, \"elevation_deg\": {:.17g}}}}}", kCamera,
                                d.sun->azimuth_deg, d.sun->elevation_deg));
  ExpectNear(e.sun->dirToSun, d.sun->dirToSun, 1e-12);
}

TEST(SceneIo, SunNullOrAbsentMeansNoSun) {
  EXPECT_FALSE(SceneFromText(std::string("{") + kCamera + R"(, "sun": null})").sun);
  EXPECT_FALSE(SceneFromText(std::string("{") + kCamera + "}").sun);
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + R"(, "sun": null})");
  EXPECT_FALSE(MakeLighting(d).sun);
}

// --- ground, sky, render settings -------------------------------------------------------------------------

TEST(SceneIo, GroundNullMeansNoGround) {
  EXPECT_FALSE(SceneFromText(std::string("{") + kCamera + R"(, "ground": null})").ground);
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + "}");
  ASSERT_TRUE(d.ground);  // absent: the default ground
  EXPECT_DOUBLE_EQ(d.ground->height, 0);
  const SceneDescription g =
      SceneFromText(std::string("{") + kCamera + R"(, "ground": {"height": -1, "albedo": 0.5}})");
  ASSERT_TRUE(g.ground);
  EXPECT_DOUBLE_EQ(g.ground->height, -1);
  EXPECT_DOUBLE_EQ(g.ground->material.albedo.r, 0.5);
}

TEST(SceneIo, SkyAndRenderSettings) {
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + R"(, "sky": {"diffuse_ratio": 0.25},
      "atmosphere": {"tau0": 0.1}, "render": {"shadows": false, "samples_per_pixel": 9, "exposure": 2}})");
  ASSERT_TRUE(d.diffuseRatio);
  EXPECT_DOUBLE_EQ(*d.diffuseRatio, 0.25);
  EXPECT_DOUBLE_EQ(d.tau0, 0.1);
  EXPECT_FALSE(d.settings.shadows);
  EXPECT_EQ(d.settings.samplesPerPixel, 9);
  EXPECT_DOUBLE_EQ(d.settings.exposure, 2);
}

TEST(SceneIo, CommentKeysAreIgnored) {
  const SceneDescription d = SceneFromText(std::string("{\"_comment\": \"hi\", ") + kCamera + R"(, "objects": [
      {"_note": 1, "model": {"_x": [], "csg": {"_y": 0, "sphere": {"_z": 0, "radius": 1}}}}]})");
  EXPECT_EQ(d.objects.size(), 1u);
}

// --- model files ------------------------------------------------------------------------------------------

using test::TempDir;

TEST(SceneIo, RelativeModelPathIsResolvedAgainstTheSceneFile) {
  TempDir t;
  t.Write("parts/ball.json", R"({"name": "ball", "csg": {"sphere": {"radius": 1}}})");
  t.Write("scenes/s.json", std::string("{") + kCamera + R"(, "objects": [{"model": "../parts/ball.json"},
      {"model": ")" + (t.path() / "parts/ball.json").string() +
                               R"("}]})");
  // From another working directory: the path is relative to the scene file, not to the process.
  const fs::path cwd = fs::current_path();
  fs::current_path("/");
  SceneDescription d;
  EXPECT_NO_THROW(d = LoadSceneDescription((t.path() / "scenes/s.json").string()));
  fs::current_path(cwd);
  ASSERT_EQ(d.objects.size(), 2u);
  EXPECT_EQ(d.objects[0].model->name, "ball");
  EXPECT_EQ(d.objects[1].model->name, "ball");
  EXPECT_EQ(d.objects[0].model, d.objects[1].model);  // the same file is read once
}

TEST(SceneIo, MissingModelFileNamesSceneKeyAndPath) {
  TempDir t;
  t.Write("scenes/s.json", std::string("{") + kCamera + R"(, "objects": [{"model": "../parts/none.json"}]})");
  const std::string scene = (t.path() / "scenes/s.json").string();
  const InputError e = ErrorOf([&] { LoadSceneDescription(scene); });
  EXPECT_EQ(e.file(), scene);
  EXPECT_EQ(e.jsonPath(), "objects[0].model");
  EXPECT_EQ(e.problem(), "cannot open model file " + (t.path() / "parts/none.json").string() + ": no such file");
}

TEST(SceneIo, ErrorInAModelFileNamesTheModelFile) {
  TempDir t;
  t.Write("parts/bad.json", R"({"csg": {"difference": [{"sphere": {"radius": 1}}, {"cone": {"base": [0,0,0],
      "top": [0,0,1], "base_radius": 1, "top_radius": -1}}]}})");
  t.Write("s.json", std::string("{") + kCamera + R"(, "objects": [{"model": "parts/bad.json"}]})");
  const std::string scene = (t.path() / "s.json").string();
  const InputError e = ErrorOf([&] { LoadSceneDescription(scene); });
  EXPECT_EQ(e.file(), (t.path() / "parts/bad.json").string());
  EXPECT_EQ(e.jsonPath(), "csg.difference[1].cone.top_radius");
  EXPECT_EQ(e.problem(), "must be >= 0, got -1 (model of " + scene + ": objects[0].model)");
}

// --- bicubic patches (bezier_patch) -------------------------------------------------------------------------

std::string Grid16(double bump) {
  std::string s = "[";
  for (int i = 0; i < 16; ++i)
    s += fmt::format("{}[{}, {}, {}]", i ? ", " : "", i / 4, i % 4,
                     (i == 5 || i == 6 || i == 9 || i == 10) ? bump : 0.0);
  return s + "]";
}

TEST(SceneIo, BezierPatchOfTheContractParsesAndTransforms) {
  const Model m = ModelFromText(R"({"csg": {"bezier_patch": {"control_points": )" + Grid16(1.0) +
                                R"(}, "transform": {"translate": [10, 0, 0]}}})");
  ASSERT_EQ(m.primitives.size(), 1u);
  const Primitive& p = m.primitives[0];
  ASSERT_EQ(p.kind, PrimitiveKind::kPatch);
  EXPECT_FALSE(p.patch->closed());
  ExpectNear(p.bounds.lo, Vec3(10, 0, 0), 1e-12);
  ExpectNear(p.bounds.hi, Vec3(13, 3, 1), 1e-12);
  // The corner control points are on the surface (Bézier interpolates its corners).
  SpanList spans;
  p.Intersect(Ray{Vec3(13, 3, 5), Vec3(0, 0, -1)}, 0.0, kInf, spans);
  ASSERT_EQ(spans.size(), 1);
  EXPECT_NEAR(spans[0].in.t, 5.0, 1e-9);
}

TEST(SceneIo, BezierPatchFormsGridsAndBadInput) {
  const Model h = ModelFromText(R"({"csg": {"bezier_patch": {"form": "hermite", "patches": [)" + Grid16(0.5) + "]}}}");
  EXPECT_EQ(h.primitives[0].patch->size(), 1);
  const Model g = ModelFromText(R"({"csg": {"bezier_patch": {"form": "bspline", "grid": [
      [[0,0,0],[1,0,0],[2,0,0],[3,0,0],[4,0,0]], [[0,1,0],[1,1,1],[2,1,1],[3,1,0],[4,1,0]],
      [[0,2,0],[1,2,1],[2,2,1],[3,2,0],[4,2,0]], [[0,3,0],[1,3,0],[2,3,0],[3,3,0],[4,3,0]]]}}})");
  EXPECT_EQ(g.primitives[0].patch->size(), 2);  // 4 × 5 points: 1 × 2 patches
  struct Case {
    std::string body, path, problem;
  };
  const std::vector<Case> cases = {
      {R"({"control_points": [[0,0,0]]})", "csg.bezier_patch.control_points",
       "must hold 16 points (a row-major 4×4 grid), got an array of 1"},
      {R"({"control_points": )" + Grid16(0) + R"(, "form": "nurbs"})", "csg.bezier_patch.form",
       "must be \"bezier\", \"hermite\" or \"bspline\", got \"nurbs\""},
      {R"({"form": "bspline"})", "csg.bezier_patch",
       "needs exactly one of \"control_points\", \"patches\" or \"grid\""},
      {R"({"grid": [[[0,0,0]]]})", "csg.bezier_patch.grid", "a control grid needs \"form\": \"bspline\""},
      {R"({"form": "bspline", "grid": [[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]]})", "csg.bezier_patch.grid",
       "a B-spline control grid needs at least 4×4 points"},
      {R"({"control_points": [)" +
           std::string("[1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], ") +
           "[1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3], [1,2,3]]}",
       "csg.bezier_patch", "the bicubic patch surface is degenerate (all its control points coincide)"},
      {R"({"control_points": )" + Grid16(0) + R"(, "wrap": [true, true]})", "csg.bezier_patch.wrap",
       "applies only to a \"grid\""},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf([&] { ModelFromText(R"({"csg": {"bezier_patch": )" + c.body + "}}"); });
    EXPECT_EQ(e.jsonPath(), c.path) << c.body;
    EXPECT_EQ(e.problem(), c.problem) << c.body;
  }
}

TEST(SceneIo, OtherCameraProjectionsAndTheirBadInput) {
  const std::string objs = R"(, "objects": []})";
  auto cam = [&](const std::string& c) {
    return SceneFromText(R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 64, "height": 48, )" +
                         c + "}" + objs);
  };
  EXPECT_EQ(cam(R"("projection": "orthographic", "view_width_m": 4)").camera.model, CameraModel::kOrthographic);
  const SceneDescription iso = cam(R"("projection": "isometric", "view_width_m": 4)");
  ExpectNear(glm::normalize(iso.camera.position - iso.camera.lookAt), glm::normalize(Vec3(1, -1, 1)), 1e-12);
  EXPECT_EQ(cam(R"("projection": "pushbroom", "line_spacing_m": 0.1, "hfov_deg": 30)").camera.model,
            CameraModel::kPushbroom);
  EXPECT_EQ(cam(R"("projection": "panoramic", "hfov_deg": 360)").camera.model, CameraModel::kPanoramic);
  struct Case {
    std::string camera, path, problem;
  };
  const std::vector<Case> cases = {
      {R"("projection": "fisheye", "hfov_deg": 30)", "camera.projection",
       "must be \"perspective\", \"orthographic\", \"isometric\", \"pushbroom\" or \"panoramic\", got \"fisheye\""},
      {R"("projection": "orthographic")", "camera",
       "an orthographic or isometric camera needs view_width_m (the width of the view in metres)"},
      {R"("projection": "orthographic", "view_width_m": 4, "hfov_deg": 30)", "camera",
       "an orthographic camera has no field of view: give view_width_m only"},
      {R"("hfov_deg": 30, "view_width_m": 4)", "camera.view_width_m",
       "applies only to an orthographic or isometric camera"},
      {R"("projection": "pushbroom", "hfov_deg": 30)", "camera",
       "a pushbroom camera needs line_spacing_m (the platform's travel between image rows, metres)"},
      {R"("projection": "orthographic", "view_width_m": -1)", "camera.view_width_m", "must be > 0, got -1"},
      {R"("projection": "panoramic", "hfov_deg": 400)", "camera.hfov_deg", "must be in (0, 360] degrees, got 400"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf([&] { cam(c.camera); });
    EXPECT_EQ(e.jsonPath(), c.path) << c.camera;
    EXPECT_EQ(e.problem(), c.problem) << c.camera;
  }
}

TEST(SceneIo, CameraDistortionParsesWithEveryKeyOptional) {
  auto cam = [&](const std::string& extra) {
    return SceneFromText(
        R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 64, "height": 48, "hfov_deg": 40)" +
        extra + R"(}, "objects": []})");
  };
  EXPECT_FALSE(cam("").camera.distortion.has_value());  // absent: none
  const CameraSpec some = cam(R"(, "distortion": {"k1": -0.2, "p2": 0.001})").camera;
  ASSERT_TRUE(some.distortion.has_value());
  EXPECT_EQ(some.distortion->k1, -0.2);
  EXPECT_EQ(some.distortion->p2, 0.001);
  EXPECT_EQ(some.distortion->k2, 0.0);
  EXPECT_EQ(some.distortion->p1, 0.0);
  EXPECT_EQ(some.distortion->k3, 0.0);
  const CameraSpec all =
      cam(R"(, "distortion": {"k1": -0.1, "k2": 0.02, "p1": 0.001, "p2": -0.002, "k3": -0.003})").camera;
  ASSERT_TRUE(all.distortion.has_value());
  EXPECT_EQ(all.distortion->k1, -0.1);
  EXPECT_EQ(all.distortion->k2, 0.02);
  EXPECT_EQ(all.distortion->p1, 0.001);
  EXPECT_EQ(all.distortion->p2, -0.002);
  EXPECT_EQ(all.distortion->k3, -0.003);
  EXPECT_TRUE(cam(R"(, "distortion": {})").camera.distortion.has_value());  // all zero: no distortion
  // The focal length form gives the same focal length in pixels to the check.
  EXPECT_TRUE(SceneFromText(R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 64, "height": 48,
      "focal_length_mm": 4, "pixel_pitch_um": 5, "distortion": {"k1": -0.2}}, "objects": []})")
                  .camera.distortion.has_value());
}

TEST(SceneIo, CameraDistortionBadInputNamesTheKey) {
  auto cam = [&](const std::string& camera) {
    return SceneFromText(R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 64, "height": 48, )" +
                         camera + R"(}, "objects": []})");
  };
  struct Case {
    std::string camera, path, problem;
  };
  const std::vector<Case> cases = {
      {R"("hfov_deg": 40, "distortion": {"k1": "0.1"})", "camera.distortion.k1",
       "must be a number, got string \"0.1\""},
      {R"("hfov_deg": 40, "distortion": {"k2": null})", "camera.distortion.k2", "must be a number, got null"},
      {R"("hfov_deg": 40, "distortion": {"p1": true})", "camera.distortion.p1", "must be a number, got true"},
      {R"("hfov_deg": 40, "distortion": {"k4": 0.1})", "camera.distortion.k4",
       "unknown key (expected one of: k1, k2, p1, p2, k3)"},
      {R"("hfov_deg": 40, "distortion": [-0.2, 0, 0, 0, 0])", "camera.distortion",
       "must be an object, got an array of 5"},
      {R"("hfov_deg": 40, "distortion": {"k1": 1e999})", "camera.distortion.k1",
       "must be a finite number, got 1e999, beyond the range of a double (line 1, column 123)"},
      {R"("hfov_deg": 40, "distortion": {"k1": 1e6})", "camera.distortion",
       "stretches the image 313 times at ideal point (-0.007536, -0.006879) (normalised), in the image's "
       "extent: no lens distorts by more than a factor of 10"},
      {R"("hfov_deg": 120, "distortion": {"k1": -1})", "camera.distortion",
       "folds the image: no ray reaches image point (-0.5, -0.5) px (the inverse of the distortion does not "
       "converge); lens distortion must map the image one-to-one"},
      {R"("projection": "orthographic", "view_width_m": 4, "distortion": {"k1": -0.1})", "camera.distortion",
       "applies only to a perspective camera (this one is \"orthographic\"; the lens model distorts a central "
       "projection)"},
      {R"("projection": "panoramic", "hfov_deg": 180, "distortion": {"k1": -0.1})", "camera.distortion",
       "applies only to a perspective camera (this one is \"panoramic\"; the lens model distorts a central "
       "projection)"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf([&] { cam(c.camera); });
    EXPECT_EQ(e.file(), "s.json") << c.camera;
    EXPECT_EQ(e.jsonPath(), c.path) << c.camera;
    EXPECT_EQ(e.problem(), c.problem) << c.camera;
  }
  // JSON has no NaN: the file does not parse, and the error names the file, line and column.
  const InputError nan = ErrorOf([&] { cam(R"("hfov_deg": 40, "distortion": {"k1": NaN})"); });
  EXPECT_EQ(nan.file(), "s.json");
  EXPECT_NE(nan.problem().find("line 1"), std::string::npos) << nan.what();
}

TEST(SceneIo, BundledModelsAndSceneParse) {
  for (const auto& e : fs::directory_iterator(fs::path(ETALON_SOURCE_DIR) / "models/parts")) {
    SCOPED_TRACE(e.path().string());
    const Model m = LoadModel(e.path().string());
    EXPECT_FALSE(m.primitives.empty());
    EXPECT_FALSE(m.bounds.IsEmpty());
  }
  const SceneDescription d = LoadSceneDescription(ETALON_SOURCE_DIR "/models/scenes/demo.json");
  EXPECT_EQ(d.objects.size(), 6u);
}

// --- textures (docs/file-formats.md "Textures") ------------------------------------------------------------

TEST(SceneIo, GroundCheckerTextureAndInheritedMaterialTexture) {
  const SceneDescription d = SceneFromText(std::string("{") + kCamera + R"(, "ground": {"albedo": 0.4,
      "texture": {"type": "checker", "size": 2, "albedo2": [0.1, 0.2, 0.3]}}})");
  ASSERT_TRUE(d.ground && d.ground->texture && d.ground->texture->albedo);
  EXPECT_EQ(d.ground->texture->albedo->a1, Rgb(0.4));  // "albedo" defaults to the ground's
  EXPECT_EQ(d.ground->texture->albedo->Value({3.0, 1.0}), Rgb(0.1, 0.2, 0.3));
  EXPECT_EQ(d.ground->texture->mean, 0.5 * (Rgb(0.4) + Rgb(0.1, 0.2, 0.3)));
  // A node's material inherits its parent's texture unless it sets its own.
  const Model m = ModelFromText(R"({"material": {"texture": {"type": "noise", "size": 1, "albedo2": 0.9}},
      "csg": {"union": [{"sphere": {"radius": 1}, "material": {"specular": 0.5}},
                        {"sphere": {"center": [3, 0, 0], "radius": 1}, "material": {"texture": {"bump": {"type": "noise", "size": 1, "height": 0.1}}}}]}})");
  ASSERT_EQ(m.textures.size(), m.materials.size());
  EXPECT_EQ(m.textures[1], m.textures[0]);
  ASSERT_TRUE(m.textures[2]);
  EXPECT_FALSE(m.textures[2]->albedo);
  EXPECT_TRUE(m.textures[2]->bump);
}

TEST(SceneIo, TextureErrorsNameTheFileAndJsonPath) {
  const TempDir dir("scene-io");
  dir.Write("corrupt.png", "not a png");
  const std::string file = dir.File("s.json");
  struct Case {
    std::string ground, path, problem;
  };
  const std::vector<Case> cases = {
      {R"({"type": "image", "image": "none.png", "size": 1})", "ground.texture.image", "no such file"},
      {R"({"type": "image", "image": "corrupt.png", "size": 1})", "ground.texture.image", "cannot read image"},
      {R"({"type": "checker", "size": -1, "albedo2": 0.5})", "ground.texture.size", "must be > 0"},
      {R"({"type": "checker", "size": 1})", "ground.texture", "needs \"albedo2\""},
      {R"({"type": "checker", "size": 1, "albedo2": 1.5})", "ground.texture.albedo2", "must be in [0, 1]"},
      {R"({"type": "tartan", "size": 1})", "ground.texture.type", "must be \"checker\", \"image\" or \"noise\""},
      {R"({"type": "noise", "size": 1, "albedo2": 0.5, "mapping": "planar"})", "ground.texture.mapping", "unknown key"},
      {R"({"size": 1})", "ground.texture", "needs a \"type\""},
      {R"({"bump": {"type": "checker", "size": 1, "height": 1}})", "ground.texture.bump.type",
       "must be \"noise\" or \"image\""},
      {R"({"type": "image", "image": "corrupt.png", "georef": {"corner": [0, 0]}})", "ground.texture.image",
       "cannot read image"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf([&] {
      const nlohmann::json j =
          ParseJsonText(std::string("{") + kCamera + R"(, "ground": {"texture": )" + c.ground + "}}", file);
      ParseSceneDescription(ReadJson(j, file, ""));
    });
    EXPECT_EQ(e.file(), file) << c.ground;
    EXPECT_EQ(e.jsonPath(), c.path) << c.ground;
    EXPECT_NE(e.problem().find(c.problem), std::string::npos) << c.ground << " → " << e.problem();
  }
  const InputError cone = ErrorOf([&] {
    ModelFromText(
        R"({"csg": {"sphere": {"radius": 1}, "material": {"texture": {"type": "noise", "size": 1, "albedo2": 0.5, "mapping": "conical"}}}})");
  });
  EXPECT_EQ(cone.jsonPath(), "csg.material.texture");
  const InputError georef = ErrorOf([&] {
    ModelFromText(
        R"({"csg": {"sphere": {"radius": 1}, "material": {"texture": {"type": "noise", "size": 1, "albedo2": 0.5, "georef": {}}}}})");
  });
  EXPECT_EQ(georef.jsonPath(), "csg.material.texture.georef");
  const InputError groundMaterial = ErrorOf([&] {
    SceneFromText(std::string("{") + kCamera +
                  R"(, "ground": {"material": {"texture": {"type": "noise", "size": 1, "albedo2": 0.5}}}})");
  });
  EXPECT_EQ(groundMaterial.jsonPath(), "ground.material.texture");
}

// --- resource limits (issue 20, docs/limits.md) -------------------------------------------------------------

// Each limit of a scene with its message, one over the limit; and the limit itself is accepted.
TEST(SceneIo, SceneLimitsAreEnforcedWithTheirMessages) {
  static_assert(kMaxCameraSide == 32768 && kMaxRayTreeDepth == 64 && kMaxSamplesPerPixel == 1024 &&
                    kMaxLightSamples == 4096 && kMaxCloudEllipsoids == 64 && kMaxSceneObjects == 65534,
                "the messages below state the limits");
  const std::string cam = R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], )";
  std::string clouds = R"(, "clouds": [{"ellipsoids": [)";
  for (int i = 0; i <= kMaxCloudEllipsoids; ++i)
    clouds += std::string(i ? ", " : "") + R"({"center": [0, 0, 9], "radii": [1, 1, 1]})";
  clouds += "]}]";
  std::string objects = R"(, "objects": [)";
  for (int i = 0; i <= kMaxSceneObjects; ++i) objects += std::string(i ? ", " : "") + R"({"model": "m.json"})";
  objects += "]";
  const std::string small = cam + R"("width": 8, "height": 8, "hfov_deg": 40})";
  struct Case {
    std::string scene, path, problem;
  };
  const std::vector<Case> cases = {
      {cam + R"("width": 32769, "height": 8, "hfov_deg": 40}})", "camera.width",
       "must be an integer in [1, 32768], got 32769"},
      {cam + R"("width": 32768, "height": 16384, "hfov_deg": 40}})", "camera",
       "a 32768x16384 image has 536870912 pixels, more than the limit of 268435456 (16384x16384)"},
      {small + R"(, "render": {"max_depth": 65}})", "render.max_depth", "must be an integer in [0, 64], got 65"},
      {small + R"(, "render": {"samples_per_pixel": 1089}})", "render.samples_per_pixel",
       "must be an integer in [1, 1024], got 1089"},
      {small + R"(, "lights": [{"position": [0, 0, 5], "intensity": 1, "samples": 4097,
                   "shape": {"disc": {"radius": 0.1}}}]})",
       "lights[0].samples", "must be an integer in [1, 4096], got 4097"},
      {small + clouds + "}", "clouds[0].ellipsoids", "too many cloud ellipsoids in the scene (at most 64 in all)"},
      {small + objects + "}", "objects", "65535 objects, more than the limit of 65534 (object ids are 16-bit)"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf([&] { SceneFromText(c.scene); });
    EXPECT_EQ(e.file(), "s.json") << c.path;
    EXPECT_EQ(e.jsonPath(), c.path);
    EXPECT_EQ(e.problem(), c.problem) << c.path;
  }
  const SceneDescription d = SceneFromText(cam + R"("width": 16384, "height": 16384, "hfov_deg": 40}})");
  EXPECT_EQ(d.camera.width, 16384);  // the limit itself: only parsed, not rendered
}

TEST(SceneIo, AModelOverTheCsgNodeLimitIsAnError) {
  static_assert(kMaxCsgNodes == 100000, "the message below states the limit");
  std::string csg = R"({"csg": {"union": [)";
  for (int i = 0; i < kMaxCsgNodes; ++i) csg += std::string(i ? ", " : "") + R"({"sphere": {"radius": 1}})";
  csg += "]}}";  // the union and kMaxCsgNodes spheres
  const InputError e = ErrorOf([&] { ModelFromText(csg); });
  EXPECT_EQ(e.file(), "m.json");
  EXPECT_EQ(e.jsonPath(), "csg.union[99999]");
  EXPECT_EQ(e.problem(), "the model has more than 100000 CSG nodes (the limit of one model)");
}

TEST(SceneIo, ASurfaceOverThePatchLimitIsAnErrorNamingTheFile) {
  static_assert(kMaxPatchesPerSurface == 32767, "the message below states the limit");
  // A B-spline grid of 185 x 185 control points: 182 x 182 = 33124 patches.
  std::string grid = "[";
  for (int i = 0; i < 185; ++i) {
    grid += i ? ", [" : "[";
    for (int j = 0; j < 185; ++j) grid += fmt::format("{}[{}, {}, 0]", j ? ", " : "", i, j);
    grid += "]";
  }
  grid += "]";
  const InputError e =
      ErrorOf([&] { ModelFromText(R"({"csg": {"bezier_patch": {"form": "bspline", "grid": )" + grid + "}}}"); });
  EXPECT_EQ(e.file(), "m.json");
  EXPECT_EQ(e.jsonPath(), "csg.bezier_patch");
  EXPECT_EQ(e.problem(), "too many patches in one surface (at most 32767)");
}

}  // namespace
}  // namespace etalon
