// The conveyor-robot cell (§6.2.2): a belt carries a seeded stream of parts of several types at random
// positions and azimuths under a camera looking straight down from a fixed mount. The camera fires once per
// part; every photo is simulated (render + PSF + exposure + sRGB + noise), recognised with adaptive
// references, and turned into a grasp command for the robot: the type, the grasp point on the belt (the
// ray through the found image position meets the belt plane) and the gripper azimuth folded into the
// part's symmetry period. docs/demos.md describes the geometry and the outputs.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace etalon::demo {

struct ConveyorOptions {
  std::string outDir = "out/conveyor";
  int parts = 50;
  std::uint64_t seed = 1;
  std::vector<std::string> modelFiles;  // empty: every *.json of the default part bank (models/parts)
  bool pictures = true;                 // overlays, contact sheet and photos

  // Cell geometry. The belt frame: x along the travel, y across, z up, origin under the camera.
  int image_px = 384;             // square image
  double cameraHeight_m = 0.6;    // the camera looks straight down; image "up" is the travel direction
  double mmPerPx = 0.5;           // ground sampling distance on the belt at the image centre
  double triggerJitter_m = 0.02;  // the part's along-belt offset from the optical axis at the exposure: U(±this)
  double lateralRange_m = 0.02;   // its across-belt position: U(±this)

  // Acceptance of a grasp command (issue 6).
  double azimuthTolerance_deg = 3;
  double positionTolerance_m = 0.002;
};

struct GraspCommand {
  std::string type;
  double x_m = 0, y_m = 0;  // grasp point on the belt
  double azimuth_deg = 0;   // gripper azimuth, folded into [0, symmetry period)
  double score = 0;
  bool detected = false;
};

struct ConveyorPart {
  int index = 0;
  std::string trueType;
  double trueX_m = 0, trueY_m = 0, trueAzimuth_deg = 0, symmetry_deg = 360;
  GraspCommand grasp;
  double positionError_m = 0, azimuthError_deg = 0;
  bool correct = false;
  double latency_ms = 0;  // photo in → grasp command out (recognition)
  double synth_ms = 0;    // simulating the photo (stands in for the camera)
};

struct ConveyorSummary {
  int parts = 0, correct = 0;
  double accuracy = 0;
  double partsPerSecond = 0;  // parts / summed latency (the camera's simulation excluded)
  double latencyMedian_ms = 0, latencyMax_ms = 0;
  double wall_s = 0;  // the whole run, photo simulation and pictures included
  std::vector<ConveyorPart> results;
};

// Throws InputError naming the option for a bad value (parts < 1, a non-positive size, ...).
void ValidateConveyorOptions(const ConveyorOptions& options);

// Runs the cell: writes outDir/grasps.jsonl, outDir/summary.json and (pictures) outDir/part_NNN.png overlays,
// outDir/contact_sheet.png and outDir/photos/part_NNN.{png,conditions.json}; prints one line per part and the
// summary to `log`.
ConveyorSummary RunConveyor(const ConveyorOptions& options, std::ostream& log);

}  // namespace etalon::demo
