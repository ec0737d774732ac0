// Numerical-robustness acceptance of the primitive kernels (docs/numerics.md).
//
// 1. Seeded stress: for every primitive kind, 10⁶ random rays (1000 random primitives × 1000 rays, each
//    primitive randomly rotated, scaled — anisotropically and mirrored for some — and translated through
//    Primitive::Transform) are intersected by etalon (double) and by an independent long-double reference
//    that solves the primitive's *definition* (box corners, centre/radii, base/top/radii, the user's
//    quadric coefficients, polygon vertices) in its model frame, with the ray mapped back through the
//    inverse transform in long double. Measured: the relative error of every span end
//    |Δt|·|d| / (|t|·|d| + s) (s: the primitive's size), the normal angle error, and the topological
//    disagreements (span count, entry/exit surfaces, inside/outside origin). A disagreement is allowed
//    only when the reference itself produces etalon's answer for a ray displaced by at most δ
//    perpendicular to itself, i.e. when the ray passes within δ of an edge, vertex, apex or tangent point.
// 2. Special rays: edges, vertices, the cube diagonal, tangents, rays in a face plane, along a cylinder
//    axis, through a cone apex, denormal/tiny/huge/zero directions.
// 3. Near-degenerate quadrics: flat ellipsoids, long thin cylinders, needle cones, tiny-coefficient
//    quadrics, hyperboloids close to a cone.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "etalon/renderer/primitive.h"
#include "etalon/renderer/shapes.h"

namespace etalon {
namespace {

using LD = long double;
constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2.22e-16
constexpr std::uint64_t kSeed = 20240611;

// ---------------------------------------------------------------------------------------------------
// Long-double vector algebra (the reference never touches glm or etalon's math).

struct L3 {
  LD x = 0, y = 0, z = 0;
  LD operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  LD& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};
L3 operator+(const L3& a, const L3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
L3 operator-(const L3& a, const L3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
L3 operator-(const L3& a) { return {-a.x, -a.y, -a.z}; }
L3 operator*(LD s, const L3& a) { return {s * a.x, s * a.y, s * a.z}; }
L3 operator/(const L3& a, LD s) { return {a.x / s, a.y / s, a.z / s}; }
LD Dot(const L3& a, const L3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
L3 Cross(const L3& a, const L3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
LD Norm(const L3& a) { return std::sqrt(Dot(a, a)); }
L3 Unit(const L3& a) { return a / Norm(a); }
L3 ToL(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 ToD(const L3& v) { return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)}; }

struct M3 {
  LD m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // row-major
};
L3 Mul(const M3& a, const L3& v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z, a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}
M3 Mul(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
  return r;
}
M3 Transpose(const M3& a) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
  return r;
}
LD Det(const M3& a) {
  return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1]) -
         a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0]) +
         a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}
M3 Inverse(const M3& a) {
  M3 r;
  const LD det = Det(a);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      r.m[i][j] = (a.m[i1][j1] * a.m[i2][j2] - a.m[i1][j2] * a.m[i2][j1]) / det;
    }
  return r;
}
M3 FromGlm(const Mat3& g) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = g[j][i];  // glm is column-major: g[col][row]
  return r;
}
Mat3 ToGlm(const M3& a) {
  Mat3 g;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g[j][i] = static_cast<double>(a.m[i][j]);
  return g;
}

// ---------------------------------------------------------------------------------------------------
// Random helpers (std::mt19937_64 is specified bit-exactly; only the helpers below turn it into numbers).

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  LD U() { return static_cast<LD>(g() >> 11) * (1.0L / 9007199254740992.0L); }  // [0, 1)
  LD U(LD a, LD b) { return a + (b - a) * U(); }
  LD LogU(LD e0, LD e1) { return std::pow(10.0, static_cast<double>(U(e0, e1))); }  // generation needs no LD trig
  int I(int n) { return static_cast<int>(g() % static_cast<std::uint64_t>(n)); }
  LD Sign() { return (g() & 1) ? 1.0L : -1.0L; }
  L3 UnitVec() {
    for (;;) {
      const L3 v{U(-1, 1), U(-1, 1), U(-1, 1)};
      const LD n2 = Dot(v, v);
      if (n2 > 1e-4L && n2 <= 1) return v / std::sqrt(n2);
    }
  }
  L3 InBall() {
    for (;;) {
      const L3 v{U(-1, 1), U(-1, 1), U(-1, 1)};
      if (Dot(v, v) <= 1) return v;
    }
  }
  M3 Rotation() {
    LD q[4];
    LD n = 0;
    do {
      n = 0;
      for (LD& c : q) {
        c = U(-1, 1);
        n += c * c;
      }
    } while (n > 1 || n < 1e-4L);
    n = std::sqrt(n);
    for (LD& c : q) c /= n;
    const LD w = q[0], x = q[1], y = q[2], z = q[3];
    M3 r;
    r.m[0][0] = 1 - 2 * (y * y + z * z);
    r.m[0][1] = 2 * (x * y - w * z);
    r.m[0][2] = 2 * (x * z + w * y);
    r.m[1][0] = 2 * (x * y + w * z);
    r.m[1][1] = 1 - 2 * (x * x + z * z);
    r.m[1][2] = 2 * (y * z - w * x);
    r.m[2][0] = 2 * (x * z - w * y);
    r.m[2][1] = 2 * (y * z + w * x);
    r.m[2][2] = 1 - 2 * (x * x + y * y);
    return r;
  }
};

L3 AnyPerp(const L3& n) {
  const L3 a = std::fabs(n.x) < 0.9L * Norm(n) ? L3{1, 0, 0} : L3{0, 1, 0};
  return Unit(Cross(n, a));
}

// ---------------------------------------------------------------------------------------------------
// The long-double reference: a primitive in its model frame, inside where every plane n·x + d ≥ 0 and
// the quadric g ≥ 0. Surface indices follow etalon's (planes in the order given, then the quadric).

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
const char* KindName(Kind k) {
  static const char* names[] = {
      "box",          "polyhedron", "sphere",      "ellipsoid",           "cylinder",
      "cone frustum", "cone apex",  "double cone", "hyperboloid 1 sheet", "hyperboloid 2 sheets",
      "paraboloid",   "polygon"};
  return names[static_cast<int>(k)];
}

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

  void Along(const L3& o, const L3& d, LD& qa, LD& qb, LD& qc) const {
    switch (q) {
      case QKind::kEllipsoid: {
        const L3 u{(o.x - center.x) / radii.x, (o.y - center.y) / radii.y, (o.z - center.z) / radii.z};
        const L3 w{d.x / radii.x, d.y / radii.y, d.z / radii.z};
        qa = -Dot(w, w);
        qb = -Dot(u, w);
        qc = 1 - Dot(u, u);
        return;
      }
      case QKind::kAxial: {
        const L3 x0 = o - base;
        const LD s0 = Dot(x0, axis), sd = Dot(d, axis);
        const L3 p = x0 - s0 * axis, dp = d - sd * axis;
        const LD r = r0 + k * s0;
        qa = k * k * sd * sd - Dot(dp, dp);
        qb = k * r * sd - Dot(p, dp);
        qc = r * r - Dot(p, p);
        return;
      }
      case QKind::kGeneral: {
        const L3 Ao = Mul(A, o);
        qa = Dot(d, Mul(A, d));
        qb = Dot(d, Ao + b);
        qc = Dot(o, Ao) + 2 * Dot(b, o) + c;
        return;
      }
      case QKind::kNone:
        break;
    }
    qa = qb = 0;
    qc = 1;
  }

  L3 Grad(const L3& x) const {  // ∇g, pointing inside
    switch (q) {
      case QKind::kEllipsoid:
        return {-2 * (x.x - center.x) / (radii.x * radii.x), -2 * (x.y - center.y) / (radii.y * radii.y),
                -2 * (x.z - center.z) / (radii.z * radii.z)};
      case QKind::kAxial: {
        const L3 x0 = x - base;
        const LD s = Dot(x0, axis);
        return 2 * k * (r0 + k * s) * axis - 2 * (x0 - s * axis);
      }
      case QKind::kGeneral:
        return 2 * (Mul(A, x) + b);
      case QKind::kNone:
        break;
    }
    return {0, 0, 1};
  }

  M3 Hessian() const {  // of g (constant for a quadric)
    M3 h;
    switch (q) {
      case QKind::kEllipsoid:
        for (int i = 0; i < 3; ++i) h.m[i][i] = -2 / (radii[i] * radii[i]);
        break;
      case QKind::kAxial:
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) h.m[i][j] = 2 * (k * k + 1) * axis[i] * axis[j] - (i == j ? 2 : 0);
        break;
      case QKind::kGeneral:
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) h.m[i][j] = 2 * A.m[i][j];
        break;
      case QKind::kNone:
        break;
    }
    return h;
  }

  L3 OutNormalLocal(int surf, const L3& x) const {
    if (polygon) return {0, 0, 1};
    if (surf < QuadSurf()) return -planes[static_cast<size_t>(surf)].first;
    return -Grad(x);
  }

  LD Eval(const L3& x) const {  // g at x (for the near-degenerate tests)
    LD qa, qb, qc;
    Along(x, {0, 0, 0}, qa, qb, qc);
    return qc;
  }

  // The inside-spans of the ray within [0, ∞).
  RSpans Spans(const L3& o, const L3& d) const {
    RSpans out;
    if (polygon) {
      if (d.z == 0) return out;
      const LD t = -o.z / d.z;
      if (!(t >= 0)) return out;
      const LD px = o.x + t * d.x, py = o.y + t * d.y;
      const size_t n = poly.size();
      LD area2 = 0;  // the vertex order's orientation about +z
      for (size_t i = 0; i < n; ++i) area2 += poly[i].x * poly[(i + 1) % n].y - poly[(i + 1) % n].x * poly[i].y;
      const LD orient = area2 > 0 ? 1 : -1;
      for (size_t i = 0; i < n; ++i) {
        const L3& a = poly[i];
        const L3& e = poly[(i + 1) % n];
        if (orient * ((e.x - a.x) * (py - a.y) - (e.y - a.y) * (px - a.x)) < 0) return out;
      }
      out.push_back({{t, 0}, {t, 0}});
      return out;
    }
    LD lo = 0, hi = std::numeric_limits<LD>::infinity();
    int inS = -1, outS = -1;
    for (size_t k2 = 0; k2 < planes.size(); ++k2) {
      const LD den = Dot(planes[k2].first, d);
      const LD num = Dot(planes[k2].first, o) + planes[k2].second;
      if (den == 0) {
        if (num <= 0) return out;
        continue;
      }
      const LD t = -num / den;
      if (den > 0) {
        if (t > lo) {
          lo = t;
          inS = static_cast<int>(k2);
        }
      } else if (t < hi) {
        hi = t;
        outS = static_cast<int>(k2);
      }
    }
    if (!(lo < hi)) return out;
    const REnd pIn{lo, inS}, pOut{hi, outS};
    if (q == QKind::kNone) {
      out.push_back({pIn, pOut});
      return out;
    }
    const int qs = QuadSurf();
    auto emit = [&](bool hasIn, LD sIn, bool hasOut, LD sOut) {
      REnd a = pIn, e = pOut;
      if (hasIn && sIn > lo) a = {sIn, qs};
      if (hasOut && sOut < hi) e = {sOut, qs};
      if (a.t < e.t) out.push_back({a, e});
    };
    // Expanded about the ray's point closest to the anchor (the apex of a cone, the centre otherwise),
    // then about the vertex of q along the ray unless that is far (a ray along an axis or generator):
    // about a far origin, about a cone's base or about a point far from a thin cylinder's axis, even
    // long double would lose the digits that matter (b² − ac cancels to thickness²/distance²).
    LD tc = Dot(d, d) > 0 ? Dot(anchor - o, d) / Dot(d, d) : 0;
    LD qa, qb, qc;
    Along(o + tc * d, d, qa, qb, qc);
    if (qa != 0) {
      const LD tv = -qb / qa;
      if (std::fabs(tv) * Norm(d) <= Norm(o - anchor) + 4 * size) {
        tc += tv;
        Along(o + tc * d, d, qa, qb, qc);
      }
    }
    // One Newton step on the exact quadratic re-expanded at a root (where q is small) polishes it.
    auto polish = [&](LD r) {
      LD pa, pb, pc;
      Along(o + r * d, d, pa, pb, pc);
      const LD pd = pb * pb - pa * pc;
      if (!(pd > 0) || pb == 0) return r;  // at a double root (a tangent) there is nothing to polish
      const LD step = -pc / (pb + std::copysign(std::sqrt(pd), pb));  // the root of the re-expansion nearest r
      return r + step;
    };
    if (qa == 0) {
      if (qb == 0) {
        if (qc > 0) emit(false, 0, false, 0);
      } else {
        const LD r = polish(tc - qc / (2 * qb));
        if (qb > 0)
          emit(true, r, false, 0);
        else
          emit(false, 0, true, r);
      }
      return out;
    }
    const LD disc = qb * qb - qa * qc;
    if (!(disc > 0)) {
      if (qa > 0) emit(false, 0, false, 0);
      return out;
    }
    const LD qq = -(qb + std::copysign(std::sqrt(disc), qb));
    LD rA = polish(tc + qq / qa), rB = polish(tc + qc / qq);
    if (rA > rB) std::swap(rA, rB);
    if (qa < 0) {
      emit(true, rA, true, rB);
    } else {
      emit(false, 0, true, rA);
      emit(true, rB, false, 0);
    }
    return out;
  }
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
Sig SigOf(const RSpans& v) {
  Sig r;
  for (const RSpan& x : v) r.Add(x.in.surf, x.out.surf);
  return r;
}
Sig SigOf(const SpanList& v) {
  Sig r;
  for (const Span& x : v) r.Add(x.in.prim == kClipped ? -1 : x.in.surf, x.out.prim == kClipped ? -1 : x.out.surf);
  return r;
}

// ---------------------------------------------------------------------------------------------------
// One random test primitive: etalon's (transformed) and the reference's (model frame) descriptions, plus
// samplers of edge points and surface points used to aim near-degenerate rays.

struct Ellipse {  // c + cos φ · u + sin φ · v
  L3 c, u, v;
};

struct Case {
  Kind kind{};
  Primitive prim;
  RefPrim ref;
  LD R = 1;  // model-frame radius of a ball around `centre` containing the primitive
  L3 centre;
  std::vector<std::array<L3, 2>> segments;                      // edges
  std::vector<Ellipse> rims;                                    // curved edges
  std::vector<L3> points;                                       // vertices, apexes
  std::function<void(const RefPrim&, Rng&, L3&, L3&)> surface;  // a surface point and its outward normal (model frame)
  std::function<L3(Rng&)> target;  // optional: where random rays aim (default: the bounding ball)
  // Placement: world = L·model + T.
  M3 L, Linv;
  L3 T;
  double s = 1;     // world size: R·|det L|^(1/3)
  double tMag = 0;  // |T|
};

// Quadric coefficients of the canonical form diag(ac)·y² + 2 bc·y + cc with y = Qᵀ(x − C), as the user
// would type them ([A,B,C,D,E,F,G,H,J,K] of the contract), rounded to double.
std::array<double, 10> QuadricCoefficients(const L3& ac, const L3& bc, LD cc, const M3& Q, const L3& C) {
  M3 D;
  for (int i = 0; i < 3; ++i) D.m[i][i] = ac[i];
  const M3 A = Mul(Mul(Q, D), Transpose(Q));
  const L3 AC = Mul(A, C);
  const L3 Qb = Mul(Q, bc);
  const L3 b = Qb - AC;
  const LD c = Dot(C, AC) - 2 * Dot(Qb, C) + cc;
  return {static_cast<double>(A.m[0][0]), static_cast<double>(A.m[1][1]), static_cast<double>(A.m[2][2]),
          static_cast<double>(A.m[0][1]), static_cast<double>(A.m[1][2]), static_cast<double>(A.m[0][2]),
          static_cast<double>(b.x),       static_cast<double>(b.y),       static_cast<double>(b.z),
          static_cast<double>(c)};
}

// The plane n_c·y + d_c ≥ 0 of the canonical frame, in model coordinates, rounded to double.
std::array<double, 4> PlaneCoefficients(const L3& nc, LD dc, const M3& Q, const L3& C) {
  const L3 n = Mul(Q, nc);
  const LD d = dc - Dot(n, C);
  return {static_cast<double>(n.x), static_cast<double>(n.y), static_cast<double>(n.z), static_cast<double>(d)};
}

void SetGeneralReference(RefPrim& r, const std::array<double, 10>& k,
                         const std::vector<std::array<double, 4>>& bounds) {
  r.q = QKind::kGeneral;
  r.A.m[0][0] = k[0];
  r.A.m[1][1] = k[1];
  r.A.m[2][2] = k[2];
  r.A.m[0][1] = r.A.m[1][0] = k[3];
  r.A.m[1][2] = r.A.m[2][1] = k[4];
  r.A.m[0][2] = r.A.m[2][0] = k[5];
  r.b = {k[6], k[7], k[8]};
  r.c = k[9];
  for (const auto& p : bounds) {
    const L3 n{p[0], p[1], p[2]};
    const LD len = Norm(n);
    r.planes.push_back({n / len, static_cast<LD>(p[3]) / len});
  }
}

L3 RandomPerp(Rng& rng, const L3& n) {
  const L3 u = AnyPerp(n), v = Unit(Cross(n, u));
  const double phi = static_cast<double>(rng.U(0, 2 * 3.14159265358979323846L));
  return static_cast<LD>(std::cos(phi)) * u + static_cast<LD>(std::sin(phi)) * v;
}

// A (sphere or) ellipsoid of the given centre and radii, in its model frame.
void FillEllipsoid(Case& cs, Kind kind, const Vec3& cD, const Vec3& radD) {
  RefPrim& r = cs.ref;
  if (kind == Kind::kSphere)
    cs.prim = MakeSphere(cD, radD.x);
  else
    cs.prim = MakeEllipsoid(cD, radD);
  r.q = QKind::kEllipsoid;
  r.center = ToL(cD);
  r.radii = ToL(radD);
  cs.centre = r.anchor = r.center;
  cs.R = std::max(r.radii.x, std::max(r.radii.y, r.radii.z));
  cs.surface = [](const RefPrim& rp, Rng& g, L3& p, L3& n) {
    const L3 u = g.UnitVec();
    p = rp.center + L3{u.x * rp.radii.x, u.y * rp.radii.y, u.z * rp.radii.z};
    n = Unit(-rp.Grad(p));
  };
}

// A capped cylinder, cone frustum, pointed cone (rbD = 0) or double cone, from its definition.
void FillAxial(Case& cs, Kind kind, const Vec3& baseD, const Vec3& topD, double raD, double rbD) {
  RefPrim& r = cs.ref;
  const LD pi = 3.14159265358979323846L;
  const LD ra = raD, rb = rbD;
  if (kind == Kind::kCylinder)
    cs.prim = MakeCylinder(baseD, topD, raD);
  else if (kind == Kind::kDoubleCone)
    cs.prim = MakeDoubleCone(baseD, topD, raD);
  else
    cs.prim = MakeCone(baseD, raD, topD, rbD);
  // Reference from the definition (base, top, radii as given, in long double).
  const L3 base = ToL(baseD), top = ToL(topD);
  const LD len = Norm(top - base);
  const L3 a = (top - base) / len;
  r.q = QKind::kAxial;
  r.axis = a;
  if (kind == Kind::kDoubleCone) {
    r.base = 0.5L * (base + top);
    r.r0 = 0;
    r.k = static_cast<LD>(raD) / (0.5L * len);
  } else {
    r.base = base;
    r.r0 = raD;
    r.k = (static_cast<LD>(rbD) - static_cast<LD>(raD)) / len;
  }
  r.planes.push_back({a, -Dot(a, base)});
  r.planes.push_back({-a, Dot(a, top)});
  cs.centre = 0.5L * (base + top);
  cs.R = std::sqrt(0.25L * len * len + std::max(ra, rb) * std::max(ra, rb));
  r.anchor = kind == Kind::kConeApex ? top : cs.centre;  // the apex of a pointed or double cone
  const L3 u = AnyPerp(a), v = Unit(Cross(a, u));
  const LD rBase = raD, rTop = kind == Kind::kDoubleCone ? raD : rbD;
  cs.rims.push_back({base, rBase * u, rBase * v});
  if (rTop > 0)
    cs.rims.push_back({top, rTop * u, rTop * v});
  else
    cs.points.push_back(top);
  if (kind == Kind::kDoubleCone) cs.points.push_back(cs.centre);
  const bool dbl = kind == Kind::kDoubleCone;
  cs.surface = [base, len, u, v, dbl, pi](const RefPrim& rp, Rng& g, L3& p, L3& n) {
    const LD s = g.U(0, len);
    const double phi = static_cast<double>(g.U(0, 2 * pi));
    const LD sr = dbl ? s - 0.5L * len : s;  // axial coordinate from the reference's base
    const LD rad = std::fabs(rp.r0 + rp.k * sr);
    p = base + s * rp.axis + rad * (static_cast<LD>(std::cos(phi)) * u + static_cast<LD>(std::sin(phi)) * v);
    n = -rp.Grad(p);
    n = Norm(n) > 0 ? Unit(n) : rp.axis;
  };
}

// The quadrics typed as coefficients: with y = Qᵀ(x − C), a one-sheet hyperboloid
// waist − x²/α² − y²/β² + z²/γ² ≥ 0 (|z| ≤ h; waist → 0: a cone), a two-sheet one z²/γ² − x²/α² − y²/β² − 1 ≥ 0
// (|z| ≤ h) or a paraboloid z/γ − x²/α² − y²/β² ≥ 0 (z ≤ h).
void FillCanonicalQuadric(Case& cs, Kind kind, const M3& Q, const L3& C, LD al, LD be, LD ga, LD h, LD waist) {
  RefPrim& r = cs.ref;
  const LD pi = 3.14159265358979323846L;
  LD zlo = 0;
  L3 ac, bc;
  LD cc = 0;
  std::vector<std::array<double, 4>> bounds;
  if (kind == Kind::kHyperboloid1) {  // 1 − x²/α² − y²/β² + z²/γ² ≥ 0, |z| ≤ h
    ac = {-1 / (al * al), -1 / (be * be), 1 / (ga * ga)};
    cc = waist;
    zlo = -h;
    bounds.push_back(PlaneCoefficients({0, 0, 1}, h, Q, C));
    bounds.push_back(PlaneCoefficients({0, 0, -1}, h, Q, C));
  } else if (kind == Kind::kHyperboloid2) {  // z²/γ² − x²/α² − y²/β² − 1 ≥ 0, |z| ≤ h
    ac = {-1 / (al * al), -1 / (be * be), 1 / (ga * ga)};
    cc = -1;
    zlo = -h;
    bounds.push_back(PlaneCoefficients({0, 0, 1}, h, Q, C));
    bounds.push_back(PlaneCoefficients({0, 0, -1}, h, Q, C));
  } else {  // z/γ − x²/α² − y²/β² ≥ 0, z ≤ h
    ac = {-1 / (al * al), -1 / (be * be), 0};
    bc = {0, 0, 0.5L / ga};
    zlo = 0;
    bounds.push_back(PlaneCoefficients({0, 0, -1}, h, Q, C));
  }
  const std::array<double, 10> k = QuadricCoefficients(ac, bc, cc, Q, C);
  cs.prim = MakeQuadric(k, bounds);
  SetGeneralReference(r, k, bounds);
  // Rim radii at the bounding planes.
  auto radiusAt = [kind, ga, waist](LD z) -> LD {
    if (kind == Kind::kHyperboloid1) return std::sqrt(waist + z * z / (ga * ga));
    if (kind == Kind::kHyperboloid2) return std::sqrt(std::max(0.0L, z * z / (ga * ga) - 1));
    return std::sqrt(std::max(0.0L, z / ga));
  };
  const LD rh = radiusAt(h);
  cs.centre = C + Mul(Q, L3{0, 0, 0.5L * (h + zlo)});
  r.anchor = C;
  cs.R = std::sqrt(0.25L * (h - zlo) * (h - zlo) + rh * rh * std::max(al, be) * std::max(al, be));
  const L3 ex = Mul(Q, L3{1, 0, 0}), ey = Mul(Q, L3{0, 1, 0}), ez = Mul(Q, L3{0, 0, 1});
  cs.rims.push_back({C + h * ez, rh * al * ex, rh * be * ey});
  if (kind != Kind::kParaboloid) cs.rims.push_back({C - h * ez, rh * al * ex, rh * be * ey});
  cs.surface = [Q, C, al, be, ga, h, kind, pi, radiusAt](const RefPrim& rp, Rng& g, L3& p, L3& n) {
    LD z;
    if (kind == Kind::kHyperboloid1)
      z = g.U(-h, h);
    else if (kind == Kind::kHyperboloid2)
      z = g.Sign() * g.U(ga, h);
    else
      z = g.U(0, h);
    const LD rr = radiusAt(z);
    const double phi = static_cast<double>(g.U(0, 2 * pi));
    p = C + Mul(Q, L3{al * rr * static_cast<LD>(std::cos(phi)), be * rr * static_cast<LD>(std::sin(phi)), z});
    n = -rp.Grad(p);
    n = Norm(n) > 0 ? Unit(n) : Mul(Q, L3{0, 0, 1});
  };
}

// Builds the model-frame primitive of `kind` (both descriptions).
Case MakeCase(Kind kind, Rng& rng) {
  Case cs;
  cs.kind = kind;
  RefPrim& r = cs.ref;
  const LD pi = 3.14159265358979323846L;
  switch (kind) {
    case Kind::kBox: {
      L3 lo, hi;
      for (int a = 0; a < 3; ++a) {
        const double c = static_cast<double>(rng.U(-0.2L, 0.2L)), h = static_cast<double>(rng.U(0.2L, 1.0L));
        lo[a] = c - h;
        hi[a] = c + h;
      }
      cs.prim = MakeBox(ToD(lo), ToD(hi));
      lo = ToL(ToD(lo));
      hi = ToL(ToD(hi));
      for (int a = 0; a < 3; ++a) {
        L3 n;
        n[a] = 1;
        r.planes.push_back({n, -lo[a]});
        r.planes.push_back({-n, hi[a]});
      }
      cs.centre = 0.5L * (lo + hi);
      cs.R = 0.5L * Norm(hi - lo);
      L3 corner[8];
      for (int i = 0; i < 8; ++i) corner[i] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
      for (int i = 0; i < 8; ++i) {
        cs.points.push_back(corner[i]);
        for (int bit = 1; bit < 8; bit <<= 1)
          if (!(i & bit)) cs.segments.push_back({corner[i], corner[i | bit]});
      }
      cs.surface = [lo, hi](const RefPrim&, Rng& g, L3& p, L3& n) {
        const int f = g.I(6), a = f / 2;
        p = {g.U(lo.x, hi.x), g.U(lo.y, hi.y), g.U(lo.z, hi.z)};
        p[a] = (f & 1) ? hi[a] : lo[a];
        n = {0, 0, 0};
        n[a] = (f & 1) ? 1 : -1;
      };
      break;
    }
    case Kind::kPolyhedron: {
      std::vector<std::array<double, 4>> pl;
      for (int a = 0; a < 6; ++a) {
        L3 u;
        u[a / 2] = (a & 1) ? 1 : -1;
        u = Unit(u + 0.3L * rng.InBall());  // outward normal
        pl.push_back({static_cast<double>(-u.x), static_cast<double>(-u.y), static_cast<double>(-u.z),
                      static_cast<double>(rng.U(0.5L, 1.0L))});
      }
      const int extra = rng.I(7);
      for (int e = 0; e < extra; ++e) {
        const L3 u = rng.UnitVec();
        const LD scale = rng.U(0.5L, 2.0L);  // unnormalised coefficients on purpose
        pl.push_back({static_cast<double>(-u.x * scale), static_cast<double>(-u.y * scale),
                      static_cast<double>(-u.z * scale), static_cast<double>(rng.U(0.45L, 1.0L) * scale)});
      }
      cs.prim = MakePolyhedron(pl);
      for (const auto& p : pl) {
        const L3 n{p[0], p[1], p[2]};
        const LD len = Norm(n);
        r.planes.push_back({n / len, static_cast<LD>(p[3]) / len});
      }
      // Vertices (with their active planes) and edges, in long double.
      struct V {
        L3 p;
        std::vector<int> act;
      };
      std::vector<V> verts;
      const int n = static_cast<int>(r.planes.size());
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          for (int k = j + 1; k < n; ++k) {
            M3 m;
            const L3* ns[3] = {&r.planes[static_cast<size_t>(i)].first, &r.planes[static_cast<size_t>(j)].first,
                               &r.planes[static_cast<size_t>(k)].first};
            for (int rr = 0; rr < 3; ++rr)
              for (int cc = 0; cc < 3; ++cc) m.m[rr][cc] = (*ns[rr])[cc];
            if (std::fabs(Det(m)) < 1e-9L) continue;
            const L3 p =
                Mul(Inverse(m), L3{-r.planes[static_cast<size_t>(i)].second, -r.planes[static_cast<size_t>(j)].second,
                                   -r.planes[static_cast<size_t>(k)].second});
            V v{p, {}};
            bool inside = true;
            for (int q = 0; q < n; ++q) {
              const LD f = Dot(r.planes[static_cast<size_t>(q)].first, p) + r.planes[static_cast<size_t>(q)].second;
              if (f < -1e-15L) inside = false;
              if (std::fabs(f) <= 1e-15L) v.act.push_back(q);
            }
            if (inside) verts.push_back(v);
          }
      L3 c;
      for (const V& v : verts) c = c + v.p;
      c = c / static_cast<LD>(verts.size());
      cs.centre = c;
      cs.R = 0;
      for (const V& v : verts) {
        cs.R = std::max(cs.R, Norm(v.p - c));
        cs.points.push_back(v.p);
      }
      for (size_t i = 0; i < verts.size(); ++i)
        for (size_t j = i + 1; j < verts.size(); ++j) {
          int common = 0;
          for (int a : verts[i].act)
            common += static_cast<int>(std::count(verts[j].act.begin(), verts[j].act.end(), a));
          if (common >= 2 && Norm(verts[i].p - verts[j].p) > 1e-12L) cs.segments.push_back({verts[i].p, verts[j].p});
        }
      cs.surface = [c](const RefPrim& rp, Rng& g, L3& p, L3& nn) {
        // The exit point of a ray from the centroid.
        const L3 d = g.UnitVec();
        const RSpans s = rp.Spans(c, d);
        p = c + s[0].out.t * d;
        nn = rp.OutNormalLocal(s[0].out.surf, p);
      };
      break;
    }
    case Kind::kSphere:
    case Kind::kEllipsoid: {
      const L3 c{rng.U(-0.3L, 0.3L), rng.U(-0.3L, 0.3L), rng.U(-0.3L, 0.3L)};
      L3 rad;
      if (kind == Kind::kSphere)
        rad = {1, 1, 1}, rad = rng.U(0.3L, 1.0L) * rad;
      else
        rad = {rng.U(0.2L, 1.0L), rng.U(0.2L, 1.0L), rng.U(0.2L, 1.0L)};
      FillEllipsoid(cs, kind, ToD(c), ToD(rad));
      break;
    }
    case Kind::kCylinder:
    case Kind::kConeFrustum:
    case Kind::kConeApex:
    case Kind::kDoubleCone: {
      const L3 mid{rng.U(-0.3L, 0.3L), rng.U(-0.3L, 0.3L), rng.U(-0.3L, 0.3L)};
      const L3 ax = rng.UnitVec();
      const LD h = rng.U(0.3L, 1.0L);
      const Vec3 baseD = ToD(mid - h * ax), topD = ToD(mid + h * ax);
      LD ra = rng.U(0.2L, 1.0L), rb = ra;
      if (kind == Kind::kConeFrustum) rb = rng.U(0.05L, 1.0L);
      if (kind == Kind::kConeApex) rb = 0;
      FillAxial(cs, kind, baseD, topD, static_cast<double>(ra), static_cast<double>(rb));
      break;
    }
    case Kind::kHyperboloid1:
    case Kind::kHyperboloid2:
    case Kind::kParaboloid: {
      const M3 Q = rng.Rotation();
      const L3 C{rng.U(-0.3L, 0.3L), rng.U(-0.3L, 0.3L), rng.U(-0.3L, 0.3L)};
      const LD al = rng.U(0.4L, 1.0L), be = rng.U(0.4L, 1.0L);
      const LD ga = kind == Kind::kHyperboloid2 ? rng.U(0.3L, 0.6L) : rng.U(0.4L, 1.0L);
      const LD h = kind == Kind::kHyperboloid2 ? rng.U(0.8L, 1.2L) : rng.U(0.5L, 1.0L);
      FillCanonicalQuadric(cs, kind, Q, C, al, be, ga, h, 1);
      break;
    }
    case Kind::kPolygon: {
      const int nv = 3 + rng.I(6);
      std::vector<LD> ang;
      for (int i = 0; i < nv; ++i) ang.push_back(rng.U(0, 2 * pi));
      std::sort(ang.begin(), ang.end());
      std::vector<Vec3> vd;
      for (int i = 0; i < nv; ++i) {
        const LD rad = rng.U(0.5L, 1.0L);
        vd.push_back(
            ToD(L3{rad * std::cos(ang[static_cast<size_t>(i)]), rad * std::sin(ang[static_cast<size_t>(i)]), 0}));
      }
      try {
        cs.prim = MakePolygon(vd);
      } catch (const std::exception&) {
        return MakeCase(kind, rng);  // a (rare) non-convex or sliver draw: draw again
      }
      r.polygon = true;
      for (const Vec3& v : vd) r.poly.push_back(ToL(v));
      cs.centre = {0, 0, 0};
      for (const L3& v : r.poly) cs.centre = cs.centre + v / static_cast<LD>(r.poly.size());
      cs.R = 0;
      for (const L3& v : r.poly) cs.R = std::max(cs.R, Norm(v - cs.centre));
      for (size_t i = 0; i < r.poly.size(); ++i) {
        cs.points.push_back(r.poly[i]);
        cs.segments.push_back({r.poly[i], r.poly[(i + 1) % r.poly.size()]});
      }
      cs.surface = [](const RefPrim& rp, Rng& g, L3& p, L3& n) {
        // A random convex combination of the vertices.
        LD wsum = 0;
        p = {0, 0, 0};
        for (const L3& v : rp.poly) {
          const LD w = g.U();
          p = p + w * v;
          wsum += w;
        }
        p = p / wsum;
        n = {0, 0, g.Sign()};
      };
      break;
    }
    case Kind::kCount:
      break;
  }
  return cs;
}

// A random placement, applied to etalon's primitive; the reference keeps the model frame.
void Place(Case& cs, Rng& rng) {
  const M3 Rm = rng.Rotation();
  M3 S;
  const LD sigma = rng.LogU(-1, 1);
  const bool aniso = rng.U() < 0.3L;
  for (int i = 0; i < 3; ++i) S.m[i][i] = sigma * (aniso ? std::exp(rng.U(-0.7L, 0.7L)) : 1.0L);
  if (rng.U() < 0.1L) S.m[0][0] = -S.m[0][0];  // a mirror
  const M3 Lexact = Mul(Rm, S);
  Affine w;
  w.L = ToGlm(Lexact);
  L3 T = sigma * cs.R * 10 * rng.InBall();
  if (rng.U() < 0.15L) T = sigma * cs.R * rng.LogU(3, 5) * rng.UnitVec();  // far from the origin
  w.t = ToD(T);
  cs.prim.Transform(w);
  cs.ref.size = cs.R;
  cs.L = FromGlm(w.L);  // the double matrix etalon received is the truth
  cs.Linv = Inverse(cs.L);
  cs.T = ToL(w.t);
  cs.s = static_cast<double>(cs.R * std::cbrt(std::fabs(Det(cs.L))));
  cs.tMag = glm::length(w.t);
}

// ---------------------------------------------------------------------------------------------------
// Statistics.

struct Stats {
  std::vector<double> errT;      // every matched, non-clipped span end
  std::vector<double> errTwc;    // well-conditioned: |cos θ| ≥ 0.01 (and ≥ 0.01·s from a cone apex)
  std::vector<double> errTcond;  // errT·|cos θ| / (ε (1 + |T|/s)): the condition-normalised error
  std::vector<double> errN;      // normal angle error (rad), every matched end
  std::vector<double> errNwc;    // well-conditioned (|cos θ| ≥ 0.01, curvature κ ≤ 10/s), / (1 + (|T| + |t d|)/s)
  std::vector<double> errNcond;  // errN / (ε (1 + κ (s + |T| + |t d|)/|cos θ|)): condition-normalised
  std::int64_t rays = 0, hits = 0, ends = 0;
  std::int64_t disagreeCount = 0, disagreeSurf = 0, disagreeRandom = 0;  // random: ray types 0, 1, 4
  double maxDelta = 0;                  // the largest δ_min/(s + |T|) of a disagreement
  std::int64_t unexplained = 0;         // disagreements with no reference ray within δ giving etalon's answer
  std::int64_t outOfBounds = 0;         // reference surface points outside prim.bounds
  std::int64_t nonFinite = 0;           // NaN/inf in t or normals
  std::vector<std::string> failures;    // the first few, with seed / primitive / ray
  std::int64_t sensitivityChecked = 0;  // ends beyond the 1/|cos θ| model, checked against the reference's sensitivity
  std::int64_t nearEventEnds = 0;       // of which within 4ε·(s + |T|) of an event (t not well defined)
  double maxSensRatio = 0;              // their largest error / sensitivity
  double worstTcond = 0, worstNcond = 0;  // and where they occurred
  std::string worstTcondAt, worstNcondAt;
  void Merge(const Stats& o) {
    if (o.worstTcond > worstTcond) {
      worstTcond = o.worstTcond;
      worstTcondAt = o.worstTcondAt;
    }
    if (o.worstNcond > worstNcond) {
      worstNcond = o.worstNcond;
      worstNcondAt = o.worstNcondAt;
    }
    errT.insert(errT.end(), o.errT.begin(), o.errT.end());
    errTwc.insert(errTwc.end(), o.errTwc.begin(), o.errTwc.end());
    errTcond.insert(errTcond.end(), o.errTcond.begin(), o.errTcond.end());
    errN.insert(errN.end(), o.errN.begin(), o.errN.end());
    errNwc.insert(errNwc.end(), o.errNwc.begin(), o.errNwc.end());
    errNcond.insert(errNcond.end(), o.errNcond.begin(), o.errNcond.end());
    rays += o.rays;
    hits += o.hits;
    ends += o.ends;
    disagreeCount += o.disagreeCount;
    disagreeSurf += o.disagreeSurf;
    disagreeRandom += o.disagreeRandom;
    maxDelta = std::max(maxDelta, o.maxDelta);
    sensitivityChecked += o.sensitivityChecked;
    nearEventEnds += o.nearEventEnds;
    maxSensRatio = std::max(maxSensRatio, o.maxSensRatio);
    unexplained += o.unexplained;
    outOfBounds += o.outOfBounds;
    nonFinite += o.nonFinite;
    for (const std::string& f : o.failures)
      if (failures.size() < 10) failures.push_back(f);
  }
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
double Max(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }

// The error bounds this file asserts (docs/numerics.md derives them).
struct Bounds {
  double errTwc = 1e-12;     // relative t error of a well-conditioned hit (|cos θ| ≥ 0.01), / (1 + |T|/s)
  double errTcond = 16;      // errT·|cos θ| in units of ε (1 + |T|/s): backward-stable
  double sensitivity = 4;    // beyond that: |Δt|·|d| ≤ 4 × the reference's change under a 4ε move of the ray
  double errNwc = 5e-13;     // normal angle (rad) of a well-conditioned hit, / (1 + (|T| + |t d|)/s)
  double errNcond = 16;      // errN in units of ε (1 + κ (s + |T| + |t d|)/|cos θ|), κ = |H|/|∇g| the curvature
  double delta = 1e-14;      // a disagreeing ray passes within δ·(s + |T|) of an edge / tangent point
  double randomRate = 1e-6;  // disagreements among the purely random rays (types 0, 1, 4), per ray
};

// The distance from the ray to the nearest topological event of the reference (an edge, vertex, apex,
// tangent point, a face plane the ray lies in or is parallel to), relative to s + |T|:
//  - the distance from the ray to the nearest vertex or apex (singular points where the topology of a
//    perturbed ray need not change, e.g. through a capped cone's apex);
//  - how far the ray is from lying in a face plane (its largest distance from the plane across the
//    primitive's bounding ball);
//  - the smallest δ such that moving the ray's points near the primitive by at most δ·(s + |T|) changes
//    the reference's span structure: the ray is translated perpendicular to itself, or tilted about a
//    pivot (its point closest to the primitive's centre, etalon's and the reference's first span end),
//    in 16 directions each. The result is an upper bound (within a factor 2) of the event distance;
//    +inf when nothing changes up to 2⁻³⁶.
// cos, sin of 2πk/64.
const std::array<std::array<LD, 2>, 64>& Circle() {
  static const std::array<std::array<LD, 2>, 64> c = [] {
    std::array<std::array<LD, 2>, 64> r{};
    for (int k = 0; k < 64; ++k)
      r[static_cast<size_t>(k)] = {std::cos(2 * 3.14159265358979323846L * k / 64),
                                   std::sin(2 * 3.14159265358979323846L * k / 64)};
    return r;
  }();
  return c;
}

double EventDistance(const Case& cs, const L3& ow, const L3& dw, const Sig& base, const std::vector<L3>& pivotsIn) {
  const L3 du = Unit(dw);
  const LD scale = cs.s + cs.tMag;
  LD best = std::numeric_limits<LD>::infinity();
  for (const L3& v : cs.points) {
    const L3 vw = Mul(cs.L, v) + cs.T;
    best = std::min(best, Norm(Cross(vw - ow, du)) / scale);
  }
  {
    // A ray lying in (within δ of) a face plane over the primitive's bounding ball.
    const L3 ol = Mul(cs.Linv, ow - cs.T), dl = Mul(cs.Linv, dw);
    const LD tcl = Dot(cs.centre - ol, dl) / Dot(dl, dl);
    const L3 m = ol + tcl * dl;
    const LD h2 = cs.R * cs.R - Dot(m - cs.centre, m - cs.centre);
    if (h2 > 0) {
      const L3 half = (std::sqrt(h2) / Norm(dl)) * dl;
      std::vector<std::pair<L3, LD>> planes = cs.ref.planes;
      if (cs.ref.polygon) planes.push_back({L3{0, 0, 1}, 0});
      for (const auto& pl : planes) {
        const LD f =
            std::max(std::fabs(Dot(pl.first, m + half) + pl.second), std::fabs(Dot(pl.first, m - half) + pl.second));
        best = std::min(best, f / cs.R * static_cast<LD>(cs.s) / scale);
      }
    }
  }
  const L3 e1 = AnyPerp(dw), e2 = Unit(Cross(du, e1));
  const L3 cw = Mul(cs.L, cs.centre) + cs.T;
  std::vector<L3> pivots{ow + (Dot(cw - ow, du)) * du};
  pivots.insert(pivots.end(), pivotsIn.begin(), pivotsIn.end());
  const LD dlen = Norm(dw);
  auto changed = [&](LD delta) {
    for (size_t mode = 0; mode <= pivots.size(); ++mode)
      for (int k = 0; k < 16; ++k) {
        const auto& cw2 = Circle()[static_cast<size_t>(4 * k + static_cast<int>(mode % 4))];
        const L3 w = delta * scale * (cw2[0] * e1 + cw2[1] * e2);
        L3 o2 = ow + w, d2 = dw;  // mode 0: a translation
        if (mode > 0) {           // a tilt about pivot q: q fixed, q + s·d̂ moved by w
          const L3& q = pivots[mode - 1];
          d2 = dlen * Unit(static_cast<LD>(cs.s) * du + w);
          o2 = q - (Dot(q - ow, du) / dlen) * d2;
        }
        if (SigOf(cs.ref.Spans(Mul(cs.Linv, o2 - cs.T), Mul(cs.Linv, d2))) != base) return true;
      }
    return false;
  };
  // Upwards in factors of 4 from 2⁻⁵⁶ (a sixteenth of an ulp), then one halving: the first δ that changes
  // anything bounds the event distance from above (a descending scan would not: a ray near an in-plane
  // event can keep its topology for mid-sized moves that throw the crossing far away).
  for (int p = -56; p <= -36; p += 2) {
    const LD delta = std::ldexp(1.0L, p);
    if (delta >= best) break;
    if (changed(delta)) {
      best = std::min(best, changed(0.5L * delta) ? 0.5L * delta : delta);
      break;
    }
  }
  return static_cast<double>(best);
}

// The reference's own sensitivity of span end (i, e) to moving the ray's points near the primitive by
// 4ε·(s + |T|) (translations and tilts as in EventDistance): the error any double-precision kernel may
// make at an ill-conditioned end (a ray sliding along a cone's generator into its apex, …). −1 when the
// topology changes under such a move: the ray then passes within 4ε·(s + |T|) of an event.
LD ReferenceSensitivity(const Case& cs, const L3& ow, const L3& dw, const Sig& base, size_t i, int e) {
  const L3 du = Unit(dw);
  const LD scale = cs.s + cs.tMag, dlen = Norm(dw);
  const L3 e1 = AnyPerp(dw), e2 = Unit(Cross(du, e1));
  const L3 cw = Mul(cs.L, cs.centre) + cs.T;
  const L3 pivot = ow + (Dot(cw - ow, du)) * du;
  const RSpans r0 = cs.ref.Spans(Mul(cs.Linv, ow - cs.T), Mul(cs.Linv, dw));
  const LD t0 = e == 0 ? r0[i].in.t : r0[i].out.t;
  LD worst = 0;
  const LD delta = 4 * static_cast<LD>(kEps) * scale;
  for (int mode = 0; mode < 2; ++mode)
    for (int k = 0; k < 16; ++k) {
      const auto& cw2 = Circle()[static_cast<size_t>(4 * k)];
      const L3 w = delta * (cw2[0] * e1 + cw2[1] * e2);
      L3 o2 = ow + w, d2 = dw;
      if (mode == 1) {
        d2 = dlen * Unit(static_cast<LD>(cs.s) * du + w);
        o2 = pivot - (Dot(pivot - ow, du) / dlen) * d2;
      }
      const RSpans r = cs.ref.Spans(Mul(cs.Linv, o2 - cs.T), Mul(cs.Linv, d2));
      if (SigOf(r) != base) return -1;
      worst = std::max(worst, std::fabs((e == 0 ? r[i].in.t : r[i].out.t) - t0) * dlen);
    }
  return worst;
}

// Runs one ray through both implementations and records the comparison.
void CompareRay(const Case& cs, const Ray& ray, int type, Stats& st, const std::function<std::string()>& whereFn,
                const Bounds& bnd) {
  ++st.rays;
  SpanList es;
  cs.prim.Intersect(ray, 0.0, kInf, es);
  const L3 ow = ToL(ray.o), dw = ToL(ray.d);
  const L3 ol = Mul(cs.Linv, ow - cs.T), dl = Mul(cs.Linv, dw);
  const RSpans rs = cs.ref.Spans(ol, dl);
  for (const Span& s : es)
    if (!std::isfinite(s.in.t) || (!std::isfinite(s.out.t) && s.out.prim != kClipped)) ++st.nonFinite;
  const Sig se = SigOf(es), sr = SigOf(rs);
  if (!rs.empty()) ++st.hits;
  std::string where;  // formatted only when needed
  auto fail = [&](const std::string& what) {
    if (where.empty()) where = whereFn();
    if (st.failures.size() < 10)
      st.failures.push_back(fmt::format("{} {}: ray o=({:.17g},{:.17g},{:.17g}) d=({:.17g},{:.17g},{:.17g})", where,
                                        what, ray.o.x, ray.o.y, ray.o.z, ray.d.x, ray.d.y, ray.d.z));
  };
  if (se != sr) {
    if (se.size() != sr.size())
      ++st.disagreeCount;
    else
      ++st.disagreeSurf;
    if (type <= 1 || type == 4) ++st.disagreeRandom;
    std::vector<L3> pivots;
    if (!es.empty()) pivots.push_back(ow + static_cast<LD>(es[0].in.prim == kClipped ? es[0].out.t : es[0].in.t) * dw);
    if (!rs.empty()) pivots.push_back(ow + (rs[0].in.surf < 0 ? rs[0].out.t : rs[0].in.t) * dw);
    const double dm = EventDistance(cs, ow, dw, sr, pivots);
    st.maxDelta = std::max(st.maxDelta, dm);
    if (!(dm <= bnd.delta)) {
      ++st.unexplained;
      fail(
          fmt::format("disagreement (etalon {} spans, reference {}) but the ray passes no edge/tangent point within δ; "
                      "event distance = {:.3g}",
                      se.size(), sr.size(), dm));
    }
    return;
  }
  const double dlen = glm::length(ray.d);
  const double far = 1.0 + cs.tMag / cs.s;
  for (size_t i = 0; i < rs.size(); ++i)
    for (int e = 0; e < 2; ++e) {
      const REnd& re = e == 0 ? rs[i].in : rs[i].out;
      const SpanEnd& ee = e == 0 ? es[static_cast<int>(i)].in : es[static_cast<int>(i)].out;
      if (re.surf < 0) continue;
      ++st.ends;
      const L3 xl = ol + re.t * dl;  // the reference point (model frame)
      const L3 xw = ow + re.t * dw;
      if (!cs.prim.bounds.Expanded(1e-9 * (cs.s + cs.tMag)).Contains(ToD(xw))) {
        ++st.outOfBounds;
        fail(fmt::format("surface point outside the primitive's bounds ({:.17g}, {:.17g}, {:.17g})",
                         static_cast<double>(xw.x), static_cast<double>(xw.y), static_cast<double>(xw.z)));
      }
      const L3 nl = cs.ref.OutNormalLocal(re.surf, xl);
      const L3 nw = Unit(Mul(Transpose(cs.Linv), nl));
      const LD cosT = std::fabs(Dot(nw, dw)) / Norm(dw);
      const double errT = static_cast<double>(std::fabs(static_cast<LD>(ee.t) - re.t) * static_cast<LD>(dlen) /
                                              (std::fabs(re.t) * static_cast<LD>(dlen) + static_cast<LD>(cs.s)));
      const Vec3 ne = cs.prim.OutwardNormal(ee.surf, ray.At(ee.t));
      if (!std::isfinite(ee.t) || !IsFinite(ne)) ++st.nonFinite;
      const L3 neL = ToL(ne);
      LD cr = Norm(Cross(neL, nw)), dt = Dot(neL, nw);
      if (cs.kind == Kind::kPolygon) dt = std::fabs(dt);  // a polygon's normal has no inside
      const double errN = static_cast<double>(std::atan2(cr, dt));
      // Curvature κ = |H|_F / |∇g| in world units (0 on a plane): a point error e turns the normal by ≤ κ e.
      LD kappa = 0;
      if (cs.ref.q != QKind::kNone && re.surf == cs.ref.QuadSurf()) {
        const M3 H = Mul(Mul(Transpose(cs.Linv), cs.ref.Hessian()), cs.Linv);
        LD hf = 0;
        for (int r2 = 0; r2 < 3; ++r2)
          for (int c2 = 0; c2 < 3; ++c2) hf += H.m[r2][c2] * H.m[r2][c2];
        kappa = std::sqrt(hf) / Norm(Mul(Transpose(cs.Linv), cs.ref.Grad(xl)));
      }
      const double along = static_cast<double>(std::fabs(re.t)) * dlen;
      const double farN = 1.0 + (cs.tMag + along) / cs.s;
      // The normal is evaluated at etalon's point, off by |Δt|·|d| ≲ ε (s + |T| + |t d|)/|cos θ| along the ray.
      const double condN =
          1.0 + static_cast<double>(kappa) * (cs.s + cs.tMag + along) / std::max(static_cast<double>(cosT), 1e-300);
      const bool wc = cosT >= 0.01L;
      st.errT.push_back(errT);
      st.errN.push_back(errN);
      st.errTcond.push_back(errT * static_cast<double>(cosT) / (kEps * far));
      st.errNcond.push_back(errN / (kEps * condN));
      if (st.errTcond.back() > st.worstTcond) {
        if (where.empty()) where = whereFn();
        st.worstTcond = st.errTcond.back();
        st.worstTcondAt =
            fmt::format("{} end {}.{} errT {:.3g} cos {:.3g}", where, i, e, errT, static_cast<double>(cosT));
      }
      if (st.errNcond.back() > st.worstNcond) {
        if (where.empty()) where = whereFn();
        st.worstNcond = st.errNcond.back();
        st.worstNcondAt = fmt::format("{} end {}.{} errN {:.3g} cos {:.3g} kappa*s {:.3g}", where, i, e, errN,
                                      static_cast<double>(cosT), static_cast<double>(kappa) * cs.s);
      }
      if (errN > bnd.errNcond * kEps * condN)
        fail(fmt::format("normal error {:.3g} at curvature {:.3g}/s", errN, static_cast<double>(kappa) * cs.s));
      if (wc) {
        st.errTwc.push_back(errT / far);
        if (errT > bnd.errTwc * far)
          fail(fmt::format("well-conditioned t error {:.3g} (cos θ {:.3g})", errT, static_cast<double>(cosT)));
      }
      if (wc && kappa * cs.s <= 10) {
        st.errNwc.push_back(errN / farN);
        if (errN > bnd.errNwc * farN) fail(fmt::format("well-conditioned normal error {:.3g}", errN));
      }
      if (errT * static_cast<double>(cosT) > bnd.errTcond * kEps * far) {
        // Beyond the 1/|cos θ| model (near a cone's apex): compare with the reference's own sensitivity.
        ++st.sensitivityChecked;
        const LD sens = ReferenceSensitivity(cs, ow, dw, sr, i, e);
        const LD errAbs = std::fabs(static_cast<LD>(ee.t) - re.t) * static_cast<LD>(dlen);
        if (sens < 0) {
          ++st.nearEventEnds;  // within 4ε·(s + |T|) of an edge/tangent point: t is not well defined
        } else {
          st.maxSensRatio = std::max(st.maxSensRatio, sens > 0 ? static_cast<double>(errAbs / sens) : kInf);
        }
        if (sens >= 0 && !(errAbs <= bnd.sensitivity * sens))
          fail(fmt::format("t error {:.3g} at cos θ {:.3g}: not backward-stable (reference sensitivity {:.3g})", errT,
                           static_cast<double>(cosT), static_cast<double>(sens)));
      }
    }
}

// Draws the ray of the given type in the model frame and maps it to the world.
Ray DrawRay(const Case& cs, Rng& rng, int& type) {
  const LD R = cs.R;
  const LD u = rng.U();
  type = u < 0.30L ? 0 : (u < 0.45L ? 1 : (u < 0.65L ? 2 : (u < 0.90L ? 3 : 4)));
  if (cs.target && (type == 0 || type == 1 || type == 4)) {  // a thin shape: aim at it from 10⁻²…10³ sizes away
    const L3 p = cs.target(rng);
    const L3 o = p + R * rng.LogU(-2, 3) * rng.UnitVec();
    const L3 ow = Mul(cs.L, o) + cs.T;
    const L3 dw = rng.LogU(-1, 1) * Unit(Mul(cs.L, p - o));
    return Ray{ToD(ow), ToD(dw)};
  }
  const bool hasEdges = !cs.segments.empty() || !cs.rims.empty() || !cs.points.empty();
  if (type == 2 && !hasEdges) type = 3;
  L3 o, d;
  switch (type) {
    case 0:  // from outside through the bounding ball
      o = cs.centre + 3 * R * rng.UnitVec();
      d = cs.centre + 1.2L * R * rng.InBall() - o;
      break;
    case 1:  // from a random point near/inside, any direction
      o = cs.centre + R * rng.InBall();
      d = rng.UnitVec();
      break;
    case 2: {  // aimed at an edge, rim, vertex or apex, with a tiny miss
      L3 p;
      const int nSeg = static_cast<int>(cs.segments.size()), nRim = static_cast<int>(cs.rims.size()),
                nPt = static_cast<int>(cs.points.size());
      const LD v = rng.U();
      if (nPt > 0 && (v < 0.25L || (nSeg == 0 && nRim == 0))) {
        p = cs.points[static_cast<size_t>(rng.I(nPt))];
      } else if (nSeg > 0 && (nRim == 0 || rng.U() < 0.5L)) {
        const auto& sg = cs.segments[static_cast<size_t>(rng.I(nSeg))];
        const LD w = rng.U();
        p = (1 - w) * sg[0] + w * sg[1];
      } else {
        const Ellipse& e = cs.rims[static_cast<size_t>(rng.I(nRim))];
        const double phi = static_cast<double>(rng.U(0, 2 * 3.14159265358979323846L));
        p = e.c + static_cast<LD>(std::cos(phi)) * e.u + static_cast<LD>(std::sin(phi)) * e.v;
      }
      if (rng.U() < 0.8L) p = p + R * rng.LogU(-17, -4) * rng.UnitVec();
      o = cs.centre + 3 * R * rng.UnitVec();
      d = p - o;
      break;
    }
    case 4:  // from far away (a camera at 10…10⁴ sizes), through the bounding ball
      o = cs.centre + R * rng.LogU(1, 4) * rng.UnitVec();
      d = cs.centre + 1.2L * R * rng.InBall() - o;
      break;
    default: {  // tangent (or lying in a face plane), tilted by a tiny angle
      L3 p, n;
      cs.surface(cs.ref, rng, p, n);
      const L3 w = RandomPerp(rng, n);
      const LD alpha = rng.U() < 0.8L ? rng.Sign() * rng.LogU(-17, -2) : 0;
      d = w + alpha * n;
      if (rng.U() < 0.5L) p = p + rng.Sign() * R * rng.LogU(-17, -4) * n;
      o = p - 3 * R * Unit(d);
      break;
    }
  }
  const LD len = rng.LogU(-1, 1);
  const L3 ow = Mul(cs.L, o) + cs.T;
  const L3 dw = len * Unit(Mul(cs.L, d));
  return Ray{ToD(ow), ToD(dw)};
}

// Runs `nPrims` primitives made by `make` (then randomly placed), `raysPerPrim` rays each.
Stats RunCases(const char* name, const std::function<void(Case&, Rng&)>& make, int nPrims, int raysPerPrim,
               const Bounds& bnd, const std::function<std::uint64_t(int)>& seedOf) {
  std::vector<Stats> per(static_cast<size_t>(nPrims));
  tbb::parallel_for(0, nPrims, [&](int i) {
    const std::uint64_t seed = seedOf(i);
    Rng rng(seed);
    Case cs;
    make(cs, rng);
    Place(cs, rng);
    Stats& st = per[static_cast<size_t>(i)];
    for (int k = 0; k < raysPerPrim; ++k) {
      int type = 0;
      const Ray ray = DrawRay(cs, rng, type);
      CompareRay(
          cs, ray, type, st,
          [&] { return fmt::format("[seed {:#x} '{}' primitive {} ray {} type {}]", seed, name, i, k, type); }, bnd);
    }
  });
  Stats all;
  for (const Stats& s : per) all.Merge(s);
  return all;
}

Stats RunKind(Kind kind, int nPrims, int raysPerPrim, const Bounds& bnd) {
  std::vector<Stats> per(static_cast<size_t>(nPrims));
  tbb::parallel_for(0, nPrims, [&](int i) {
    const std::uint64_t seed =
        kSeed ^ (static_cast<std::uint64_t>(kind) << 40) ^ static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL;
    Rng rng(seed);
    Case cs = MakeCase(kind, rng);
    Place(cs, rng);
    Stats& st = per[static_cast<size_t>(i)];
    for (int k = 0; k < raysPerPrim; ++k) {
      int type = 0;
      const Ray ray = DrawRay(cs, rng, type);
      CompareRay(
          cs, ray, type, st,
          [&] {
            return fmt::format("[seed {:#x} kind '{}' primitive {} ray {} type {}]", seed, KindName(kind), i, k, type);
          },
          bnd);
    }
  });
  Stats all;
  for (const Stats& s : per) all.Merge(s);
  return all;
}

class PrimitiveStress : public testing::TestWithParam<Kind> {};

TEST_P(PrimitiveStress, MillionRandomRaysAgainstLongDoubleReference) {
  const Kind kind = GetParam();
  SCOPED_TRACE(
      fmt::format("seed {:#x}, kind '{}' (per-primitive seeds are printed with each failure)", kSeed, KindName(kind)));
  const Bounds bnd;
  const auto t0 = std::chrono::steady_clock::now();
  Stats st = RunKind(kind, 1000, 1000, bnd);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "STRESS %-21s rays %lld hits %lld ends %lld | t rel err max %.2e p99.9 %.2e | wc max %.2e | "
      "cond max %.0f eps | normal max %.2e p99.9 %.2e wc max %.2e cond max %.0f eps | disagree count %lld surf %lld "
      "(random %lld) max delta %.2e unexplained %lld | %.2fs\n",
      KindName(kind), static_cast<long long>(st.rays), static_cast<long long>(st.hits), static_cast<long long>(st.ends),
      Max(st.errT), Quantile(st.errT, 0.999), Max(st.errTwc), Max(st.errTcond), Max(st.errN), Quantile(st.errN, 0.999),
      Max(st.errNwc), Max(st.errNcond), static_cast<long long>(st.disagreeCount),
      static_cast<long long>(st.disagreeSurf), static_cast<long long>(st.disagreeRandom), st.maxDelta,
      static_cast<long long>(st.unexplained), secs);
  std::printf(
      "TABLE | %s | %.2e | %.2e | %.2e | %.2e | %.1f | %.2e | %.2e | %.2e | %.1f | %lld | %lld | %lld | %.1e |\n",
      KindName(kind), Max(st.errT), Quantile(st.errT, 0.999), Max(st.errTwc), Quantile(st.errTwc, 0.999),
      Max(st.errTcond), Max(st.errN), Quantile(st.errN, 0.999), Max(st.errNwc), Max(st.errNcond),
      static_cast<long long>(st.disagreeCount), static_cast<long long>(st.disagreeSurf),
      static_cast<long long>(st.disagreeRandom), st.maxDelta);
  std::printf(
      "  %lld ends beyond the 1/|cos θ| model: error ≤ %.3g × the reference's own sensitivity, %lld near an event\n",
      static_cast<long long>(st.sensitivityChecked), st.maxSensRatio, static_cast<long long>(st.nearEventEnds));
  std::printf("  worst t (cond-normalised %.3g): %s\n  worst normal (cond-normalised %.3g): %s\n", st.worstTcond,
              st.worstTcondAt.c_str(), st.worstNcond, st.worstNcondAt.c_str());
  for (const std::string& f : st.failures) ADD_FAILURE() << f;
  EXPECT_EQ(st.rays, 1000000);
  EXPECT_GT(st.hits, st.rays / 4);
  EXPECT_EQ(st.nonFinite, 0);
  EXPECT_EQ(st.outOfBounds, 0);
  EXPECT_EQ(st.unexplained, 0);
  EXPECT_LE(Max(st.errTwc), bnd.errTwc);
  EXPECT_LE(st.maxSensRatio, bnd.sensitivity);
  EXPECT_LE(Max(st.errNwc), bnd.errNwc);
  EXPECT_LE(Max(st.errNcond), bnd.errNcond);
  EXPECT_LE(st.maxDelta, bnd.delta);
  EXPECT_LE(static_cast<double>(st.disagreeRandom), bnd.randomRate * static_cast<double>(st.rays));
}

INSTANTIATE_TEST_SUITE_P(AllKinds, PrimitiveStress,
                         testing::Values(Kind::kBox, Kind::kPolyhedron, Kind::kSphere, Kind::kEllipsoid,
                                         Kind::kCylinder, Kind::kConeFrustum, Kind::kConeApex, Kind::kDoubleCone,
                                         Kind::kHyperboloid1, Kind::kHyperboloid2, Kind::kParaboloid, Kind::kPolygon),
                         [](const testing::TestParamInfo<Kind>& p) {
                           std::string n = KindName(p.param);
                           for (char& ch : n)
                             if (ch == ' ') ch = '_';
                           return n;
                         });

// ---------------------------------------------------------------------------------------------------
// 3. Near-degenerate quadrics, through the same reference comparison (10⁵ rays each, randomly placed).

void ExpectStats(const char* name, const Stats& st, const Bounds& bnd) {
  std::printf(
      "DEGENERATE %-28s rays %lld hits %lld ends %lld | t rel err max %.2e p99.9 %.2e | cond max %.1f eps | "
      "normal cond max %.1f eps | disagree %lld+%lld, max delta %.2e | %lld ends checked by sensitivity (max ratio "
      "%.3g, "
      "%lld near an event)\n",
      name, static_cast<long long>(st.rays), static_cast<long long>(st.hits), static_cast<long long>(st.ends),
      Max(st.errT), Quantile(st.errT, 0.999), Max(st.errTcond), Max(st.errNcond),
      static_cast<long long>(st.disagreeCount), static_cast<long long>(st.disagreeSurf), st.maxDelta,
      static_cast<long long>(st.sensitivityChecked), st.maxSensRatio, static_cast<long long>(st.nearEventEnds));
  std::printf("  worst t (cond-normalised %.3g): %s\n  worst normal (cond-normalised %.3g): %s\n", st.worstTcond,
              st.worstTcondAt.c_str(), st.worstNcond, st.worstNcondAt.c_str());
  for (const std::string& f : st.failures) ADD_FAILURE() << name << ": " << f;
  EXPECT_GT(st.hits, st.rays / 10) << name;
  EXPECT_EQ(st.nonFinite, 0) << name;
  EXPECT_EQ(st.outOfBounds, 0) << name;
  EXPECT_EQ(st.unexplained, 0) << name;
  EXPECT_LE(Max(st.errTwc), bnd.errTwc) << name;
  EXPECT_LE(st.maxSensRatio, bnd.sensitivity) << name;
  EXPECT_LE(Max(st.errNcond), bnd.errNcond) << name;
  EXPECT_LE(st.maxDelta, bnd.delta) << name;
}

// The near-degenerate primitives (model frame); the tests place them randomly.
const char* const kDegenerateNames[] = {"ellipsoid radii 1, 1, 1e-6", "cylinder r 1e-6, length 1e3",
                                        "cone half-angle 1e-9",       "frustum r 1 -> 1 - 1e-12",
                                        "hyperboloid waist 1e-6",     "1e-12 x sphere + noise"};
void MakeDegenerate(int which, Case& cs, Rng& rng) {
  switch (which) {
    case 0:
      FillEllipsoid(cs, Kind::kEllipsoid, {0, 0, 0}, {1, 1, 1e-6});
      break;
    case 1:
      FillAxial(cs, Kind::kCylinder, {0, 0, 0}, {0, 0, 1000}, 1e-6, 1e-6);
      cs.target = [](Rng& g) {  // near the axis, anywhere along it
        const L3 perp{g.U(-1, 1), g.U(-1, 1), 0};
        return L3{0, 0, g.U(-10, 1010)} + 2e-6L * perp;
      };
      break;
    case 2:
      FillAxial(cs, Kind::kConeApex, {0, 0, 0}, {0, 0, 1}, 1e-9, 0);
      cs.target = [](Rng& g) {
        const L3 perp{g.U(-1, 1), g.U(-1, 1), 0};
        const LD z = g.U(-0.1L, 1.1L);
        return L3{0, 0, z} + 2e-9L * std::fabs(1 - z) * perp;
      };
      break;
    case 3:
      FillAxial(cs, Kind::kConeFrustum, {0, 0, 0}, {0, 0, 1}, 1.0, 1.0 - 1e-12);
      break;
    case 4:
      FillCanonicalQuadric(cs, Kind::kHyperboloid1, rng.Rotation(), {0, 0, 0}, 1, 1, 1, 1, 1e-12);
      cs.target = [](Rng& g) {  // half the rays at the waist
        if (g.U() < 0.5L) return L3{g.U(-2e-6L, 2e-6L), g.U(-2e-6L, 2e-6L), g.U(-2e-6L, 2e-6L)};
        return 1.2L * g.InBall();
      };
      break;
    default: {
      // f = 1e-12 (1 − |x|²) + noise of 1e-22 on every coefficient: a sphere of radius 1 ± ~1e-10.
      std::array<double, 10> k = {-1e-12, -1e-12, -1e-12, 0, 0, 0, 0, 0, 0, 1e-12};
      for (double& v : k) v += 1e-22 * static_cast<double>(rng.U(-1, 1));
      cs.prim = MakeQuadric(k, {});
      SetGeneralReference(cs.ref, k, {});
      cs.ref.anchor = cs.centre = {0, 0, 0};
      cs.R = 1;
      cs.surface = [](const RefPrim& rp, Rng& g, L3& p, L3& n) {
        p = g.UnitVec();
        n = Unit(-rp.Grad(p));
      };
      break;
    }
  }
}

std::uint64_t DegenerateSeed(int which, int i) {
  return kSeed ^ (0x5DEECE66DULL * static_cast<std::uint64_t>(which + 1)) ^
         static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL;
}

class NearDegenerate : public testing::TestWithParam<int> {};

TEST_P(NearDegenerate, AgainstLongDoubleReference) {
  const int which = GetParam();
  const char* name = kDegenerateNames[which];
  SCOPED_TRACE(fmt::format("seed {:#x}, '{}'", kSeed, name));
  const Bounds bnd;
  const Stats st = RunCases(
      name, [which](Case& cs, Rng& rng) { MakeDegenerate(which, cs, rng); }, 100, 1000, bnd,
      [which](int i) { return DegenerateSeed(which, i); });
  ExpectStats(name, st, bnd);
}

INSTANTIATE_TEST_SUITE_P(NearDegenerateQuadrics, NearDegenerate, testing::Range(0, 6));

TEST(NearDegenerateQuadrics, DenormalAndHugeCoefficientsAreNormalisedExactly) {
  // A sphere typed with coefficients 1e-310 (subnormal) or 1e300: MakeQuadric normalises by a power of
  // two, so the solid is the unit sphere exactly (1/1e-310 would overflow to inf and give NaNs).
  for (double scale : {1e-310, 1e-200, 1.0, 1e200, 1e300}) {
    SCOPED_TRACE(fmt::format("scale {}", scale));
    const Primitive q = MakeQuadric({-scale, -scale, -scale, 0, 0, 0, 0, 0, 0, scale}, {});
    SpanList s;
    q.Intersect(Ray{{0.6, 0, -5}, {0, 0, 1}}, 0, kInf, s);
    ASSERT_EQ(s.size(), 1);
    EXPECT_NEAR(s[0].in.t, 5 - 0.8, 1e-14);
    EXPECT_NEAR(s[0].out.t, 5 + 0.8, 1e-14);
    const Vec3 n = q.OutwardNormal(s[0].in.surf, {0.6, 0, -0.8});
    EXPECT_NEAR(glm::length(n - Vec3(0.6, 0, -0.8)), 0, 1e-15);
  }
}

// Why quadrics keep their own frame: baking a rotation into A (the old representation) moves the rim of
// a flat ellipsoid by ~ε·(aspect ratio)² of its size; the frame form keeps it to ~ε.
TEST(NearDegenerateQuadrics, BakedRotationWouldMisplaceAFlatEllipsoidsRim) {
  const double pi = 3.14159265358979323846;
  const Vec3 axis = glm::normalize(Vec3(1, 2, 3));
  const double ang = 0.7;
  const Mat3 Rm = RotationAbout(axis, ang);
  Primitive e = MakeEllipsoid({0, 0, 0}, {1, 1, 1e-6});
  e.Transform(Affine{Rm, Vec3(0.0)});
  Primitive baked = e;  // the same quadric with the rotation multiplied into A
  baked.quadric.A = glm::transpose(e.quadric.frame) * e.quadric.A * e.quadric.frame;
  baked.quadric.frame = Mat3(1.0);
  double errFrame = 0, errBaked = 0;
  for (int k = 0; k < 64; ++k) {
    // Rays in the ellipsoid's mid-plane aimed at its rim, whose exact distance is known.
    const double phi = 2 * pi * k / 64;
    const Vec3 dirLocal(std::cos(phi), std::sin(phi), 0);
    const Vec3 o = Rm * (3.0 * dirLocal), d = -(Rm * dirLocal);
    SpanList a, b;
    e.Intersect(Ray{o, d}, 0, kInf, a);
    baked.Intersect(Ray{o, d}, 0, kInf, b);
    ASSERT_EQ(a.size(), 1);
    errFrame = std::max(errFrame, std::fabs(a[0].in.t - 2.0));
    if (b.size() == 1)
      errBaked = std::max(errBaked, std::fabs(b[0].in.t - 2.0));
    else
      errBaked = std::max(errBaked, 1.0);
  }
  std::printf("flat ellipsoid rim error: frame form %.3g, baked rotation %.3g\n", errFrame, errBaked);
  EXPECT_LT(errFrame, 1e-14);
  EXPECT_GT(errBaked, 1e-7);  // documents the bug the frame form fixes
}

// ---------------------------------------------------------------------------------------------------
// 2. Special rays.

int CountSpans(const Primitive& p, const Ray& r, SpanList& s) {
  s.clear();
  p.Intersect(r, 0, kInf, s);
  for (const Span& x : s) {
    EXPECT_TRUE(std::isfinite(x.in.t));
    EXPECT_FALSE(std::isnan(x.out.t));
    EXPECT_LE(x.in.t, x.out.t);
  }
  return s.size();
}

TEST(SpecialRays, ThroughBoxEdgesAndVertices) {
  const Primitive b = MakeBox({0, 0, 0}, {1, 1, 1});
  SpanList s;
  // Diagonally through the edge x = y = 0 and out through the edge x = y = 1: one span, exact ends.
  ASSERT_EQ(CountSpans(b, Ray{{-1, -1, 0.5}, {1, 1, 0}}, s), 1);
  EXPECT_EQ(s[0].in.t, 1.0);
  EXPECT_EQ(s[0].out.t, 2.0);
  // Touching the edge x = 1, y = 0 only, or the vertex (1, 1, 1) only: a single point is a miss.
  EXPECT_EQ(CountSpans(b, Ray{{0, -1, 0.5}, {1, 1, 0}}, s), 0);
  EXPECT_EQ(CountSpans(b, Ray{{2, 0, 1}, {-1, 1, 0}}, s), 0);
  EXPECT_EQ(CountSpans(b, Ray{{2, 2, 0}, {-1, -1, 1}}, s), 0);
  // Through opposite vertices along the main diagonal, the cube's body diagonal (6 plane roots → 2 points).
  ASSERT_EQ(CountSpans(b, Ray{{-1, -1, -1}, {1, 1, 1}}, s), 1);
  EXPECT_EQ(s[0].in.t, 1.0);
  EXPECT_EQ(s[0].out.t, 2.0);
  for (int e = 0; e < 2; ++e) {
    const SpanEnd& x = e == 0 ? s[0].in : s[0].out;
    const Vec3 n = b.OutwardNormal(x.surf, {1.0 * e, 1.0 * e, 1.0 * e});
    EXPECT_EQ(glm::length(n), 1.0);
    EXPECT_EQ(glm::dot(n, Vec3(1, 1, 1)) > 0, e == 1);  // entering faces face the ray, exit faces away
  }
  // Random rays through exact points of every edge and vertex: at most one span, never NaN, and the
  // edge point is one of its ends to rounding.
  Rng rng(kSeed);
  int spans = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec3 p(static_cast<double>(rng.U()), static_cast<double>(rng.U()), static_cast<double>(rng.U()));
    const int free = rng.I(4);  // 0–2: an edge along that axis; 3: a vertex
    for (int a = 0; a < 3; ++a)
      if (a != free) p[a] = static_cast<double>(rng.I(2));
    const Vec3 d = ToD(rng.UnitVec());
    const Ray r{p - 2.0 * d, d};
    const int n = CountSpans(b, r, s);
    ASSERT_LE(n, 1) << "edge point " << p.x << " " << p.y << " " << p.z;
    spans += n;
    if (n == 1) {  // the edge point is where the ray enters or leaves, to rounding ~ε·|o|/|cos θ|
      const bool atIn = std::fabs(s[0].in.t - 2.0) < std::fabs(s[0].out.t - 2.0);
      const SpanEnd& x = atIn ? s[0].in : s[0].out;
      const double cosT = std::fabs(glm::dot(b.OutwardNormal(x.surf, p), d));
      EXPECT_LE(std::fabs(x.t - 2.0), 16 * kEps / cosT);
    }
  }
  EXPECT_GT(spans, 1000);
}

TEST(SpecialRays, CubeDiagonalUnderRotationAndScale) {
  Rng rng(kSeed + 1);
  for (int i = 0; i < 1000; ++i) {
    Primitive b = MakeBox({-1, -1, -1}, {1, 1, 1});
    const M3 R = rng.Rotation();
    const double sc = static_cast<double>(rng.LogU(-3, 3));
    Affine w{ToGlm(R) * sc, ToD(rng.InBall()) * 1e3 * sc};
    b.Transform(w);
    const Vec3 c0 = w.Apply(Vec3(-1, -1, -1)), c1 = w.Apply(Vec3(1, 1, 1));
    const Vec3 d = c1 - c0;
    SpanList s;
    ASSERT_EQ(CountSpans(b, Ray{c0 - d, d}, s), 1) << i;
    EXPECT_NEAR(s[0].in.t, 1.0, 1e-12) << i;
    EXPECT_NEAR(s[0].out.t, 2.0, 1e-12) << i;
  }
}

TEST(SpecialRays, TangentRaysMiss) {
  SpanList s;
  // Sphere radius 5: the line x = 3, y = 4 touches it at (3, 4, 0); so does (3, 4) + t (−4, 3).
  const Primitive sp = MakeSphere({0, 0, 0}, 5);
  EXPECT_EQ(CountSpans(sp, Ray{{3, 4, -10}, {0, 0, 1}}, s), 0);
  EXPECT_EQ(CountSpans(sp, Ray{{3, 4, 0}, {-4, 3, 0}}, s), 0);
  EXPECT_EQ(CountSpans(sp, Ray{{3 + 8, 4 - 6, 0}, {-4, 3, 0}}, s), 0);
  // Just inside and outside: a hit and a miss.
  EXPECT_EQ(CountSpans(sp, Ray{{3, 3.999999, -10}, {0, 0, 1}}, s), 1);
  EXPECT_EQ(CountSpans(sp, Ray{{3, 4.000001, -10}, {0, 0, 1}}, s), 0);
  // Cylinder radius 5 about z: tangent across it, and lying on it along a generator.
  const Primitive cy = MakeCylinder({0, 0, -1}, {0, 0, 1}, 5);
  EXPECT_EQ(CountSpans(cy, Ray{{5, -10, 0.5}, {0, 1, 0}}, s), 0);
  EXPECT_EQ(CountSpans(cy, Ray{{3, 4, 0.5}, {-4, 3, 0}}, s), 0);
  EXPECT_EQ(CountSpans(cy, Ray{{3, 4, -5}, {0, 0, 1}}, s), 0);  // on the surface
  EXPECT_EQ(CountSpans(cy, Ray{{3, 3.999999, -5}, {0, 0, 1}}, s), 1);
}

// A ray lying exactly in a face plane: a miss for a lone box's max faces (inward normal −axis), a grazing
// hit along its min faces (inward normal +axis) — the tie-break that makes two boxes sharing the face
// claim the ray exactly once (no crack in their union; CubeGrid.RaysInSharedFacePlanesDoNotSeeThrough).
TEST(SpecialRays, RaysLyingInAFacePlane) {
  const Primitive b = MakeBox({0, 0, 0}, {1, 1, 1});
  SpanList s;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side)
      for (int dir = 0; dir < 2; ++dir) {
        // A ray in the face plane x_a = side, crossing the face's square along the next axis.
        Vec3 o(0.5), d(0.0);
        o[a] = side;
        o[(a + 1) % 3] = dir ? 2.0 : -1.0;
        d[(a + 1) % 3] = dir ? -1.0 : 1.0;
        SCOPED_TRACE(fmt::format("axis {} side {} dir {}", a, side, dir));
        const int n = CountSpans(b, Ray{o, d}, s);
        if (side == 1) {
          EXPECT_EQ(n, 0);
        } else {
          ASSERT_EQ(n, 1);
          EXPECT_EQ(s[0].in.t, 1.0);
          EXPECT_EQ(s[0].out.t, 2.0);
        }
        // The neighbouring box across that plane gives the complementary answer.
        Vec3 lo(0.0), hi(1.0);
        lo[a] = side == 1 ? 1.0 : -1.0;
        hi[a] = side == 1 ? 2.0 : 0.0;
        EXPECT_EQ(CountSpans(MakeBox(lo, hi), Ray{o, d}, s), 1 - n);
      }
  // Rotated and translated copies of two abutting boxes: the shared plane is claimed exactly once.
  Rng rng(kSeed + 3);
  for (int i = 0; i < 2000; ++i) {
    Primitive b0 = MakeBox({-1, 0, 0}, {0, 1, 1}), b1 = MakeBox({0, 0, 0}, {1, 1, 1});
    const Affine w{ToGlm(rng.Rotation()), ToD(rng.InBall()) * 10.0};
    b0.Transform(w);
    b1.Transform(w);
    // A ray in the shared plane x = 0 (model frame), mapped exactly as the boxes were.
    const Vec3 o = w.Apply(Vec3(0, static_cast<double>(rng.U(0.3L, 0.7L)), -1));
    const Vec3 d = w.L * Vec3(0, static_cast<double>(rng.U(-0.1L, 0.1L)), 1);
    SpanList s1;
    const int n0 = CountSpans(b0, Ray{o, d}, s), n1 = CountSpans(b1, Ray{o, d}, s1);
    // Rounding leaves the ray in the plane, or crossing it at some t: the two boxes share the passage
    // from z = 0 to z = 1 (t = 1…2) without a gap, and never both miss it.
    ASSERT_GE(n0 + n1, 1) << i;
    double covered = 0;
    for (const SpanList* l : {&s, &s1})
      for (const Span& x : *l) covered += x.out.t - x.in.t;
    EXPECT_NEAR(covered, 1.0, 1e-12) << i;
  }
  const Primitive poly = MakePolygon({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  EXPECT_EQ(CountSpans(poly, Ray{{-1, 0.5, 0}, {1, 0, 0}}, s), 0);
}

TEST(SpecialRays, AlongACylindersAxis) {
  // a = 0 exactly for an axis-aligned cylinder, ~ε² for an oblique one: the caps bound the span.
  for (const Vec3 axis : {Vec3(0, 0, 1), glm::normalize(Vec3(1, 1, 1)), glm::normalize(Vec3(-3, 1e-3, 7))}) {
    SCOPED_TRACE(fmt::format("axis {} {} {}", axis.x, axis.y, axis.z));
    const Vec3 base(1, 2, 3);
    const Primitive c = MakeCylinder(base, base + 10.0 * axis, 0.5);
    const Vec3 perp = AnyPerpendicular(axis);
    SpanList s;
    for (const double off : {0.0, 0.3, 0.49}) {
      ASSERT_EQ(CountSpans(c, Ray{base - 5.0 * axis + off * perp, axis}, s), 1) << off;
      EXPECT_NEAR(s[0].in.t, 5, 1e-13);
      EXPECT_NEAR(s[0].out.t, 15, 1e-13);
      EXPECT_EQ(s[0].in.surf, 0);  // the base cap
      EXPECT_NEAR(glm::length(c.OutwardNormal(s[0].in.surf, base) + axis), 0, 1e-15);
      // From inside, along and against the axis.
      ASSERT_EQ(CountSpans(c, Ray{base + 3.0 * axis + off * perp, -axis}, s), 1);
      EXPECT_EQ(s[0].in.prim, kClipped);
      EXPECT_NEAR(s[0].out.t, 3, 1e-13);
    }
    EXPECT_EQ(CountSpans(c, Ray{base - 5.0 * axis + 0.51 * perp, axis}, s), 0);
  }
}

TEST(SpecialRays, ThroughAConesApex) {
  const Primitive cone = MakeCone({0, 0, 0}, 1, {0, 0, 1}, 0);
  SpanList s;
  // From above through the apex, inside the opening: enters at the apex, leaves at the base.
  ASSERT_EQ(CountSpans(cone, Ray{{-0.3, 0, 2}, {0.3, 0, -1}}, s), 1);
  EXPECT_NEAR(s[0].in.t, 1, 1e-15);
  EXPECT_NEAR(s[0].out.t, 2, 1e-15);
  // Along the axis.
  ASSERT_EQ(CountSpans(cone, Ray{{0, 0, 3}, {0, 0, -1}}, s), 1);
  EXPECT_NEAR(s[0].in.t, 2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 3, 1e-15);
  // Outside the opening: touches the apex only — no span of positive length.
  EXPECT_EQ(CountSpans(cone, Ray{{-2, 0, 2}, {2, 0, -1}}, s), 0);
  // Random rays through the apex (to rounding): one span inside the opening, none of positive length
  // outside it. The rounded ray misses the apex by ~ε, so the top cap and the second nappe's root can
  // cross there and leave a sliver span (≤ 1e-12) beside the main one; the CSG's joinGap merges it.
  Rng rng(kSeed + 2);
  int slivers = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 d = ToD(rng.UnitVec());
    const Ray r{Vec3(0, 0, 1) - 3.0 * d, d};
    int n = CountSpans(cone, r, s);
    ASSERT_LE(n, 2);
    if (n == 2) {
      ++slivers;
      EXPECT_LT(s[1].in.t - s[0].out.t, 1e-12);
      EXPECT_LT(std::min(s[0].out.t - s[0].in.t, s[1].out.t - s[1].in.t), 1e-12);
      SpanUnionAll(s, 1e-12);
      n = s.size();
      ASSERT_EQ(n, 1);
    }
    // Inside the opening (the half-angle is 45°), a ray from above or below passes the solid.
    const bool through = std::fabs(d.z) > std::sqrt(0.5) + 1e-9;
    if (through) {
      EXPECT_EQ(n, 1) << d.x << " " << d.y << " " << d.z;
    }
    if (n == 1 && !through) {
      EXPECT_LT(s[0].out.t - s[0].in.t, 1e-9) << d.x << " " << d.y << " " << d.z;
    }
  }
  std::printf("rays through a cone's apex: %d of 20000 with an ε-sliver beside the span\n", slivers);
  EXPECT_LT(slivers, 200);
  // The double cone: through the apex along the axis stays inside (the apex is a single point).
  const Primitive dc = MakeDoubleCone({0, 0, -1}, {0, 0, 1}, 1);
  ASSERT_EQ(CountSpans(dc, Ray{{0, 0, -3}, {0, 0, 1}}, s), 1);
  EXPECT_NEAR(s[0].in.t, 2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 4, 1e-15);
}

TEST(SpecialRays, TinyHugeDenormalAndZeroDirections) {
  const Primitive prims[] = {MakeBox({-1, -1, -1}, {1, 1, 1}), MakeSphere({0, 0, 0}, 1),
                             MakeCylinder({0, 0, -1}, {0, 0, 1}, 1), MakeCone({0, 0, -1}, 1, {0, 0, 1}, 0),
                             MakePolygon({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})};
  const Vec3 o(0.1, 0.2, -5);
  const Vec3 dir = glm::normalize(Vec3(0.01, -0.02, 1));
  for (const Primitive& p : prims) {
    SCOPED_TRACE(fmt::format("primitive {} of box, sphere, cylinder, cone, polygon", &p - prims));
    SpanList ref, s;
    p.Intersect(Ray{o, dir}, 0, kInf, ref);
    ASSERT_EQ(ref.size(), 1);
    // The same ray with |d| scaled by 2^±1000, 1e±300, 1e-310 (subnormal): t scales, distances agree.
    for (const double k : {0x1p-1000, 1e-300, 1e-310, 1e-320, 1e300, 0x1p1000}) {
      SCOPED_TRACE(fmt::format("|d| scale {}", k));
      s.clear();
      p.Intersect(Ray{o, dir * k}, 0, kInf, s);
      const bool representable = std::isfinite(ref[0].out.t / k) && std::isnormal(dir.z * k);
      if (!representable) {
        for (const Span& x : s) EXPECT_TRUE(std::isfinite(x.in.t));
        continue;
      }
      ASSERT_EQ(s.size(), 1);
      EXPECT_NEAR(s[0].in.t * k, ref[0].in.t, 1e-13 * ref[0].in.t);
      EXPECT_NEAR(s[0].out.t * k, ref[0].out.t, 1e-13 * ref[0].out.t);
    }
    // Subnormal components beside normal ones behave like zeros.
    s.clear();
    p.Intersect(Ray{o, Vec3(4e-320, -1e-310, 1)}, 0, kInf, s);
    SpanList z;
    p.Intersect(Ray{o, Vec3(0, 0, 1)}, 0, kInf, z);
    ASSERT_EQ(s.size(), z.size());
    for (int i = 0; i < s.size(); ++i) EXPECT_NEAR(s[i].in.t, z[i].in.t, 1e-14);
    // A zero direction: the whole window from inside a solid, nothing from outside; NaN/inf: nothing.
    s.clear();
    p.Intersect(Ray{{0.1, 0.2, -0.3}, Vec3(0.0)}, 0, 7, s);
    if (p.kind == PrimitiveKind::kPolygon) {
      EXPECT_EQ(s.size(), 0);
    } else {
      ASSERT_EQ(s.size(), 1);
      EXPECT_EQ(s[0].in.prim, kClipped);
      EXPECT_EQ(s[0].out.prim, kClipped);
      EXPECT_EQ(s[0].in.t, 0);
      EXPECT_EQ(s[0].out.t, 7);
    }
    s.clear();
    p.Intersect(Ray{o, Vec3(0.0)}, 0, kInf, s);
    EXPECT_EQ(s.size(), 0);
    for (const Vec3 bad : {Vec3(std::nan(""), 0, 1), Vec3(kInf, 0, 1), Vec3(0, -kInf, 0)}) {
      s.clear();
      p.Intersect(Ray{o, bad}, 0, kInf, s);
      EXPECT_EQ(s.size(), 0);
    }
  }
}

// STRESS_DEBUG="kind prim ray" prints both answers for one ray (kind 100 + i: near-degenerate case i).
TEST(PrimitiveStressDebug, OneRay) {
  const char* env = std::getenv("STRESS_DEBUG");
  if (!env) GTEST_SKIP();
  int kind = 0, i = 0, ray = 0;
  std::sscanf(env, "%d %d %d", &kind, &i, &ray);  // kind ≥ 100: near-degenerate case kind − 100
  const std::uint64_t seed = kind >= 100 ? DegenerateSeed(kind - 100, i)
                                         : kSeed ^ (static_cast<std::uint64_t>(kind) << 40) ^
                                               static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL;
  Rng rng(seed);
  Case cs;
  if (kind >= 100)
    MakeDegenerate(kind - 100, cs, rng);
  else
    cs = MakeCase(static_cast<Kind>(kind), rng);
  Place(cs, rng);
  Ray r{};
  int type = 0;
  for (int k = 0; k <= ray; ++k) r = DrawRay(cs, rng, type);
  SpanList es;
  cs.prim.Intersect(r, 0.0, kInf, es);
  const L3 ol = Mul(cs.Linv, ToL(r.o) - cs.T), dl = Mul(cs.Linv, ToL(r.d));
  const auto rs = cs.ref.Spans(ol, dl);
  std::printf("type %d s %.3g |T| %.3g\n", type, cs.s, cs.tMag);
  for (const Span& x : es)
    std::printf("etalon: [%.17g (%d,%d), %.17g (%d,%d)]\n", x.in.t, x.in.prim, x.in.surf, x.out.t, x.out.prim,
                x.out.surf);
  for (const RSpan& x : rs) std::printf("ref:    [%.20Lg (%d), %.20Lg (%d)]\n", x.in.t, x.in.surf, x.out.t, x.out.surf);
  if (cs.prim.kind == PrimitiveKind::kQuadric) {
    const Quadric& q = cs.prim.quadric;
    const Vec3 x0 = q.Local(r.o), dl2 = q.frame * r.d;
    const double tc = -glm::dot(x0, dl2) / glm::dot(dl2, dl2);
    const Vec3 xc = x0 + tc * dl2;
    const Vec3 Axb = q.A * xc + q.b;
    const double a = glm::dot(dl2, q.A * dl2), b = glm::dot(dl2, Axb), c = glm::dot(xc, Axb) + glm::dot(q.b, xc) + q.c;
    std::printf("etalon quadric: x0 %.6g %.6g %.6g  tc %.17g xc %.6g %.6g %.6g  a %.6g b %.6g c %.6g disc %.6g\n", x0.x,
                x0.y, x0.z, tc, xc.x, xc.y, xc.z, a, b, c, b * b - a * c);
    const double tv = -b / a;
    const double size = cs.prim.bounds.IsBounded() ? MaxAbsComponent(cs.prim.bounds.Diagonal()) : 0.0;
    std::printf("vertex step: |tv| |d| %.6g reach %.6g (origin %.6g size %.6g)\n", std::fabs(tv) * MaxAbsComponent(r.d),
                MaxAbsComponent(r.o - q.origin) + size, MaxAbsComponent(r.o - q.origin), size);
    const L3 xr = ol + (Dot(cs.ref.anchor - ol, dl) / Dot(dl, dl)) * dl;
    LD qa, qb, qc;
    cs.ref.Along(xr, dl, qa, qb, qc);
    std::printf("ref: xc-anchor %.6Lg %.6Lg %.6Lg a %.6Lg b %.6Lg c %.6Lg disc %.6Lg\n", (xr - cs.ref.anchor).x,
                (xr - cs.ref.anchor).y, (xr - cs.ref.anchor).z, qa, qb, qc, qb * qb - qa * qc);
  }
  std::printf("local ray o %.10Lg %.10Lg %.10Lg d %.10Lg %.10Lg %.10Lg\n", ol.x, ol.y, ol.z, dl.x, dl.y, dl.z);
  if (cs.ref.polygon) {
    const LD t = -ol.z / dl.z;
    std::printf("ref crossing t %.17Lg at %.17Lg %.17Lg\n", t, ol.x + t * dl.x, ol.y + t * dl.y);
  }
  for (const L3& v : cs.ref.poly) std::printf("vertex %.17Lg %.17Lg %.17Lg\n", v.x, v.y, v.z);
  if (!es.empty()) {
    const Vec3 hp = r.At(es[0].in.t);
    const L3 hl = Mul(cs.Linv, ToL(hp) - cs.T);
    std::printf("etalon hit local %.17Lg %.17Lg %.17Lg support %.3g\n", hl.x, hl.y, hl.z, cs.prim.support.Eval(hp));
    for (const Plane& e : cs.prim.planes) std::printf("  edge plane %.6g\n", e.Eval(hp));
  }
  for (size_t k = 0; k < cs.ref.planes.size(); ++k) {
    const auto& pl = cs.ref.planes[k];
    std::printf("plane %zu: ref num %.6Lg den %.6Lg t %.20Lg | etalon num %.6g den %.6g\n", k,
                Dot(pl.first, ol) + pl.second, Dot(pl.first, dl), -(Dot(pl.first, ol) + pl.second) / Dot(pl.first, dl),
                cs.prim.planes[k].Eval(r.o), glm::dot(cs.prim.planes[k].n, r.d));
  }
}

}  // namespace
}  // namespace etalon
