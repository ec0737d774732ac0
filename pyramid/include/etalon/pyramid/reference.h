// Adaptive references (§6.2.1–6.2.3): a candidate model rendered under the photo's own conditions at a
// hypothesised pose, cropped to the object and its shadow, at one pyramid level.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/stage.h"

namespace etalon {

struct Pose {
  Vec3 ground{0.0};  // the model origin (its placement point on the ground)
  double azimuth_deg = 0;
};

struct ReferenceRequest {
  const Stage* stage = nullptr;  // the photo's camera, light, ground and fixed content (outlives the reference)
  const Model* model = nullptr;
  Pose pose;
  int level = 0;           // pyramid level: receptors sampled every 2^level
  int samplesPerSide = 1;  // n×n sensor-area samples per output pixel
  double psfSigma_px = 0;  // the photo's PSF (full-resolution pixels), in addition to the pixel aperture
  int margin_px = 4;       // margin around object ∪ shadow, full-resolution pixels
  bool includeShadow = true;
  // Also shade the traced surfaces with the sun dark (Reference::skyImage): the sky-only component, from
  // the same primary rays (the recogniser's photometric fit). ReferenceSynthesizer honours it too (its
  // reused and interpolated nodes follow the sunlit image's decisions).
  bool skyTwin = false;
  // Known content rigid with the candidate (a landmark's site buildings): each placed in the pose's frame —
  // at pose.ground + R(azimuth)·position, turned by azimuth + its own — after the candidate (ids 3, 4, …,
  // before the stage's fixed content). The models outlive the reference.
  std::span<const PlacedModel> carried;
};

// The candidate (placement 0) and the request's carried content, placed at the request's pose.
std::vector<Placement> PlacementsOf(const ReferenceRequest& req);

// The candidate's id in a reference's scene: placement 0 (the stage's fixed content follows it, ids 3, 4, …;
// 0 is nothing, 1 the ground).
inline constexpr std::uint16_t kCandidateId = 2;

struct Reference {
  cv::Mat image;         // CV_32F linear luminance, PSF-adapted (blurred, never noised: §6.2.4); the stage's
                         // fixed content is in it (it hides and shades the candidate as in the photo)
  cv::Mat mask;          // CV_8U: 255 where the candidate or a shadow on the ground is seen
  cv::Mat objectMask;    // CV_8U: 255 where the candidate itself is seen, without shadow or fixed content
  cv::Mat fixedMask;     // CV_8U: 255 where the stage's fixed content is seen; empty when none is in the window
  cv::Mat skyImage;      // with ReferenceRequest::skyTwin: `image` lit by the sky alone (same blur), else empty
  cv::Rect rect;         // the window in full-resolution receptors; rect.x, rect.y are multiples of 2^level
  Vec2 origin_px{0.0};   // full-resolution image position of the model origin
  bool visible = false;  // the object projects into the image
  RenderStats stats;
};

// The full-resolution image rectangle that holds the object's box and its shadow on the ground (§5.3
// shells), padded; empty when nothing is in front of the camera.
cv::Rect ProjectedFootprint(const Scene& scene, int objectIndex, bool includeShadow, int margin_px);

// The footprint aligned to the grid of pyramid level `level` (so that the window's pixels are exactly the
// photo pyramid's pixels) and clipped to the image's whole level pixels; empty when less than 2×2 level
// pixels remain.
cv::Rect LevelWindow(const cv::Rect& footprint, int level, int width, int height);

// The Gaussian sigma, in level-k pixels, that makes a reference rendered with n×n samples per level-k
// pixel match level k of the photo's pyramid: the photo's PSF σ (full-res px) shrinks by 2^k, and the
// residual of the 2^k-wide block average that n×n point samples do not integrate adds (1/12)/n².
double LevelSigma(double psfSigma_px, int level, int samplesPerSide);

Reference RenderReference(const ReferenceRequest& req);

}  // namespace etalon
