#include "etalon/renderer/csg.h"

#include <algorithm>

namespace etalon {

// Table 3.2.1, written as functions. Union is the maximum and intersection the minimum of φ; the
// difference is min(φA, −φB) except that a point on both surfaces lies outside A − B (row φA = φB = 0).
int PhiComplement(int a) { return -a; }
int PhiUnion(int a, int b) { return std::max(a, b); }
int PhiIntersection(int a, int b) { return std::min(a, b); }
int PhiDifference(int a, int b) {
  if (a == 0 && b == 0) return -1;
  return std::min(a, -b);
}

namespace {
// Unions with fewer parts are searched flat (a box test per part, nearest-first by box entry): for a
// handful of parts that is fewer box tests than a hierarchy's two per visited node.
constexpr size_t kUnionBvhMinChildren = 16;
constexpr int kFlatSortMax = 32;

struct PartEntry {
  double t;
  std::int32_t node;
};
}  // namespace

void CsgTree::Finalize(const std::vector<Primitive>& prims) {
  if (root_ >= 0) FinalizeNode(prims, root_);
}

void CsgTree::FinalizeNode(const std::vector<Primitive>& prims, std::int32_t ni) {
  CsgNode& n = nodes_[static_cast<size_t>(ni)];
  for (std::int32_t c : n.children) FinalizeNode(prims, c);
  auto child = [&](size_t i) -> const CsgNode& { return nodes_[static_cast<size_t>(n.children[i])]; };
  switch (n.op) {
    case CsgOp::kPrimitive:
      n.bounds = prims[static_cast<size_t>(n.prim)].bounds;
      n.empty = n.bounds.IsEmpty();
      break;
    case CsgOp::kUnion: {
      n.bounds = Bounds3();
      n.empty = true;
      bool allBounded = true;
      std::vector<Bounds3> boxes;
      for (size_t i = 0; i < n.children.size(); ++i) {
        if (child(i).empty) {
          boxes.push_back(Bounds3());
          continue;
        }
        n.bounds.Extend(child(i).bounds);
        n.empty = false;
        allBounded = allBounded && child(i).bounds.IsBounded();
        boxes.push_back(child(i).bounds);
      }
      if (n.empty) break;  // all parts empty: nothing to search
      // Empty parts contribute nothing (φ = −1 everywhere): drop them, and keep the parts' boxes together.
      std::vector<Bounds3> kept;
      std::vector<std::int32_t> keptChildren;
      for (size_t i = 0; i < boxes.size(); ++i)
        if (!child(i).empty) {
          kept.push_back(boxes[i]);
          keptChildren.push_back(n.children[i]);
        }
      n.children = keptChildren;
      if (allBounded && n.children.size() >= kUnionBvhMinChildren) {
        n.bvh.Build(kept, 1);  // single-item leaves: a leaf's box is its part's box, tested once
      } else {
        n.childBoxes = std::move(kept);
      }
      break;
    }
    case CsgOp::kIntersection:
      n.bounds = Bounds3::Infinite();
      for (size_t i = 0; i < n.children.size(); ++i) n.bounds = Intersect(n.bounds, child(i).bounds);
      n.empty = n.bounds.IsEmpty();
      for (size_t i = 0; i < n.children.size(); ++i) n.empty = n.empty || child(i).empty;
      break;
    case CsgOp::kDifference:
      n.bounds = child(0).bounds;
      n.empty = child(0).empty;
      break;
    case CsgOp::kComplement:
      n.bounds = Bounds3::Infinite();
      n.empty = false;
      break;
  }
}

void CsgTree::Spans(const std::vector<Primitive>& prims, const Ray& ray, const RayInv& rinv, double t0, double t1,
                    double joinGap, SpanList& out) const {
  out.clear();
  NodeSpans(prims, root_, ray, rinv, t0, t1, joinGap, out, false);
}

// `boxTested`: the caller has already clipped the ray to this node's box (a hierarchy's single-item leaf,
// or the object's box in the renderer), so it is not tested again.
void CsgTree::NodeSpans(const std::vector<Primitive>& prims, std::int32_t ni, const Ray& ray, const RayInv& rinv,
                        double t0, double t1, double joinGap, SpanList& out, bool boxTested) const {
  out.clear();
  const CsgNode& n = nodes_[static_cast<size_t>(ni)];
  if (n.empty) return;
  double a = t0, b = t1;
  // A complement is unbounded; a union with a hierarchy has its box tested by Traverse.
  const bool clip = !boxTested && n.op != CsgOp::kComplement && !(n.op == CsgOp::kUnion && !n.bvh.empty());
  if (clip && !ClipToBox(n.bounds, rinv, a, b)) return;
  switch (n.op) {
    case CsgOp::kPrimitive:
      prims[static_cast<size_t>(n.prim)].Intersect(ray, t0, t1, out);
      return;
    case CsgOp::kUnion: {
      SpanList tmp;
      if (!n.bvh.empty()) {
        double tMax = t1;
        n.bvh.Traverse(
            rinv, t0, tMax,
            [&](std::int32_t item, double&, bool tested) {
              NodeSpans(prims, n.children[static_cast<size_t>(item)], ray, rinv, t0, t1, joinGap, tmp, tested);
              for (const Span& s : tmp) out.push_back(s);
              return true;
            },
            boxTested);
        SpanUnionAll(out, joinGap);
        return;
      }
      for (size_t i = 0; i < n.children.size(); ++i) {
        double ca = t0, cb = t1;
        if (!ClipToBox(n.childBoxes[i], rinv, ca, cb)) continue;
        NodeSpans(prims, n.children[i], ray, rinv, t0, t1, joinGap, tmp, true);
        for (const Span& sp : tmp) out.push_back(sp);
      }
      SpanUnionAll(out, joinGap);
      return;
    }
    case CsgOp::kIntersection:
    case CsgOp::kDifference: {
      NodeSpans(prims, n.children[0], ray, rinv, t0, t1, joinGap, out, false);
      SpanList tmp, result;
      for (size_t i = 1; i < n.children.size() && !out.empty(); ++i) {
        // Only the range the accumulated solid occupies can change: narrow the window to it.
        const double lo = std::max(t0, out.front().in.t - joinGap);
        const double hi = std::min(t1, out.back().out.t + joinGap);
        NodeSpans(prims, n.children[i], ray, rinv, lo, hi, joinGap, tmp, false);
        if (n.op == CsgOp::kIntersection) {
          SpanIntersect(out, tmp, joinGap, result);
        } else {
          if (tmp.empty()) continue;
          SpanSubtract(out, tmp, joinGap, result);
        }
        out = result;
      }
      return;
    }
    case CsgOp::kComplement: {
      SpanList tmp;
      NodeSpans(prims, n.children[0], ray, rinv, t0, t1, joinGap, tmp, false);
      SpanComplement(tmp, t0, t1, out);
      return;
    }
  }
}

std::optional<SpanEnd> CsgTree::NodeFirstHit(const std::vector<Primitive>& prims, std::int32_t ni, const Ray& ray,
                                             const RayInv& rinv, double t0, double t1, double joinGap,
                                             bool& originInside, bool boxTested) const {
  const CsgNode& n = nodes_[static_cast<size_t>(ni)];
  if (n.op != CsgOp::kUnion) {
    SpanList s;
    NodeSpans(prims, ni, ray, rinv, t0, t1, joinGap, s, boxTested);
    if (s.empty()) return std::nullopt;
    if (s[0].in.prim == kClipped) {
      originInside = true;
      return std::nullopt;
    }
    return s[0].in;
  }
  // A union seen from outside all its parts: its first surface point is the nearest first entry of any
  // part. Parts are visited nearest-first and the window shrinks to the best hit so far.
  if (n.empty) return std::nullopt;
  double a = t0, b = t1;
  // With a hierarchy its root box is the union's box, tested by Traverse.
  if (!boxTested && n.bvh.empty() && !ClipToBox(n.bounds, rinv, a, b)) return std::nullopt;
  std::optional<SpanEnd> best;
  double tBest = t1;
  auto visit = [&](std::int32_t c, double& tMax, bool tested) {
    auto h = NodeFirstHit(prims, c, ray, rinv, t0, tMax, joinGap, originInside, tested);
    if (originInside) return false;
    if (h && h->t <= tMax) {
      tMax = h->t;
      best = h;
    }
    return true;
  };
  if (!n.bvh.empty()) {
    n.bvh.Traverse(
        rinv, t0, tBest,
        [&](std::int32_t item, double& tMax, bool tested) {
          return visit(n.children[static_cast<size_t>(item)], tMax, tested);
        },
        boxTested);
  } else if (n.children.size() <= static_cast<size_t>(kFlatSortMax)) {
    // The parts whose box the ray crosses, in the order of entry (then index: deterministic).
    PartEntry e[kFlatSortMax];
    int m = 0;
    for (size_t c = 0; c < n.children.size(); ++c) {
      double ca = t0, cb = tBest;
      if (!ClipToBox(n.childBoxes[c], rinv, ca, cb)) continue;
      int i = m++;
      while (i > 0 && e[i - 1].t > ca) {
        e[i] = e[i - 1];
        --i;
      }
      e[i] = PartEntry{ca, n.children[c]};
    }
    for (int k = 0; k < m; ++k) {
      if (e[k].t > tBest) break;  // this part and all later ones start beyond the best hit
      if (!visit(e[k].node, tBest, true)) break;
    }
  } else {
    for (std::int32_t c : n.children)
      if (!visit(c, tBest, false)) break;
  }
  return originInside ? std::nullopt : best;
}

std::optional<SpanEnd> CsgTree::FirstHit(const std::vector<Primitive>& prims, const Ray& ray, const RayInv& rinv,
                                         double t0, double t1, double joinGap, bool boxTested) const {
  return SubtreeFirstHit(prims, root_, ray, rinv, t0, t1, joinGap, boxTested);
}

std::optional<SpanEnd> CsgTree::SubtreeFirstHit(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray,
                                                const RayInv& rinv, double t0, double t1, double joinGap,
                                                bool boxTested) const {
  bool inside = false;
  auto h = NodeFirstHit(prims, node, ray, rinv, t0, t1, joinGap, inside, boxTested);
  if (!inside) return h;
  // The origin is inside some part: classify exactly with the whole span list.
  SpanList s;
  NodeSpans(prims, node, ray, rinv, t0, t1, joinGap, s, boxTested);
  for (const Span& sp : s) {
    if (sp.in.prim != kClipped) return sp.in;
    if (sp.out.prim != kClipped) return sp.out;
  }
  return std::nullopt;
}

bool CsgTree::NodeAnyHit(const std::vector<Primitive>& prims, std::int32_t ni, const Ray& ray, const RayInv& rinv,
                         double t0, double t1, double joinGap, bool boxTested) const {
  const CsgNode& n = nodes_[static_cast<size_t>(ni)];
  if (n.empty) return false;
  if (n.op == CsgOp::kUnion) {
    // A union is non-empty on the ray iff some part is.
    double a = t0, b = t1;
    if (!boxTested && n.bvh.empty() && !ClipToBox(n.bounds, rinv, a, b)) return false;  // else Traverse tests it
    bool hit = false;
    if (!n.bvh.empty()) {
      double tMax = t1;
      n.bvh.Traverse(
          rinv, t0, tMax,
          [&](std::int32_t item, double&, bool tested) {
            hit = NodeAnyHit(prims, n.children[static_cast<size_t>(item)], ray, rinv, t0, t1, joinGap, tested);
            return !hit;
          },
          boxTested);
      return hit;
    }
    for (size_t i = 0; i < n.children.size(); ++i) {
      double ca = t0, cb = t1;
      if (!ClipToBox(n.childBoxes[i], rinv, ca, cb)) continue;
      if (NodeAnyHit(prims, n.children[i], ray, rinv, t0, t1, joinGap, true)) return true;
    }
    return false;
  }
  SpanList s;
  NodeSpans(prims, ni, ray, rinv, t0, t1, joinGap, s, boxTested);
  return !s.empty();
}

bool CsgTree::AnyHit(const std::vector<Primitive>& prims, const Ray& ray, const RayInv& rinv, double t0, double t1,
                     double joinGap, bool boxTested) const {
  return NodeAnyHit(prims, root_, ray, rinv, t0, t1, joinGap, boxTested);
}

bool CsgTree::SubtreeAnyHit(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray, const RayInv& rinv,
                            double t0, double t1, double joinGap, bool boxTested) const {
  return NodeAnyHit(prims, node, ray, rinv, t0, t1, joinGap, boxTested);
}

int CsgTree::Classify(const std::vector<Primitive>& prims, const Vec3& p, double tol) const {
  return NodeClassify(prims, root_, p, tol);
}

int CsgTree::NodeClassify(const std::vector<Primitive>& prims, std::int32_t ni, const Vec3& p, double tol) const {
  const CsgNode& n = nodes_[static_cast<size_t>(ni)];
  switch (n.op) {
    case CsgOp::kPrimitive:
      return prims[static_cast<size_t>(n.prim)].Classify(p, tol);
    case CsgOp::kComplement:
      return PhiComplement(NodeClassify(prims, n.children[0], p, tol));
    default:
      break;
  }
  int phi = NodeClassify(prims, n.children[0], p, tol);
  for (size_t i = 1; i < n.children.size(); ++i) {
    const int c = NodeClassify(prims, n.children[i], p, tol);
    if (n.op == CsgOp::kUnion)
      phi = PhiUnion(phi, c);
    else if (n.op == CsgOp::kIntersection)
      phi = PhiIntersection(phi, c);
    else
      phi = PhiDifference(phi, c);
  }
  return phi;
}

}  // namespace etalon
