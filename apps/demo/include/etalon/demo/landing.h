// Landing approach (§6.2.1): optical position fixing on a landmark building. An aircraft on a 3° glide path
// photographs a thermal power plant beside the approach (models/landmarks/power_plant.json, the book's
// Fig. 3.2.11) with a stabilised camera whose attitude is known and which is pointed at the landmark from the
// navigation system's prior position; the altitude is known (radio altimeter). For each frame the photo is
// simulated (a hazier atmosphere than forecast, the real PSF, noise), the reference is rendered under the
// forecast conditions (the sun from date, time and place) with the azimuth fixed, found in a search region
// that covers the prior's uncertainty, and the image position of the landmark is turned into a position fix:
// the ray through it, under the known attitude, meets the known landmark from the known altitude.
// docs/demos.md describes the geometry and the outputs.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "etalon/renderer/camera.h"

namespace etalon::demo {

struct LandingOptions {
  std::string outDir = "out/landing";
  std::string landmarkFile;  // empty: models/landmarks/power_plant.json of the source tree
  // The site's other buildings around the landmark, in the landmark's frame (placed at its origin): in the
  // photo and, known from the site map, in the conditions as fixed content (they hide and shade the
  // landmark in every reference; never reported). Empty: models/landmarks/power_plant_surroundings.json
  // for the default landmark, none for another; surroundings = false: none.
  std::string surroundingsFile;
  bool surroundings = true;
  int frames = 10;
  std::uint64_t seed = 1;
  double fromDistance_m = 6000, toDistance_m = 1500;  // along-track distance to the threshold, first/last frame
  int width_px = 800;                                 // image width; the height is 3/4 of it
  bool pictures = true;

  // Approach geometry: runway threshold at the origin, runway heading north (+Y), X east, Z up.
  double glideSlope_deg = 3, thresholdCrossingHeight_m = 15;
  double landmarkX_m = -500, landmarkY_m = -800;           // the landmark's origin (chimney foot) on the ground
  double crossTrackSpread_m = 40;                          // the true cross-track deviation: U(±this)
  double priorAlongError_m = 150, priorCrossError_m = 60;  // navigation prior error: U(±these)
  double landmarkSpan_px = 0.5;  // the plant's width in the image, as a fraction of the image width

  double acceptancePct = 0.2;  // median fix error, % of slant range (issue 6)
};

struct LandingFrame {
  int index = 0;
  double distance_m = 0, altitude_m = 0, slantRange_m = 0;
  double trueAlong_m = 0, trueCross_m = 0;  // along-track distance to the threshold, cross-track (east +)
  double priorAlong_m = 0, priorCross_m = 0;
  double fixAlong_m = 0, fixCross_m = 0;
  double priorError_m = 0, fixError_m = 0, fixErrorPct = 0;
  double score = 0, latency_ms = 0;
  bool found = false;
};

struct LandingSummary {
  int frames = 0;
  double medianFixError_m = 0, medianFixErrorPct = 0, maxFixErrorPct = 0, medianPriorError_m = 0;
  bool accepted = false;
  std::vector<LandingFrame> results;
};

// Throws InputError naming the option for a bad value.
void ValidateLandingOptions(const LandingOptions& options);

// The position fix (§6.2.1): the landmark's origin `landmark` is seen at full-resolution pixel `px` by a
// camera with the attitude of `attitude` (its position is not used) at altitude `altitude_m`. The ray's world
// direction d follows from the attitude; landmark = C + t·d with t = (landmark.z − altitude)/d.z gives the
// camera position C = landmark − t·d. nullopt when the ray does not go down.
std::optional<Vec3> FixFromBearing(const Camera& attitude, const Vec2& px, const Vec3& landmark, double altitude_m);

// Default landmark model file (the source tree's models/landmarks/power_plant.json).
std::string DefaultLandmarkFile();
// The default landmark's surroundings (models/landmarks/power_plant_surroundings.json).
std::string DefaultSurroundingsFile();

// Runs the approach: writes outDir/fixes.jsonl, outDir/summary.json and (pictures) outDir/frame_NN.png
// overlays, outDir/fix_error.png and outDir/photos/frame_NN.{png,conditions.json}; prints one line per frame
// and the summary to `log`.
LandingSummary RunLanding(const LandingOptions& options, std::ostream& log);

}  // namespace etalon::demo
