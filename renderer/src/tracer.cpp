#include "tracer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace etalon::detail {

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

Tracer::Tracer(const Scene& scene, const RenderWindow& window)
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

void Tracer::TileCandidates(int x0, int y0, int x1, int y1, std::vector<int>& cand) const {
  cand.clear();
  if (x0 % kTile == 0 && y0 % kTile == 0 && x1 - x0 <= kTile && y1 - y0 <= kTile) {
    cand = tileItems_[static_cast<size_t>(y0 / kTile) * static_cast<size_t>(tilesX_) + static_cast<size_t>(x0 / kTile)];
  } else {
    for (size_t k = 0; k < shells_.size(); ++k) {
      const ScreenShell& s = shells_[k];
      if (s.x1 >= x0 && s.x0 < x1 && s.y1 >= y0 && s.y0 < y1) cand.push_back(static_cast<int>(k));
    }
  }
}

void Tracer::TraceTile(int x0, int y0, int x1, int y1, const SampleGrid& grid, SurfaceSample* samples, Scratch& scratch,
                       RenderStats& st) const {
  std::vector<int>& cand = scratch.cand;
  TileCandidates(x0, y0, x1, y1, cand);
  std::vector<int>& pixCand = scratch.pixCand;
  BoxEntry* entries = Grow(scratch.entries, cand.size() + 1);
  const int n = n_;
  double* offset = Grow(scratch.offset, static_cast<size_t>(n));  // sub-sample offsets in a block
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
          TraceOne(ctx_, ray, pixCand.data(), static_cast<int>(pixCand.size()), entries, st,
                   samples[grid.Index(i, j, sy * n + sx)]);
        }
    }
}

}  // namespace etalon::detail
