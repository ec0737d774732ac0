// Seeded synthetic photos of a conveyor cell with ground truth (docs/datasets.md).
//
// Each case is one photo of a grey belt (the ground plane) with at most one part of the model bank on it,
// the conditions file that `etalon recognize` needs for it (docs/file-formats.md: a scene file without
// objects, no "psf", so the recogniser has to estimate the blur) and the truth (type, azimuth, position,
// the PSF sigma and noise actually applied, ...). The photo is simulated by the chain of §1.7-1.8:
// sensor-area integration (n×n supersampling), a Gaussian PSF, exposure, sRGB encoding, additive read
// noise, 8-bit quantisation (photo_chain.h). A scene set (SynthOptions::scenes) puts several parts and
// objects that are not in the bank on a textured belt instead; any set may state its capture conditions
// with errors (capture_perturbation.h), save some photos as JPEG and give some cameras lens distortion.
//
// Determinism: a case is a function of the options and its index alone (its random streams are seeded from
// (seed, kind, k), never from a shared generator), and the renderer and the photo chain give bit-identical
// results for any thread count, so GenerateSet() returns the same bytes however it is scheduled.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "etalon/datasets_synth/capture_perturbation.h"
#include "etalon/datasets_synth/random_parts.h"
#include "etalon/renderer/scene_description.h"

namespace etalon {

struct SynthOptions {
  std::uint64_t seed = 1;
  int count = 200;      // cases with one part (scenes: with parts): indices [0, count)
  int objectFree = 50;  // cases with no part (scenes: distractors only): indices [count, count + objectFree)
  int width = 640, height = 480;
  std::vector<std::string> modelFiles;  // empty: every *.json in DefaultModelDir(), sorted by file name
  // Set when modelFiles are a generated bank (`etalon synth --random-bank`, random_parts.h): recorded in
  // index.json as options.random_bank, and nothing else.
  std::optional<RandomBankOptions> randomBank;

  // Geometry (uniform distributions; a configuration that violates the framing constraints is redrawn).
  double distanceMin_m = 0.4, distanceMax_m = 0.8;  // camera to the belt point at the image centre
  double tiltMax_deg = 60;                          // optical axis off vertical, uniform in [0, max]
  double horizonMargin_deg = 10;                    // the top image row looks at least this far below the horizon
  double spanMin_px = 60, spanMax_px = 140;  // the part's size in the image at 640×480; scaled by min(W/640, H/480)
  double beltOffsetMax_m = 0.3;              // the image-centre belt point is uniform in ±this (x and y)
  double marginFraction = 0.05;              // part box margin to the image border, fraction of min(W, H)
  double shadowInsideMin = 0.6;              // fraction of the shadow shell that must lie inside the image

  // Illumination.
  double sunElevationMin_deg = 15, sunElevationMax_deg = 75;  // uniform; sun azimuth uniform in [0, 360)
  double placeTimeSunFraction = 0.5;  // fraction of cases whose sun is given as latitude/longitude/time
  double diffuseRatioMin = 0.1, diffuseRatioMax = 0.4;
  double tau0Min = 0.2, tau0Max = 0.5;
  double groundAlbedoMin = 0.2, groundAlbedoMax = 0.5;

  // Photo chain.
  int supersample = 3;                          // n×n sensor-area samples per pixel
  double psfSigmaMin = 0.5, psfSigmaMax = 3.0;  // Gaussian PSF sigma, pixels
  double noiseMin = 0.5, noiseMax = 3.0;        // read-noise sigma, 8-bit units, added after sRGB encoding
  double whiteLevel = 200;                      // 8-bit value of a surface of the part's albedo facing the sun and sky
  double exposureJitter = 0.2;                  // the exposure is scaled by a factor uniform in [1 - j, 1 + j]

  // What the conditions file suggests to the recogniser ("search": {"azimuth_step_deg": ...}); 0 omits it.
  double searchAzimuthStep_deg = 5;

  // Scenes (`etalon synth --scenes`, docs/datasets.md "Scenes"): each part case holds partsMin…partsMax parts
  // of the bank (uniform) and distractorsMin…distractorsMax objects that are not in the bank, on a belt with an
  // fBm noise texture; each object-free case holds max(1, distractorsMin)…max(1, distractorsMax) distractors.
  // The conditions file keeps a plain belt of the texture's mean albedo and asks for up to
  // sceneMaxInstances instances.
  bool scenes = false;
  int partsMin = 2, partsMax = 4;
  int distractorsMin = 0, distractorsMax = 3;
  double closeFraction = 1.0 / 3;  // scenes where a part is put right against another or overlaps it in the image
  double visibleMin = 0.6;         // every part shows at least this fraction of the pixels it covers alone
  int sceneMaxInstances = 6;
  // The conditions file states the camera and sun with Gaussian errors of these sizes (the photo is rendered
  // with the true ones) and says so in "uncertainty"; absent: exact.
  std::optional<CaptureUncertainty> uncertainty;
  double jpegFraction = 0;        // share of photos written as JPEG (quality uniform in 80…95) instead of PNG
  double distortionFraction = 0;  // share of cases whose camera has lens distortion (camera.distortion)

  // Render the photos with POV-Ray 3.7 instead of etalon (`etalon synth --povray`, docs/datasets.md): the same
  // drawn scene exported with radiosity on (povray_export.h, PovMode::kRadiosity), rendered linear (Radiance
  // HDR) with the same n×n supersampling, then the same photo chain (PSF, exposure, sRGB, noise, 8 bits).
  // Needs `povray` on PATH. Unlike etalon's photos these are not promised bit-identical across runs.
  bool povray = false;
  // Render the photos with Blender Cycles instead (`etalon synth --cycles`, docs/datasets.md): the same drawn scene
  // exported by cycles_export.h (Principled BSDF materials, Blender's physical Nishita sky, a sun lamp of 0.53°),
  // path traced with `cyclesSamples` paths per pixel over the same padded frame, exposed by a camera meter
  // reading the rendered frame (MeteredExposure, photo_chain.h) times the exposure jitter, then the same photo
  // chain. Needs `blender` on PATH.
  bool cycles = false;
  int cyclesSamples = 64;

  // Execution (no effect on the output).
  int threads = 0;         // 0: all cores
  bool keepClean = false;  // also return SynthCase::clean (for tests and studies)
};

struct SynthCase {
  int index = 0;
  // "part_00042" (k-th part case) or "empty_00007" (k-th object-free case); in a scene set "scene_00042" and
  // "clutter_00007".
  std::string id;
  // The capture conditions as values (no objects), as the conditions file states them. Without uncertainty
  // and belt texture this is what the photo was rendered from (with the objects placed): `rendered`.
  SceneDescription conditions;
  // What the photo was rendered from: the true camera and sun, the placed parts (first) and distractors, the
  // belt with its texture.
  SceneDescription rendered;
  double searchAzimuthStep_deg = 0;  // what the file suggests to the recogniser (SynthOptions); 0: nothing
  // The conditions file for `etalon recognize` (no "psf", no "objects"): `conditions`, the search step (and a
  // scene set's max_instances, the uncertainty when stated), written by the scene writer
  // (etalon/renderer/scene_writer.h), so it reads back as those very values.
  std::string conditionsJson;
  nlohmann::json truth;   // see docs/datasets.md
  std::string photoFile;  // <id>.png, or <id>.jpg
  int jpegQuality = 0;    // the JPEG quality of a .jpg photo; 0 for PNG
  cv::Mat photo;          // CV_8UC3, sRGB, channels in R, G, B order
  cv::Mat clean;          // keepClean only: CV_32FC3, the sRGB-encoded photo (0-255) before noise and quantisation
};

// Throws InputError("", <option>, problem) for the first inconsistent option (a negative count, an empty
// or reversed range, an image smaller than 32 px, a supersampling outside 1..16, ...).
void ValidateSynthOptions(const SynthOptions& options);

// The bank used when SynthOptions::modelFiles is empty: the source tree's models/parts (set at build time),
// or $ETALON_MODELS_DIR when that environment variable is set.
std::string DefaultModelDir();
// The model files a generator uses, in order (modelFiles, or the *.json of DefaultModelDir() by name).
// Throws InputError when the default directory is missing or empty.
std::vector<std::string> ResolveModelFiles(const SynthOptions& options);

// Number of cases (count + objectFree) and the id of case `index`.
int CaseCount(const SynthOptions& options);
std::string CaseId(const SynthOptions& options, int index);

// Validates the options and loads the model bank once; then generates cases on any thread.
class SynthGenerator {
 public:
  explicit SynthGenerator(SynthOptions options);
  ~SynthGenerator();
  SynthGenerator(const SynthGenerator&) = delete;
  SynthGenerator& operator=(const SynthGenerator&) = delete;

  const SynthOptions& options() const { return options_; }
  const std::vector<std::string>& modelFiles() const { return modelFiles_; }
  // Scenes: the bank seed of the random-part distractors, which no bank part of the set comes from.
  std::uint64_t distractorBankSeed() const;
  // index in [0, CaseCount(options)); thread-safe.
  SynthCase Generate(int index) const;

 private:
  struct Bank;
  SynthOptions options_;
  std::vector<std::string> modelFiles_;
  std::unique_ptr<const Bank> bank_;
};

// One case, deterministic from (options, index) alone. Loads the bank on every call: for many cases use
// SynthGenerator or GenerateSet.
SynthCase GenerateCase(const SynthOptions& options, int index);
// All cases, in index order; parallel (TBB) but deterministic.
std::vector<SynthCase> GenerateSet(const SynthOptions& options);

// Writes dir/<photoFile>, dir/<id>.conditions.json and dir/<id>.truth.json, each atomically. dir must exist.
void WriteCase(const SynthCase& c, const std::string& dir);
// Generates every case in parallel and writes it as soon as it is done (photos are not kept in memory),
// then dir/index.json; creates dir when needed. Returns the index. `caseWritten`, when given, is called
// after each case is written, from the worker threads (it must be thread-safe).
nlohmann::json WriteSet(const SynthOptions& options, const std::string& dir,
                        const std::function<void()>& caseWritten = {});

// Writes JSON (2-space indent, trailing newline) to a temporary file beside `path`, then renames it.
void WriteJsonAtomic(const std::string& path, const nlohmann::json& j);

}  // namespace etalon
