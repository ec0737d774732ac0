// CSG trees of primitives (§3.2.2–3.2.4, §3.3.2): union (+), intersection (&), difference (−) and
// complement (¬), evaluated along a ray as span lists and at a point by the membership table 3.2.1.
#pragma once

#include <optional>
#include <vector>

#include "etalon/renderer/bvh.h"
#include "etalon/renderer/primitive.h"
#include "etalon/renderer/span.h"

namespace etalon {

enum class CsgOp : std::uint8_t { kPrimitive, kUnion, kIntersection, kDifference, kComplement };

struct CsgNode {
  CsgOp op = CsgOp::kPrimitive;
  std::int32_t prim = -1;              // kPrimitive: index into the primitive table
  std::vector<std::int32_t> children;  // operands; for kDifference the first minus all the others
  Bounds3 bounds;                      // shell of the node (infinite under a complement)
  Bvh bvh;                             // over the children of a large union (empty otherwise)
  std::vector<Bounds3> childBoxes;     // union: the children's boxes, side by side (the flat search)
  bool empty = false;                  // the shell is empty (e.g. disjoint operands of an intersection)
};

// Membership of a point in the combination of two solids, Table 3.2.1 of §3.2.4 (−1 out, 0 on, +1 in).
int PhiComplement(int a);
int PhiUnion(int a, int b);
int PhiIntersection(int a, int b);
int PhiDifference(int a, int b);  // φ(A − B); a point on both surfaces is outside the difference

// A CSG solid over a shared primitive table. The tree owns its nodes; the primitives live in the scene.
class CsgTree {
 public:
  CsgTree() = default;
  CsgTree(std::vector<CsgNode> nodes, std::int32_t root) : nodes_(std::move(nodes)), root_(root) {}

  // Computes every node's shell and the unions' hierarchies. Call after the primitives are final.
  void Finalize(const std::vector<Primitive>& prims);

  const Bounds3& bounds() const { return nodes_[static_cast<size_t>(root_)].bounds; }
  const std::vector<CsgNode>& nodes() const { return nodes_; }
  std::int32_t root() const { return root_; }

  // Inside-spans of the solid along the ray within [t0, t1]; `joinGap` as for SpanUnion.
  void Spans(const std::vector<Primitive>& prims, const Ray& ray, const RayInv& rinv, double t0, double t1,
             double joinGap, SpanList& out) const;

  // The first point in (t0, t1] where the ray crosses the solid's surface (entering it, or leaving it when
  // the origin is inside). Unions are searched nearest-first with a shrinking window. `boxTested`: the
  // caller has already clipped [t0, t1] to bounds() (the test is not repeated).
  std::optional<SpanEnd> FirstHit(const std::vector<Primitive>& prims, const Ray& ray, const RayInv& rinv, double t0,
                                  double t1, double joinGap, bool boxTested = false) const;

  // FirstHit of the solid of one node of the tree (nodes() index), e.g. a part of a top-level union.
  std::optional<SpanEnd> SubtreeFirstHit(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray,
                                         const RayInv& rinv, double t0, double t1, double joinGap,
                                         bool boxTested = false) const;

  // True when any part of the solid lies on the ray within (t0, t1) (shadow rays, §3.3.3).
  bool AnyHit(const std::vector<Primitive>& prims, const Ray& ray, const RayInv& rinv, double t0, double t1,
              double joinGap, bool boxTested = false) const;
  // AnyHit of the solid of one node of the tree.
  bool SubtreeAnyHit(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray, const RayInv& rinv,
                     double t0, double t1, double joinGap, bool boxTested = false) const;

  // φ of the point against the whole solid (§3.2.4), `tol` a distance.
  int Classify(const std::vector<Primitive>& prims, const Vec3& p, double tol) const;

 private:
  void NodeSpans(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray, const RayInv& rinv, double t0,
                 double t1, double joinGap, SpanList& out, bool boxTested) const;
  std::optional<SpanEnd> NodeFirstHit(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray,
                                      const RayInv& rinv, double t0, double t1, double joinGap, bool& originInside,
                                      bool boxTested) const;
  bool NodeAnyHit(const std::vector<Primitive>& prims, std::int32_t node, const Ray& ray, const RayInv& rinv, double t0,
                  double t1, double joinGap, bool boxTested) const;
  int NodeClassify(const std::vector<Primitive>& prims, std::int32_t node, const Vec3& p, double tol) const;
  void FinalizeNode(const std::vector<Primitive>& prims, std::int32_t node);

  std::vector<CsgNode> nodes_;
  std::int32_t root_ = -1;
};

}  // namespace etalon
