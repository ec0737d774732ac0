// A model seen straight down: the height of its top surface over a square grid of vertical rays — for checking
// shapes numerically (a generated part's footprint and height, the symmetry its file claims) and for the
// recogniser's footprints (two upright objects on the ground cannot share ground).
#pragma once

#include <opencv2/core.hpp>

#include "etalon/renderer/scene.h"

namespace etalon {

struct TopView {
  // CV_32F, metres: the height of the first surface a ray straight down meets, 0 where it meets nothing
  // (there is no ground). Pixel (i, j) looks at x = (j − c)·pixel_m, y = (c − i)·pixel_m with c = (n − 1)/2,
  // so north is up and the model origin is at the image centre.
  cv::Mat height_m;
  double pixel_m = 0;
};

// The model turned by azimuth_deg about +Z (as a scene places it), traced by the renderer's orthographic
// camera over a square of side ≥ side_m centred on the origin (an odd number of pixels of pixel_m, so the
// origin is a pixel centre). Deterministic for any
// thread count (threads 0: all cores).
TopView RenderTopView(const Model& model, double azimuth_deg, double side_m, double pixel_m, int threads = 0);

// The number of pixels whose heights differ by more than tolerance_m (the views must have one size).
int CountDifferentPixels(const TopView& a, const TopView& b, double tolerance_m);

}  // namespace etalon
