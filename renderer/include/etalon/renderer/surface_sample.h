// What the primary rays of a render see: one SurfaceSample per ray, and a window's samples
// (VisibleSurfaces), which Shade() lights without tracing the primary rays again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "etalon/core/math.h"
#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/render_window.h"

namespace etalon {

// What one sample ray sees.
struct SurfaceSample {
  Vec3 p{0.0};               // visible point (world); for a miss (id 0) the ray direction
  glm::vec3 n{0.f};          // unit normal facing the viewer
  std::int32_t prim = -1;    // primitive index (−1: ground or nothing)
  std::uint16_t id = 0;      // 0 nothing, 1 ground, 2 + i objects[i]
  std::uint8_t outward = 0;  // 1: n is prim's own outward normal (seen from outside it), or prim is a polygon
  float depth = 0;           // distance along the ray (inf when nothing is hit)
};

struct VisibleSurfaces {
  RenderWindow window;
  int width = 0, height = 0;           // output size
  int samplesPerSide = 1;              // n×n stratified samples per output pixel
  std::vector<SurfaceSample> samples;  // (row, col, sample) order
  RenderStats stats;
  int AovSample() const { return (samplesPerSide * samplesPerSide) / 2; }  // the centre sample (odd n)
  const SurfaceSample& At(int i, int j, int s) const {
    return samples[(static_cast<size_t>(i) * width + j) * static_cast<size_t>(samplesPerSide * samplesPerSide) + s];
  }
};

}  // namespace etalon
