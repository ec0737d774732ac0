// Where the object may stand (§6.2.1: it stands on the ground plane): the search region split into
// hypothesis cells, each with the ground point at its centre.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "etalon/renderer/camera.h"

namespace etalon::search {

struct HypothesisCell {
  cv::Rect2d rect;   // where the model origin may project (full-resolution px)
  Vec3 ground{0.0};  // the ground point seen at the cell's centre
};

// The search region split into n×n cells, n = 1 … 4 the first for which, inside every cell, the ground's
// distance from the camera (the object's scale) varies by at most `maxScaleChange`; cells whose centre
// does not see the ground are dropped.
std::vector<HypothesisCell> PlanHypothesisCells(const Camera& camera, double groundZ, const cv::Rect& region,
                                                double maxScaleChange);

}  // namespace etalon::search
