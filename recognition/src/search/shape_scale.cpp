#include "shape_scale.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace etalon::search {

ShapeScale MeasureShape(const cv::Mat& objectMask, double pixelSize_px, const Vec2& origin) {
  ShapeScale s;
  if (objectMask.empty() || cv::countNonZero(objectMask) == 0) return s;
  // Distance to the nearest background pixel; a one-pixel border of background so the window's edge counts
  // as outline (a part cut by the window is measured as what is seen).
  cv::Mat padded;
  cv::copyMakeBorder(objectMask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat dist;
  cv::distanceTransform(padded, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double sum = 0, reach2 = 0;
  long n = 0;
  for (int y = 0; y < objectMask.rows; ++y) {
    const unsigned char* m = objectMask.ptr<unsigned char>(y);
    const float* d = dist.ptr<float>(y + 1) + 1;
    for (int x = 0; x < objectMask.cols; ++x) {
      if (!m[x]) continue;
      // A pixel's distance runs from its centre to the nearest background pixel's centre: the outline lies
      // half a pixel nearer.
      sum += std::max(0.0, static_cast<double>(d[x]) - 0.5);
      ++n;
      const double ox = x + 0.5 - origin.x, oy = y + 0.5 - origin.y;
      reach2 = std::max(reach2, ox * ox + oy * oy);
    }
  }
  s.thickness_px = 4.0 * sum / static_cast<double>(n) * pixelSize_px;
  s.reach_px = std::sqrt(reach2) * pixelSize_px;
  return s;
}

int LevelKeeping(double length_px, int maxLevel, double minPx) {
  int level = 0;
  while (level < maxLevel && length_px / std::ldexp(1.0, level + 1) >= minPx) ++level;
  return level;
}

int CoarsestLevelFor(const ShapeScale& s, int maxLevel, double minObjectPx, double minFeaturePx) {
  return std::min(LevelKeeping(s.diameter_px, maxLevel, minObjectPx),
                  LevelKeeping(s.thickness_px, maxLevel, minFeaturePx));
}

double SnapAzimuthStep(double limit_deg, double floor_deg) {
  static const int kDivisions[] = {1, 2, 3, 4, 5, 6, 8, 9, 10, 12, 15, 16, 18, 20, 24, 30, 36, 40, 45, 48, 60, 72};
  for (int n : kDivisions) {
    const double step = 360.0 / n;
    if (step <= limit_deg + 1e-9) return std::max(step, floor_deg);
  }
  return std::max(360.0 / 72, floor_deg);
}

}  // namespace etalon::search
