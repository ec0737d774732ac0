// The layout of a scene case (private to datasets_synth; docs/datasets.md "Scenes"): where its bank parts and
// distractors lie on the belt. Footprints (the placed model boxes seen from above) never overlap, so no two
// solids interpenetrate; in a share of the scenes (SynthOptions::closeFraction) a part is put right against
// another or where the image shows the two overlapping; every part shows at least SynthOptions::visibleMin of
// the pixels it covers when it is alone. A layout that breaks a rule is drawn again.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "distractors.h"
#include "etalon/core/rng.h"
#include "etalon/datasets_synth/synth.h"
#include "etalon/renderer/camera.h"

namespace etalon::synth {

struct LayoutItem {
  std::shared_ptr<const Model> model;
  int bankIndex = -1;  // parts: the model's index in the bank
  std::string kind;    // distractors: Distractor::kind
  Vec3 position{0.0};
  double azimuth_deg = 0;
  std::vector<Vec2> footprint;  // the placed model box's corners on the belt, counter-clockwise
  int closeTo = -1;             // parts: the part it was placed close to (−1: none) …
  std::string placement;        // … "touching" (footprints 0.5 mm apart) or "overlapping" (in the image)
  // Parts: the pixel centres that see it when it is alone, their box, and those that see it in the scene.
  int alonePx = 0, visiblePx = 0;
  cv::Rect aloneBox;
};

struct SceneLayout {
  std::vector<LayoutItem> parts, distractors;
};

// The corners of the box of `model` placed at `position`, turned by azimuth_deg, on the belt (convex hull,
// counter-clockwise).
std::vector<Vec2> Footprint(const Model& model, const Vec3& position, double azimuth_deg);

// The first part (framed by the camera, DrawFraming) is `first`; a distractor-only case passes none. Draws
// from `rng`, in order: the number of parts, whether one is close to another and how, the other parts' models
// and azimuths, the number of distractors and each one (DrawDistractor), then the placements; objects that
// find no layout are drawn again. Throws InputError when none of a few drawings can be laid out (the image
// cannot hold them).
SceneLayout DrawSceneLayout(const SynthOptions& o, const std::vector<std::shared_ptr<const Model>>& bank,
                            std::uint64_t distractorBankSeed, const Camera& camera, const LayoutItem* first, Rng& rng,
                            int index);

}  // namespace etalon::synth
