// The tile loop shared by the render entry points: kTile×kTile output tiles handed to the workers one at a
// time, each worker with scratch of its own for the length of the loop, and the work counters summed over
// the tiles.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "etalon/renderer/render_stats.h"

namespace etalon::detail {

inline constexpr int kTile = 16;

// Runs body(scratch, x0, y0, x1, y1) on every tile [x0, x1) × [y0, y1) of a width × height output, on
// `threads` workers (0: all cores). `scratch` is the running worker's Scratch, made on its first tile and
// reused by its later ones: nothing is allocated per tile.
template <class Scratch, class Body>
void ParallelTiles(int width, int height, int threads, Body&& body) {
  const int tx = (width + kTile - 1) / kTile, ty = (height + kTile - 1) / kTile;
  const int nTiles = tx * ty;
  tbb::enumerable_thread_specific<Scratch> scratch;
  auto run = [&] {
    // Grain 1 with the simple partitioner: tiles are handed out one at a time (dynamic load balancing);
    // every pixel's value is independent of which worker computes it, so output is bit-identical.
    tbb::parallel_for(
        tbb::blocked_range<int>(0, nTiles, 1),
        [&](const tbb::blocked_range<int>& r) {
          Scratch& s = scratch.local();
          for (int t = r.begin(); t < r.end(); ++t) {
            const int x0 = (t % tx) * kTile, y0 = (t / tx) * kTile;
            body(s, x0, y0, std::min(x0 + kTile, width), std::min(y0 + kTile, height));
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

// A scratch buffer of at least n elements (grown, never shrunk or cleared: each element is written before
// it is read).
template <class T>
T* Grow(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

// RenderStats summed over the tiles of a loop, from any worker.
class StatsTotal {
 public:
  void Add(const RenderStats& s) {
    counters_[0] += s.primaryRays;
    counters_[1] += s.shadowRays;
    counters_[2] += s.shadowRaysSkipped;
    counters_[3] += s.objectTests;
  }
  RenderStats Get() const { return {counters_[0], counters_[1], counters_[2], counters_[3]}; }

 private:
  std::atomic<std::int64_t> counters_[4] = {0, 0, 0, 0};
};

// Where sample s of output pixel (i, j) lies in a buffer of the samples of a rectangle of output pixels
// starting at (x0, y0), `width` pixels a row, in (row, col, sample) order.
struct SampleGrid {
  int x0 = 0, y0 = 0;
  int width = 0;
  int perPixel = 1;

  size_t Index(int i, int j, int s) const {
    return (static_cast<size_t>(i - y0) * static_cast<size_t>(width) + static_cast<size_t>(j - x0)) *
               static_cast<size_t>(perPixel) +
           static_cast<size_t>(s);
  }
};

}  // namespace etalon::detail
