#include "shadow_rays.h"

#include <vector>

namespace etalon::detail {

bool Occluded(const Scene& scene, const ObjectIndex& index, const Vec3& origin, const Vec3& dir, double tMax,
              double gap, int& lastHit, RenderStats& st) {
  ++st.shadowRays;
  const Ray ray{origin, dir};
  const RayInv ri(ray);
  const std::vector<SceneObject>& objects = scene.objects();
  const std::vector<Primitive>& prims = scene.primitives();
  auto hits = [&](int k, bool boxTested) {
    const SceneObject& obj = objects[static_cast<size_t>(k)];
    double a = 0.0, b = tMax;
    if (!boxTested && !ClipToBox(obj.bounds, ri, a, b)) return false;
    return obj.csg.AnyHit(prims, ray, ri, 0.0, tMax, gap, /*boxTested=*/true);  // obj.bounds is the tree's box
  };
  if (lastHit >= 0 && hits(lastHit, false)) return true;
  for (int k : index.unbounded)
    if (k != lastHit && hits(k, false)) {
      lastHit = k;
      return true;
    }
  bool hit = false;
  double tm = tMax;
  index.bvh.Traverse(ri, 0.0, tm, [&](std::int32_t item, double&, bool boxTested) {
    const int k = index.items[static_cast<size_t>(item)];
    if (k != lastHit && hits(k, boxTested)) {
      hit = true;
      lastHit = k;
    }
    return !hit;
  });
  return hit;
}

bool OccludedBy(const Scene& scene, const Caster* casters, int nCasters, const Vec3& origin, const Vec3& dir,
                double gap, Caster& lastHit, RenderStats& st) {
  ++st.shadowRays;
  const Ray ray{origin, dir};
  const RayInv ri(ray);
  auto hits = [&](const Caster& c) {
    const CsgTree& tree = scene.objects()[static_cast<size_t>(c.object)].csg;
    double a = 0.0, b = kInf;
    return ClipToBox(tree.nodes()[static_cast<size_t>(c.node)].bounds, ri, a, b) &&
           tree.SubtreeAnyHit(scene.primitives(), c.node, ray, ri, 0.0, kInf, gap, true);
  };
  bool lastIsCaster = false;
  for (int i = 0; i < nCasters; ++i) lastIsCaster = lastIsCaster || casters[i] == lastHit;
  if (lastIsCaster && hits(lastHit)) return true;
  for (int i = 0; i < nCasters; ++i)
    if (!(casters[i] == lastHit) && hits(casters[i])) {
      lastHit = casters[i];
      return true;
    }
  return false;
}

}  // namespace etalon::detail
