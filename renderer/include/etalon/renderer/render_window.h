// The part of the camera image a render covers (a region of interest) and its sampling step.
#pragma once

#include "etalon/core/math.h"
#include "etalon/renderer/camera.h"

namespace etalon {

// Output pixel (i, j) covers the step×step block of camera receptors starting at (x0 + j·step, y0 + i·step);
// it is sampled at the block's centre (x0 + j·step + (step − 1)/2, …), which is where the centre of a
// 2^k×2^k average of the full-resolution image lies.
struct RenderWindow {
  int x0 = 0, y0 = 0;
  int width = 0, height = 0;  // in camera receptors
  int step = 1;

  static RenderWindow Full(const Camera& c) { return {0, 0, c.width(), c.height(), 1}; }
  int OutWidth() const { return (width + step - 1) / step; }
  int OutHeight() const { return (height + step - 1) / step; }
  Vec2 Receptor(int i, int j) const { return {x0 + j * step + 0.5 * (step - 1), y0 + i * step + 0.5 * (step - 1)}; }
};

}  // namespace etalon
