// The simulated camera chain of the synthetic photos (§1.7-1.8, simplified): the renderer already integrates
// the irradiance over each sensor cell (n×n supersampling); the optics' PSF blurs the linear image (by
// GaussianBlur of core/gaussian.h, the kernel recognition blurs its references with); here the
// exposure scales it, the sensor saturates, the response is sRGB, read noise is added to the encoded signal
// and the result is quantised to 8 bits.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "etalon/core/rng.h"
#include "etalon/renderer/camera_physics.h"

namespace etalon {

struct SensorParams {
  double exposure = 1;    // linear radiance → [0, 1] display scale (saturates at 1)
  double noiseSigma = 0;  // read noise, 8-bit units, added after the response curve
  // The camera's response (renderer camera_physics.h): sRGB by default; linear, gamma or a film's D(lg H).
  ResponseCurve response;
  // Line-correlated noise of a scanning (push-broom) sensor, 8-bit units: one N(0, σ_line) offset per image
  // row, shared by its pixels and channels, drawn before the row's pixel noise. 0: none (no draws).
  double lineNoiseSigma = 0;
};

// radiance: CV_32FC3 linear. Returns CV_8UC3: round(clamp(255·response(min(1, exposure·L)) + noise, 0, 255)).
// The noise is i.i.d. normal per pixel and channel, drawn in row-major (y, x, channel) order from `rng`.
// clean (optional): CV_32FC3, the 255·sRGB(...) values before noise and quantisation.
// A camera's averaging meter: the exposure that puts the frame's mean luminance (Rec. 709, `radiance` linear
// CV_32FC3) at kMeteredMeanLevel of saturation — the calibration of a reflected-light meter (ISO 2720,
// K = 12.5) with a saturation-based speed (ISO 12232: saturation at 78/S, the meter's exposure at 10/S), so
// an average scene lands at 10/78 of full scale, ≈ 100/255 after sRGB encoding.
inline constexpr double kMeteredMeanLevel = 10.0 / 78.0;
double MeteredExposure(const cv::Mat& radiance);

cv::Mat ExposeEncodeQuantise(const cv::Mat& radiance, const SensorParams& sensor, Rng& rng, cv::Mat* clean = nullptr);

}  // namespace etalon
