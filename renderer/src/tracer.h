// Primary rays (ch. 3): the first visible point along each sample ray of a window, searched only among the
// primary items whose screen shell (§5.3) holds the ray's output pixel.
#pragma once

#include <vector>

#include "etalon/renderer/render_stats.h"
#include "etalon/renderer/render_window.h"
#include "etalon/renderer/scene.h"
#include "etalon/renderer/surface_sample.h"
#include "shells.h"
#include "tiles.h"

namespace etalon::detail {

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
              SurfaceSample& s);

// Primary rays of a window, tile by tile (shared by TraceVisible and the fused Render).
class Tracer {
 public:
  // A worker's buffers, reused from tile to tile (ParallelTiles).
  struct Scratch {
    std::vector<int> cand, pixCand;
    std::vector<BoxEntry> entries;
    std::vector<double> offset;
  };

  Tracer(const Scene& scene, const RenderWindow& window);
  int SamplesPerSide() const { return n_; }

  // Traces the output pixels [x0, x1) × [y0, y1): sample s of pixel (i, j) goes to samples[grid.Index(i, j, s)].
  void TraceTile(int x0, int y0, int x1, int y1, const SampleGrid& grid, SurfaceSample* samples, Scratch& scratch,
                 RenderStats& st) const;

 private:
  // Objects (parts) whose screen shell overlaps the tile: the only ones its receptors trace.
  void TileCandidates(int x0, int y0, int x1, int y1, std::vector<int>& cand) const;

  const Scene& scene_;
  const RenderWindow& window_;
  std::vector<PrimaryItem> items_;
  TraceContext ctx_;
  std::vector<ScreenShell> shells_;  // per item
  int tilesX_ = 0, tilesY_ = 0;
  std::vector<std::vector<int>> tileItems_;  // per output tile: the items whose screen shell overlaps it
  int n_ = 1;
};

}  // namespace etalon::detail
