// The photometric unknowns the conditions cannot fix, estimated from the photo itself: how bright the sun is
// against the sky as the camera saw it, and the part's albedo against the belt's. A reference is shaded
// twice — with the sun and sky (the reference itself) and with the sky alone (ReferenceRequest::skyTwin, from
// the same trace) — and where it matched, the photo is fitted by least squares as
//
//     photo ≈ a·R·o + b·S·o + c·R·(1 − o) + d·S·(1 − o) + e
//
// over the template window (R the reference, S its sky-only twin, o the object's mask): the sun/sky balance
// and the gain of the part and of the belt each get their own weight, while where the lit and shadowed
// faces, the shadow and the outline lie stays the renderer's — the geometry that tells types and poses
// apart. The fitted template replaces the reference for the final correlation (docs/recognition.md
// "Photometric fit").
#pragma once

#include <opencv2/core.hpp>

#include "etalon/core/math.h"
#include "etalon/pyramid/reference.h"

namespace etalon::search {

struct PhotometricFit {
  bool ok = false;                      // false: too few pixels, or a singular system
  cv::Mat image;                        // the fitted template: the reference's size, CV_32F
  double weights[5] = {0, 0, 0, 0, 0};  // a, b, c, d, e above
};

// Fits `full` and its sky-only twin image `sky` (same window, level and pose) to `photoLevel` with the model origin
// at `origin_px` (full-resolution px): the template window is placed as MatchReference places it (its corner
// rounded to the level's pixel) and the fit uses the pixels inside the photo.
PhotometricFit FitLightComponents(const Reference& full, const cv::Mat& sky, const cv::Mat& photoLevel, int level,
                                  const Vec2& origin_px);

}  // namespace etalon::search
