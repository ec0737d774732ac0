// Blender Cycles export of an etalon Scene, and a runner for the `blender` binary: a path tracer with physically
// based materials and a physical sky, the photo source of `etalon synth --cycles` (docs/datasets.md).
//
// The export is a self-contained Blender Python script that builds the scene and renders it:
//  - geometry: each object's CSG solid as meshes combined by Boolean modifiers (Blender's EXACT solver);
//    polyhedra exactly (the vertices of their half-spaces), ellipsoids (spheres included, optionally cut by
//    planes), circular cylinders and cone frusta between perpendicular caps as polygon meshes whose silhouette
//    is within `silhouetteTolerance_px` of the true one at the camera's scale. Not supported (InputError):
//    bicubic patches, polygons, other quadrics (paraboloids, hyperboloids, elliptic cylinders, slanted caps),
//    a complement anywhere but as an operand of an intersection, unbounded solids, mirror or transparent
//    materials, textures;
//  - the ground a large diffuse square of its albedo; the camera etalon's pinhole (perspective only);
//  - materials: Principled BSDF, base colour = albedo, roughness = (2 / (n + 2))^¼ from the Phong exponent n
//    (Beckmann α = √(2 / (n + 2)), Blender's α = roughness²), Specular = r_s / 0.4 (r_s = 0.2 → 0.5, i.e. F0 = 4 %);
//  - light: Blender's Nishita sky for the sun's position (its own sun disc off) and a sun lamp of angular
//    diameter 0.53° in the sun's direction whose irradiance is measured in the script from the Nishita sun disc
//    itself (a telephoto render of the disc before the photo), so that the sun/sky balance is the sky model's;
//  - output: the linear radiance (EXR, RGB float) and the object-index pass (IndexOB: 0 nothing, 1 ground,
//    2 + i objects[i], etalon's id convention) as a second EXR.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/renderer/scene.h"

namespace etalon::cycles {

enum class CyclesMode {
  kPhoto,  // the physical sky, sun and materials, path traced with `samples` per pixel
  kId,     // the object-index pass only: one sample at each pixel centre, no lights
};

struct CyclesExportOptions {
  CyclesMode mode = CyclesMode::kPhoto;
  int samples = 64;   // paths per pixel (kPhoto)
  int threads = 1;    // Cycles threads
  int seed = 0;       // Cycles' sampling seed
  int bounces = 4;    // diffuse and glossy bounces (interreflections between the part and the belt)
  double tau0 = 0.3;  // the vertical optical depth at 550 nm (conditions `atmosphere.tau0`): the sky's aerosol
  double silhouetteTolerance_px = 0.1;  // curved surfaces are meshed finely enough for this at the camera
  std::string photoFile, indexFile;     // where the script writes its EXR files (absolute paths)
  std::string workDir;                  // the script's scratch directory (must exist)
};

// The whole scene as a Blender Python script. Throws InputError("", "objects[i] (name)...", ...) for what the
// export does not support (see above).
std::string ExportCyclesScript(const Scene& scene, const CyclesExportOptions& options);

// A polygon mesh, faces counter-clockwise seen from outside.
struct PolyMesh {
  std::vector<Vec3> vertices;
  std::vector<std::vector<int>> faces;
};
// Where the mesh is seen from: curved surfaces get enough segments for `tolerance_px` at the nearest point of
// their box to the camera; unbounded polyhedra are clipped to `clip`.
struct MeshView {
  Vec3 eye{0.0};
  double focal_px = 1000;
  double tolerance_px = 0.1;
  Bounds3 clip;
};
// One primitive as a closed mesh (nullopt: not supported; `why` says what it is). An ellipsoid cut by planes is
// returned whole: `cut` receives the polyhedron of its planes, to be intersected in by the caller.
std::optional<PolyMesh> MeshPrimitive(const Primitive& p, const MeshView& view, std::string& why,
                                      std::optional<PolyMesh>* cut = nullptr);
// The segments of a circle of radius r_px whose inscribed-and-circumscribed polygon stays within tolerance_px.
int CircleSegments(double radius_px, double tolerance_px);

// The Principled BSDF parameters of a material (the mapping above).
struct PrincipledParams {
  Rgb baseColour;
  double roughness = 0.5, specular = 0.5;
};
PrincipledParams PrincipledFromMaterial(const Material& m);
// Blender's Nishita dust density for the conditions' τ₀: the aerosol part τ₀ − 0.1 over the Nishita aerosol's
// optical depth at density 1 (2·10⁻⁵ m⁻¹ × 1.11 extinction/scattering × 1200 m scale height), at most 10.
double NishitaDustDensity(double tau0);

// `blender` on PATH.
bool BlenderAvailable();

struct CyclesRunResult {
  int exitCode = -1;
  double wallSeconds = 0;
  std::string logFile;
  std::string lastMessage;  // Blender's last error line, or its last line
};
// Runs `blender -b --factory-startup -noaudio --python script` in workDir (its HOME and log directory).
CyclesRunResult RunBlender(const std::string& scriptFile, const std::string& workDir);

// Reads the export's two EXR files: the radiance (CV_32FC3, R G B) and the object-index pass as CV_16U ids.
cv::Mat ReadCyclesRadiance(const std::string& photoFile);
cv::Mat ReadCyclesIds(const std::string& indexFile);

}  // namespace etalon::cycles
