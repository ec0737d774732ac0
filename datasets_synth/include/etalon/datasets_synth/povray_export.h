// POV-Ray 3.7 export of an etalon Scene, and a runner for the `povray` binary: the independent CSG
// tracer that the cross-check tests and the renderer benchmark compare etalon against.
//
// Every primitive is written exactly, in the world frame it was baked into:
//  - a polyhedron as intersection { plane ... } (etalon n·p + d ≥ 0 inside ⇔ POV plane { −n, d });
//  - a quadric as quadric { <A,B,C>, <D,E,F>, <G,H,I>, J } translated to its local origin, negated (POV's
//    inside is where its polynomial is < 0, etalon's where f ≥ 0), intersected with its bounding planes;
//  - a polygon as polygon { } through its vertices.
// With `nativeShapes` boxes, spheres and circular cylinders/cones are recognised and written as POV's own
// box/sphere/cylinder/cone, its fastest objects (the benchmark's fair baseline).
// The camera is written with explicit direction/right/up vectors that reproduce etalon's pinhole exactly
// (POV's ray is direction + x0·right + y0·up, x0 = (x − (W−1)/2)/W, y0 = ((H−1)/2 − y)/H), so POV's
// left-handedness plays no part.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "etalon/renderer/scene.h"

namespace etalon::pov {

enum class PovMode {
  kId,      // each object a flat unique colour (PovIdColour), the ground too; no lights
  kShadow,  // white Lambert surfaces, ambient 0, the sun as a very bright parallel light: lit = white
  kShaded,  // the scene's materials: diffuse, phong highlight, sky as ambient, the sun with shadows
  // The scene's materials lit by POV-Ray's radiosity: the sky a sky_sphere of the sky's radiance, the sun a
  // parallel light with shadows, no ambient term; light between the part and the ground interreflects
  // (`etalon synth --povray`: photos from a shading model other than etalon's).
  kRadiosity,
};

struct PovExportOptions {
  PovMode mode = PovMode::kShaded;
  bool nativeShapes = false;  // box/sphere/cylinder/cone where a primitive is exactly one of those
  bool boundedBy = true;      // bounded_by boxes from etalon's primitive bounds (planes and quadrics are infinite)
};

// The whole scene as a POV-Ray 3.7 SDL file.
std::string ExportPovScene(const Scene& scene, const PovExportOptions& options);

// One primitive as an SDL object (no texture); `nativeShapes` as in PovExportOptions.
std::string ExportPovPrimitive(const Primitive& prim, bool nativeShapes, bool boundedBy);

// The flat colour (linear, [0, 1]) of id-image value `id` (0 nothing, 1 ground, 2 + i objects[i]); ids < 512.
cv::Vec3d PovIdColour(int id);
// A PovMode::kId rendering (CV_32FC3, R G B in 0–65535, as ReadImage returns a 16-bit PNG) → CV_16U ids.
cv::Mat DecodePovIds(const cv::Mat& rgb);
// A PovMode::kShadow rendering + its decoded ids → etalon's --shadow convention (CV_8U: 255 where the
// visible point is not lit by the sun, 0 where it is or nothing is hit).
cv::Mat DecodePovShadow(const cv::Mat& rgb, const cv::Mat& ids);

// The `povray` executable on PATH.
bool PovrayAvailable();

enum class PovOutput {
  kPng16,  // 16-bit PNG, linear (File_Gamma 1), clipped to [0, 1]
  kHdr,    // Radiance HDR (+FH), linear float: no clipping
};

struct PovRunOptions {
  int width = 320, height = 240;
  int threads = 1;
  PovOutput output = PovOutput::kPng16;
  int supersample = 1;     // n > 1: n×n rays in every pixel (+A0 +AM1 +Rn, no jitter); 1: none
  bool writeImage = true;  // false: render without writing the output file (-F), for timing
  std::string workDir;     // HOME for POV-Ray and where its log goes; must exist
};

struct PovRunResult {
  int exitCode = -1;
  double wallSeconds = 0;    // the whole process
  double parseSeconds = -1;  // POV-Ray's own statistics (-1 when not found)
  double traceSeconds = -1;
  double traceCpuSeconds = -1;  // CPU-seconds of the trace over all POV-Ray threads
  std::string logFile;
};

// Runs povray on `povFile` (antialiasing as `supersample` says), writing a linear image to `outFile`.
PovRunResult RunPovray(const std::string& povFile, const std::string& outFile, const PovRunOptions& options);

}  // namespace etalon::pov
