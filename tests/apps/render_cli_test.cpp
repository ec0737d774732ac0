// The `etalon` program on bad input (docs/cli.md): every mistake gives exactly one line on stderr
// that names the file, the JSON path (or the flag) and the problem, exit code 2, no crash, and no output
// file (nor any temporary) left behind. Each test runs the real binary as a subprocess in a fresh directory.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <vector>

#include "etalon/core/image_io.h"
#include "support/cli_run.h"

namespace fs = std::filesystem;

namespace {

using etalon::test::Listing;
using etalon::test::RunEtalon;
using etalon::test::RunResult;
using etalon::test::WriteFile;

// A camera and the rest of a small valid scene, to wrap around the part under test.
const char* kCamera =
    R"("camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 32, "height": 24, "hfov_deg": 40})";

std::string SceneWithModel(const std::string& csg) {
  return std::string("{") + kCamera + R"(, "sun": {"azimuth_deg": 135, "elevation_deg": 40},
  "objects": [ { "model": { "name": "m", "csg": )" +
         csg + R"( } } ] })";
}

class RenderCli : public etalon::test::TempDirTest {
 protected:
  RunResult Run(const std::vector<std::string>& args) {
    before_ = Listing(dir_);
    return RunEtalon(args, dir_);
  }

  // `etalon render scene.json -o out.png [extra]` with `scene` as scene.json.
  RunResult Render(const std::string& scene, std::vector<std::string> extra = {}) {
    Write("scene.json", scene);
    std::vector<std::string> args = {"render", "scene.json", "-o", "out.png"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Run(args);
  }

  // Exit code 2, one line on stderr, nothing on stdout, nothing new in the directory; returns the line
  // without the "etalon: " prefix and the newline.
  std::string BadInput(const RunResult& r) {
    EXPECT_EQ(r.code, 2) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
    EXPECT_FALSE(r.err.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr is not one line: " << r.err;
    EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
    EXPECT_EQ(r.err.rfind("etalon: ", 0), 0u) << r.err;
    EXPECT_EQ(Listing(dir_), before_) << "files were created or removed";
    EXPECT_FALSE(fs::exists(dir_ / "out.png"));
    std::string line = r.err;
    if (line.rfind("etalon: ", 0) == 0) line = line.substr(8);
    if (!line.empty() && line.back() == '\n') line.pop_back();
    return line;
  }

  std::set<std::string> before_;
};

#define EXPECT_CONTAINS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

// --- textures (docs/textures.md) -------------------------------------------------------------------------

TEST_F(RenderCli, MissingOrCorruptTextureImageNamesTheImageAndJsonPath) {
  const std::string ground = R"(, "ground": {"texture": {"type": "image", "image": "aerial.png", "size": 4}}})";
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + ground)),
            "scene.json: ground.texture.image: aerial.png: cannot open image: no such file");
  Write("aerial.png", "this is not a PNG");
  EXPECT_CONTAINS(BadInput(Render(std::string("{") + kCamera + ground)),
                  "scene.json: ground.texture.image: aerial.png: cannot read image");
  const std::string model =
      R"({"sphere": {"radius": 1}, "material": {"texture": {"type": "checker", "size": 0.5, "albedo2": 0.2, "mapping": "toroidal"}}})";
  EXPECT_EQ(
      BadInput(Render(SceneWithModel(model))),
      "scene.json: objects[0].model.csg.material.texture.mapping: must be \"planar\", \"cylindrical\", \"spherical\" "
      "or \"conical\", got \"toroidal\"");
}

// --- JSON syntax ------------------------------------------------------------------------------------------

TEST_F(RenderCli, MalformedJsonNamesLineAndColumn) {
  const std::string msg = BadInput(Render(std::string("{") + kCamera + ",\n  \"sun\": null,\n  \"objects\": [1,,2] }"));
  EXPECT_EQ(msg,
            "scene.json: invalid JSON at line 3, column 17: syntax error while parsing value - unexpected ','; "
            "expected '[', '{', or a literal");
}

TEST_F(RenderCli, TruncatedJson) {
  const std::string msg = BadInput(Render(std::string("{") + kCamera + ",\n \"objects\": ["));
  EXPECT_CONTAINS(msg, "scene.json: invalid JSON at line 2, column 14: syntax error");
}

TEST_F(RenderCli, EmptyFile) { EXPECT_EQ(BadInput(Render("")), "scene.json: file is empty"); }

TEST_F(RenderCli, BlankFile) { EXPECT_EQ(BadInput(Render(" \n\t\n")), "scene.json: file is empty"); }

TEST_F(RenderCli, NotAnObject) {
  EXPECT_EQ(BadInput(Render("[1, 2]")), "scene.json: must be an object, got an array of 2");
}

TEST_F(RenderCli, DuplicateKey) {
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + R"(, "sun": null, "sun": null})")),
            "scene.json: sun: duplicate key (each key may appear once in an object)");
}

TEST_F(RenderCli, NestingTooDeep) {
  // 100000 nested arrays: an error, not a stack overflow.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string msg = BadInput(Render(std::string("{") + kCamera + R"(, "lights": )" + deep + "}"));
  EXPECT_CONTAINS(msg, "scene.json: lights");
  EXPECT_CONTAINS(msg, "nested more than 256 levels deep");
}

TEST_F(RenderCli, CsgNestingTooDeepIsAnErrorNotACrash) {
  std::string csg = R"({"sphere": {"radius": 1}})";
  for (int i = 0; i < 300; ++i) csg = R"({"complement": )" + csg + "}";
  const std::string msg = BadInput(Render(SceneWithModel(csg)));
  EXPECT_CONTAINS(msg, "scene.json: objects[0].model.csg.complement.complement.");
  EXPECT_CONTAINS(msg, "deep");
}

TEST_F(RenderCli, MissingSceneFile) {
  EXPECT_EQ(BadInput(Run({"render", "nothere.json", "-o", "out.png"})),
            "nothere.json: cannot open file: No such file or directory");
}

TEST_F(RenderCli, SceneIsADirectory) {
  fs::create_directory(dir_ / "sub");
  EXPECT_EQ(BadInput(Run({"render", "sub", "-o", "out.png"})), "sub: cannot read: this is a directory, not a file");
}

// --- keys and types ---------------------------------------------------------------------------------------

// One file language: a conditions file of `recognize` renders (search, psf and camera_response are the
// recogniser's and ignored), and --add-object places models in it — the same image as the scene file that
// lists the model among its objects.
TEST_F(RenderCli, AConditionsFileRendersWithAddedObjects) {
  const std::string cond =
      R"({"camera": {"position": [0, -0.5, 0.4], "look_at": [0, 0, 0], "width": 64, "height": 48, "hfov_deg": 40},
      "sun": {"azimuth_deg": 135, "elevation_deg": 40}, "ground": {"height": 0},
      "search": {"azimuth_step_deg": 5}, "psf": {"sigma_px": 1}, "camera_response": "srgb"})";
  RunResult r = Render(cond, {"-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "out.png"));
  const std::string part = std::string(ETALON_SOURCE_DIR) + "/models/parts/bracket.json";
  r = Run({"render", "scene.json", "-o", "added.png", "--id", "added_id.png", "-q", "--add-object",
           part + "@0.06,-0.02,30", "--add-object", part + "@-0.07,0.05"});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json scene = nlohmann::json::parse(cond);
  scene.erase("search");
  scene.erase("psf");
  scene.erase("camera_response");
  scene["objects"] = {{{"model", part}, {"position", {0.06, -0.02, 0}}, {"azimuth_deg", 30}},
                      {{"model", part}, {"position", {-0.07, 0.05, 0}}, {"azimuth_deg", 0}}};
  WriteFile(dir_ / "listed.json", scene.dump());
  r = Run({"render", "listed.json", "-o", "listed.png", "--id", "listed_id.png", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat a = etalon::ReadImage((dir_ / "added.png").string()),
                b = etalon::ReadImage((dir_ / "listed.png").string());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  const cv::Mat ida = etalon::ReadImage((dir_ / "added_id.png").string());
  double maxId = 0;
  cv::minMaxLoc(ida, nullptr, &maxId);
  EXPECT_EQ(maxId, 3.0);  // both added objects are seen (ids 2 and 3)
}

TEST_F(RenderCli, BadAddObjectIsOneLine) {
  const std::string scene = std::string("{") + kCamera + "}";
  EXPECT_CONTAINS(BadInput(Render(scene, {"--add-object", "part.json@1,x"})), "--add-object");
  EXPECT_CONTAINS(BadInput(Render(scene, {"--add-object", "part.json@1"})), "1 numbers after '@'");
  EXPECT_CONTAINS(BadInput(Render(scene, {"--add-object", "@1,2"})), "no model file");
  EXPECT_CONTAINS(BadInput(Render(scene, {"--add-object", "gone.json@1,2"})), "gone.json");
}

TEST_F(RenderCli, UnknownTopLevelKey) {
  EXPECT_EQ(
      BadInput(Render(std::string("{") + kCamera + R"(, "light": []})")),
      "scene.json: light: unknown key (expected one of: camera, sun, sky, atmosphere, ground, lights, render, clouds, "
      "objects, search, psf, camera_response, uncertainty)");
}

TEST_F(RenderCli, UnknownKeyInsidePrimitive) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"sphere": {"center": [0, 0, 1], "radus": 1}})"))),
            "scene.json: objects[0].model.csg.sphere.radus: unknown key (expected one of: center, radius)");
}

TEST_F(RenderCli, UnknownNodeKind) {
  const std::string msg = BadInput(Render(SceneWithModel(R"({"union": [{"sphere": {"radius": 1}}, {"torus": {}}]})")));
  EXPECT_CONTAINS(msg, "scene.json: objects[0].model.csg.union[1].torus: unknown node kind (expected union,");
}

TEST_F(RenderCli, WrongTypeStringForNumber) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"sphere": {"radius": "1"}})"))),
            "scene.json: objects[0].model.csg.sphere.radius: must be a number, got string \"1\"");
}

TEST_F(RenderCli, WrongTypeNumberForVector) {
  EXPECT_EQ(BadInput(Render(
                std::string("{") +
                R"("camera": {"position": 5, "look_at": [0, 0, 0], "width": 32, "height": 24, "hfov_deg": 40}})")),
            "scene.json: camera.position: must be an array of 3 numbers [x, y, z], got 5");
}

TEST_F(RenderCli, NonFiniteNumber) {
  // nlohmann::json refuses 1e999 with out_of_range.406 ("number overflow"); the reader turns it into a
  // path-naming InputError instead of an internal error.
  EXPECT_EQ(BadInput(Render(SceneWithModel("{\"sphere\": {\n  \"radius\": 1e999}}"))),
            "scene.json: objects[0].model.csg.sphere.radius: must be a finite number, got 1e999, beyond the range of "
            "a double (line 3, column 13)");
}

TEST_F(RenderCli, NonIntegerWidth) {
  EXPECT_EQ(
      BadInput(Render(
          R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 32.5, "height": 24, "hfov_deg": 40}})")),
      "scene.json: camera.width: must be an integer, got 32.5");
}

// --- degenerate primitives and CSG ------------------------------------------------------------------------

TEST_F(RenderCli, ZeroRadiusSphere) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(
                R"({"union": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]}}, {"sphere": {"radius": 0}}]})"))),
            "scene.json: objects[0].model.csg.union[1].sphere.radius: must be > 0, got 0");
}

TEST_F(RenderCli, NegativeCylinderRadius) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": -0.5}})"))),
            "scene.json: objects[0].model.csg.cylinder.radius: must be > 0, got -0.5");
}

TEST_F(RenderCli, ZeroLengthCylinder) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"cylinder": {"base": [0, 0, 1], "top": [0, 0, 1], "radius": 1}})"))),
            "scene.json: objects[0].model.csg.cylinder.top: must differ from base (the axis has zero length)");
}

TEST_F(RenderCli, EmptyPolyhedronNoPlanes) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"polyhedron": {"planes": []}})"))),
            "scene.json: objects[0].model.csg.polyhedron.planes: a bounded polyhedron needs at least 4 planes, got 0");
}

TEST_F(RenderCli, EmptyPolyhedronContradictoryPlanes) {
  // z >= 1 and z <= 0: nothing is inside.
  const std::string msg = BadInput(Render(SceneWithModel(
      R"({"polyhedron": {"planes": [[0,0,1,-1], [0,0,-1,0], [1,0,0,1], [-1,0,0,1], [0,1,0,1], [0,-1,0,1]]}})")));
  EXPECT_EQ(msg,
            "scene.json: objects[0].model.csg.polyhedron.planes: the planes enclose no bounded solid (empty, flat "
            "or unbounded polyhedron)");
}

TEST_F(RenderCli, UnboundedPolyhedron) {
  // A slab in x and z, open along y.
  EXPECT_EQ(
      BadInput(Render(SceneWithModel(R"({"polyhedron": {"planes": [[0,0,1,0], [0,0,-1,1], [1,0,0,0], [-1,0,0,1]]}})"))),
      "scene.json: objects[0].model.csg.polyhedron.planes: the planes enclose no bounded solid (empty, flat or "
      "unbounded polyhedron)");
}

TEST_F(RenderCli, NonPlanarPolygon) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"polygon": {"vertices": [[0,0,0], [1,0,0], [1,1,0.5], [0,1,0]]}})"))),
            "scene.json: objects[0].model.csg.polygon.vertices: the polygon is not planar (a vertex is 0.118 off its "
            "plane)");
}

TEST_F(RenderCli, NonConvexPolygon) {
  EXPECT_EQ(
      BadInput(Render(SceneWithModel(R"({"polygon": {"vertices": [[0,0,0], [2,0,0], [1,0.3,0], [2,2,0], [0,2,0]]}})"))),
      "scene.json: objects[0].model.csg.polygon.vertices: the polygon is not convex (vertices must go round it "
      "in one direction)");
}

TEST_F(RenderCli, CollinearPolygon) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"polygon": {"vertices": [[0,0,0], [1,0,0], [2,0,0]]}})"))),
            "scene.json: objects[0].model.csg.polygon.vertices: the polygon has zero area (collinear or repeated "
            "vertices)");
}

TEST_F(RenderCli, DifferenceWithOneOperand) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"difference": [{"sphere": {"radius": 1}}]})"))),
            "scene.json: objects[0].model.csg.difference: difference needs at least 2 operands, got 1");
}

TEST_F(RenderCli, NodeWithTwoPrimitives) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"sphere": {"radius": 1}, "box": {"min": [0,0,0], "max": [1,1,1]}})"))),
            "scene.json: objects[0].model.csg: a node has one operation or primitive, found both \"box\" and "
            "\"sphere\"");
}

TEST_F(RenderCli, EmptySolid) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(
                R"({"intersection": [{"sphere": {"radius": 1}}, {"sphere": {"center": [5, 0, 0], "radius": 1}}]})"))),
            "scene.json: objects[0].model.csg: the solid is empty");
}

TEST_F(RenderCli, SingularTransform) {
  EXPECT_EQ(BadInput(Render(SceneWithModel(R"({"sphere": {"radius": 1}, "transform": {"scale": [1, 0, 1]}})"))),
            "scene.json: objects[0].model.csg.transform.scale: scale factors must be non-zero (a zero scale flattens "
            "the solid)");
}

// --- models -----------------------------------------------------------------------------------------------

TEST_F(RenderCli, MissingModelFile) {
  const std::string msg =
      BadInput(Render(std::string("{") + kCamera + R"(, "objects": [{"model": "parts/gone.json"}]})"));
  EXPECT_EQ(msg, "scene.json: objects[0].model: cannot open model file parts/gone.json: no such file");
}

TEST_F(RenderCli, InlineModelFailsDeepInside) {
  const std::string scene = std::string("{") + kCamera + R"(, "objects": [
    {"model": {"csg": {"sphere": {"radius": 0.5}}}},
    {"model": {"csg": {"difference": [
        {"union": [{"sphere": {"radius": 1}}, {"sphere": {"center": [1, 0, 0], "radius": 1}},
                   {"box": {"min": [0, 0, 0], "max": [1, -1, 1]}}]},
        {"sphere": {"radius": 0.2}}]}}}]})";
  EXPECT_EQ(BadInput(Render(scene)),
            "scene.json: objects[1].model.csg.difference[0].union[2].box.max: must exceed min on every axis, but -1 <= "
            "0 on y");
}

TEST_F(RenderCli, ModelFileErrorNamesTheModelFile) {
  Write("parts/bad.json",
        R"({"name": "bad", "csg": {"union": [{"sphere": {"radius": 1}}, {"sphere": {"radius": 0}}]}})");
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + R"(, "objects": [{"model": "parts/bad.json"}]})")),
            "parts/bad.json: csg.union[1].sphere.radius: must be > 0, got 0 (model of scene.json: objects[0].model)");
}

TEST_F(RenderCli, ModelFileSyntaxError) {
  Write("parts/bad.json", "{\"csg\": {\"sphere\": {\"radius\": 1}}\n  \"name\": \"x\"}");
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + R"(, "objects": [{"model": "parts/bad.json"}]})")),
            "parts/bad.json: invalid JSON at line 2, column 8: syntax error while parsing object - unexpected string "
            "literal; expected '}' (model of scene.json: objects[0].model)");
}

TEST_F(RenderCli, ModelOfWrongType) {
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + R"(, "objects": [{"model": 7}]})")),
            "scene.json: objects[0].model: must be a model file path or an inline model object, got 7");
}

// --- camera, render settings, sun -------------------------------------------------------------------------

TEST_F(RenderCli, MissingCamera) {
  EXPECT_EQ(BadInput(Render(R"({"objects": []})")), "scene.json: camera: required key is missing");
}

TEST_F(RenderCli, CameraLookAtEqualsPosition) {
  EXPECT_EQ(
      BadInput(Render(
          R"({"camera": {"position": [1, 2, 3], "look_at": [1, 2, 3], "width": 32, "height": 24, "hfov_deg": 40}})")),
      "scene.json: camera.look_at: must differ from camera.position");
}

TEST_F(RenderCli, CameraFocalLengthWithoutPitch) {
  EXPECT_EQ(
      BadInput(Render(
          R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 32, "height": 24, "focal_length_mm": 8}})")),
      "scene.json: camera.pixel_pitch_um: required with focal_length_mm (or give hfov_deg instead)");
}

// camera.distortion (docs/file-formats.md): its coefficients are numbers, and a lens that folds the image
// or stretches it beyond any real lens is refused with the reason.
std::string CameraWithDistortion(const std::string& distortion, double hfov = 40, const std::string& projection = "") {
  return R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 32, "height": 24, "hfov_deg": )" +
         std::to_string(hfov) + projection + R"(, "distortion": )" + distortion + "}}";
}

TEST_F(RenderCli, DistortionNotANumber) {
  EXPECT_EQ(BadInput(Render(CameraWithDistortion(R"({"k1": "-0.2"})"))),
            "scene.json: camera.distortion.k1: must be a number, got string \"-0.2\"");
  EXPECT_EQ(BadInput(Render(CameraWithDistortion(R"({"k1": -0.2, "k5": 0})"))),
            "scene.json: camera.distortion.k5: unknown key (expected one of: k1, k2, p1, p2, k3)");
  EXPECT_EQ(BadInput(Render(CameraWithDistortion("-0.2"))),
            "scene.json: camera.distortion: must be an object, got -0.2");
}

TEST_F(RenderCli, DistortionNaN) {
  // JSON has no NaN (nor Infinity): the file does not parse.
  const std::string msg = BadInput(Render(CameraWithDistortion(R"({"k1": NaN})")));
  EXPECT_EQ(msg.rfind("scene.json: ", 0), 0u) << msg;
  EXPECT_CONTAINS(msg, "line 1, column ");
  EXPECT_EQ(BadInput(Render(CameraWithDistortion(R"({"p1": 1e400})"))),
            "scene.json: camera.distortion.p1: must be a finite number, got 1e400, beyond the range of a double "
            "(line 1, column 130)");
}

TEST_F(RenderCli, DistortionThatStretchesBeyondAnyLens) {
  EXPECT_EQ(BadInput(Render(CameraWithDistortion(R"({"k1": 1e6})"))),
            "scene.json: camera.distortion: stretches the image 313 times at ideal point (-0.007536, -0.006879) "
            "(normalised), in the image's extent: no lens distorts by more than a factor of 10");
}

TEST_F(RenderCli, DistortionThatFoldsAWideView) {
  EXPECT_EQ(BadInput(Render(CameraWithDistortion(R"({"k1": -1})", 100))),
            "scene.json: camera.distortion: folds the image: no ray reaches image point (-0.5, -0.5) px (the inverse "
            "of the distortion does not converge); lens distortion must map the image one-to-one");
}

TEST_F(RenderCli, DistortionOfAnotherProjection) {
  EXPECT_EQ(BadInput(Render(CameraWithDistortion(R"({"k1": -0.1})", 40, R"(, "projection": "pushbroom",
      "line_spacing_m": 0.1)"))),
            "scene.json: camera.distortion: applies only to a perspective camera (this one is \"pushbroom\"; the lens "
            "model distorts a central projection)");
}

// --width/--height keep the field of view, and a new aspect ratio reaches other parts of the lens.
TEST_F(RenderCli, SizeOverrideThatMakesTheDistortionFold) {
  const std::string scene = CameraWithDistortion(R"({"k1": -0.2})", 60);
  EXPECT_EQ(Render(scene, {"--width", "64", "-q"}).code, 0);  // the same view, twice the pixels
  fs::remove(dir_ / "out.png");
  const std::string msg = BadInput(Render(scene, {"--width", "32", "--height", "64"}));
  EXPECT_EQ(msg.rfind("--width: at 32x64 the camera's distortion folds the image: ", 0), 0u) << msg;
}

TEST_F(RenderCli, SamplesPerPixelNotASquare) {
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + R"(, "render": {"samples_per_pixel": 3}})")),
            "scene.json: render.samples_per_pixel: must be a square number (1, 4, 9, 16, ...): the samples form an n x "
            "n grid, got 3");
}

TEST_F(RenderCli, BadSunTime) {
  const std::string msg =
      BadInput(Render(std::string("{") + kCamera +
                      R"(, "sun": {"latitude_deg": 45, "longitude_deg": 7, "time": "2021-06-21 12:00"}})"));
  EXPECT_CONTAINS(msg, "scene.json: sun.time: invalid ISO 8601 time \"2021-06-21 12:00\"");
}

TEST_F(RenderCli, SunLatitudeOutOfRange) {
  EXPECT_EQ(
      BadInput(Render(std::string("{") + kCamera +
                      R"(, "sun": {"latitude_deg": 91, "longitude_deg": 7, "time": "2021-06-21T12:00:00+02:00"}})")),
      "scene.json: sun.latitude_deg: must be a finite number in [-90, 90] degrees, got 91");
}

TEST_F(RenderCli, SunFormsMixed) {
  EXPECT_EQ(BadInput(Render(std::string("{") + kCamera + R"(, "sun": {"azimuth_deg": 10, "direction": [0, 0, 1]}})")),
            "scene.json: sun: give one of azimuth_deg + elevation_deg, or direction, or latitude_deg + longitude_deg + "
            "time (or null for no sun), not a mix");
}

// --- outputs ----------------------------------------------------------------------------------------------

class RenderCliOutputs : public RenderCli {
 protected:
  RunResult RenderTo(const std::vector<std::string>& outArgs) {
    Write("scene.json", SceneWithModel(R"({"sphere": {"radius": 1}})"));
    std::vector<std::string> args = {"render", "scene.json"};
    args.insert(args.end(), outArgs.begin(), outArgs.end());
    return Run(args);
  }
};

TEST_F(RenderCliOutputs, OutputDirectoryMissing) {
  EXPECT_EQ(BadInput(RenderTo({"-o", "nodir/out.png"})),
            "nodir/out.png: cannot write: the directory nodir does not exist");
}

TEST_F(RenderCliOutputs, OutputUnderARegularFile) {
  // Tests run as root, for whom a read-only directory is writable: a path under a regular file cannot be.
  Write("file.txt", "x");
  EXPECT_EQ(BadInput(RenderTo({"-o", "file.txt/out.png"})),
            "file.txt/out.png: cannot write: file.txt is not a directory");
}

TEST_F(RenderCliOutputs, OutputInUnwritableDirectory) {
  // Nobody, root included, can create files in /proc.
  const std::string msg = BadInput(RenderTo({"-o", "/proc/etalon-out.png"}));
  EXPECT_CONTAINS(msg, "/proc/etalon-out.png: cannot write: cannot create a file in /proc: ");
  EXPECT_FALSE(fs::exists("/proc/etalon-out.png"));
}

TEST_F(RenderCliOutputs, SecondOutputUnwritableWritesNothing) {
  // The first output is fine, the --id one is not: neither may appear.
  const std::string msg = BadInput(RenderTo({"-o", "out.png", "--id", "/proc/etalon-id.png"}));
  EXPECT_CONTAINS(msg, "/proc/etalon-id.png: cannot write");
}

TEST_F(RenderCliOutputs, OutputIsADirectory) {
  fs::create_directory(dir_ / "out.png");
  const RunResult r = RenderTo({"-o", "out.png"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "etalon: out.png: cannot write: this is a directory\n");
  EXPECT_TRUE(fs::is_directory(dir_ / "out.png"));
  EXPECT_EQ(Listing(dir_), before_);
}

TEST_F(RenderCliOutputs, WrongOutputExtension) {
  EXPECT_EQ(BadInput(RenderTo({"-o", "out.bmp"})),
            "out.bmp: -o must be a .exr, .png, .tif, .tiff, .jpg or .jpeg file, got \".bmp\"");
  EXPECT_FALSE(fs::exists(dir_ / "out.bmp"));
}

TEST_F(RenderCliOutputs, WrongIdExtension) {
  EXPECT_EQ(BadInput(RenderTo({"-o", "out.png", "--id", "id.exr"})), "id.exr: --id must be a .png file, got \".exr\"");
}

TEST_F(RenderCliOutputs, TwoOutputsSameFile) {
  EXPECT_EQ(BadInput(RenderTo({"-o", "out.png", "--shadow", "./out.png"})),
            "./out.png: --shadow names the same file as -o");
}

TEST_F(RenderCliOutputs, RoiOutsideTheImage) {
  EXPECT_EQ(BadInput(RenderTo({"-o", "out.png", "--roi", "20,10,16,8"})),
            "--roi: 20,10,16,8 does not lie inside the 32x24 image");
}

TEST_F(RenderCliOutputs, RoiNotNumbers) {
  const std::string msg = BadInput(RenderTo({"-o", "out.png", "--roi", "0,0,a,4"}));
  EXPECT_CONTAINS(msg, "render: ");
  EXPECT_CONTAINS(msg, "--roi");
}

TEST_F(RenderCliOutputs, RoiTooFewNumbers) {
  const std::string msg = BadInput(RenderTo({"-o", "out.png", "--roi", "0,0,4"}));
  EXPECT_CONTAINS(msg, "--roi");
}

TEST_F(RenderCliOutputs, ValidRenderWritesExactlyTheRequestedFiles) {
  const RunResult r = RenderTo({"-o", "out.png", "--id", "id.png", "--shadow", "shadow.png", "--depth", "depth.exr"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(r.out.rfind("wrote out.png (32x24)", 0), 0u) << r.out;
  std::set<std::string> expected = before_;
  for (const char* f : {"out.png", "id.png", "shadow.png", "depth.exr"}) expected.insert(f);
  EXPECT_EQ(Listing(dir_), expected);
  for (const char* f : {"out.png", "id.png", "shadow.png", "depth.exr"}) EXPECT_GT(fs::file_size(dir_ / f), 0u) << f;
}

TEST_F(RenderCliOutputs, QuietValidRenderPrintsNothing) {
  const RunResult r = RenderTo({"-o", "out.exr", "-q"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty() && r.err.empty()) << r.out << r.err;
  std::set<std::string> expected = before_;
  expected.insert("out.exr");
  EXPECT_EQ(Listing(dir_), expected);
}

// -o x.jpg: an 8-bit sRGB JPEG at quality 95 of the same image as the PNG (within the JPEG's loss).
TEST_F(RenderCliOutputs, JpegOutputIsTheImageAtQuality95) {
  RunResult r = RenderTo({"-o", "out.png", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = RenderTo({"-o", "out.jpg", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = RenderTo({"-o", "out.jpeg", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  int bits = 0;
  const cv::Mat png = etalon::ReadImage((dir_ / "out.png").string());
  const cv::Mat jpg = etalon::ReadImage((dir_ / "out.jpg").string(), &bits);
  EXPECT_EQ(bits, 8);
  ASSERT_EQ(jpg.size(), png.size());
  ASSERT_EQ(jpg.channels(), 3);
  EXPECT_LT(cv::norm(png, jpg, cv::NORM_L1) / (png.total() * 3), 4.0);  // mean error in 8-bit levels
  EXPECT_EQ(etalon::test::ReadFile(dir_ / "out.jpg"), etalon::test::ReadFile(dir_ / "out.jpeg"));
  // Quality 95, not the library's 98: the JPEG quantisation tables say so (the luminance DC step is 2 at 95,
  // 1 at 98).
  const std::string bytes = etalon::test::ReadFile(dir_ / "out.jpg");
  const size_t dqt = bytes.find("\xff\xdb");
  ASSERT_NE(dqt, std::string::npos);
  EXPECT_EQ(static_cast<unsigned char>(bytes[dqt + 5]), 2u);
  fs::remove(dir_ / "out.png");
  EXPECT_EQ(BadInput(RenderTo({"-o", "x.jpg", "--bit-depth", "16"})),
            "--bit-depth: a JPEG output has 8 bits per channel, not 16");
}

TEST_F(RenderCli, SizeOverrideThatDegeneratesTheImage) {
  // A 1x100 camera at --height 10 would be 0 px wide (this used to abort in the camera's invariant check).
  const std::string scene =
      R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 1, "height": 100, "hfov_deg": 40}})";
  EXPECT_EQ(BadInput(Render(scene, {"--height", "10"})),
            "--height: keeping the camera's 1x100 aspect ratio gives a 0x10 image (each side must be 1 to 32768); give "
            "both --width and --height");
  // And 32768 px wide would make it 3276800 px high (this used to fail allocating 1.3 TB).
  EXPECT_EQ(BadInput(Render(scene, {"--width", "32768"})),
            "--width: keeping the camera's 1x100 aspect ratio gives a 32768x3276800 image (each side must be 1 to "
            "32768); give both --width and --height");
}

// Issue 20: the image size limits of a render (docs/limits.md), refused before anything is rendered.
TEST_F(RenderCli, ImageOverThePixelLimitIsRefused) {
  const std::string scene =
      R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 32, "height": 24, "hfov_deg": 40}})";
  EXPECT_EQ(BadInput(Render(scene, {"--width", "20000", "--height", "20000"})),
            "--width: a 20000x20000 image has 400000000 pixels, more than the limit of 268435456 (16384x16384)");
  EXPECT_EQ(
      BadInput(Render(
          R"({"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "width": 32768, "height": 32768, "hfov_deg": 40}})")),
      "scene.json: camera: a 32768x32768 image has 1073741824 pixels, more than the limit of 268435456 "
      "(16384x16384)");
}

TEST_F(RenderCli, JsonOverTheSizeLimitIsRefusedBeforeReading) {
  Write("scene.json", "{}");
  fs::resize_file(dir_ / "scene.json", (std::uintmax_t{256} << 20) + 1);  // sparse: nothing is written
  EXPECT_EQ(BadInput(Run({"render", "scene.json", "-o", "out.png"})),
            "scene.json: file too large for a JSON scene or model (over 256 MiB)");
}

// --- the command line -------------------------------------------------------------------------------------

TEST_F(RenderCli, SunBadNumber) {
  EXPECT_EQ(BadInput(Run({"sun", "--latitude", "abc", "--longitude", "0", "--time", "2020-01-01T00:00:00Z"})),
            "--latitude: expected a finite number, got \"abc\"");
}

TEST_F(RenderCli, SunMissingFlag) { EXPECT_EQ(BadInput(Run({"sun", "--latitude", "45"})), "--longitude: is required"); }

TEST_F(RenderCli, SunLatitudeOutOfRangeFlag) {
  EXPECT_EQ(BadInput(Run({"sun", "--latitude", "100", "--longitude", "0", "--time", "2020-01-01T00:00:00Z"})),
            "--latitude: must be a finite number in [-90, 90] degrees, got 100");
}

TEST_F(RenderCli, SunTimeWithoutOffset) {
  const std::string msg =
      BadInput(Run({"sun", "--latitude", "45", "--longitude", "0", "--time", "2020-01-01T00:00:00"}));
  EXPECT_CONTAINS(msg, "--time: ");
}

TEST_F(RenderCli, UnknownSubcommand) {
  const std::string msg = BadInput(Run({"frobnicate"}));
  EXPECT_CONTAINS(msg, "unknown command \"frobnicate\" (expected one of: render, sun");
}

TEST_F(RenderCli, NoSubcommand) { EXPECT_CONTAINS(BadInput(Run({})), "a command is required (one of: render, sun"); }

TEST_F(RenderCli, UnknownFlag) {
  Write("scene.json", SceneWithModel(R"({"sphere": {"radius": 1}})"));
  EXPECT_EQ(BadInput(Run({"render", "scene.json", "-o", "out.png", "--bogus"})),
            "render: The following argument was not expected: --bogus (see etalon render --help)");
}

TEST_F(RenderCli, MissingOutputFlag) {
  Write("scene.json", SceneWithModel(R"({"sphere": {"radius": 1}})"));
  EXPECT_EQ(BadInput(Run({"render", "scene.json"})), "render: --output is required (see etalon render --help)");
}

TEST_F(RenderCli, FlagValueOutOfRange) {
  Write("scene.json", SceneWithModel(R"({"sphere": {"radius": 1}})"));
  EXPECT_CONTAINS(BadInput(Run({"render", "scene.json", "-o", "out.png", "--width", "0"})), "render: --width: ");
}

TEST_F(RenderCli, HelpAndVersion) {
  RunResult r = Run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_CONTAINS(r.out, "render");
  EXPECT_CONTAINS(r.out, "sun");
  r = Run({"render", "--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* flag : {"--output", "--width", "--height", "--id", "--shadow", "--depth", "--normal", "--roi"})
    EXPECT_CONTAINS(r.out, flag);
  r = Run({"sun", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_CONTAINS(r.out, "--latitude");
  r = Run({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("etalon ", 0), 0u) << r.out;
  EXPECT_EQ(Listing(dir_), before_);
}

}  // namespace
