// Capture conditions of a photo (§6.2.1): a scene file without objects, plus the search and the photo's
// optical quality (docs/file-formats.md, docs/cli.md `etalon recognize`).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "etalon/renderer/scene_io.h"

namespace etalon {

struct CameraResponse {
  enum class Kind { kAuto, kSrgb, kLinear, kGamma };
  Kind kind = Kind::kAuto;  // auto: sRGB for 8-bit photos, linear for 16-bit and float
  double gamma = 2.2;
};

struct SearchSpec {
  double azimuthStep_deg = 5;
  double azimuthFrom_deg = 0, azimuthTo_deg = 360;  // from == to fixes the azimuth
  bool fullCircle = true;
  std::optional<cv::Rect> region;  // where the object's origin may project (full-res px); absent: the whole photo
  int maxInstances = 1;            // search.max_instances: how many objects may be reported (1 … kMaxInstances)
  // search.fixed_content: how the known fixed content (the conditions' objects) relates to the candidate.
  // "masked" (false, the default): it stands still while the candidate may be anywhere (a fixture on a
  // belt) — it is left out of the correlation on both sides. "carried" (true): it is rigid with the
  // candidate — the candidate's world place is known and its image offset is the camera's error (a landmark
  // among its site's buildings) — so the objects' positions and azimuths are in the candidate's frame
  // (origin and azimuth), every reference places them with its candidate and correlates them with it.
  bool carryFixedContent = false;
};

inline constexpr int kMaxInstances = 64;

// "uncertainty": the one-sigma errors of what the file says about the capture (each ≥ 0, absent keys 0). Each
// angle is the sigma of every component of a small rotation: of the camera about its position, of the sun's
// direction about an axis across it.
struct Uncertainty {
  double cameraPosition_m = 0;  // each coordinate of camera.position
  double cameraAngle_deg = 0;   // the camera's orientation (look_at and up)
  double focalRel = 0;          // the focal length (hfov_deg or focal_length_mm), relative
  double sunAngle_deg = 0;      // the sun's direction
};

struct Conditions {
  SceneDescription scene;
  SearchSpec search;
  std::optional<Uncertainty> uncertainty;  // absent: the file claims exact values
  std::optional<double> psfSigma_px;       // given PSF; absent: estimated from the photo
  CameraResponse response;
};

Conditions ParseConditions(const JsonReader& j);
Conditions LoadConditions(const std::string& file);

}  // namespace etalon
