// Lighting of visible points (§3.3.3, (1.4.9)): sky, sun with its shadow ray, ground light, point lights;
// mirrors and glass through the ray tree (§3.5), clouds (§6.5.2), haze (§1.7).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/scene.h"
#include "etalon/renderer/surface_sample.h"
#include "ray_tree.h"
#include "shadow_rays.h"
#include "shells.h"
#include "tiles.h"

namespace etalon::detail {

// Lighting of visible points, tile by tile (shared by Shade and the fused Render).
class Shader final : public LocalShading {
 public:
  // A visible point's shadow-ray origin (offset along the normal), the offset, and the origin's projection
  // along the sun.
  struct ShadowPrep {
    Vec3 origin;
    double pad;  // Scene::OffsetAt of the visible point
    Vec2 q;
  };
  // A worker's buffers, reused from tile to tile (ParallelTiles).
  struct Scratch {
    std::vector<int> tileShells;  // object indices
    std::vector<Caster> casters;
    std::vector<ShadowPrep> prep;  // per sample of the tile
  };

  Shader(const Scene& scene, const Lighting& lighting);

  // Shades the output pixels [x0, x1) × [y0, y1) of grid.perPixel samples each (samples[grid.Index(i, j,
  // s)]), writing radiance(i, j) (CV_32FC3) and shadow(i, j) (CV_8U, from sample `aov`). A scene without
  // mirrors, transparent bodies and clouds runs an instantiation without their tests.
  void ShadeTile(int x0, int y0, int x1, int y1, const SampleGrid& grid, const SurfaceSample* samples, int aov,
                 Scratch& scratch, cv::Mat& radiance, cv::Mat& shadow, RenderStats& st) const;

  // A secondary hit of the ray tree: Local with the sun ray tested through the object hierarchy.
  Rgb LocalRadiance(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v, RenderStats& st) const override;

 private:
  struct PartShell {
    ShadowShell shell;
    int prim;
    bool neverReentered;
  };
  struct ShadowPart {
    std::int32_t node;
    std::vector<PartShell> cover;
  };
  // What the samples of one tile share while they are shaded in order.
  struct TileState {
    bool byShells = false;  // sun rays are tested by the shadow shells' casters
    int lastOccluder = -1;
    Caster lastPart{-1, -1};
    Material textured;  // texture.h: a textured sample's material (albedo looked up) and normal (bumped)
  };

  // Set-up for one sun.
  void BuildShadowShells();
  std::vector<ShadowPart> ShadowParts(const SceneObject& o, bool& covered) const;
  void PrecomputeFlatGround();

  template <bool kExtras>
  void ShadeTileOf(int x0, int y0, int x1, int y1, const SampleGrid& grid, const SurfaceSample* samples, int aov,
                   Scratch& scratch, cv::Mat& radiance, cv::Mat& shadow, RenderStats& st) const;
  // The steps of the tile loop are forced inline into it: they were one loop before they were split out,
  // and called out of line they cost ~5 % of a frame (etalon_render_bench).
  [[gnu::always_inline]] inline void PrepareShadowRays(int x0, int y0, int x1, int y1, const SampleGrid& grid,
                                                       const SurfaceSample* samples, bool byShells,
                                                       Scratch& scratch) const;
  template <bool kExtras>
  [[gnu::always_inline]] inline Rgb ShadeSample(const SurfaceSample& smp, const ShadowPrep& prep, Scratch& scratch,
                                                TileState& tile, RenderStats& st, bool& inShadow) const;
  template <bool kExtras>
  [[gnu::always_inline]] inline Rgb SkySeen(const SurfaceSample& smp) const;
  [[gnu::always_inline]] inline bool PrimarySunBlocked(const SurfaceSample& smp, const ShadowPrep& prep, const Vec3& u,
                                                       Scratch& scratch, TileState& tile, RenderStats& st) const;
  Rgb WithExtras(const SurfaceSample& smp, const Material& m, const Vec3& n, const Vec3& v, const Rgb& local,
                 RenderStats& st) const;
  template <bool kExtras, class SunBlocked>
  [[gnu::always_inline]] inline Rgb Local(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v,
                                          const Vec3& origin, double pad, bool flatGround, SunBlocked&& sunBlocked,
                                          int& lastOccluder, RenderStats& st, bool& inShadow) const;
  void AddCasters(int k, const Vec3& origin, const Vec2& q, double pad, int self, bool selfOutward,
                  std::vector<Caster>& out) const;

  // Scene::OffsetAt, inline (the same expression, without the libm fmax calls).
  double OffsetAt(const Vec3& p) const {
    const double m = std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z)));
    return 1e-9 * scene_.extent() + 1e-10 * m;
  }

  // The ground point that a sun ray through p projects to (along the sun; needs the sun above the horizon).
  // (Rounded unlike a division, by far less than the shells' padding.)
  Vec2 SunProjection(const Vec3& p) const {
    const Vec3& u = lighting_.sun->dirToSun;
    const double h = (p.z - scene_.ground->height) * invSunZ_;
    return {p.x - u.x * h, p.y - u.y * h};
  }

  const Scene& scene_;
  const Lighting& lighting_;
  ObjectIndex index_;
  std::vector<ShadowShell> shadowShells_;
  std::vector<std::vector<ShadowPart>> shadowParts_;  // per object: its parts and their covers' shells
  std::vector<char> covered_;                         // per object: shadowParts_ is usable
  bool anyEverywhere_ = false;
  bool sunUp_ = false;
  bool skyDist_ = false, groundLight_ = false, haze_ = false;
  bool groundConst_ = false;
  bool partialSun_ = false;         // sun rays may be partially transmitted (transparent bodies, clouds)
  bool transparentBodies_ = false;  // some object material is transparent
  std::unique_ptr<CloudLayer> clouds_;
  std::unique_ptr<RayTree> tree_;
  bool textures_ = false, groundTextured_ = false;
  double invSunZ_ = 0.0;
  Rgb groundSky_{0.0}, groundLit_{0.0};
};

}  // namespace etalon::detail
