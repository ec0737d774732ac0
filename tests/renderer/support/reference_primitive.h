// The long-double reference of the primitive stress tests: a primitive in its model frame, solved from its
// *definition* (box corners, centre/radii, base/top/radii, the user's quadric coefficients, polygon
// vertices), never through etalon's kernels. Inside is where every plane n·x + d ≥ 0 and the quadric g ≥ 0;
// surface indices follow etalon's (planes in the order given, then the quadric).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "etalon/renderer/span.h"
#include "renderer/support/ld_math.h"

namespace etalon::stress {

// The primitive kinds of the million-ray stress (one test instance each).
enum class Kind {
  kBox,
  kPolyhedron,
  kSphere,
  kEllipsoid,
  kCylinder,
  kConeFrustum,
  kConeApex,
  kDoubleCone,
  kHyperboloid1,
  kHyperboloid2,
  kParaboloid,
  kPolygon,
  kCount
};
const char* KindName(Kind k);

enum class QKind { kNone, kEllipsoid, kAxial, kGeneral };

struct REnd {
  LD t;
  int surf;  // −1: clipped by the window (origin inside)
};
struct RSpan {
  REnd in, out;
};
// At most two spans (a double cone, a two-sheet hyperboloid): a fixed-capacity list, no allocation.
struct RSpans {
  std::array<RSpan, 2> v{};
  int n = 0;
  void push_back(const RSpan& s) { v[static_cast<size_t>(n++)] = s; }
  bool empty() const { return n == 0; }
  size_t size() const { return static_cast<size_t>(n); }
  const RSpan& operator[](size_t i) const { return v[i]; }
  const RSpan* begin() const { return v.data(); }
  const RSpan* end() const { return v.data() + n; }
};

struct RefPrim {
  std::vector<std::pair<L3, LD>> planes;  // unit inward normal n, offset d
  QKind q = QKind::kNone;
  L3 center, radii;  // ellipsoid: g = 1 − Σ((x − c)/r)²
  L3 base, axis;     // axial: g = (r0 + k s)² − |x⊥|², s = (x − base)·axis
  LD r0 = 0, k = 0;
  M3 A;  // general: g = xᵀA x + 2 b·x + c
  L3 b;
  LD c = 0;
  L3 anchor;    // the quadratic is set up about the ray's point closest to it
  LD size = 1;  // the primitive's radius (for the expansion point's reach)
  bool polygon = false;
  std::vector<L3> poly;  // convex, either orientation, in the plane z = 0

  int QuadSurf() const { return static_cast<int>(planes.size()); }
  // g(o + t d) = qa t² + 2 qb t + qc.
  void Along(const L3& o, const L3& d, LD& qa, LD& qb, LD& qc) const;
  L3 Grad(const L3& x) const;  // ∇g, pointing inside
  M3 Hessian() const;          // of g (constant for a quadric)
  L3 OutNormalLocal(int surf, const L3& x) const;
  LD Eval(const L3& x) const;  // g at x
  // The inside-spans of the ray within [0, ∞).
  RSpans Spans(const L3& o, const L3& d) const;
};

// Topological signature: the span count and, per span, the surface (or −1: clipped) of both ends.
struct Sig {
  int n = 0;
  std::array<std::array<int, 2>, 4> s{};
  size_t size() const { return static_cast<size_t>(n); }
  void Add(int a, int b) {
    if (n < 4) s[static_cast<size_t>(n)] = {a, b};
    ++n;
  }
  bool operator==(const Sig& o) const {
    if (n != o.n) return false;
    for (int i = 0; i < std::min(n, 4); ++i)
      if (s[static_cast<size_t>(i)] != o.s[static_cast<size_t>(i)]) return false;
    return true;
  }
  bool operator!=(const Sig& o) const { return !(*this == o); }
};
Sig SigOf(const RSpans& v);
Sig SigOf(const SpanList& v);

}  // namespace etalon::stress
