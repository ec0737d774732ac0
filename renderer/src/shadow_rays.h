// Shadow rays (§3.3.3): whether anything lies between a surface point and a light source, through the
// object hierarchy or against the parts that the shadow shells (§5.3) leave.
#pragma once

#include <cstdint>

#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/scene.h"
#include "ray_tree.h"

namespace etalon::detail {

// True when any object lies on the ray within (0, tMax). `lastHit` is the object that occluded the previous
// ray of this tile (−1: none), tried first: neighbouring points are usually shadowed by the same object.
// The answer does not depend on it.
bool Occluded(const Scene& scene, const ObjectIndex& index, const Vec3& origin, const Vec3& dir, double tMax,
              double gap, int& lastHit, RenderStats& st);

// A part of an object that a sun ray must be tested against: a subtree of its CSG tree.
struct Caster {
  int object;
  std::int32_t node;
  bool operator==(const Caster& o) const { return object == o.object && node == o.node; }
};

// A sun ray tested against only the parts whose shadow shells hold its ground projection (the others
// cannot meet it): no hierarchy to traverse. `lastHit` is the part that occluded the previous ray of the
// tile, tried first; the answer does not depend on it.
bool OccludedBy(const Scene& scene, const Caster* casters, int nCasters, const Vec3& origin, const Vec3& dir,
                double gap, Caster& lastHit, RenderStats& st);

}  // namespace etalon::detail
