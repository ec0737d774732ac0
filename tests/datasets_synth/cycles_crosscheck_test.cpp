// The Cycles export's geometry against etalon's: each scene is rendered by etalon (its id image) and by Blender
// Cycles from the exported script in id mode (the object-index pass, one sample at each pixel centre), and the
// two classifications — nothing, ground, objects[i] — must agree on ≥ 99 % of the pixels away from etalon's id
// boundaries (the edge band: pixels with a differing id among their 8 neighbours). Label crosscheck; skipped,
// with the reason printed, when `blender` is not installed.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/cycles_export.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;

std::string Part(const char* name) { return std::string(ETALON_SOURCE_DIR) + "/models/parts/" + name + ".json"; }

// A camera `distance` from `aim`, its axis `tilt_deg` off vertical, seen from azimuth `azimuth_deg`.
nlohmann::json TiltedCamera(const Vec3& aim, double distance, double tilt_deg, double azimuth_deg, double hfov_deg) {
  const double t = Radians(tilt_deg), a = Radians(azimuth_deg);
  const Vec3 eye = aim + distance * Vec3(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
  return {{"position", {eye.x, eye.y, eye.z}},
          {"look_at", {aim.x, aim.y, aim.z}},
          {"hfov_deg", hfov_deg},
          {"width", 320},
          {"height", 240}};
}

// The six bank parts in a 3 × 2 grid under a camera tilted by 40°.
nlohmann::json BankParts() {
  nlohmann::json objects = nlohmann::json::array();
  const char* names[] = {"bracket", "cone", "cube", "flange", "prism", "sphere"};
  for (int i = 0; i < 6; ++i)
    objects.push_back({{"model", Part(names[i])},
                       {"position", {0.15 * (i % 3 - 1), 0.15 * (i / 3) - 0.075, 0}},
                       {"azimuth_deg", 35.0 * i + 10}});
  return {{"camera", TiltedCamera(Vec3(0, 0, 0.02), 0.6, 40, 30, 52)},
          {"sun", {{"azimuth_deg", 135}, {"elevation_deg", 40}}},
          {"ground", {{"height", 0}, {"albedo", 0.3}}},
          {"objects", objects}};
}

// A drilled block (a union minus a through hole along z, a cross bore along y and a slot) with the bracket and
// the flange, under a camera tilted by 78° that sees the sky above the horizon.
nlohmann::json DrilledBlock() {
  const nlohmann::json block = {
      {"name", "drilled_block"},
      {"csg",
       {{"difference",
         {{{"union",
            {{{"box", {{"min", {-0.04, -0.03, 0}}, {"max", {0.04, 0.03, 0.04}}}}},
             {{"cylinder", {{"base", {0, 0, 0.04}}, {"top", {0, 0, 0.06}}, {"radius", 0.018}}}}}}},
          {{"cylinder", {{"base", {0, 0, -0.01}}, {"top", {0, 0, 0.07}}, {"radius", 0.01}}}},
          {{"cylinder", {{"base", {0.026, -0.05, 0.02}}, {"top", {0.026, 0.05, 0.02}}, {"radius", 0.007}}}},
          {{"box", {{"min", {-0.05, -0.004, 0.025}}, {"max", {-0.02, 0.004, 0.05}}}}}}}}}};
  return {{"camera", TiltedCamera(Vec3(0, 0, 0.03), 0.35, 78, -60, 48)},
          {"sun", {{"azimuth_deg", 200}, {"elevation_deg", 30}}},
          {"ground", {{"height", 0}, {"albedo", 0.3}}},
          {"objects",
           {{{"model", block}, {"position", {0, 0, 0}}, {"azimuth_deg", 20}},
            {{"model", Part("bracket")}, {"position", {-0.06, 0.11, 0}}, {"azimuth_deg", 250}},
            {{"model", Part("flange")}, {"position", {0.08, -0.1, 0}}, {"azimuth_deg", 75}}}}};
}

// The other shapes the export meshes: an ellipsoid cut by a box, a box with a complemented sphere (a dent), a
// rotated and skewed ellipsoid, a leaning cone frustum — close to the camera, so their meshes are fine.
nlohmann::json CurvedShapes() {
  const nlohmann::json dome = nlohmann::json::parse(R"({"name": "dome", "csg": {"intersection": [
      {"ellipsoid": {"center": [0, 0, 0], "radii": [0.04, 0.03, 0.035]}},
      {"box": {"min": [-0.05, -0.05, 0], "max": [0.05, 0.05, 0.05]}}]}})");
  const nlohmann::json dented = {{"name", "dented"},
                                 {"csg",
                                  {{"intersection",
                                    {{{"box", {{"min", {-0.03, -0.03, 0}}, {"max", {0.03, 0.03, 0.05}}}}},
                                     {{"complement", {{"sphere", {{"center", {0, 0, 0.05}}, {"radius", 0.025}}}}}}}}}}};
  const nlohmann::json egg = {
      {"name", "egg"},
      {"csg",
       {{"sphere", {{"center", {0, 0, 0}}, {"radius", 1}}},
        {"transform", {{"scale", {0.035, 0.015, 0.015}}, {"rotate_deg", {0, 30, 40}}, {"translate", {0, 0, 0.03}}}}}}};
  const nlohmann::json leaning = {
      {"name", "leaning"},
      {"csg",
       {{"cone", {{"base", {0, 0, 0}}, {"base_radius", 0.025}, {"top", {0.02, 0.01, 0.05}}, {"top_radius", 0.01}}}}}};
  return {{"camera", TiltedCamera(Vec3(0, 0, 0.02), 0.3, 50, 120, 45)},
          {"sun", {{"azimuth_deg", 60}, {"elevation_deg", 55}}},
          {"ground", {{"height", 0}, {"albedo", 0.3}}},
          {"objects",
           {{{"model", dome}, {"position", {-0.05, -0.05, 0}}},
            {{"model", dented}, {"position", {0.06, -0.04, 0}}, {"azimuth_deg", 15}},
            {{"model", egg}, {"position", {-0.04, 0.06, 0}}},
            {{"model", leaning}, {"position", {0.06, 0.06, 0}}, {"azimuth_deg", 200}}}}};
}

// True where all 8 neighbours of a pixel have its id (outside the edge band).
cv::Mat AwayFromEdges(const cv::Mat& id) {
  cv::Mat m(id.size(), CV_8U, cv::Scalar(0));
  for (int y = 1; y + 1 < id.rows; ++y)
    for (int x = 1; x + 1 < id.cols; ++x) {
      bool uniform = true;
      for (int dy = -1; dy <= 1 && uniform; ++dy)
        for (int dx = -1; dx <= 1 && uniform; ++dx)
          uniform = id.at<std::uint16_t>(y + dy, x + dx) == id.at<std::uint16_t>(y, x);
      m.at<std::uint8_t>(y, x) = uniform ? 1 : 0;
    }
  return m;
}

class CyclesCrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!cycles::BlenderAvailable())
      GTEST_SKIP() << "blender is not installed (scripts/install_deps.sh installs it): the Cycles cross-check "
                      "did not run";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / fmt::format("etalon_cycles_{}_{}", info->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (dir_.empty()) return;
    if (HasFailure() || std::getenv("ETALON_KEEP_CYCLES"))
      std::cout << "[ cycles   ] files kept in " << dir_.string() << "\n";
    else
      fs::remove_all(dir_);
  }

  cv::Mat CyclesIds(const Scene& scene) {
    cycles::CyclesExportOptions o;
    o.mode = cycles::CyclesMode::kId;
    o.threads = 2;
    o.workDir = dir_.string();
    o.photoFile = (dir_ / "photo.exr").string();
    o.indexFile = (dir_ / "index.exr").string();
    const std::string script = (dir_ / "scene.py").string();
    std::ofstream(script) << cycles::ExportCyclesScript(scene, o);
    const cycles::CyclesRunResult r = cycles::RunBlender(script, dir_.string());
    EXPECT_EQ(r.exitCode, 0) << "blender failed: " << r.lastMessage << " (log " << r.logFile << ")";
    if (r.exitCode != 0) return {};
    return cycles::ReadCyclesIds(o.indexFile);
  }

  void Compare(const nlohmann::json& json, const std::string& name) {
    const Scene scene = BuildScene(ParseSceneDescription(ReadJson(json, name + ".json", "")));
    const RenderOutput e = Render(scene);
    const cv::Mat ids = CyclesIds(scene);
    ASSERT_FALSE(ids.empty());
    ASSERT_EQ(ids.size(), e.id.size());
    WriteImage((dir_ / "etalon_id.png").string(), e.id);
    WriteImage((dir_ / "cycles_id.png").string(), ids);
    const cv::Mat away = AwayFromEdges(e.id);
    const int considered = cv::countNonZero(away);
    const int agree = cv::countNonZero((e.id == ids) & away);
    const int all = cv::countNonZero(e.id == ids);
    const double agreement = static_cast<double>(agree) / std::max(considered, 1);
    std::cout << fmt::format("[ cycles   ] {:<14} agreement {:.4f} % of {} px away from edges; {:.4f} % of all {} px\n",
                             name, 100 * agreement, considered, 100.0 * all / static_cast<double>(ids.total()),
                             ids.total());
    for (size_t k = 0; k < scene.objects().size(); ++k)
      EXPECT_GT(cv::countNonZero(e.id == static_cast<std::uint16_t>(k + 2)), 300)
          << "object " << k << " hardly visible";
    EXPECT_GE(agreement, 0.99) << name;
  }

  fs::path dir_;
};

TEST_F(CyclesCrossCheck, BankPartsUnderATiltedCamera) { Compare(BankParts(), "bank_parts"); }

TEST_F(CyclesCrossCheck, DrilledBlockWithTheSkyInView) {
  const nlohmann::json j = DrilledBlock();
  Compare(j, "drilled_block");
  // The camera sees above the horizon: the background class is tested too.
  const Scene scene = BuildScene(ParseSceneDescription(ReadJson(j, "drilled_block.json", "")));
  EXPECT_GT(cv::countNonZero(Render(scene).id == 0), 1000);
}

TEST_F(CyclesCrossCheck, CutAndComplementedCurvedShapes) { Compare(CurvedShapes(), "curved_shapes"); }

}  // namespace
}  // namespace etalon
