// Agreement with an independent CSG tracer: each scene is rendered by etalon and by POV-Ray 3.7 (exported
// exactly by datasets_synth/include/etalon/datasets_synth/povray_export.h) and the id and shadow images are compared
// away from boundaries.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;
using pov::PovMode;

// --- The scenes (inline models, so the model parser is exercised too) ---------------------------------

const char* kBoxesAndSpheres = R"({
  "camera": {"position": [12, -14, 9], "look_at": [0, 0, 1], "hfov_deg": 30, "width": 240, "height": 180},
  "sun": {"azimuth_deg": 135, "elevation_deg": 40},
  "ground": {"height": 0, "albedo": 0.3},
  "objects": [
    {"model": {"name": "block", "csg": {"box": {"min": [-1, -1, 0], "max": [1, 1, 1.5]}}}, "position": [0, 0, 0], "azimuth_deg": 20},
    {"model": {"name": "ball", "csg": {"sphere": {"center": [0, 0, 1], "radius": 1}}}, "position": [3, 2, 0]},
    {"model": {"name": "post", "csg": {"box": {"min": [-0.5, -0.5, 0], "max": [0.5, 0.5, 3]}}}, "position": [-3, 1, 0], "azimuth_deg": -35},
    {"model": {"name": "egg", "csg": {"ellipsoid": {"center": [0, 0, 0.8], "radii": [1.5, 0.7, 0.8]}}}, "position": [1, -3.5, 0], "azimuth_deg": 45},
    {"model": {"name": "float", "csg": {"sphere": {"center": [0, 0, 2.5], "radius": 0.6}}}, "position": [-1.5, -3, 0]}
  ]})";

const char* kCylindersAndCones = R"({
  "camera": {"position": [11, -13, 8], "look_at": [0, -0.5, 1], "hfov_deg": 32, "width": 240, "height": 180},
  "sun": {"azimuth_deg": 200, "elevation_deg": 35},
  "ground": {"height": 0},
  "objects": [
    {"model": {"name": "pillar", "csg": {"cylinder": {"base": [0, 0, 0], "top": [0, 0, 2], "radius": 0.8}}}, "position": [0, 0, 0]},
    {"model": {"name": "log", "csg": {"cylinder": {"base": [-1.5, 0, 0.5], "top": [1.5, 0, 0.5], "radius": 0.5}}}, "position": [0, 3, 0], "azimuth_deg": 30},
    {"model": {"name": "spike", "csg": {"cone": {"base": [0, 0, 0], "base_radius": 1, "top": [0, 0, 2.5], "top_radius": 0}}}, "position": [3, -1, 0]},
    {"model": {"name": "frustum", "csg": {"cone": {"base": [0, 0, 0], "base_radius": 1.2, "top": [0, 0, 1.5], "top_radius": 0.5}}}, "position": [-3, -1, 0]},
    {"model": {"name": "leaning", "csg": {"cylinder": {"base": [0, 0, 0.3], "top": [1, 1, 2], "radius": 0.4}}}, "position": [-1, -4, 0]},
    {"model": {"name": "funnel", "csg": {"cone": {"base": [0, 0, 0], "base_radius": 0.3, "top": [0, 0, 1.5], "top_radius": 1.0}}}, "position": [2.5, -4.5, 0]}
  ]})";

const char* kPolyhedra = R"({
  "camera": {"position": [9, -11, 7], "look_at": [0, 0, 0.7], "hfov_deg": 30, "width": 240, "height": 180},
  "sun": {"azimuth_deg": 110, "elevation_deg": 50},
  "ground": {"height": 0},
  "objects": [
    {"model": {"name": "prism", "csg": {"polyhedron": {"planes": [[0, 0, 1, 0], [0, 0, -1, 1.5], [0, 1, 0, 0.8], [-1.8, -1, 0, 1], [1.8, -1, 0, 1]]}}},
     "position": [0, 0, 0], "azimuth_deg": 15},
    {"model": {"name": "tetra", "csg": {"polyhedron": {"planes": [[0, 0, 1, 0], [0, -1, -0.6, 1.2], [0.8660254, 0.5, -0.6, 1.2], [-0.8660254, 0.5, -0.6, 1.2]]}}},
     "position": [2.8, 1.5, 0], "azimuth_deg": 40},
    {"model": {"name": "hexprism", "csg": {"polyhedron": {"planes": [[0, 0, 1, 0], [0, 0, -1, 1], [-1, 0, 0, 0.8], [-0.5, -0.8660254, 0, 0.8], [0.5, -0.8660254, 0, 0.8],
                                                                   [1, 0, 0, 0.8], [0.5, 0.8660254, 0, 0.8], [-0.5, 0.8660254, 0, 0.8]]}}},
     "position": [-2.8, 1, 0], "azimuth_deg": 10},
    {"model": {"name": "panel", "csg": {"polygon": {"vertices": [[-1, 0, 0.2], [1, 0, 0.2], [1, 0, 1.8], [-1, 0, 1.8]]}}},
     "position": [0.5, -3, 0], "azimuth_deg": 25},
    {"model": {"name": "wedge", "csg": {"polyhedron": {"planes": [[0, 0, 1, 0], [1, 0, 0, 1], [-1, 0, 0, 1], [0, 1, 0, 0.7], [0, -1, 0, 0.7], [0, -0.8, -1, 1.2]]}}},
     "position": [-2.5, -2.5, 0], "azimuth_deg": -20}
  ]})";

const char* kCsgOperations = R"({
  "camera": {"position": [10, -12, 9], "look_at": [0, 0, 0.8], "hfov_deg": 33, "width": 240, "height": 180},
  "sun": {"azimuth_deg": 150, "elevation_deg": 45},
  "ground": {"height": 0},
  "objects": [
    {"model": {"name": "tower", "csg": {"union": [{"box": {"min": [-1, -1, 0], "max": [1, 1, 1]}},
                                                  {"cylinder": {"base": [0, 0, 1], "top": [0, 0, 2], "radius": 0.5}}]}},
     "position": [0, 0, 0], "azimuth_deg": 10},
    {"model": {"name": "rounded", "csg": {"intersection": [{"box": {"min": [-1, -1, 0], "max": [1, 1, 2]}},
                                                           {"sphere": {"center": [0, 0, 1], "radius": 1.3}}]}},
     "position": [3.2, 1.5, 0], "azimuth_deg": 33},
    {"model": {"name": "drilled", "csg": {"difference": [{"box": {"min": [-1.2, -0.6, 0], "max": [1.2, 0.6, 1.2]}},
                                                         {"cylinder": {"base": [0, -1, 0.6], "top": [0, 1, 0.6], "radius": 0.4}},
                                                         {"sphere": {"center": [1.2, 0.6, 1.2], "radius": 0.5}}]}},
     "position": [-3, 1, 0], "azimuth_deg": -25},
    {"model": {"name": "dented", "csg": {"intersection": [{"box": {"min": [-1, -1, 0], "max": [1, 1, 1.6]}},
                                                          {"complement": {"sphere": {"center": [0, 0, 1.6], "radius": 0.9}}}]}},
     "position": [0.5, -3.2, 0], "azimuth_deg": 5},
    {"model": {"name": "cup", "csg": {"difference": [{"cylinder": {"base": [0, 0, 0], "top": [0, 0, 1.5], "radius": 0.9}},
                                                     {"cone": {"base": [0, 0, 0.3], "base_radius": 0.3, "top": [0, 0, 1.6], "top_radius": 0.75}}]}},
     "position": [3.5, -2.2, 0]}
  ]})";

const char* kNestedTransforms = R"({
  "camera": {"position": [9, -10, 8], "look_at": [0, 0, 0.7], "hfov_deg": 33, "width": 240, "height": 180},
  "sun": {"azimuth_deg": 160, "elevation_deg": 38},
  "ground": {"height": 0},
  "objects": [
    {"model": {"name": "assembly", "csg": {"union": [
        {"box": {"min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]}, "transform": {"scale": [2, 1, 0.5], "rotate_deg": [0, 0, 30], "translate": [0, 0, 0.25]}},
        {"union": [{"cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": 0.3}}, {"sphere": {"center": [0, 0, 1], "radius": 0.45}}],
         "transform": {"rotate_deg": [20, 0, 0], "translate": [0.5, 0, 0.5]}},
        {"difference": [{"box": {"min": [-0.4, -0.4, 0], "max": [0.4, 0.4, 0.8]}}, {"cylinder": {"base": [0, -1, 0.4], "top": [0, 1, 0.4], "radius": 0.25}}],
         "transform": {"scale": 1.5, "rotate_deg": [0, 0, -45], "translate": [-1.2, 0.6, 0]}}],
        "transform": {"rotate_deg": [0, 0, 10]}}},
     "position": [0, 0, 0], "azimuth_deg": 0},
    {"model": {"name": "assembly2", "csg": {"union": [
        {"box": {"min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]}, "transform": {"scale": [2, 1, 0.5], "rotate_deg": [0, 0, 30], "translate": [0, 0, 0.25]}},
        {"union": [{"cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": 0.3}}, {"sphere": {"center": [0, 0, 1], "radius": 0.45}}],
         "transform": {"rotate_deg": [20, 0, 0], "translate": [0.5, 0, 0.5]}}]}},
     "position": [2.5, 2.5, 0], "azimuth_deg": 120},
    {"model": {"name": "skew_egg", "csg": {"sphere": {"center": [0, 0, 0], "radius": 1},
                                           "transform": {"scale": [1.5, 0.6, 0.6], "rotate_deg": [0, 30, 40], "translate": [0, 0, 1]}}},
     "position": [-2.8, -2, 0]},
    {"model": {"name": "mirrored_cone", "csg": {"cone": {"base": [0, 0, 0], "base_radius": 0.8, "top": [0.4, 0.3, 1.6], "top_radius": 0.2},
                                                "transform": {"scale": [-1, 1.3, 1], "rotate_deg": [0, 0, 15]}}},
     "position": [2, -3, 0], "azimuth_deg": 70}
  ]})";

// Bicubic patches (§3.4.4): a curved sail and a hill (single Bézier patches), two Bézier patches joined
// along a seam, and a closed periodic B-spline torus; POV-Ray tessellates its bicubic_patch 64 × 64 per patch.
const char* kBicubicPatches =
    R"({"camera":{"position":[11,-13,9],"look_at":[0,0,0.8],"hfov_deg":32,"width":240,"height":180},"sun":{"azimuth_deg":140,"elevation_deg":42},"ground":{"height":0},"objects":[{"model":{"name":"sail","csg":{"bezier_patch":{"control_points":[[-1.5,-0.135,0.2],[-1.5,-0.135,1.0],[-1.5,-0.135,1.8],[-1.5,-0.135,2.6],[-0.5,-0.045,0.2],[-0.5,0.63,1.0],[-0.5,0.63,1.8],[-0.5,-0.045,2.6],[0.5,0.045,0.2],[0.5,0.72,1.0],[0.5,0.72,1.8],[0.5,0.045,2.6],[1.5,0.135,0.2],[1.5,0.135,1.0],[1.5,0.135,1.8],[1.5,0.135,2.6]]}}},"position":[0,0,0],"azimuth_deg":15},{"model":{"name":"hill","csg":{"bezier_patch":{"control_points":[[-1.2,-1.2,0.15],[-1.2,-0.4,0.35],[-1.2,0.4,0.55],[-1.2,1.2,0.75],[-0.4,-1.2,0.15],[-0.4,-0.4,1.95],[-0.4,0.4,2.15],[-0.4,1.2,0.75],[0.4,-1.2,0.15],[0.4,-0.4,1.95],[0.4,0.4,2.15],[0.4,1.2,0.75],[1.2,-1.2,0.15],[1.2,-0.4,0.35],[1.2,0.4,0.55],[1.2,1.2,0.75]]}}},"position":[3.2,1.8,0],"azimuth_deg":30},{"model":{"name":"torus","csg":{"bezier_patch":{"form":"bspline","grid":[[[1.75,0.0,0.9],[1.6182,0.0,1.2182],[1.3,0.0,1.35],[0.9818,0.0,1.2182],[0.85,0.0,0.9],[0.9818,0.0,0.5818],[1.3,0.0,0.45],[1.6182,0.0,0.5818]],[[1.5155,0.875,0.9],[1.4014,0.8091,1.2182],[1.1258,0.65,1.35],[0.8503,0.4909,1.2182],[0.7361,0.425,0.9],[0.8503,0.4909,0.5818],[1.1258,0.65,0.45],[1.4014,0.8091,0.5818]],[[0.875,1.5155,0.9],[0.8091,1.4014,1.2182],[0.65,1.1258,1.35],[0.4909,0.8503,1.2182],[0.425,0.7361,0.9],[0.4909,0.8503,0.5818],[0.65,1.1258,0.45],[0.8091,1.4014,0.5818]],[[0.0,1.75,0.9],[0.0,1.6182,1.2182],[0.0,1.3,1.35],[0.0,0.9818,1.2182],[0.0,0.85,0.9],[0.0,0.9818,0.5818],[0.0,1.3,0.45],[0.0,1.6182,0.5818]],[[-0.875,1.5155,0.9],[-0.8091,1.4014,1.2182],[-0.65,1.1258,1.35],[-0.4909,0.8503,1.2182],[-0.425,0.7361,0.9],[-0.4909,0.8503,0.5818],[-0.65,1.1258,0.45],[-0.8091,1.4014,0.5818]],[[-1.5155,0.875,0.9],[-1.4014,0.8091,1.2182],[-1.1258,0.65,1.35],[-0.8503,0.4909,1.2182],[-0.7361,0.425,0.9],[-0.8503,0.4909,0.5818],[-1.1258,0.65,0.45],[-1.4014,0.8091,0.5818]],[[-1.75,0.0,0.9],[-1.6182,0.0,1.2182],[-1.3,0.0,1.35],[-0.9818,0.0,1.2182],[-0.85,0.0,0.9],[-0.9818,0.0,0.5818],[-1.3,0.0,0.45],[-1.6182,0.0,0.5818]],[[-1.5155,-0.875,0.9],[-1.4014,-0.8091,1.2182],[-1.1258,-0.65,1.35],[-0.8503,-0.4909,1.2182],[-0.7361,-0.425,0.9],[-0.8503,-0.4909,0.5818],[-1.1258,-0.65,0.45],[-1.4014,-0.8091,0.5818]],[[-0.875,-1.5155,0.9],[-0.8091,-1.4014,1.2182],[-0.65,-1.1258,1.35],[-0.4909,-0.8503,1.2182],[-0.425,-0.7361,0.9],[-0.4909,-0.8503,0.5818],[-0.65,-1.1258,0.45],[-0.8091,-1.4014,0.5818]],[[-0.0,-1.75,0.9],[-0.0,-1.6182,1.2182],[-0.0,-1.3,1.35],[-0.0,-0.9818,1.2182],[-0.0,-0.85,0.9],[-0.0,-0.9818,0.5818],[-0.0,-1.3,0.45],[-0.0,-1.6182,0.5818]],[[0.875,-1.5155,0.9],[0.8091,-1.4014,1.2182],[0.65,-1.1258,1.35],[0.4909,-0.8503,1.2182],[0.425,-0.7361,0.9],[0.4909,-0.8503,0.5818],[0.65,-1.1258,0.45],[0.8091,-1.4014,0.5818]],[[1.5155,-0.875,0.9],[1.4014,-0.8091,1.2182],[1.1258,-0.65,1.35],[0.8503,-0.4909,1.2182],[0.7361,-0.425,0.9],[0.8503,-0.4909,0.5818],[1.1258,-0.65,0.45],[1.4014,-0.8091,0.5818]]],"wrap":[true,true],"closed":true}}},"position":[-3,1,0]},{"model":{"name":"wall","csg":{"bezier_patch":{"patches":[[[-2.0,0.0,0.1],[-1.3333,0.4456,0.1],[-0.6667,0.4042,0.1],[0.0,-0.0789,0.1],[-2.0,0.1947,0.7],[-1.3333,0.4987,0.7],[-0.6667,0.2578,0.7],[0.0,-0.2649,0.7],[-2.0,0.3587,1.3],[-1.3333,0.4732,1.3],[-0.6667,0.0706,1.3],[0.0,-0.4091,1.3],[-2.0,0.466,1.9],[-1.3333,0.3729,1.9],[-0.6667,-0.1278,1.9],[0.0,-0.4888,1.9]],[[0.0,-0.0789,0.1],[0.6667,-0.4758,0.1],[1.3333,-0.3528,0.1],[2.0,0.1558,0.1],[0.0,-0.2649,0.7],[0.6667,-0.4981,0.7],[1.3333,-0.1869,0.7],[2.0,0.3285,0.7],[0.0,-0.4091,1.3],[0.6667,-0.4417,1.3],[1.3333,0.0084,1.3],[2.0,0.4494,1.3],[0.0,-0.4888,1.9],[0.6667,-0.3156,1.9],[1.3333,0.2024,1.9],[2.0,0.4993,1.9]]]}}},"position":[0.5,-3.3,0],"azimuth_deg":-10}]})";

const char* kMutualShadows = R"({
  "camera": {"position": [-6, -14, 7], "look_at": [0, 0, 1], "hfov_deg": 30, "width": 240, "height": 180},
  "sun": {"azimuth_deg": 250, "elevation_deg": 25},
  "ground": {"height": 0},
  "objects": [
    {"model": {"name": "tall", "csg": {"box": {"min": [-0.4, -0.4, 0], "max": [0.4, 0.4, 4]}}}, "position": [-3, 0, 0], "azimuth_deg": 10},
    {"model": {"name": "wall", "csg": {"box": {"min": [-0.15, -2, 0], "max": [0.15, 2, 1.8]}}}, "position": [0, 0, 0]},
    {"model": {"name": "drum", "csg": {"cylinder": {"base": [0, 0, 0], "top": [0, 0, 1.4], "radius": 0.7}}}, "position": [2, 1, 0]},
    {"model": {"name": "ball", "csg": {"sphere": {"center": [0, 0, 0.7], "radius": 0.7}}}, "position": [2, -1.6, 0]},
    {"model": {"name": "arch", "csg": {"difference": [{"box": {"min": [-0.3, -1.2, 0], "max": [0.3, 1.2, 2]}},
                                                      {"cylinder": {"base": [-1, 0, 0], "top": [1, 0, 0], "radius": 0.8}}]}},
     "position": [-1.5, -3, 0], "azimuth_deg": 15}
  ]})";

// --- Harness -------------------------------------------------------------------------------------------

Scene BuildFromJson(const nlohmann::json& j, const std::string& name) {
  return BuildScene(ParseSceneDescription(ReadJson(j, name + ".json", "")));
}

// Moves the camera and every object by `offset` (the far-from-origin variant of a scene).
nlohmann::json Shifted(nlohmann::json j, const Vec3& offset) {
  auto add = [&](nlohmann::json& v) {
    for (int a = 0; a < 3; ++a) v[static_cast<size_t>(a)] = v[static_cast<size_t>(a)].get<double>() + offset[a];
  };
  add(j["camera"]["position"]);
  add(j["camera"]["look_at"]);
  for (auto& o : j["objects"]) {
    if (!o.contains("position")) o["position"] = {0, 0, 0};
    add(o["position"]);
  }
  j["ground"]["height"] = j["ground"].value("height", 0.0) + offset.z;
  return j;
}

// True where the 3×3 neighbourhood of (i, j) holds one value only.
template <class T>
cv::Mat Interior(const cv::Mat& img) {
  cv::Mat m(img.size(), CV_8U, cv::Scalar(0));
  for (int i = 0; i < img.rows; ++i)
    for (int j = 0; j < img.cols; ++j) {
      const T v = img.at<T>(i, j);
      bool uniform = true;
      for (int di = -1; di <= 1 && uniform; ++di)
        for (int dj = -1; dj <= 1 && uniform; ++dj) {
          const int y = i + di, x = j + dj;
          if (y >= 0 && y < img.rows && x >= 0 && x < img.cols && img.at<T>(y, x) != v) uniform = false;
        }
      m.at<std::uint8_t>(i, j) = uniform ? 1 : 0;
    }
  return m;
}

struct Agreement {
  double id = 0, shadow = 0;
  int idPixels = 0, shadowPixels = 0;
};

class PovrayCrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!pov::PovrayAvailable()) GTEST_SKIP() << "povray is not installed (scripts/install_deps.sh installs it)";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / fmt::format("etalon_povray_{}_{}", info->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (dir_.empty()) return;
    if (HasFailure() || std::getenv("ETALON_KEEP_POVRAY"))
      std::cout << "[ povray  ] files kept in " << dir_.string() << "\n";
    else
      fs::remove_all(dir_);
  }

  // Renders `mode` with POV-Ray into dir_/<tag>.png and returns the image (CV_32FC3, 0–65535).
  cv::Mat RenderPov(const Scene& scene, PovMode mode, const std::string& tag, bool nativeShapes = false) {
    pov::PovExportOptions opt;
    opt.mode = mode;
    opt.nativeShapes = nativeShapes;
    const std::string pov = (dir_ / (tag + ".pov")).string();
    std::ofstream(pov) << pov::ExportPovScene(scene, opt);
    pov::PovRunOptions run;
    run.width = scene.camera.width();
    run.height = scene.camera.height();
    run.threads = 2;
    run.workDir = dir_.string();
    const std::string png = (dir_ / (tag + ".png")).string();
    const pov::PovRunResult r = pov::RunPovray(pov, png, run);
    EXPECT_EQ(r.exitCode, 0) << "povray failed; see " << r.logFile;
    if (r.exitCode != 0) return {};
    return ReadImage(png);
  }

  Agreement Compare(const Scene& scene, const std::string& name, bool nativeShapes = false) {
    const RenderOutput e = Render(scene);
    WriteImage((dir_ / "etalon_id.png").string(), e.id);
    WriteImage((dir_ / "etalon_shadow.png").string(), e.shadow);
    const cv::Mat povId = RenderPov(scene, PovMode::kId, "pov_id", nativeShapes);
    const cv::Mat povLit = RenderPov(scene, PovMode::kShadow, "pov_shadow", nativeShapes);
    Agreement a;
    if (povId.empty() || povLit.empty()) return a;
    const cv::Mat ids = pov::DecodePovIds(povId);
    const cv::Mat shadow = pov::DecodePovShadow(povLit, ids);
    WriteImage((dir_ / "pov_id_decoded.png").string(), ids);
    WriteImage((dir_ / "pov_shadow_decoded.png").string(), shadow);
    EXPECT_EQ(ids.size(), e.id.size());
    const cv::Mat idIn = Interior<std::uint16_t>(e.id) & Interior<std::uint16_t>(ids);
    const cv::Mat shIn = idIn & Interior<std::uint8_t>(e.shadow) & Interior<std::uint8_t>(shadow);
    int idOk = 0, shOk = 0;
    cv::Mat diff(ids.size(), CV_8UC3, cv::Scalar::all(0));  // red: id differs, green: shadow differs (interior)
    for (int i = 0; i < ids.rows; ++i)
      for (int j = 0; j < ids.cols; ++j) {
        if (idIn.at<std::uint8_t>(i, j)) {
          ++a.idPixels;
          const bool same = e.id.at<std::uint16_t>(i, j) == ids.at<std::uint16_t>(i, j);
          idOk += same;
          if (!same) diff.at<cv::Vec3b>(i, j)[0] = 255;
        }
        if (shIn.at<std::uint8_t>(i, j)) {
          ++a.shadowPixels;
          const bool same = e.shadow.at<std::uint8_t>(i, j) == shadow.at<std::uint8_t>(i, j);
          shOk += same;
          if (!same) diff.at<cv::Vec3b>(i, j)[1] = 255;
        }
      }
    WriteImage((dir_ / "diff.png").string(), diff);
    a.id = a.idPixels ? static_cast<double>(idOk) / a.idPixels : 0;
    a.shadow = a.shadowPixels ? static_cast<double>(shOk) / a.shadowPixels : 0;
    const int idDiffAll = cv::countNonZero(e.id != ids), shDiffAll = cv::countNonZero(e.shadow != shadow);
    std::cout << fmt::format(
        "[ povray  ] {:<16} id agreement {:.4f}% of {} px, shadow agreement {:.4f}% of {} px"
        " (all {} px incl. boundaries: {} id, {} shadow differ)\n",
        name, 100 * a.id, a.idPixels, 100 * a.shadow, a.shadowPixels, ids.total(), idDiffAll, shDiffAll);
    // Every object must actually be in view, or the scene tests nothing.
    for (size_t k = 0; k < scene.objects().size(); ++k)
      EXPECT_GT(cv::countNonZero(e.id == static_cast<std::uint16_t>(k + 2)), 400)
          << "object " << k << " hardly visible";
    EXPECT_GE(a.id, 0.995) << name;
    EXPECT_GE(a.shadow, 0.99) << name;
    return a;
  }

  void CheckScene(const char* json, const std::string& name) {
    Compare(BuildFromJson(nlohmann::json::parse(json), name), name);
  }

  fs::path dir_;
};

// The ray tree (§3.5) against POV-Ray's: a mirror sphere and a glass sphere over a black-and-white checker
// board, lit by a uniform sky only (POV: ambient only), so that every radiance is a fixed fraction of the sky
// and the board's pattern is unambiguous. Both images are thresholded at half the sky; the pattern seen in
// (reflected by, refracted through) each sphere must agree on ≥ 98 % of its pixels away from the pattern's
// edges and the silhouettes. The board is a union of 24 × 24 tiles (1.5 units) of two materials.
nlohmann::json CheckerSpheres(const nlohmann::json& glass, bool groundTexture) {
  nlohmann::json tiles = nlohmann::json::array();
  for (int y = -8; y < 16; ++y)
    for (int x = -12; x < 12; ++x)
      tiles.push_back({{"box", {{"min", {1.5 * x, 1.5 * y, -0.2}}, {"max", {1.5 * (x + 1), 1.5 * (y + 1), 0}}}},
                       {"material", {{"albedo", (x + y) % 2 == 0 ? 0.9 : 0.1}}}});
  nlohmann::json j = {
      {"camera",
       {{"position", {0.4, -8, 2.2}}, {"look_at", {0, 0, 1.1}}, {"hfov_deg", 40}, {"width", 240}, {"height", 180}}},
      {"ground", nullptr},
      {"render", {{"max_depth", 8}, {"min_weight", 1.0 / 255}}},
      {"objects",
       {{{"model", {{"name", "board"}, {"csg", {{"union", tiles}}}}}},
        {{"model",
          {{"name", "mirror"},
           {"material", {{"albedo", 0.0}, {"mirror", 1.0}}},
           {"csg", {{"sphere", {{"center", {0, 0, 0}}, {"radius", 1.3}}}}}}},
         {"position", {-1.6, 0.3, 1.4}}},
        {{"model",
          {{"name", "glass"}, {"material", glass}, {"csg", {{"sphere", {{"center", {0, 0, 0}}, {"radius", 1.3}}}}}}},
         {"position", {1.6, -0.2, 1.4}}}}}};
  if (groundTexture) {
    // The same board as the ground's checker texture (texture.h), exported as POV's checker pigment.
    j["ground"] = {{"height", 0}, {"texture", {{"type", "checker"}, {"size", 1.5}, {"albedo", 0.9}, {"albedo2", 0.1}}}};
    j["objects"].erase(0);
  }
  return j;
}

TEST_F(PovrayCrossCheck, MirrorAndGlassSpheresOverACheckerBoard) {
  const nlohmann::json clear = {{"albedo", 0.0}, {"transparency", 1.0}, {"ior", 1.5}};
  const nlohmann::json dense = {{"albedo", 0.0}, {"transparency", 1.0}, {"ior", 1.9}};
  for (const auto& [name, glass, groundTexture] :
       {std::tuple<std::string, nlohmann::json, bool>{"checker_ground", clear, true},
        std::tuple<std::string, nlohmann::json, bool>{"dense_glass_ground", dense, true},
        std::tuple<std::string, nlohmann::json, bool>{"tile_board", clear, false}}) {
    Scene scene = BuildFromJson(CheckerSpheres(glass, groundTexture), name);
    const std::uint16_t base = groundTexture ? 1 : 2;  // the board's id: the ground, or an object
    scene.lighting = Lighting{};
    scene.lighting.sky.radiance = Rgb(1.0);  // the sky only: radiance = albedo × sky on the board's top
    const RenderOutput e = Render(scene);
    const cv::Mat pov = RenderPov(scene, PovMode::kShaded, name);
    ASSERT_FALSE(pov.empty());
    ASSERT_EQ(pov.size(), e.radiance.size());
    // AutoExposure maps the sky to 1 in POV's output (0–65535).
    cv::Mat eG, pG;
    cv::extractChannel(e.radiance, eG, 1);
    cv::extractChannel(pov, pG, 1);
    const cv::Mat eBin = eG > 0.5, pBin = pG > 0.5 * 65535.0;
    WriteImage((dir_ / (name + "_etalon.png")).string(), eBin);
    WriteImage((dir_ / (name + "_pov.png")).string(), pBin);
    // Away from edges: 3×3-uniform in both patterns; 5×5-uniform id (2 px from the silhouettes).
    const cv::Mat ids = e.id;
    cv::Mat idInner(ids.size(), CV_8U, cv::Scalar(0));
    for (int i = 2; i < ids.rows - 2; ++i)
      for (int j = 2; j < ids.cols - 2; ++j) {
        bool same = true;
        for (int di = -2; di <= 2 && same; ++di)
          for (int dj = -2; dj <= 2 && same; ++dj)
            same = ids.at<std::uint16_t>(i + di, j + dj) == ids.at<std::uint16_t>(i, j);
        idInner.at<std::uint8_t>(i, j) = same ? 255 : 0;
      }
    const cv::Mat mask = idInner & Interior<std::uint8_t>(eBin) & Interior<std::uint8_t>(pBin);
    for (const auto& [sphere, id] : {std::pair<std::string, int>{"mirror", base + 1}, {"glass", base + 2}}) {
      int n = 0, agree = 0, white = 0;
      for (int i = 0; i < ids.rows; ++i)
        for (int j = 0; j < ids.cols; ++j) {
          if (ids.at<std::uint16_t>(i, j) != id || !mask.at<std::uint8_t>(i, j)) continue;
          ++n;
          agree += eBin.at<std::uint8_t>(i, j) == pBin.at<std::uint8_t>(i, j);
          white += eBin.at<std::uint8_t>(i, j) != 0;
        }
      const double frac = n ? static_cast<double>(agree) / n : 0.0;
      std::cout << fmt::format("[ povray  ] {} {} sphere: pattern agreement {:.2f}% of {} px ({} white)\n", name,
                               sphere, 100 * frac, n, white);
      EXPECT_GT(n, 800) << name << " " << sphere;
      EXPECT_GT(white, n / 10) << name << " " << sphere;  // the pattern is really there: both colours
      EXPECT_LT(white, n - n / 10) << name << " " << sphere;
      EXPECT_GE(frac, 0.98) << name << " " << sphere;
    }
    // And the board seen directly.
    int n = 0, agree = 0;
    for (int i = 0; i < ids.rows; ++i)
      for (int j = 0; j < ids.cols; ++j)
        if (ids.at<std::uint16_t>(i, j) == base && mask.at<std::uint8_t>(i, j)) {
          ++n;
          agree += eBin.at<std::uint8_t>(i, j) == pBin.at<std::uint8_t>(i, j);
        }
    EXPECT_GE(static_cast<double>(agree) / std::max(n, 1), 0.99) << name;
  }
}

TEST_F(PovrayCrossCheck, BoxesAndSpheres) { CheckScene(kBoxesAndSpheres, "boxes_spheres"); }
TEST_F(PovrayCrossCheck, CylindersAndCones) { CheckScene(kCylindersAndCones, "cylinders_cones"); }
TEST_F(PovrayCrossCheck, Polyhedra) { CheckScene(kPolyhedra, "polyhedra"); }
TEST_F(PovrayCrossCheck, UnionIntersectionDifferenceComplement) { CheckScene(kCsgOperations, "csg_operations"); }
TEST_F(PovrayCrossCheck, NestedTransforms) { CheckScene(kNestedTransforms, "nested_transforms"); }
TEST_F(PovrayCrossCheck, ObjectsShadowEachOtherAndTheGround) { CheckScene(kMutualShadows, "mutual_shadows"); }
TEST_F(PovrayCrossCheck, BicubicPatches) { CheckScene(kBicubicPatches, "bicubic_patches"); }

TEST_F(PovrayCrossCheck, CameraLookingStraightDown) {
  nlohmann::json j = nlohmann::json::parse(kCsgOperations);
  j["camera"] = {
      {"position", {0.3, -0.5, 16}}, {"look_at", {0.3, -0.5, 0}}, {"hfov_deg", 36}, {"width", 240}, {"height", 180}};
  Compare(BuildFromJson(j, "top_down"), "top_down");
}

TEST_F(PovrayCrossCheck, OrthographicAndIsometricCameras) {
  nlohmann::json j = nlohmann::json::parse(kCsgOperations);
  j["camera"] = {{"projection", "orthographic"},
                 {"position", {10, -12, 9}},
                 {"look_at", {0, 0, 0.8}},
                 {"view_width_m", 11},
                 {"width", 240},
                 {"height", 180}};
  Compare(BuildFromJson(j, "ortho"), "orthographic");
  j["camera"]["projection"] = "isometric";
  Compare(BuildFromJson(j, "iso"), "isometric");
}

TEST_F(PovrayCrossCheck, FarFromTheOrigin) {
  Compare(BuildFromJson(Shifted(nlohmann::json::parse(kCsgOperations), Vec3(1e4, -1e4, 0)), "far"), "far_1e4");
  Compare(BuildFromJson(Shifted(nlohmann::json::parse(kCylindersAndCones), Vec3(-1e4, 1e4, 25)), "far2"),
          "far_1e4_cones");
}

// The native-shape export (box/sphere/cylinder/cone, used by the benchmark) must draw the same solids.
TEST_F(PovrayCrossCheck, NativeShapeExportMatches) {
  Compare(BuildFromJson(nlohmann::json::parse(kCylindersAndCones), "native"), "native_cones", true);
  Compare(BuildFromJson(nlohmann::json::parse(kBoxesAndSpheres), "native2"), "native_boxes", true);
}

// The pinhole conventions (pixel centres at integers, principal point at the centre, hfov across W pixels)
// are invisible to a boundary-excluding metric: check each object's centroid to a small fraction of a pixel.
TEST_F(PovrayCrossCheck, PixelGridMatchesToASmallFractionOfAPixel) {
  nlohmann::json j = nlohmann::json::parse(kBoxesAndSpheres);
  j["camera"]["width"] = 200;  // non-square, even × odd, to catch half-pixel and aspect errors
  j["camera"]["height"] = 151;
  const Scene scene = BuildFromJson(j, "grid");
  const RenderOutput e = Render(scene);
  const cv::Mat ids = pov::DecodePovIds(RenderPov(scene, PovMode::kId, "grid"));
  ASSERT_EQ(ids.size(), e.id.size());
  for (size_t k = 0; k < scene.objects().size(); ++k) {
    const auto id = static_cast<std::uint16_t>(k + 2);
    const cv::Moments me = cv::moments(e.id == id, true), mp = cv::moments(ids == id, true);
    ASSERT_GT(me.m00, 100);
    const double dx = me.m10 / me.m00 - mp.m10 / mp.m00, dy = me.m01 / me.m00 - mp.m01 / mp.m00;
    std::cout << fmt::format("[ povray  ] object {} centroid offset ({:+.4f}, {:+.4f}) px, area {} vs {}\n", k, dx, dy,
                             me.m00, mp.m00);
    EXPECT_LT(std::fabs(dx), 0.05);
    EXPECT_LT(std::fabs(dy), 0.05);
    EXPECT_NEAR(me.m00, mp.m00, 0.01 * me.m00 + 5);
  }
}

}  // namespace
}  // namespace etalon
