// What a candidate's image does at the photo's scale, measured by rendering it (not assumed from its size):
// the search chooses its coarsest level and its coarse azimuth steps from these (search.cpp ChooseLevels,
// coarse_passes.cpp).
//
// A compact part (a cube, a cylinder) is about as thick as it is wide, and a coarse level with a part of
// 16–32 px, swept in 90° then 15° steps, still shows where it stands. A thin part — a T with arms a tenth of
// its length, a rod, a frame — is not: its arms are a few pixels wide at that level, and a turn of a few
// degrees moves them off themselves. Two measured lengths say which kind a part is:
//
//   thickness  the width of its typical feature: 4 × the mean distance of its object pixels to its
//              outline (a long bar of width w gives w; a square of side s gives 2s/3; a disc of diameter d
//              gives 2d/3; a T, between its stem's and its bar's widths). (Twice a low percentile of the
//              distance map's ridge, which would single out the thinnest feature, was tried: on the 6-part
//              bank it takes the search to full resolution — rims, holes and aliased corners are thin too.)
//   reach      the largest distance of an object pixel from the origin's projection, about which it turns
//
// A turn by δ (radians) moves the farthest feature by reach·δ, so the reference has decorrelated by about
// half its features' width when reach·δ = thickness/2: the "turn scale" thickness/reach (radians) sets how
// fine the coarse sweeps must step.
#pragma once

#include <opencv2/core.hpp>

#include "etalon/core/math.h"

namespace etalon::search {

struct ShapeScale {
  double diameter_px = 0;   // the footprint's diagonal with its shadow (full-resolution px)
  double thickness_px = 0;  // 4 × the mean inner distance of the object's pixels to its outline
  double reach_px = 0;      // the largest distance of an object pixel from the origin's projection
  // thickness / reach: the azimuth turn (radians) that moves the farthest feature by its own width.
  double TurnScale() const { return reach_px > 0 ? thickness_px / reach_px : 1.0; }
};

// Measures thickness and reach from an object mask (CV_8U, 255 on the object) whose pixels are
// `pixelSize_px` full-resolution pixels wide, with the origin's projection at `origin` in the mask's own
// pixel coordinates. An empty mask gives zero thickness and reach.
ShapeScale MeasureShape(const cv::Mat& objectMask, double pixelSize_px, const Vec2& origin);

// The largest level L ≤ maxLevel at which `length_px` still spans `minPx` level pixels (length/2^L ≥ minPx;
// 0 when even level 0 falls short).
int LevelKeeping(double length_px, int maxLevel, double minPx);
// The coarsest level keeping both the part (diameter ≥ minObjectPx) and its feature (thickness ≥ minFeaturePx).
int CoarsestLevelFor(const ShapeScale& s, int maxLevel, double minObjectPx, double minFeaturePx);

// The largest step of {360/n} (n = 1, 2, 3, 4, 5, 6, 8, 9, 10, 12, 15, 16, 18, 20, 24, 30, 36, 40, 45, 48, 60, 72) not
// above `limit_deg`, and at least `floor_deg` — so the steps of a full circle meet their start.
double SnapAzimuthStep(double limit_deg, double floor_deg);

}  // namespace etalon::search
