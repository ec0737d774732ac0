// Perturbed capture conditions (`etalon synth --uncertainty`, docs/datasets.md "Perturbed conditions"): a
// photo is rendered with the true camera and sun, and its conditions file says them with Gaussian errors of
// stated one-sigma sizes, as a calibrated camera and a sun model would in a real cell.
//
// The errors are drawn first (DrawCapturePerturbation, a function of the stream alone) and then applied to
// the true values (PerturbedCamera, PerturbedSun), so their sizes can be checked without rendering.
#pragma once

#include "etalon/core/math.h"
#include "etalon/core/rng.h"
#include "etalon/renderer/camera.h"
#include "etalon/renderer/scene_description.h"

namespace etalon {

// One-sigma sizes; each angle is the sigma of every component of a small rotation vector (so a direction
// across which it turns moves by that sigma along each of its two free axes).
struct CaptureUncertainty {
  double cameraPosition_m = 0;  // each coordinate of the camera's position
  double cameraAngle_deg = 0;   // the camera's orientation: a rotation about its position (pan, tilt and roll)
  double focalRel = 0;          // the focal length, relative
  double sunAngle_deg = 0;      // the sun's direction: a rotation about an axis across it
};

// Throws InputError("", "uncertainty", problem) unless every size is finite and ≥ 0, the position at most
// 1 m, the angles at most 10°, and the focal error at most 0.1 (so a drawn focal length stays positive).
void ValidateCaptureUncertainty(const CaptureUncertainty& u);

// The drawn errors of one case.
struct CapturePerturbation {
  Vec3 cameraShift_m{0.0};
  Vec3 cameraRotation_deg{0.0};  // rotation vector (axis × angle), world frame, about the camera's position
  double focalFactor = 1;        // the stated focal length over the true one
  Vec3 sunRotation_deg{0.0};     // rotation vector, perpendicular to the true sun direction
};

// Draws the errors from `rng`, in a fixed order: the shift (x, y, z), the rotation (x, y, z), the focal
// factor, the sun's two components.
CapturePerturbation DrawCapturePerturbation(const CaptureUncertainty& u, const Vec3& dirToSun, Rng& rng);

// The camera as the conditions file states it: moved by the shift, turned about its true position by the
// rotation (look_at and the image's up vector turn with it), its focal length scaled by the factor (as
// hfov_deg), rounded as the file writes them (position and look_at to 10 µm, up to 1e-6, hfov to 1e-6°).
// A perspective camera given by hfov_deg.
CameraSpec PerturbedCamera(const CameraSpec& trueCamera, const CapturePerturbation& p);

// The sun as the conditions file states it: the true direction turned by the sun rotation, given as azimuth
// and elevation rounded to 1e-4° (whatever form the true sun was given in).
SunSpec PerturbedSun(const SunSpec& trueSun, const CapturePerturbation& p);

}  // namespace etalon
