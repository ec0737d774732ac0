// The framing of a synthetic conveyor photo (docs/datasets.md): camera pose, focal length and the part's place
// on the belt, drawn until the part with its margin and most of its shadow are in the image.
#pragma once

#include "etalon/core/rng.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/renderer/scene.h"

namespace etalon::synth {

struct Framing {
  Vec3 eye, aim, position;
  double hfov_deg = 0, tilt_deg = 0, cameraAzimuth_deg = 0, span_px = 0;
};

// Draws the camera pose, focal length and the part's position until the framing constraints hold; throws
// InputError after too many attempts (the ranges cannot be met).
Framing DrawFraming(const SynthOptions& o, const Model& model, double azimuth_deg, const Vec3& toSun, Rng& rng,
                    int index);

}  // namespace etalon::synth
