// A bounding-volume hierarchy over boxes (§5.3: nested shells). Used inside n-ary CSG unions, where a
// ray must visit only the parts whose shells it crosses, nearest first.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "etalon/renderer/bounds.h"

namespace etalon {

// The slab test of ClipToBounds (bounds.h) with the near/far face chosen by the direction's sign instead of
// a compare-and-swap: branch-free, the same answer (NaN-safe: 0·∞ leaves a bound unchanged; the far
// bound is widened by 4 ulp so that rays grazing a face are not lost).
inline bool ClipToBox(const Bounds3& b, const RayInv& r, double& t0, double& t1) {
  constexpr double kWiden = 1.0 + 4.0 * std::numeric_limits<double>::epsilon();
  const bool nx = r.invD.x < 0.0, ny = r.invD.y < 0.0, nz = r.invD.z < 0.0;
  const double xn = ((nx ? b.hi.x : b.lo.x) - r.o.x) * r.invD.x,
               xf = ((nx ? b.lo.x : b.hi.x) - r.o.x) * r.invD.x * kWiden;
  const double yn = ((ny ? b.hi.y : b.lo.y) - r.o.y) * r.invD.y,
               yf = ((ny ? b.lo.y : b.hi.y) - r.o.y) * r.invD.y * kWiden;
  const double zn = ((nz ? b.hi.z : b.lo.z) - r.o.z) * r.invD.z,
               zf = ((nz ? b.lo.z : b.hi.z) - r.o.z) * r.invD.z * kWiden;
  double lo = t0, hi = t1;
  lo = xn > lo ? xn : lo;
  lo = yn > lo ? yn : lo;
  lo = zn > lo ? zn : lo;
  hi = xf < hi ? xf : hi;
  hi = yf < hi ? yf : hi;
  hi = zf < hi ? zf : hi;
  if (lo > hi) return false;
  t0 = lo;
  t1 = hi;
  return true;
}

class Bvh {
 public:
  struct Node {
    Bounds3 box;
    std::int32_t first = 0;  // leaf: first item in items(); inner: index of the left child (right = first + 1)
    std::int32_t count = 0;  // > 0 for a leaf
  };

  // Builds over the given boxes (all must be bounded). Leaves hold at most `leafSize` items.
  void Build(const std::vector<Bounds3>& boxes, int leafSize = 2);
  bool empty() const { return nodes_.empty(); }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::int32_t>& items() const { return items_; }

  // Visits the items whose box the ray crosses within [t0, tMax], nearer subtrees first.
  // `visit(item, tMax)` — or `visit(item, tMax, boxTested)`, told whether the ray was clipped to the item's
  // own box (a single-item leaf) — may lower tMax (closest-hit) and returns false to stop the traversal.
  // `rootTested`: the caller has already clipped the ray to the root box.
  template <class Visit>
  void Traverse(const RayInv& r, double t0, double& tMax, Visit&& visit, bool rootTested = false) const {
    if (nodes_.empty()) return;
    // Each pushed node remembers where the ray enters its box: popped after tMax has dropped below that
    // (a nearer hit found meanwhile), it is skipped.
    std::int32_t stack[64];
    double entry[64];
    int sp = 0;
    double a = t0, b = tMax;
    if (!rootTested && !ClipToBox(nodes_[0].box, r, a, b)) return;
    stack[sp] = 0;
    entry[sp++] = a;
    while (sp > 0) {
      --sp;
      if (entry[sp] > tMax) continue;
      const Node& n = nodes_[static_cast<size_t>(stack[sp])];
      if (n.count > 0) {
        for (std::int32_t i = 0; i < n.count; ++i) {
          const std::int32_t item = items_[static_cast<size_t>(n.first + i)];
          if constexpr (std::is_invocable_v<Visit&, std::int32_t, double&, bool>) {
            if (!visit(item, tMax, n.count == 1)) return;
          } else {
            if (!visit(item, tMax)) return;
          }
        }
        continue;
      }
      const std::int32_t l = n.first, rr = n.first + 1;
      double la = t0, lb = tMax, ra = t0, rb = tMax;
      const bool hl = ClipToBox(nodes_[static_cast<size_t>(l)].box, r, la, lb);
      const bool hr = ClipToBox(nodes_[static_cast<size_t>(rr)].box, r, ra, rb);
      auto push = [&](std::int32_t node, double t) {
        stack[sp] = node;
        entry[sp++] = t;
      };
      if (hl && hr) {
        // Push the farther first so the nearer is visited first.
        if (la <= ra) {
          push(rr, ra);
          push(l, la);
        } else {
          push(l, la);
          push(rr, ra);
        }
      } else if (hl) {
        push(l, la);
      } else if (hr) {
        push(rr, ra);
      }
    }
  }

 private:
  void BuildRange(const std::vector<Bounds3>& boxes, std::vector<Vec3>& centroids, int begin, int end, int leafSize,
                  int nodeIndex, int depth);
  std::vector<Node> nodes_;
  std::vector<std::int32_t> items_;
};

}  // namespace etalon
