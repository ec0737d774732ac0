// Image formation in the camera (book §1.7, §1.8; docs/physics.md): image irradiance (1.7.4) with the
// cos⁴ falloff and vignetting, exposure, response curves (linear, sRGB, gamma, a film's D(lg H)) and the
// blur of a chain of Gaussian PSFs (1.8.3).
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "etalon/core/math.h"

namespace etalon {

class Camera;
struct RenderWindow;

// The optics of `camera.optics` in a scene file. With them the render output is the image-plane irradiance
// E = (π/4) (D/f)² L k(w) τ_opt cos⁴ w (1.7.4) with D/f = 1/N (N the f-number), or the exposure H = E t_e
// when an exposure time is given.
struct CameraOptics {
  double fNumber = 8.0;
  double transmittance = 1.0;  // τ_opt
  double exposure_s = 0.0;     // t_e; 0: output E, not H
  bool cos4 = true;            // the cos⁴ w falloff of (1.7.4)
  double vignetting = 0.0;     // k(w) = 1 − v (r / r_corner)², r the image radius: v = 0 none, v < 1
};

// π τ_opt / (4 N²) (× t_e when given): the on-axis factor from scene radiance to E (or H).
double OpticsGain(const CameraOptics& o);
// G(w) = k(w) cos⁴ w = k(w) / [1 + (x² + y²)/f²]² at image offset (dx, dy) from the principal point (pixels,
// focal length f_px in pixels); rCorner_px is the principal point's distance to the image corner.
double FieldFalloff(const CameraOptics& o, double dx, double dy, double f_px, double rCorner_px);
// OpticsGain × FieldFalloff at the image point p (pixel centres at integer coordinates, as RenderWindow's
// receptors) of `camera`.
double CameraOpticsFactorAt(const Camera& camera, const CameraOptics& o, const Vec2& p);
// Multiplies a CV_32FC3 radiance image (a window of `camera`) by OpticsGain × FieldFalloff in place.
void ApplyCameraOptics(cv::Mat& radiance, const Camera& camera, const RenderWindow& window, const CameraOptics& o);

// A sensor's or film's response: the display value in [0, 1] from the (exposure-scaled) linear signal x.
struct ResponseCurve {
  enum class Kind { kLinear, kSrgb, kGamma, kFilm } kind = Kind::kSrgb;
  double gamma = 2.2;  // kGamma: v = x^(1/γ)
  // kFilm: a characteristic curve D(lg H) = D_fog + (D_max − D_fog) / (1 + 10^(−k (lg H − lg H_mid))) with
  // slope `filmGamma` (the film's contrast γ = dD/d lg H) at lg H_mid; the output is the density above fog
  // normalised to [0, 1], (D − D_fog)/(D_max − D_fog) (what a positive print shows).
  double dFog = 0.1, dMax = 2.5, filmGamma = 0.8, lgHMid = 0.0;  // H = x for the film curve

  double Density(double x) const;  // D(lg x) of the film curve
  double Apply(double x) const;    // x ≥ 0 (negatives clamp to 0), result in [0, 1]
};

// Encodes a CV_32FC3 linear image for display through `curve` (the image × exposure is the curve's x):
// CV_8UC3 or CV_16UC3 (bits 8 or 16). Non-finite values encode as 0.
cv::Mat EncodeWithResponse(const cv::Mat& linear, double exposure, int bits, const ResponseCurve& curve);

// The total σ of a chain of Gaussian PSFs (1.8.3): σ² = Σ σ_i² (the variances of convolved kernels add). A
// uniform motion smear of length ℓ and a sensor cell of width w add ℓ²/12 and w²/12 (their second moments:
// exact for the variance, the shape becomes Gaussian only approximately).
struct PsfChain {
  double opticsSigma_px = 0.0;
  double sensorWidth_px = 0.0;  // 0: point receptors (the renderer's supersampling integrates the cell)
  double motion_px = 0.0;
  double atmosphereSigma_px = 0.0;
  double TotalSigma() const;
};

}  // namespace etalon
