// The lens of a synthetic case (docs/datasets.md "Lens distortion"): its draw, and the rendering of a
// distorted camera by renderers without a lens model (POV-Ray, Cycles).
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <optional>

#include "etalon/core/rng.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/renderer/lens_distortion.h"
#include "etalon/renderer/scene_description.h"

namespace etalon::synth {

// OpenCV's model, coefficients uniform in ranges a real industrial lens may show. A wide view gives a strong
// barrel no inverse at the frame's corners (its image turns back before them): such a draw is weakened (×0.7 at
// a time) until `camera`'s frame, padded for the widest blur, is a lens's image; nullopt when it never is.
std::optional<LensDistortion> DrawCaseLens(const SynthOptions& o, const CameraSpec& camera, Rng& lens);

// A distorted camera rendered by `render` as its pinhole — the same focal length and principal point — over a
// frame holding the distorted frame's ideal extent, then resampled through the lens: each pixel of the
// distorted frame takes the pinhole image at its undistorted position (bilinear; the renderers' own
// supersampling has integrated the pixels, the resampling adds under half a pixel of blur).
cv::Mat ThroughLens(const SceneDescription& d, const std::function<cv::Mat(SceneDescription)>& render);

}  // namespace etalon::synth
