// The ray tree of mirror and refracting surfaces (§3.5, §3.6; docs/optics.md).
//
// A visible point on a surface with mirror reflectance ρ_m and transparency τ (Material) is seen with
//   L = (1 − ρ_m − τ) L_local + ρ_m L(r) + τ [R L(r) + (1 − R) L(t)],
// L_local the ordinary shading (sky, sun with its shadow test, ground light, point lights), r the mirror
// direction, t the Snell direction, R the unpolarised Fresnel reflectance of the interface (1 under total
// internal reflection). Each L(·) is the radiance brought back by a secondary ray, itself split the same way
// at the next surface it meets: the branching tree of §3.5. A branch ends (§3.5) when its ray leaves the
// scene (the sky's radiance, or the sun's within its angular radius), meets an opaque non-mirror surface
// (its local shading only), when its weight — the product of the factors above and of the Bouguer–Lambert
// attenuation e^(−α r) of the paths inside absorbing bodies — falls below `min_weight`, or at `max_depth`
// generations of secondary rays (a branch cut there contributes nothing).
//
// Media: a ray refracted into a body is inside that body's material (its index and absorption) until it
// refracts out; bodies are assumed to be surrounded by air (n = 1), not nested in one another. Polygons are
// thin sheets: light crosses them unbent. The ground reflects (ρ_m) but its transparency is ignored.
#pragma once

#include <optional>
#include <vector>

#include "etalon/renderer/bvh.h"
#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/scene.h"

namespace etalon::detail {

// The top level of the hierarchy of shells (§5.3): a BVH over the objects' boxes, for shadow rays and the
// ray tree's secondary rays.
struct ObjectIndex {
  Bvh bvh;
  std::vector<int> items;      // BVH item → object index
  std::vector<int> unbounded;  // objects with an infinite box (complements), tested by every ray

  explicit ObjectIndex(const Scene& scene) {
    std::vector<Bounds3> boxes;
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const Bounds3& b = scene.objects()[i].bounds;
      if (b.IsEmpty()) continue;  // nothing to hit
      if (b.IsBounded()) {
        boxes.push_back(b);
        items.push_back(static_cast<int>(i));
      } else {
        unbounded.push_back(static_cast<int>(i));
      }
    }
    if (!boxes.empty()) bvh.Build(boxes, 1);
  }
};

// What the tree asks of the renderer: the local shading of a point (the same code as for primary hits).
class LocalShading {
 public:
  // Radiance towards the unit direction v of a surface point p with unit normal n (facing v), material m.
  virtual Rgb LocalRadiance(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v, RenderStats& st) const = 0;

 protected:
  ~LocalShading() = default;
};

class RayTree {
 public:
  // True when some material of the scene (the ground's included) is a mirror or transparent: only then is
  // a tree built and consulted.
  static bool Needed(const Scene& scene);
  // True when some object material is transparent (sun rays then cross such bodies, see SunTransmittance).
  static bool AnyTransparent(const Scene& scene);

  // `index` (the renderer's, for shadow rays) and `clouds` (null: none; blended over what secondary rays
  // see) must outlive the tree.
  RayTree(const Scene& scene, const Lighting& lighting, const ObjectIndex& index, const CloudLayer* clouds);

  // The radiance seen along the unit direction d at a primary hit p on material m, given its local shading
  // `local`: the whole formula above. `nOut` is the solid's outward unit normal at p (a polygon's plane normal,
  // the ground's +z), `thin` a polygon, `ground` the ground plane.
  Rgb Shade(const LocalShading& host, const Vec3& p, const Vec3& d, const Vec3& nOut, bool thin, bool ground,
            const Material& m, const Rgb& local, RenderStats& st) const;

  // The fraction of the sun's light reaching `origin` along the unit direction u through the objects: 0
  // behind an opaque body; each crossing of a transparent surface passes τ and each path inside a body
  // e^(−α r), the ray going straight (no refraction: no caustics, as POV-Ray's filter/transmit without
  // photons). Per channel.
  Rgb SunTransmittance(const Vec3& origin, const Vec3& u, RenderStats& st) const;

  int maxDepth() const { return maxDepth_; }
  double minWeight() const { return minWeight_; }

 private:
  struct Hit {
    double t;
    int prim;   // −1: the ground
    Vec3 nOut;  // the solid's outward unit normal
    bool thin;
  };
  std::optional<Hit> Nearest(const Ray& ray, RenderStats& st) const;
  Rgb Radiance(const LocalShading& host, const Ray& ray, const Rgb& weight, int depth, const Material* medium,
               RenderStats& st) const;
  Rgb Branches(const LocalShading& host, const Vec3& p, const Vec3& d, const Vec3& nOut, bool thin, bool ground,
               const Material& m, const Rgb& weight, int depth, const Material* medium, RenderStats& st) const;
  Rgb Escape(const Vec3& d) const;
  double Offset(const Vec3& p) const { return 4.0 * scene_.OffsetAt(p); }

  const Scene& scene_;
  const Lighting& lighting_;
  const ObjectIndex& index_;
  const CloudLayer* clouds_;
  int maxDepth_;
  double minWeight_;
  bool sunVisible_ = false;
  double cosSun_ = 1.0;   // cosine of the sun's angular radius
  Rgb sunRadiance_{0.0};  // irradiance / solid angle of the disc
};

}  // namespace etalon::detail
