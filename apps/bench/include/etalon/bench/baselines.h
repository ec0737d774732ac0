// The baselines of `etalon bench` that Recognize() has no switch for (docs/benchmarks.md):
//  (b) non-adaptive references — one bank rendered once under fixed sun and view conditions and reused for
//      every photo (the stored-image approach §6.2.1 argues against), only scaled to the photo's expected
//      object size;
//  (c) one adaptive reference per type, rendered under the photo's conditions at azimuth 0 and rotated in
//      2-D for every azimuth of the sweep (what §6.2.2 argues fails: shading and shadows do not rotate).
// Both search the photo with the same coarse-to-fine template search (SearchTemplates).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "etalon/recognition/recognizer.h"

namespace etalon {

struct BankTemplate {
  int model = 0;
  double azimuth_deg = 0;  // the world azimuth this template stands for in the photo
  cv::Mat image;           // CV_32F linear luminance, in the photo's full-resolution pixels
  Vec2 origin_px{0.0};     // the model origin inside the template (continuous pixel coordinates)
};

struct TemplateSearchOptions {
  int coarseLevel = 2;  // every template is correlated with this pyramid level of the whole photo
  int keep = 8;         // placements re-matched at full resolution (each type's best among them)
  double detectThreshold = 0.55;
};

// Coarse-to-fine search: all templates at `coarseLevel` over the whole photo, then the best placements
// re-matched at full resolution around their coarse position. `linear`: the photo's linear luminance.
RecognitionResult SearchTemplates(const cv::Mat& linear, const std::vector<BankTemplate>& templates,
                                  const std::vector<LoadedModel>& models, const TemplateSearchOptions& options);

// The pyramid level at which the largest candidate (image diagonal `diag_px`) still spans `minObjectPx`,
// at most `maxLevel`, with the level at least 24 pixels wide (the rule Recognize() uses by default).
int CoarseLevelFor(double diag_px, int imageWidth, int maxLevel = 3, int minObjectPx = 16);

// Image diagonal of `model` placed at `ground` (azimuth 0) seen under `scene`'s camera.
double FootprintDiagonalPx(const SceneDescription& scene, const Model& model, const Vec3& ground);

// The ground point at the centre of the search region (the recogniser's first hypothesis).
Vec3 SearchCentreGround(const Conditions& conditions);

// Image angle (pixel frame, radians, atan2(dy, dx)) of the world direction `azimuth_deg` on the ground at
// `ground`, as the camera sees it.
double ImageAngleOfAzimuth(const Camera& camera, const Vec3& ground, double azimuth_deg, double length_m);

// Rotates `image` by `angle_rad` in the pixel frame (+: from +x towards +y) about `centre`, on a canvas
// that holds the whole rotated image (borders replicated). Returns the rotated image and moves `centre`
// to its place in it. `mask` (CV_8U, optional) is rotated alike and the result cropped to it plus `margin`.
cv::Mat RotateAbout(const cv::Mat& image, const cv::Mat& mask, double angle_rad, Vec2& centre, int margin);

// The azimuths a type is searched at: [0, period) in `step_deg` steps; a body of revolution: {0}.
std::vector<double> SweepAzimuths(double symmetry_deg, double step_deg);

// (b) A bank rendered once: nadir camera, sun at azimuth 180°, elevation 45°, fixed sky, ground and PSF.
class FixedBank {
 public:
  FixedBank(const std::vector<LoadedModel>& models, double step_deg);
  RecognitionResult Recognize(const cv::Mat& photo, int bitDepth, const Conditions& conditions,
                              const std::vector<LoadedModel>& models, double detectThreshold) const;
  double buildMs() const { return buildMs_; }
  size_t size() const { return entries_.size(); }

 private:
  std::vector<BankTemplate> entries_;
  std::vector<double> diagPx_;  // each model's image diagonal in the bank's camera
  double heading_rad_ = 0;      // image angle of world azimuth 0 in the bank's camera
  double bankSense_ = 1;        // +1 when that angle grows with the azimuth
  double buildMs_ = 0;
};

// (c) One reference per type rotated in 2-D.
RecognitionResult RecognizeRotated2D(const cv::Mat& photo, int bitDepth, const Conditions& conditions,
                                     const std::vector<LoadedModel>& models, double detectThreshold);

}  // namespace etalon
