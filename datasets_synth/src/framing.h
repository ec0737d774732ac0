// The framing of a synthetic conveyor photo (docs/datasets.md): camera pose, focal length and the part's place
// on the belt, drawn until the part with its margin and most of its shadow are in the image.
#pragma once

#include <array>
#include <optional>

#include "etalon/core/rng.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/renderer/scene.h"

namespace etalon::synth {

struct Framing {
  Vec3 eye, aim, position;
  double hfov_deg = 0, tilt_deg = 0, cameraAzimuth_deg = 0, span_px = 0;
};

// The model-frame box, rotated by azimuth_deg and moved to `position`: its 8 corners bound the placed solid.
std::array<Vec3, 8> PlacedCorners(const Bounds3& b, const Vec3& position, double azimuth_deg);

// Where the ray through pixel (x, y) meets the belt (z = 0); nullopt when it does not go down.
std::optional<Vec3> OnBelt(const Camera& cam, double x, double y);

// Bounding box in pixels of projected points; false when a point is behind the camera.
bool ProjectBox(const Camera& cam, const std::array<Vec3, 8>& pts, double& x0, double& y0, double& x1, double& y1);

// Draws the camera pose, focal length and the part's position until the framing constraints hold; throws
// InputError after too many attempts (the ranges cannot be met).
Framing DrawFraming(const SynthOptions& o, const Model& model, double azimuth_deg, const Vec3& toSun, Rng& rng,
                    int index);

}  // namespace etalon::synth
