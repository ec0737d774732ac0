#include "hypotheses.h"

#include <algorithm>
#include <cmath>

#include "etalon/recognition/recognizer.h"

namespace etalon {

std::optional<Vec3> GroundPointAt(const Camera& camera, double groundHeight, const Vec2& px) {
  const Ray r = camera.PrimaryRay(px.x, px.y);
  if (!(r.d.z < 0.0) || !(r.o.z > groundHeight)) return std::nullopt;
  const double t = (groundHeight - r.o.z) / r.d.z;
  return r.At(t);
}

namespace search {
namespace {

// Cell (cx, cy) of an n×n split of the region.
cv::Rect2d CellRect(const cv::Rect& region, int n, int cx, int cy) {
  const double x0 = region.x + region.width * cx / double(n), x1 = region.x + region.width * (cx + 1) / double(n);
  const double y0 = region.y + region.height * cy / double(n), y1 = region.y + region.height * (cy + 1) / double(n);
  return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
}

}  // namespace

std::vector<HypothesisCell> PlanHypothesisCells(const Camera& camera, double groundZ, const cv::Rect& region,
                                                double maxScaleChange) {
  // The ground's distance from the camera seen at (x, y): the object's scale goes with its inverse.
  auto rangeAt = [&](double x, double y) -> double {
    auto g = GroundPointAt(camera, groundZ, Vec2(x, y));
    return g ? glm::length(*g - camera.position()) : kInf;
  };
  int cellsPerSide = 1;
  for (; cellsPerSide < 4; ++cellsPerSide) {
    double worst = 0;
    for (int cy = 0; cy < cellsPerSide; ++cy)
      for (int cx = 0; cx < cellsPerSide; ++cx) {
        const cv::Rect2d c = CellRect(region, cellsPerSide, cx, cy);
        const double rc = rangeAt(c.x + 0.5 * c.width, c.y + 0.5 * c.height);
        for (double x : {c.x, c.x + c.width})
          for (double y : {c.y, c.y + c.height}) worst = std::max(worst, std::fabs(rangeAt(x, y) / rc - 1.0));
      }
    if (worst <= maxScaleChange) break;
  }
  std::vector<HypothesisCell> cells;
  for (int cy = 0; cy < cellsPerSide; ++cy)
    for (int cx = 0; cx < cellsPerSide; ++cx) {
      const cv::Rect2d c = CellRect(region, cellsPerSide, cx, cy);
      auto g = GroundPointAt(camera, groundZ, Vec2(c.x + 0.5 * c.width, c.y + 0.5 * c.height));
      if (g) cells.push_back({c, *g});
    }
  return cells;
}

}  // namespace search
}  // namespace etalon
