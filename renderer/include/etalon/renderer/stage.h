// The stage of a photo and placing models on it.
//
// Everything about a view that does not depend on the object being looked for — the camera, the lighting
// with its sky table, the haze, the ground, the clouds, the fixed content and the render settings — is the
// *stage*. It is built once per photo (BuildStage), never changes afterwards and is shared by every thread;
// placing candidate models on it (PlaceOnStage) is the cheap step done for every reference image.
#pragma once

#include <span>
#include <vector>

#include "etalon/renderer/scene.h"
#include "etalon/renderer/scene_description.h"

namespace etalon {

struct Stage {
  Camera camera;
  Lighting lighting;
  std::optional<Ground> ground;
  RenderSettings settings;
  std::optional<CameraOptics> optics;
  std::vector<Cloud> clouds;
  // Known content that is always there (a scene's objects): placed into every scene made on the stage,
  // after the placements, so placement i is object i.
  std::vector<PlacedModel> fixedObjects;
};

// A model at a pose: rotated by azimuth_deg about +Z, then moved to `position` (the model outlives the
// scene it is placed in).
struct Placement {
  const Model* model = nullptr;
  Vec3 position{0.0};
  double azimuth_deg = 0;
};

// The lighting a description implies (§1.2, §1.3): sun irradiance 1 (relative units) normal to the beam,
// or its Planck colour and τ(λ) attenuation (atmosphere.spectral); the sky from diffuse_ratio (or from τ₀
// and the sun elevation), with a CIE distribution when asked for; point sources; ground-reflected light;
// haze. EstimateDiffuseRatio (the Bird & Hulstrom clear sky) and KastenYoungAirMass are in atmosphere.h.
Lighting MakeLighting(const SceneDescription& d);

// The stage of a description: camera, lighting, ground, clouds, settings, and its objects as fixed content.
Stage BuildStage(const SceneDescription& d);

// A scene: the stage with `placements` as objects 0 … n−1, then the stage's fixed content.
Scene PlaceOnStage(const Stage& stage, std::span<const Placement> placements = {});

// BuildStage then PlaceOnStage with no placements: the scene a scene file describes.
Scene BuildScene(const SceneDescription& d);

}  // namespace etalon
