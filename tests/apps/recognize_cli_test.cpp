// `etalon recognize` on bad input (issue 3, acceptance 4): an unreadable, corrupt or empty photo, a photo
// whose size differs from the camera's, conditions without a camera, no models, a model that fails to
// parse — each one line on stderr naming the file (or flag) and the problem, exit code 2, no output file —
// and a sun below the horizon, which is legitimate: the part is still recognised on sky light alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "etalon/core/image_io.h"
#include "etalon/renderer/camera.h"
#include "support/cli_run.h"
#include "support/image_headers.h"
#include "support/scene_json.h"

namespace {

using etalon::test::Listing;
using etalon::test::RunEtalon;
using etalon::test::RunResult;
using etalon::test::WriteFile;
namespace fs = std::filesystem;

const std::string kParts = std::string(ETALON_SOURCE_DIR) + "/models/parts/";

// A small camera over the belt (160×120 keeps every run well under a second).
std::string Conditions(double sunElevation_deg, int width = 160, int height = 120, bool camera = true) {
  const std::string cam = R"("camera": { "position": [0.08, -0.3, 0.42], "look_at": [0, 0, 0], "width": )" +
                          std::to_string(width) + R"(, "height": )" + std::to_string(height) +
                          R"(, "hfov_deg": 40 }, )";
  return "{ " + (camera ? cam : std::string()) + R"("sun": { "azimuth_deg": 200, "elevation_deg": )" +
         std::to_string(sunElevation_deg) + R"( }, "ground": { "height": 0, "albedo": 0.3 },
  "search": { "azimuth_step_deg": 10 } })";
}

// The same conditions as a scene with a bracket at azimuth 120°, for `etalon render` to make the photo.
std::string PhotoScene(double sunElevation_deg, int width = 160, int height = 120,
                       const std::string& model = "bracket") {
  nlohmann::json s = nlohmann::json::parse(Conditions(sunElevation_deg, width, height));
  s.erase("search");
  s["objects"] = {{{"model", kParts + model + ".json"}, {"position", {0, 0, 0}}, {"azimuth_deg", 120}}};
  s["render"] = {{"samples_per_pixel", 4}};
  return s.dump();
}

class RecognizeCli : public etalon::test::TempDirTest {
 protected:
  // Renders photo.png from a scene (the setup of a test, not under test).
  void MakePhoto(const std::string& scene) {
    Write("scene.json", scene);
    const RunResult r = RunEtalon({"render", "scene.json", "-o", "photo.png"}, dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    fs::remove(dir_ / "scene.json");
  }
  RunResult Recognize(const std::vector<std::string>& models = {kParts + "cube.json", kParts + "bracket.json"},
                      const std::string& photo = "photo.png") {
    std::vector<std::string> args = {"recognize", "--photo", photo,      "--conditions",
                                     "cond.json", "-o",      "out.json", "-q"};
    if (!models.empty()) {
      args.push_back("--models");
      args.insert(args.end(), models.begin(), models.end());
    }
    before_ = Listing(dir_);
    return RunEtalon(args, dir_);
  }
  // Exit code 2, exactly one line on stderr, nothing on stdout, no file created; returns the line.
  std::string BadInput(const RunResult& r) {
    EXPECT_EQ(r.code, 2) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr is not one line: " << r.err;
    EXPECT_EQ(r.err.rfind("etalon: ", 0), 0u) << r.err;
    EXPECT_EQ(Listing(dir_), before_) << "files were created or removed";
    EXPECT_FALSE(fs::exists(dir_ / "out.json"));
    return r.err;
  }

  std::set<std::string> before_;
};

#define EXPECT_CONTAINS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

TEST_F(RecognizeCli, UnreadablePhoto) {
  Write("cond.json", Conditions(40));
  const std::string msg = BadInput(Recognize({kParts + "cube.json"}, "gone.png"));
  EXPECT_CONTAINS(msg, "gone.png");
}

TEST_F(RecognizeCli, CorruptPhoto) {
  Write("cond.json", Conditions(40));
  Write("bad.png", std::string("\x89PNG\r\n\x1a\n", 8) + "this is not image data at all");
  const std::string msg = BadInput(Recognize({kParts + "cube.json"}, "bad.png"));
  EXPECT_CONTAINS(msg, "bad.png");
}

TEST_F(RecognizeCli, EmptyPhoto) {
  Write("cond.json", Conditions(40));
  Write("empty.png", "");
  const std::string msg = BadInput(Recognize({kParts + "cube.json"}, "empty.png"));
  EXPECT_CONTAINS(msg, "empty.png");
}

TEST_F(RecognizeCli, PhotoSizeDiffersFromCamera) {
  MakePhoto(PhotoScene(40));
  Write("cond.json", Conditions(40, 200, 150));
  const std::string msg = BadInput(Recognize());
  EXPECT_CONTAINS(msg, "photo.png");
  EXPECT_CONTAINS(msg, "160x120");
  EXPECT_CONTAINS(msg, "200x150");
}

// Issue 20: sizes are checked from the photo's header, before decoding. The files below are only headers
// (a few hundred bytes): decoding them would allocate the declared size first and then fail as corrupt.
TEST_F(RecognizeCli, PhotoSizeDiffersFromCameraIsRefusedFromTheHeader) {
  Write("cond.json", Conditions(40));
  Write("big.png", etalon::test::PngDeclaring(16000, 16000, 2));  // 3 GiB as floats, within the limits
  EXPECT_EQ(BadInput(Recognize({kParts + "cube.json"}, "big.png")),
            "etalon: big.png: the photo is 16000x16000 but cond.json says camera 160x120\n");
}

TEST_F(RecognizeCli, PhotoOverThePixelLimitIsRefusedFromTheHeader) {
  Write("cond.json", Conditions(40));
  Write("huge.png", etalon::test::PngDeclaring(30000, 30000));
  Write("huge.jpg", etalon::test::JpegDeclaring(30000, 30000));
  for (const std::string photo : {"huge.png", "huge.jpg"}) {
    // `recognize` compares the header with the camera first (it used to decode for 23 s and 4.4 GB first).
    EXPECT_EQ(BadInput(Recognize({kParts + "cube.json"}, photo)),
              "etalon: " + photo + ": the photo is 30000x30000 but cond.json says camera 160x120\n");
    // `etalon psf` knows no camera: the pixel limit refuses it (it used to run for minutes at 18 GB).
    before_ = Listing(dir_);
    EXPECT_EQ(
        BadInput(RunEtalon({"psf", "--photo", photo}, dir_)),
        "etalon: " + photo + ": image too large: 30000x30000 pixels, more than the limit of 268435456 (16384x16384)\n");
  }
}

TEST_F(RecognizeCli, ConditionsWithoutCamera) {
  MakePhoto(PhotoScene(40));
  Write("cond.json", Conditions(40, 160, 120, false));
  const std::string msg = BadInput(Recognize());
  EXPECT_CONTAINS(msg, "cond.json");
  EXPECT_CONTAINS(msg, "camera");
}

TEST_F(RecognizeCli, NoModels) {
  MakePhoto(PhotoScene(40));
  Write("cond.json", Conditions(40));
  const std::string msg = BadInput(Recognize({}));
  EXPECT_CONTAINS(msg, "--models");
}

TEST_F(RecognizeCli, ModelFailsToParse) {
  MakePhoto(PhotoScene(40));
  Write("cond.json", Conditions(40));
  Write("broken.json", R"({ "name": "broken", "csg": { "box": { "min": [0, 0, 0], "max": [1, 1 } } })");
  const std::string msg = BadInput(Recognize({kParts + "cube.json", "broken.json"}));
  EXPECT_CONTAINS(msg, "broken.json");
}

TEST_F(RecognizeCli, SunBelowTheHorizonStillRecognisesOnSkyLight) {
  MakePhoto(PhotoScene(-10));
  Write("cond.json", Conditions(-10));
  const RunResult r = Recognize();
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "out.json"));
  EXPECT_TRUE(j["detected"].get<bool>());
  EXPECT_EQ(j["type"], "bracket");
  const double az = j["azimuth_deg"].get<double>();
  EXPECT_LT(std::fabs(std::remainder(az - 120.0, 360.0)), 3.0) << az;
}

// The overlay outlines the object itself (its id-image pixels), not its cast shadow: with the sun at 25° the
// bracket's shadow reaches well beyond the part, and every outline pixel must lie next to the part.
TEST_F(RecognizeCli, OverlayOutlinesTheObjectNotItsShadow) {
  Write("scene.json", PhotoScene(25));
  RunResult r =
      RunEtalon({"render", "scene.json", "-o", "photo.png", "--id", "id.png", "--shadow", "shadow.png", "-q"}, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  Write("cond.json", Conditions(25));
  r = RunEtalon({"recognize", "--photo", "photo.png", "--conditions", "cond.json", "--models", kParts + "bracket.json",
                 "--overlay", "overlay.png", "-q"},
                dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat ov = etalon::ReadImage((dir_ / "overlay.png").string());
  const cv::Mat id = etalon::ReadImage((dir_ / "id.png").string());
  const cv::Mat shadow = etalon::ReadImage((dir_ / "shadow.png").string());
  ASSERT_EQ(ov.size(), id.size());
  cv::Mat object = id >= 2.0f, near;                     // CV_8U 255 on the part
  cv::dilate(object, near, cv::Mat::ones(5, 5, CV_8U));  // 2 px: the outline is drawn around the pixels
  // The ground in shadow, more than 2 px from the part: where an outline of object ∪ shadow would run.
  const cv::Mat groundShadow = (id == 1.0f) & (shadow > 127.0f) & ~near;
  ASSERT_GT(cv::countNonZero(groundShadow), 40) << "the test scene needs a visible cast shadow";
  int outline = 0, strays = 0;
  for (int i = 0; i < ov.rows; ++i)
    for (int j = 0; j < ov.cols; ++j) {
      const cv::Vec3f p = ov.at<cv::Vec3f>(i, j);                      // R, G, B
      if (!(p[1] > 200.0f && p[0] < 90.0f && p[2] < 90.0f)) continue;  // the green outline
      if (i < 28) continue;                                            // the caption band
      ++outline;
      if (!near.at<std::uint8_t>(i, j)) ++strays;
    }
  EXPECT_GT(outline, 20);
  EXPECT_EQ(strays, 0) << "outline pixels away from the part (on its shadow?) out of " << outline;
}

// A part near the image border whose long shadow runs out of the image (case part_00135 of the seed-2026
// set): the template keeps the part of the reference that stays inside as long as it holds most of the
// object itself. The old rule (≥ 60 % of object ∪ shadow, all-or-nothing) never placed the template there
// and returned a wrong azimuth and position (230°, 14 mm off, score 0.69).
TEST_F(RecognizeCli, PartWhoseShadowLeavesTheImageIsFound) {
  const std::string cond =
      R"({ "camera": { "position": [0.24366, 0.08772, 0.61341], "look_at": [0.22257, -0.10852, 0.0],
    "width": 640, "height": 480, "hfov_deg": 33.458997 },
    "sun": { "azimuth_deg": 270.64, "elevation_deg": 29.8 }, "ground": { "height": 0, "albedo": 0.222 },
    "sky": { "diffuse_ratio": 0.3126 } })";
  nlohmann::json scene = nlohmann::json::parse(cond);
  scene["objects"] = {
      {{"model", kParts + "bracket.json"}, {"position", {0.35188, -0.08706, 0}}, {"azimuth_deg", 255.79}}};
  scene["render"] = {{"samples_per_pixel", 4}};
  Write("scene.json", scene.dump());
  RunResult r = RunEtalon({"render", "scene.json", "-o", "photo.png", "-q"}, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  Write("cond.json", cond);
  r = Recognize({kParts + "cube.json", kParts + "bracket.json", kParts + "prism.json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "out.json"));
  EXPECT_TRUE(j["detected"].get<bool>());
  EXPECT_EQ(j["type"], "bracket");
  EXPECT_LT(std::fabs(std::remainder(j["azimuth_deg"].get<double>() - 255.79, 360.0)), 2.0) << j["azimuth_deg"];
  EXPECT_NEAR(j["position_world"][0].get<double>(), 0.35188, 0.002);
  EXPECT_NEAR(j["position_world"][1].get<double>(), -0.08706, 0.002);
}

// Off a terminal (here: a pipe) the result JSON is printed as before, with the answer's keys first and the
// candidates last (issue 17); the -o file holds the same text. A cone among cone and bracket candidates: the
// bracket stays the runner-up (margin and runner_up are present).
TEST_F(RecognizeCli, JsonOffATerminalHasTheAnswerFirst) {
  MakePhoto(PhotoScene(40, 160, 120, "cone"));
  Write("cond.json", Conditions(40));
  const RunResult r = RunEtalon({"recognize", "--photo", "photo.png", "--conditions", "cond.json", "--models",
                                 kParts + "cone.json", kParts + "bracket.json", "-o", "out.json"},
                                dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  const std::vector<std::string> first = {"type",  "azimuth_deg", "position_px", "position_world",
                                          "score", "margin",      "runner_up",   "detected"};
  ASSERT_GE(keys.size(), first.size() + 1);
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + static_cast<long>(first.size())), first);
  EXPECT_EQ(keys.back(), "candidates");
  EXPECT_EQ(keys[first.size()], "instances");
  for (const char* k : {"symmetry_deg", "psf", "noise_sigma", "pyramid", "timing_ms", "work"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(keys.size(), first.size() + 8);  // nothing else
  // A candidate's own keys in the same order.
  std::vector<std::string> candidateKeys;
  for (const auto& item : j["candidates"][0].items()) candidateKeys.push_back(item.key());
  EXPECT_EQ(candidateKeys, (std::vector<std::string>{"type", "azimuth_deg", "position_px", "position_world", "score",
                                                     "joint_score", "level_scores"}));
  EXPECT_EQ(r.out, etalon::test::ReadFile(dir_ / "out.json"));
  EXPECT_EQ(j["type"], "cone");
  EXPECT_EQ(j["runner_up"]["type"], "bracket");
}

// --human: the summary a terminal gets (type, azimuth, position in px and world, score, margin to the
// runner-up, time), and no JSON; --json and --human exclude each other.
TEST_F(RecognizeCli, HumanSummary) {
  MakePhoto(PhotoScene(40, 160, 120, "cone"));
  Write("cond.json", Conditions(40));
  const RunResult r = RunEtalon({"recognize", "--photo", "photo.png", "--conditions", "cond.json", "--models",
                                 kParts + "cone.json", kParts + "bracket.json", "--human"},
                                dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_EQ(r.out.rfind("detected   cone (score 0.", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find('{'), std::string::npos) << r.out;
  EXPECT_CONTAINS(r.out, "\nazimuth    0.00 deg (any: a body of revolution)\n");
  EXPECT_CONTAINS(r.out, " px; world (");
  EXPECT_CONTAINS(r.out, "\nrunner-up  bracket (score ");
  EXPECT_CONTAINS(r.out, "), margin 0.");
  EXPECT_CONTAINS(r.out, "\ntime       ");
  EXPECT_CONTAINS(r.out, "\njson       not written (-o FILE or --json)\n");
  const RunResult both = RunEtalon({"recognize", "--photo", "photo.png", "--conditions", "cond.json", "--models",
                                    kParts + "cube.json", "--human", "--json"},
                                   dir_);
  etalon::test::ExpectOneLineBadInput(both, "--json");
}

// The search knobs of `evaluate` are accepted by `recognize` too (one option group), with --threads.
TEST_F(RecognizeCli, AcceptsTheSharedSearchKnobsAndThreads) {
  MakePhoto(PhotoScene(40));
  Write("cond.json", Conditions(40));
  const RunResult r = RunEtalon({"recognize",
                                 "--photo",
                                 "photo.png",
                                 "--conditions",
                                 "cond.json",
                                 "--models",
                                 kParts + "bracket.json",
                                 "--threads",
                                 "1",
                                 "--localise-step",
                                 "45",
                                 "--sweep-step",
                                 "10",
                                 "--no-reuse",
                                 "--final-samples",
                                 "1",
                                 "--type-prune-margin",
                                 "0.2",
                                 "--max-scale-change",
                                 "0.3",
                                 "--coarsest-level",
                                 "2",
                                 "--json"},
                                dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["detected"].get<bool>());
  EXPECT_EQ(j["pyramid"]["coarsest_level"], 2);
  etalon::test::ExpectOneLineBadInput(RunEtalon({"recognize", "--photo", "photo.png", "--conditions", "cond.json",
                                                 "--models", kParts + "bracket.json", "--threads", "-1"},
                                                dir_),
                                      "--threads");
}

// Known fixed content (conditions `objects`): a fixture 60 mm tall stands 65 mm from the part, on four
// sides — in front of it (hiding a third of it from the camera), behind it, and beside it in its shadow or
// casting one. With the fixture in the conditions every reference has it in place, the correlation leaves
// it and its shadow out on both sides, the part is found at its pose, and the fixture is never reported.
// (Without the fixture in the conditions, 0 of 8 such placements gave the right answer.)
TEST_F(RecognizeCli, FixedContentInTheConditionsHidesAndIsNeverReported) {
  for (const double side_deg : {0.0, 90.0, 180.0, 270.0}) {
    SCOPED_TRACE(side_deg);
    const double fx = 0.065 * std::cos(side_deg * M_PI / 180), fy = 0.065 * std::sin(side_deg * M_PI / 180);
    nlohmann::json cond = nlohmann::json::parse(Conditions(45, 320, 240));
    cond["objects"] = {
        {{"model",
          {{"name", "fixture"}, {"csg", {{"box", {{"min", {-0.012, -0.03, 0}}, {"max", {0.012, 0.03, 0.06}}}}}}}},
         {"position", {fx, fy, 0}},
         {"azimuth_deg", 0}}};
    nlohmann::json scene = cond;
    scene.erase("search");
    scene["objects"].push_back({{"model", kParts + "bracket.json"}, {"position", {0, 0, 0}}, {"azimuth_deg", 120}});
    scene["render"] = {{"samples_per_pixel", 4}};
    MakePhoto(scene.dump());
    Write("cond.json", cond.dump());
    const RunResult r = Recognize({kParts + "cube.json", kParts + "bracket.json", kParts + "prism.json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "out.json"));
    EXPECT_TRUE(j["detected"].get<bool>());
    EXPECT_EQ(j["type"], "bracket");
    EXPECT_LT(std::fabs(std::remainder(j["azimuth_deg"].get<double>() - 120.0, 360.0)), 1.0) << j["azimuth_deg"];
    EXPECT_NEAR(j["position_world"][0].get<double>(), 0.0, 0.001);
    EXPECT_NEAR(j["position_world"][1].get<double>(), 0.0, 0.001);
    for (const auto& c : j["candidates"]) EXPECT_NE(c["type"], "fixture");
  }
}

// Fixed content whose model fails to load or parse is bad input of the conditions file: one line naming
// the file and the JSON path, exit 2, no output.
TEST_F(RecognizeCli, FixedContentWhoseModelFailsIsBadInput) {
  MakePhoto(PhotoScene(45));
  nlohmann::json cond = nlohmann::json::parse(Conditions(45));
  cond["objects"] = {{{"model", "missing_fixture.json"}, {"position", {0.05, 0, 0}}}};
  Write("cond.json", cond.dump());
  RunResult r = Recognize();
  etalon::test::ExpectOneLineBadInput(r, "missing_fixture.json");
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));
  cond["objects"] = {{{"model", {{"name", "fixture"}, {"csg", {{"box", {{"min", {0, 0, 0}}}}}}}}}};
  Write("cond.json", cond.dump());
  r = Recognize();
  etalon::test::ExpectOneLineBadInput(r, "objects[0].model");
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));
}

// search.max_instances must be a whole number in 1 … 64: 0, negative, fractional or absurd values are bad
// input of the conditions file (one line naming the file and the JSON path, exit 2, no output).
TEST_F(RecognizeCli, MaxInstancesOutOfRangeIsBadInput) {
  MakePhoto(PhotoScene(45));
  for (const nlohmann::json& n :
       {nlohmann::json(0), nlohmann::json(-2), nlohmann::json(1000000), nlohmann::json(1.5), nlohmann::json("four")}) {
    SCOPED_TRACE(n.dump());
    nlohmann::json cond = nlohmann::json::parse(Conditions(45));
    cond["search"]["max_instances"] = n;
    Write("cond.json", cond.dump());
    const std::string line = BadInput(Recognize());
    EXPECT_CONTAINS(line, "cond.json");
    EXPECT_CONTAINS(line, "search.max_instances");
  }
}

// Four parts in one photo — two brackets (one touching a cube that partly hides it from the camera), a cube
// and a prism: with max_instances 6 each is reported once, best first, with its type and pose; the top-level
// answer repeats instances[0]; every instance carries its upright rotation.
TEST_F(RecognizeCli, SeveralPartsAreEachReportedOnceWithTheirPoses) {
  struct Part {
    std::string model;
    double x, y, azimuth;
  };
  const std::vector<Part> parts = {
      {"bracket", 0, 0, 120}, {"cube", 0.045, -0.085, 20}, {"prism", -0.08, 0.08, 200}, {"bracket", 0.1, 0.04, 300}};
  nlohmann::json scene = nlohmann::json::parse(Conditions(50, 320, 240));
  scene.erase("search");
  scene["objects"] = nlohmann::json::array();
  for (const Part& p : parts)
    scene["objects"].push_back(
        {{"model", kParts + p.model + ".json"}, {"position", {p.x, p.y, 0}}, {"azimuth_deg", p.azimuth}});
  scene["render"] = {{"samples_per_pixel", 4}};
  MakePhoto(scene.dump());
  nlohmann::json cond = nlohmann::json::parse(Conditions(50, 320, 240));
  cond["search"]["max_instances"] = 6;
  Write("cond.json", cond.dump());
  const RunResult r = Recognize({kParts + "cube.json", kParts + "bracket.json", kParts + "prism.json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "out.json"));
  ASSERT_TRUE(j["detected"].get<bool>());
  const nlohmann::json& inst = j["instances"];
  ASSERT_EQ(inst.size(), parts.size()) << inst.dump(1);
  EXPECT_EQ(inst[0]["type"], j["type"]);
  EXPECT_EQ(inst[0]["position_px"], j["position_px"]);
  for (size_t i = 1; i < inst.size(); ++i) EXPECT_GE(inst[i - 1]["score"], inst[i]["score"]);
  std::vector<bool> found(parts.size(), false);
  for (const nlohmann::json& f : inst) {
    SCOPED_TRACE(f.dump());
    const double x = f["position_world"][0].get<double>(), y = f["position_world"][1].get<double>();
    const double az = f["azimuth_deg"].get<double>();
    const double a = az * M_PI / 180;
    EXPECT_NEAR(f["rotation"][0][0].get<double>(), std::cos(a), 1e-9);
    EXPECT_NEAR(f["rotation"][1][0].get<double>(), std::sin(a), 1e-9);
    EXPECT_NEAR(f["rotation"][2][2].get<double>(), 1.0, 1e-12);
    bool matched = false;
    for (size_t k = 0; k < parts.size(); ++k) {
      const Part& p = parts[k];
      const double period = p.model == "cube" ? 90 : p.model == "prism" ? 120 : 360;
      if (found[k] || f["type"] != p.model || std::hypot(x - p.x, y - p.y) > 0.002) continue;
      EXPECT_LT(std::fabs(std::remainder(az - p.azimuth, period)), 2.0);
      found[k] = matched = true;
      break;
    }
    EXPECT_TRUE(matched) << "an instance that is none of the parts";
  }
}

// search.fixed_content is "masked" or "carried"; "carried" moves the content with the one candidate, so it
// cannot go with several instances: both mistakes are bad input naming the key.
TEST_F(RecognizeCli, FixedContentModeIsCheckedAgainstMaxInstances) {
  MakePhoto(PhotoScene(45));
  for (const auto& [mode, instances] : std::vector<std::pair<std::string, int>>{{"moving", 1}, {"carried", 3}}) {
    SCOPED_TRACE(mode);
    nlohmann::json cond = nlohmann::json::parse(Conditions(45));
    cond["search"]["fixed_content"] = mode;
    cond["search"]["max_instances"] = instances;
    Write("cond.json", cond.dump());
    const std::string line = BadInput(Recognize());
    EXPECT_CONTAINS(line, "search.fixed_content");
  }
}

// Carried fixed content is in the candidate's frame and slides with every reference: a bracket with a
// fixture rigidly 65 mm beside it (as a landmark among its site's buildings), the conditions stating the
// fixture relative to the bracket — the bracket is found with its pose, the fixture never reported.
TEST_F(RecognizeCli, CarriedFixedContentMovesWithTheCandidate) {
  const nlohmann::json fixture = {{"name", "fixture"},
                                  {"csg", {{"box", {{"min", {-0.012, -0.03, 0}}, {"max", {0.012, 0.03, 0.06}}}}}}};
  const double az = 30, a = az * M_PI / 180;
  const double px = 0.02, py = -0.01;  // the bracket's place in the photo
  nlohmann::json scene = nlohmann::json::parse(Conditions(45, 320, 240));
  scene.erase("search");
  scene["objects"] = {
      {{"model", kParts + "bracket.json"}, {"position", {px, py, 0}}, {"azimuth_deg", az}},
      {{"model", fixture}, {"position", {px + 0.065 * std::cos(a), py + 0.065 * std::sin(a), 0}}, {"azimuth_deg", az}}};
  scene["render"] = {{"samples_per_pixel", 4}};
  MakePhoto(scene.dump());
  nlohmann::json cond = nlohmann::json::parse(Conditions(45, 320, 240));
  cond["search"]["fixed_content"] = "carried";
  cond["objects"] = {{{"model", fixture}, {"position", {0.065, 0, 0}}, {"azimuth_deg", 0}}};
  Write("cond.json", cond.dump());
  const RunResult r = Recognize({kParts + "cube.json", kParts + "bracket.json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "out.json"));
  EXPECT_TRUE(j["detected"].get<bool>());
  EXPECT_EQ(j["type"], "bracket");
  EXPECT_LT(std::fabs(std::remainder(j["azimuth_deg"].get<double>() - az, 360.0)), 1.0) << j["azimuth_deg"];
  EXPECT_NEAR(j["position_world"][0].get<double>(), px, 0.001);
  EXPECT_NEAR(j["position_world"][1].get<double>(), py, 0.001);
  for (const auto& c : j["candidates"]) EXPECT_NE(c["type"], "fixture");
}

// --- lens distortion and JPEG photos (issue 14) -------------------------------------------------------------

// The result's type, azimuth and positions.
struct Found {
  std::string type;
  double azimuth_deg;
  etalon::Vec2 px, world;
};
Found ReadFound(const fs::path& file) {
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  return {j["type"].get<std::string>(), j["azimuth_deg"].get<double>(),
          etalon::Vec2(j["position_px"][0].get<double>(), j["position_px"][1].get<double>()),
          etalon::Vec2(j["position_world"][0].get<double>(), j["position_world"][1].get<double>())};
}

// A photo through a barrel lens (k1 = −0.2 on a 60° view, 320×240) of a bracket near the image's border,
// where the lens moves it 5–9 px from where a pinhole would show it. Recognised with conditions that state
// the lens, the bracket is found where the photo shows it: within 0.5 px (0.03 and 0.18 px here, as good as
// the recogniser is on pinhole photos) and 0.5 mm. With the distortion left out of the conditions the same
// photo gives a pose 11–14 mm off, 1.2–2.4 px from where the part is, at a lower score: the point of stating
// the lens.
TEST_F(RecognizeCli, DistortedPhotoIsRecognisedWhereItIsWithTheStatedLens) {
  struct Case {
    etalon::Vec2 at;
    double azimuth_deg;
  };
  for (const Case& c : {Case{{-0.2, -0.05}, 0}, Case{{0.19095, -0.16013}, 120}}) {
    SCOPED_TRACE(c.at.x);
    nlohmann::json cond = nlohmann::json::parse(R"({ "camera": { "position": [0.0, -0.32, 0.38], "look_at": [0, 0, 0],
      "width": 320, "height": 240, "hfov_deg": 60, "distortion": { "k1": -0.2 } },
      "sun": { "azimuth_deg": 200, "elevation_deg": 45 }, "ground": { "height": 0, "albedo": 0.3 },
      "search": { "azimuth_step_deg": 10 } })");
    nlohmann::json scene = cond;
    scene.erase("search");
    scene["objects"] = {
        {{"model", kParts + "bracket.json"}, {"position", {c.at.x, c.at.y, 0}}, {"azimuth_deg", c.azimuth_deg}}};
    scene["render"] = {{"samples_per_pixel", 4}};
    MakePhoto(scene.dump());
    const etalon::Camera lens(etalon::test::Describe(scene).camera);
    const etalon::Vec2 truth = *lens.Project(etalon::Vec3(c.at.x, c.at.y, 0));
    const std::vector<std::string> models = {kParts + "cube.json", kParts + "bracket.json", kParts + "prism.json"};

    Write("cond.json", cond.dump());
    ASSERT_EQ(Recognize(models).code, 0);
    const Found stated = ReadFound(dir_ / "out.json");
    cond["camera"].erase("distortion");
    Write("cond.json", cond.dump());
    ASSERT_EQ(Recognize(models).code, 0);
    const Found omitted = ReadFound(dir_ / "out.json");

    const double statedPx = glm::length(stated.px - truth), omittedPx = glm::length(omitted.px - truth);
    const double statedMm = 1000 * glm::length(stated.world - c.at),
                 omittedMm = 1000 * glm::length(omitted.world - c.at);
    std::printf("lens stated: %.2f px, %.2f mm, azimuth %.2f; omitted: %.2f px, %.2f mm, azimuth %.2f\n", statedPx,
                statedMm, stated.azimuth_deg, omittedPx, omittedMm, omitted.azimuth_deg);
    EXPECT_EQ(stated.type, "bracket");
    EXPECT_LE(statedPx, 0.5);
    EXPECT_LE(statedMm, 0.5);
    EXPECT_LT(std::fabs(std::remainder(stated.azimuth_deg - c.azimuth_deg, 360.0)), 1.0);
    EXPECT_GT(omittedPx, 1.0);
    EXPECT_GT(omittedMm, 5.0);
  }
}

// A JPEG photo (quality 90, as a camera saves it) is recognised as well as the PNG it was made from: the
// same type, and positions within 0.5 px of each other.
TEST_F(RecognizeCli, JpegPhotoIsRecognisedAsWellAsItsPng) {
  MakePhoto(PhotoScene(40, 320, 240));
  cv::Mat rgb;
  etalon::ReadImage((dir_ / "photo.png").string()).convertTo(rgb, CV_8UC3);
  etalon::WriteImage((dir_ / "photo.jpg").string(), rgb, etalon::ImageWriteOptions{90});
  Write("cond.json", Conditions(40, 320, 240));
  const std::vector<std::string> models = {kParts + "cube.json", kParts + "bracket.json", kParts + "prism.json"};
  ASSERT_EQ(Recognize(models, "photo.png").code, 0);
  const Found png = ReadFound(dir_ / "out.json");
  ASSERT_EQ(Recognize(models, "photo.jpg").code, 0);
  const Found jpg = ReadFound(dir_ / "out.json");
  std::printf("PNG (%.2f, %.2f) px at %.2f deg; JPEG (%.2f, %.2f) px at %.2f deg\n", png.px.x, png.px.y,
              png.azimuth_deg, jpg.px.x, jpg.px.y, jpg.azimuth_deg);
  EXPECT_EQ(png.type, "bracket");
  EXPECT_EQ(jpg.type, png.type);
  EXPECT_LE(glm::length(jpg.px - png.px), 0.5);
  EXPECT_LT(std::fabs(std::remainder(jpg.azimuth_deg - png.azimuth_deg, 360.0)), 2.0);
  EXPECT_LT(std::fabs(std::remainder(png.azimuth_deg - 120.0, 360.0)), 2.0);
}

}  // namespace
