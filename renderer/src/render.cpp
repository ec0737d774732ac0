#include "etalon/renderer/render.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>

#include "etalon/core/colour.h"
#include "etalon/renderer/bvh.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/texture.h"
#include "huge_pages.h"
#include "ray_tree.h"
#include "shadow_rays.h"
#include "shells.h"

namespace etalon {
namespace {

constexpr int kTile = 16;

// A frame-sized output image: from the caller's pool, else fresh memory with huge pages advised
// (frame_pool.h).
cv::Mat FrameBuffer(FramePool* pool, int rows, int cols, int type) {
  if (pool) return pool->Allocate(rows, cols, type);
  cv::Mat m(rows, cols, type);
  detail::AdviseHugePages(m.data, m.total() * m.elemSize());
  return m;
}

using detail::Caster;
using detail::Cover;
using detail::MakeShadowShell;
using detail::NeverReentered;
using detail::ObjectIndex;
using detail::Occluded;
using detail::OccludedBy;
using detail::PrimaryItem;
using detail::PrimaryItems;
using detail::ProjectShell;
using detail::ScreenShell;
using detail::ShadowShell;

struct TraceContext {
  const Scene& scene;
  const std::vector<Primitive>& prims;
  double gap;
  const std::vector<PrimaryItem>& items;
};

struct BoxEntry {
  double t;
  int object;  // the PrimaryItem
};

// The first visible point along a primary ray among the candidate objects `cand` (the ground included).
// Candidates are visited in the order of their box entry and the search stops at the first box that
// starts beyond the best hit so far. `scratch` holds nCand entries.
void TraceOne(const TraceContext& ctx, const Ray& ray, const int* cand, int nCand, BoxEntry* scratch, RenderStats& st,
              SurfaceSample& s) {
  const Scene& scene = ctx.scene;
  s = SurfaceSample{};
  s.depth = std::numeric_limits<float>::infinity();
  double tBest = kInf;
  if (scene.ground && ray.d.z < 0.0 && ray.o.z > scene.ground->height) {
    tBest = (scene.ground->height - ray.o.z) / ray.d.z;
    s.id = 1;
  }
  std::optional<SpanEnd> best;
  int bestObject = -1;
  if (nCand > 0) {
    const RayInv ri(ray);
    int m = 0;
    for (int k = 0; k < nCand; ++k) {
      const PrimaryItem& item = ctx.items[static_cast<size_t>(cand[k])];
      double a = 0.0, b = tBest;
      if (!ClipToBox(item.box, ri, a, b)) continue;
      // Insertion by (entry, index): a deterministic order whatever the candidate list's order.
      int i = m++;
      while (i > 0 && (scratch[i - 1].t > a || (scratch[i - 1].t == a && scratch[i - 1].object > cand[k]))) {
        scratch[i] = scratch[i - 1];
        --i;
      }
      scratch[i] = BoxEntry{a, cand[k]};
    }
    for (int k = 0; k < m; ++k) {
      if (!(scratch[k].t < tBest)) break;  // this box and all later ones start beyond the best hit
      const PrimaryItem& item = ctx.items[static_cast<size_t>(scratch[k].object)];
      const CsgTree& tree = scene.objects()[static_cast<size_t>(item.object)].csg;
      ++st.objectTests;
      auto h = item.whole ? tree.FirstHit(ctx.prims, ray, ri, 0.0, tBest, ctx.gap, /*boxTested=*/true)
                          : tree.SubtreeFirstHit(ctx.prims, item.node, ray, ri, 0.0, tBest, ctx.gap, true);
      if (h && h->t < tBest) {
        tBest = h->t;
        best = h;
        bestObject = item.object;
      }
    }
  }
  if (s.id == 0 && !best) {
    s.p = ray.d;  // a miss: the ray's direction (what a non-uniform sky needs)
    return;
  }
  s.p = ray.At(tBest);
  s.depth = static_cast<float>(tBest * glm::length(ray.d));
  Vec3 n(0, 0, 1);
  if (best) {
    s.id = static_cast<std::uint16_t>(bestObject + 2);
    s.prim = best->prim;
    const Primitive& prim = ctx.prims[static_cast<size_t>(best->prim)];
    n = prim.OutwardNormal(best->surf, s.p);
    if (best->flip) n = -n;
    s.outward = prim.kind == PrimitiveKind::kPolygon || (!best->flip && !(glm::dot(n, ray.d) > 0.0));
  }
  // Face the viewer: exact for solids seen from outside, the adaptive normal of §3.4.1 for thin polygons.
  if (glm::dot(n, ray.d) > 0.0) n = -n;
  s.n = glm::vec3(n);
}

template <class Body>
void ParallelTiles(int width, int height, int threads, Body&& body) {
  const int tx = (width + kTile - 1) / kTile, ty = (height + kTile - 1) / kTile;
  const int nTiles = tx * ty;
  auto run = [&] {
    // Grain 1 with the simple partitioner: tiles are handed out one at a time (dynamic load balancing);
    // every pixel's value is independent of which worker computes it, so output is bit-identical.
    tbb::parallel_for(
        tbb::blocked_range<int>(0, nTiles, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int t = r.begin(); t < r.end(); ++t) {
            const int x0 = (t % tx) * kTile, y0 = (t / tx) * kTile;
            body(x0, y0, std::min(x0 + kTile, width), std::min(y0 + kTile, height));
          }
        },
        tbb::simple_partitioner());
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(run);
  } else {
    run();
  }
}

void Accumulate(std::atomic<std::int64_t>* dst, const RenderStats& s) {
  dst[0] += s.primaryRays;
  dst[1] += s.shadowRays;
  dst[2] += s.shadowRaysSkipped;
  dst[3] += s.objectTests;
}

RenderStats Collect(const std::atomic<std::int64_t>* src) { return {src[0], src[1], src[2], src[3]}; }

// A visible point's shadow-ray origin (offset along the normal), the offset, and the origin's projection
// along the sun.
struct ShadowPrep {
  Vec3 origin;
  double pad;  // Scene::OffsetAt of the visible point
  Vec2 q;
};

// Per-thread scratch of the tile loops, reused from tile to tile: nothing is allocated or initialised per
// tile. (Each element is written before it is read.)
struct TileScratch {
  std::vector<int> cand, pixCand, tileShells;
  std::vector<Caster> casters;
  std::vector<BoxEntry> entries;
  std::vector<double> offset;
  std::vector<ShadowPrep> prep;
  std::vector<SurfaceSample> samples;
};

TileScratch& Scratch() {
  thread_local TileScratch s;
  return s;
}

template <class T>
T* Grow(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

// Primary rays of a window, tile by tile (shared by TraceVisible and the fused Render).
class Tracer {
 public:
  Tracer(const Scene& scene, const RenderWindow& window)
      : scene_(scene),
        window_(window),
        items_(PrimaryItems(scene, true)),
        ctx_{scene, scene.primitives(), scene.joinGap(), items_} {
    const int spp = std::max(1, scene.settings.samplesPerPixel);
    n_ = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp)))));
    for (const PrimaryItem& it : items_) shells_.push_back(ProjectShell(scene.camera, window, it.box));
    // Each item listed in the kTile×kTile output tiles its screen shell overlaps (ParallelTiles' grid).
    tilesX_ = (window.OutWidth() + kTile - 1) / kTile;
    tilesY_ = (window.OutHeight() + kTile - 1) / kTile;
    tileItems_.resize(static_cast<size_t>(tilesX_) * static_cast<size_t>(tilesY_));
    for (size_t k = 0; k < shells_.size(); ++k) {
      const ScreenShell& sh = shells_[k];
      if (sh.x1 < sh.x0 || sh.y1 < sh.y0) continue;
      for (int ty = sh.y0 / kTile; ty <= std::min(sh.y1 / kTile, tilesY_ - 1); ++ty)
        for (int tx = sh.x0 / kTile; tx <= std::min(sh.x1 / kTile, tilesX_ - 1); ++tx)
          tileItems_[static_cast<size_t>(ty) * static_cast<size_t>(tilesX_) + static_cast<size_t>(tx)].push_back(
              static_cast<int>(k));
    }
  }
  int SamplesPerSide() const { return n_; }

  // Traces the output pixels [x0, x1) × [y0, y1); `at(i, j, s)` is where sample s of pixel (i, j) goes.
  template <class At>
  void TraceTile(int x0, int y0, int x1, int y1, At&& at, RenderStats& st) const {
    // Objects (parts) whose screen shell overlaps this tile: the only ones its receptors trace.
    TileScratch& scratchSpace = Scratch();
    std::vector<int>& cand = scratchSpace.cand;
    cand.clear();
    if (x0 % kTile == 0 && y0 % kTile == 0 && x1 - x0 <= kTile && y1 - y0 <= kTile) {
      cand =
          tileItems_[static_cast<size_t>(y0 / kTile) * static_cast<size_t>(tilesX_) + static_cast<size_t>(x0 / kTile)];
    } else {
      for (size_t k = 0; k < shells_.size(); ++k) {
        const ScreenShell& s = shells_[k];
        if (s.x1 >= x0 && s.x0 < x1 && s.y1 >= y0 && s.y0 < y1) cand.push_back(static_cast<int>(k));
      }
    }
    std::vector<int>& pixCand = scratchSpace.pixCand;
    BoxEntry* scratch = Grow(scratchSpace.entries, cand.size() + 1);
    const int n = n_;
    double* offset = Grow(scratchSpace.offset, static_cast<size_t>(n));  // sub-sample offsets in a block
    for (int k = 0; k < n; ++k) offset[k] = window_.step * ((k + 0.5) / n - 0.5);
    for (int i = y0; i < y1; ++i)
      for (int j = x0; j < x1; ++j) {
        pixCand.clear();
        for (int k : cand) {
          const ScreenShell& s = shells_[static_cast<size_t>(k)];
          if (j >= s.x0 && j <= s.x1 && i >= s.y0 && i <= s.y1) pixCand.push_back(k);
        }
        const Vec2 c = window_.Receptor(i, j);
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const Ray ray = scene_.camera.PrimaryRay(c.x + offset[sx], c.y + offset[sy]);
            ++st.primaryRays;
            TraceOne(ctx_, ray, pixCand.data(), static_cast<int>(pixCand.size()), scratch, st, at(i, j, sy * n + sx));
          }
      }
  }

 private:
  const Scene& scene_;
  const RenderWindow& window_;
  std::vector<PrimaryItem> items_;
  TraceContext ctx_;
  std::vector<ScreenShell> shells_;  // per item
  int tilesX_ = 0, tilesY_ = 0;
  std::vector<std::vector<int>> tileItems_;  // per output tile: the items whose screen shell overlaps it
  int n_ = 1;
};

// Lighting of visible points, tile by tile (shared by Shade and the fused Render).
class Shader final : public detail::LocalShading {
 public:
  Shader(const Scene& scene, const Lighting& lighting) : scene_(scene), lighting_(lighting), index_(scene) {
    // Mirrors and transparent bodies: the ray tree, only for a scene that has them.
    // Clouds (§6.5.2), only for a scene that has them.
    if (!scene.clouds.empty()) clouds_ = std::make_unique<CloudLayer>(scene.clouds, lighting);
    if (detail::RayTree::Needed(scene)) {
      tree_ = std::make_unique<detail::RayTree>(scene, lighting, index_, clouds_.get());
      transparentBodies_ = detail::RayTree::AnyTransparent(scene);
    }
    partialSun_ = transparentBodies_ || clouds_;
    // Shadow shells of all objects for this sun (§5.3); only ground points inside one need a shadow ray.
    if (lighting.sun && scene.ground) {
      for (const SceneObject& o : scene.objects()) {
        shadowShells_.push_back(MakeShadowShell(o.bounds, lighting.sun->dirToSun, scene.ground->height));
        anyEverywhere_ = anyEverywhere_ || shadowShells_.back().everywhere;
        // Nested shells (§5.3): the object's parts (a top-level union's operands, else the whole tree),
        // each with the shells of the primitives that cover it. A sun ray that misses every shell of a
        // part misses the part; only the parts it may meet are searched.
        const CsgNode& root = o.csg.nodes()[static_cast<size_t>(o.csg.root())];
        std::vector<std::int32_t> partNodes;
        if (root.op == CsgOp::kUnion)
          partNodes = root.children;
        else
          partNodes.push_back(o.csg.root());
        std::vector<ShadowPart> parts;
        bool covered = true;
        for (std::int32_t pn : partNodes) {
          ShadowPart part{pn, {}};
          auto cover = Cover(o.csg, scene.primitives(), pn);
          if (!cover) {
            covered = false;
            break;
          }
          for (int k : *cover) {
            const Primitive& prim = scene.primitives()[static_cast<size_t>(k)];
            PartShell ps{MakeShadowShell(prim.bounds, lighting.sun->dirToSun, scene.ground->height), k,
                         NeverReentered(prim)};
            covered = covered && !ps.shell.everywhere;
            part.cover.push_back(std::move(ps));
          }
          parts.push_back(std::move(part));
        }
        if (!covered) parts.clear();
        shadowParts_.push_back(std::move(parts));
        covered_.push_back(covered);
      }
    }
    // A sun below the horizon lights nothing above an opaque ground; without a ground it is still traced.
    sunUp_ = lighting.sun && (!scene.ground || lighting.sun->dirToSun.z > 0.0);
    if (lighting.sun) invSunZ_ = 1.0 / lighting.sun->dirToSun.z;
    // Optional physics (docs/physics.md), each tested once per sample only when the scene uses it.
    skyDist_ = lighting.sky.distribution != nullptr;
    groundLight_ = lighting.HasGroundLight();
    haze_ = lighting.haze.IsOn();
    textures_ = scene.HasTextures();
    // A matte ground under sun and sky alone has two radiances, lit and shadowed (the same sums as below).
    if (scene.ground && lighting.points.empty()) {
      Material gm = scene.materials()[static_cast<size_t>(scene.groundMaterial())];
      // A textured matte ground: both radiances are linear in the albedo, so they are kept for albedo 1 and
      // scaled by the texture's albedo at each point (a relief needs the full shading).
      const Texture* gt = scene.MaterialTexture(scene.groundMaterial());
      groundTextured_ = gt && gt->albedo;
      if (groundTextured_) gm.albedo = Rgb(1.0);
      if (!gm.HasSpecular() && !gm.HasRetro() && !(gt && gt->bump) && !gm.IsOptical() && !partialSun_) {
        const Vec3 up(0, 0, 1);
        groundConst_ = true;
        groundSky_ = Rgb(0.0);
        if (lighting.sky.IsOn()) groundSky_ += SkyRadiance(gm, up, lighting.sky);
        groundLit_ = groundSky_;
        if (sunUp_ && glm::dot(up, lighting.sun->dirToSun) > 0.0)
          groundLit_ += DirectRadiance(gm, up, up, lighting.sun->dirToSun, lighting.sun->irradiance);
      }
    }
  }

  // Shades the output pixels [x0, x1) × [y0, y1) of `perPixel` samples each (`at(i, j, s)`), writing
  // radiance(i, j) (CV_32FC3) and shadow(i, j) (CV_8U, from sample `aov`). A scene without mirrors,
  // transparent bodies and clouds runs an instantiation without their tests.
  template <class At>
  void ShadeTile(int x0, int y0, int x1, int y1, int perPixel, int aov, At&& at, cv::Mat& radiance, cv::Mat& shadow,
                 RenderStats& st) const {
    if (tree_ || clouds_)
      ShadeTileOf<true>(x0, y0, x1, y1, perPixel, aov, at, radiance, shadow, st);
    else
      ShadeTileOf<false>(x0, y0, x1, y1, perPixel, aov, at, radiance, shadow, st);
  }

 private:
  template <bool kExtras, class At>
  void ShadeTileOf(int x0, int y0, int x1, int y1, int perPixel, int aov, At&& at, cv::Mat& radiance, cv::Mat& shadow,
                   RenderStats& st) const {
    const Scene& scene = scene_;
    const Lighting& lighting = lighting_;
    const bool shadows = scene.settings.shadows;
    const double gap = scene.joinGap();
    const std::vector<Material>& mats = scene.materials();
    const std::vector<Primitive>& prims = scene.primitives();

    // Per sample: the shadow-ray origin (offset along the normal) and, for sun rays tested by shadow shells
    // (all visible points; needs a ground plane to project on), its projection along the sun.
    const bool byShells = sunUp_ && shadows && !anyEverywhere_ && !shadowShells_.empty();
    const int tileSamples = (x1 - x0) * (y1 - y0) * perPixel;
    TileScratch& scratchSpace = Scratch();
    ShadowPrep* const prep = Grow(scratchSpace.prep, static_cast<size_t>(tileSamples));
    Vec2 lo(kInf), hi(-kInf);
    double maxPad = 0.0;
    {
      ShadowPrep* pp = prep;
      for (int i = y0; i < y1; ++i)
        for (int j = x0; j < x1; ++j)
          for (int s = 0; s < perPixel; ++s, ++pp) {
            const SurfaceSample& smp = at(i, j, s);
            if (smp.id == 0) continue;
            pp->pad = OffsetAt(smp.p);
            pp->origin = smp.p + Vec3(smp.n) * pp->pad;
            if (!byShells) continue;
            pp->q = SunProjection(pp->origin);
            lo = glm::min(lo, pp->q);
            hi = glm::max(hi, pp->q);
            maxPad = std::max(maxPad, pp->pad);
          }
    }
    // The shells that can hold the projection of a sun ray of this tile: those overlapping their box.
    std::vector<int>& tileShells = scratchSpace.tileShells;  // object indices
    std::vector<Caster>& casters = scratchSpace.casters;
    tileShells.clear();
    if (byShells && lo.x <= hi.x)
      for (size_t k = 0; k < shadowShells_.size(); ++k)
        if (shadowShells_[k].Overlaps(lo, hi, maxPad)) tileShells.push_back(static_cast<int>(k));

    int lastOccluder = -1;
    Caster lastPart{-1, -1};
    Material textured;  // texture.h: a textured sample's material (albedo looked up) and normal (bumped)
    const ShadowPrep* pp = prep;
    for (int i = y0; i < y1; ++i)
      for (int j = x0; j < x1; ++j) {
        Rgb sum(0.0);
        bool aovShadow = false;
        for (int s = 0; s < perPixel; ++s, ++pp) {
          const SurfaceSample& smp = at(i, j, s);
          Rgb L(0.0);
          bool inShadow = false;
          if (smp.id == 0) {
            L = skyDist_ ? SkyBackground(lighting.sky, smp.p) : lighting.sky.radiance;  // the sky seen directly
            // Clouds against the sky (the ray's origin: the camera's centre; exact for a single-centre camera).
            if constexpr (kExtras)
              if (clouds_) L = clouds_->Composite(scene.camera.position(), glm::normalize(smp.p), kInf, L);
          } else {
            const int mi = smp.id == 1 ? scene.groundMaterial() : prims[static_cast<size_t>(smp.prim)].material;
            const Material* mp = &mats[static_cast<size_t>(mi)];
            Vec3 n(smp.n);
            if (textures_) {
              textured = *mp;
              if (ApplyTexture(scene, mi, smp.id - 2, smp.p, textured, n)) mp = &textured;
            }
            const Material& m = *mp;
            const bool flatGround = smp.id == 1 && groundConst_;  // radiance groundLit_ or groundSky_
            const Vec3 v = flatGround ? n : scene.camera.ViewVector(smp.p);
            const Vec3& origin = pp->origin;
            // The sun ray of a primary hit: tested against the shadow shells' casters when it can be.
            auto sunBlocked = [&](const Vec3& u) {
              bool occluded = false;
              if (shadows && !scene.objects().empty()) {
                if (byShells && origin.z >= scene.ground->height) {
                  // Only the objects whose shadow shell holds the ray's projection, and whose box reaches
                  // above its origin, can shadow the point.
                  casters.clear();
                  for (int k : tileShells) AddCasters(k, origin, pp->q, pp->pad, smp.prim, smp.outward != 0, casters);
                  if (casters.empty())
                    ++st.shadowRaysSkipped;
                  else
                    occluded = OccludedBy(scene, casters.data(), static_cast<int>(casters.size()), origin, u, gap,
                                          lastPart, st);
                } else {
                  occluded = Occluded(scene, index_, origin, u, kInf, gap, lastOccluder, st);
                }
              }
              return occluded;
            };
            L = Local<kExtras>(m, smp.p, n, v, origin, pp->pad, flatGround, sunBlocked, lastOccluder, st, inShadow);
            if constexpr (kExtras) {  // mirrors, glass, clouds (an instantiation of their own)
              if (tree_ && m.IsOptical()) {
                // Mirror and transparent surfaces: the ray tree (§3.5) around the local shading.
                const bool ground = smp.id == 1,
                           thin = !ground && prims[static_cast<size_t>(smp.prim)].kind == PrimitiveKind::kPolygon;
                const Vec3 nOut = ground ? Vec3(0, 0, 1) : (smp.outward || thin ? n : -n);
                L = tree_->Shade(*this, smp.p, -v, nOut, thin, ground, m, L, st);
              }
              if (clouds_) {
                // The clouds in front of the point, blended over it.
                const Vec3 d = -scene.camera.ViewVector(smp.p);
                const double dist = smp.depth;
                L = clouds_->Composite(smp.p - d * dist, d, dist, L);
              }
            }
            if (haze_) L = lighting.haze.Apply(L, smp.depth);  // extinction and airlight (§1.7)
          }
          sum += L;
          if (s == aov) aovShadow = inShadow;
        }
        sum /= static_cast<double>(perPixel);
        radiance.at<cv::Vec3f>(i, j) =
            cv::Vec3f(static_cast<float>(sum.r), static_cast<float>(sum.g), static_cast<float>(sum.b));
        shadow.at<std::uint8_t>(i, j) = (at(i, j, aov).id != 0 && aovShadow) ? 255 : 0;
      }
  }

  // The local shading of a surface point (the bracket of (1.4.9) summed over the sources): sky, ground light,
  // the sun unless `sunBlocked(u)` says its ray is occluded (partially transmitted through transparent bodies
  // when the scene has any), point lights with their shadow rays from `origin` (the point offset by `pad`
  // along n). `flatGround`: the matte ground's precomputed radiances. The same code for primary hits and for
  // the ray tree's secondary hits.
  template <bool kExtras, class SunBlocked>
  Rgb Local(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v, const Vec3& origin, double pad,
            bool flatGround, SunBlocked&& sunBlocked, int& lastOccluder, RenderStats& st, bool& inShadow) const {
    const Lighting& lighting = lighting_;
    Rgb L(0.0);
    if (lighting.sky.IsOn() && !flatGround) L += SkyRadiance(m, n, lighting.sky);
    if (groundLight_) L += GroundReflectedRadiance(m, n, lighting);
    inShadow = true;
    if (sunUp_) {
      const Vec3& u = lighting.sun->dirToSun;
      if (glm::dot(n, u) > 0.0) {
        if (!kExtras || !partialSun_) {
          if (!sunBlocked(u)) {
            if (!flatGround) L += DirectRadiance(m, n, v, u, lighting.sun->irradiance);
            inShadow = false;
          }
        } else {
          // Transparent bodies: an occluded sun ray may still bring part of the light (ray_tree.h); clouds
          // pass the fraction a of each ellipsoid crossed (clouds.h).
          Rgb T(1.0);
          if (sunBlocked(u)) T = transparentBodies_ ? tree_->SunTransmittance(origin, u, st) : Rgb(0.0);
          if (clouds_ && (T.r > 0.0 || T.g > 0.0 || T.b > 0.0)) T *= clouds_->SunTransmittance(origin, u);
          if (T.r > 0.0 || T.g > 0.0 || T.b > 0.0) L += DirectRadiance(m, n, v, u, lighting.sun->irradiance) * T;
          inShadow = Luminance(T) < 0.5;
        }
      }
    }
    const bool shadows = scene_.settings.shadows;
    for (const PointLight& pl : lighting.points) {
      const Vec3 toLight = pl.position - p;
      const double r2 = glm::dot(toLight, toLight);
      if (!(r2 > 0.0)) continue;
      const double r = std::sqrt(r2);
      const Vec3 u = toLight / r;
      if (!(glm::dot(n, u) > 0.0)) continue;
      const double q = glm::dot(glm::normalize(pl.axis), -u);
      const double ind = pl.Indicatrix(q);
      if (!(ind > 0.0)) continue;
      if (shadows && Occluded(scene_, index_, origin, u, r - pad, scene_.joinGap(), lastOccluder, st)) continue;
      L += DirectRadiance(m, n, v, u, pl.intensity * (ind / r2));
    }
    if (flatGround) {
      L = inShadow ? groundSky_ : groundLit_;
      if (groundTextured_) L *= m.albedo;  // groundSky_/groundLit_ are then for albedo 1
    }
    return L;
  }

  // A secondary hit of the ray tree: Local with the sun ray tested through the object hierarchy.
  Rgb LocalRadiance(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v, RenderStats& st) const override {
    const double pad = OffsetAt(p);
    const Vec3 origin = p + n * pad;
    int lastOccluder = -1;
    bool inShadow = false;
    auto sunBlocked = [&](const Vec3& u) {
      return scene_.settings.shadows && !scene_.objects().empty() &&
             Occluded(scene_, index_, origin, u, kInf, scene_.joinGap(), lastOccluder, st);
    };
    return Local<true>(m, p, n, v, origin, pad, false, sunBlocked, lastOccluder, st, inShadow);
  }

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

  // Appends the parts of object k that a sun ray from `origin` (projection q) may meet: the object's shell
  // holds q, and so does the shell of one of the primitives covering the part — other than the visible
  // primitive `self` when the ray leaves that one outwards and cannot come back (`selfOutward`).
  void AddCasters(int k, const Vec3& origin, const Vec2& q, double pad, int self, bool selfOutward,
                  std::vector<Caster>& out) const {
    const ShadowShell& sh = shadowShells_[static_cast<size_t>(k)];
    if (!(sh.top >= origin.z - pad)) return;
    if (!covered_[static_cast<size_t>(k)]) {
      if (sh.Inside(q, pad)) out.push_back({k, scene_.objects()[static_cast<size_t>(k)].csg.root()});
      return;
    }
    // A covered object's parts decide (they lie within the object's shell): only its box here.
    if (q.x < sh.lo.x - pad || q.x > sh.hi.x + pad || q.y < sh.lo.y - pad || q.y > sh.hi.y + pad) return;
    for (const ShadowPart& part : shadowParts_[static_cast<size_t>(k)])
      for (const PartShell& ps : part.cover) {
        if (ps.prim == self && selfOutward && ps.neverReentered) continue;
        if (ps.shell.top >= origin.z - pad && ps.shell.Inside(q, pad)) {
          out.push_back({k, part.node});
          break;
        }
      }
  }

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
  std::unique_ptr<detail::RayTree> tree_;
  bool textures_ = false, groundTextured_ = false;
  double invSunZ_ = 0.0;
  Rgb groundSky_{0.0}, groundLit_{0.0};
};

}  // namespace

double AutoExposure(const Lighting& lighting) {
  double e = 0.0;
  if (lighting.sun) e += Luminance(lighting.sun->irradiance);
  e += kPi * Luminance(lighting.sky.radiance);
  return e > 0.0 ? kPi / e : 1.0;
}

SurfaceSample TraceRay(const Scene& scene, const Ray& ray) {
  const std::vector<PrimaryItem> items = PrimaryItems(scene, false);  // any origin: whole objects
  std::vector<int> all(items.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  std::vector<BoxEntry> scratch(all.size() + 1);
  RenderStats st;
  const TraceContext ctx{scene, scene.primitives(), scene.joinGap(), items};
  SurfaceSample s;
  TraceOne(ctx, ray, all.data(), static_cast<int>(all.size()), scratch.data(), st, s);
  return s;
}

VisibleSurfaces TraceVisible(const Scene& scene, const RenderWindow& window, const RenderOptions& options) {
  const Tracer tracer(scene, window);
  VisibleSurfaces vs;
  vs.window = window;
  vs.width = window.OutWidth();
  vs.height = window.OutHeight();
  vs.samplesPerSide = tracer.SamplesPerSide();
  const size_t perPixel = static_cast<size_t>(vs.samplesPerSide * vs.samplesPerSide);
  const size_t count = static_cast<size_t>(vs.width) * static_cast<size_t>(vs.height) * perPixel;
  vs.samples.reserve(count);
  detail::AdviseHugePages(vs.samples.data(), count * sizeof(SurfaceSample));
  vs.samples.resize(count);
  std::atomic<std::int64_t> counters[4] = {0, 0, 0, 0};
  ParallelTiles(vs.width, vs.height, options.threads, [&](int x0, int y0, int x1, int y1) {
    RenderStats st;
    tracer.TraceTile(
        x0, y0, x1, y1,
        [&](int i, int j, int s) -> SurfaceSample& {
          return vs.samples[(static_cast<size_t>(i) * vs.width + j) * perPixel + static_cast<size_t>(s)];
        },
        st);
    Accumulate(counters, st);
  });
  vs.stats = Collect(counters);
  return vs;
}

ShadedImage Shade(const Scene& scene, const Lighting& lighting, const VisibleSurfaces& vs,
                  const RenderOptions& options) {
  const Shader shader(scene, lighting);
  ShadedImage img;
  img.radiance = FrameBuffer(options.framePool, vs.height, vs.width, CV_32FC3);
  img.shadow = FrameBuffer(options.framePool, vs.height, vs.width, CV_8U);
  const int perPixel = vs.samplesPerSide * vs.samplesPerSide;
  std::atomic<std::int64_t> counters[4] = {0, 0, 0, 0};
  ParallelTiles(vs.width, vs.height, options.threads, [&](int x0, int y0, int x1, int y1) {
    RenderStats st;
    shader.ShadeTile(
        x0, y0, x1, y1, perPixel, vs.AovSample(),
        [&](int i, int j, int s) -> const SurfaceSample& { return vs.At(i, j, s); }, img.radiance, img.shadow, st);
    Accumulate(counters, st);
  });
  img.stats = Collect(counters);
  if (scene.optics) ApplyCameraOptics(img.radiance, scene.camera, vs.window, *scene.optics);
  return img;
}

RenderOutput Render(const Scene& scene, const RenderWindow& window, const RenderOptions& options) {
  // TraceVisible + Shade fused tile by tile: the same per-sample work and results, without a full-frame
  // buffer of samples (48 bytes per sample: the memory traffic and page faults of a frame).
  const Tracer tracer(scene, window);
  const Shader shader(scene, scene.lighting);
  const int W = window.OutWidth(), H = window.OutHeight();
  const int n = tracer.SamplesPerSide();
  const int perPixel = n * n, aov = perPixel / 2;
  RenderOutput out;
  out.radiance = FrameBuffer(options.framePool, H, W, CV_32FC3);
  out.shadow = FrameBuffer(options.framePool, H, W, CV_8U);
  out.id = FrameBuffer(options.framePool, H, W, CV_16U);
  out.depth = FrameBuffer(options.framePool, H, W, CV_32F);
  out.normal = FrameBuffer(options.framePool, H, W, CV_32FC3);
  std::atomic<std::int64_t> traced[4] = {0, 0, 0, 0}, shaded[4] = {0, 0, 0, 0};
  ParallelTiles(W, H, options.threads, [&](int x0, int y0, int x1, int y1) {
    const int tw = x1 - x0;
    SurfaceSample* const buf = Grow(Scratch().samples, static_cast<size_t>(tw * (y1 - y0) * perPixel));
    auto at = [&](int i, int j, int s) -> SurfaceSample& { return buf[((i - y0) * tw + (j - x0)) * perPixel + s]; };
    RenderStats st, sh;
    tracer.TraceTile(x0, y0, x1, y1, at, st);
    shader.ShadeTile(x0, y0, x1, y1, perPixel, aov, at, out.radiance, out.shadow, sh);
    for (int i = y0; i < y1; ++i)
      for (int j = x0; j < x1; ++j) {
        const SurfaceSample& a = at(i, j, aov);
        out.id.at<std::uint16_t>(i, j) = a.id;
        out.depth.at<float>(i, j) = a.depth;
        out.normal.at<cv::Vec3f>(i, j) = a.id ? cv::Vec3f(a.n.x, a.n.y, a.n.z) : cv::Vec3f(0, 0, 0);
      }
    Accumulate(traced, st);
    Accumulate(shaded, sh);
  });
  out.stats = Collect(traced);
  const RenderStats s = Collect(shaded);
  out.stats.shadowRays = s.shadowRays;
  out.stats.shadowRaysSkipped = s.shadowRaysSkipped;
  if (scene.optics) ApplyCameraOptics(out.radiance, scene.camera, window, *scene.optics);
  return out;
}

}  // namespace etalon
