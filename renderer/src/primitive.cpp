#include "etalon/renderer/primitive.h"

#include <cmath>
#include <limits>

namespace etalon {

namespace {

// True for the first non-zero component positive: exactly one of n and −n.
inline bool PositiveSide(const Vec3& n) {
  return n.x > 0.0 || (n.x == 0.0 && (n.y > 0.0 || (n.y == 0.0 && n.z > 0.0)));
}

}  // namespace

int SolveQuadratic(double a, double b, double c, double& t0, double& t1) {
  // D = b² − a c, with the product's rounding error recovered by an FMA (Kahan) so that nearly
  // tangent rays get the sign of D right.
  const double w = a * c;
  const double e = std::fma(-a, c, w);
  const double disc = std::fma(b, b, -w) + e;
  if (!(disc > 0.0)) return 0;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  // q ≠ 0 here because |q| ≥ √D > 0.
  double r0 = q / a;
  double r1 = c / q;
  if (a == 0.0) r0 = r1;  // linear case: the single root c/q = −c/(2b)
  if (r0 > r1) std::swap(r0, r1);
  t0 = r0;
  t1 = r1;
  return a == 0.0 ? 1 : 2;
}

Plane TransformPlane(const Plane& pl, const Affine& w) {
  const Mat3 invT = glm::transpose(glm::inverse(w.L));
  Vec3 n = invT * pl.n;
  double d = pl.d - glm::dot(n, w.t);
  const double len = glm::length(n);
  return {n / len, d / len};
}

Quadric TransformQuadric(const Quadric& q, const Affine& w) {
  // f'(p') = f(W⁻¹p'): x = frame·(W⁻¹p' − origin) = frame·L⁻¹·(p' − W origin). A, b, c are untouched.
  Quadric r = q;
  r.frame = q.frame * glm::inverse(w.L);
  r.origin = w.Apply(q.origin);
  return r;
}

void Primitive::Intersect(const Ray& rayIn, double t0, double t1, SpanList& out) const {
  // Directions far from unit length are rescaled by a power of two (exact: every t scales back exactly)
  // so that the squares of d in the quadric neither underflow nor overflow. Rays of the renderer are unit.
  if (!IsFinite(rayIn.d) || !IsFinite(rayIn.o)) return;  // NaN or infinite: no ray (NaN would pass every test)
  if (kind == PrimitiveKind::kPatch) {
    patch->Intersect(rayIn, t0, t1, index, out);
    return;
  }
  const double dMax = MaxAbsComponent(rayIn.d);
  if (dMax > 0.0 && !(dMax >= 0x1p-200 && dMax <= 0x1p200)) {
    const int e = std::ilogb(dMax);
    const Ray scaled{rayIn.o, Vec3(std::ldexp(rayIn.d.x, -e), std::ldexp(rayIn.d.y, -e), std::ldexp(rayIn.d.z, -e))};
    SpanList tmp;
    IntersectScaled(scaled, std::ldexp(t0, e), std::ldexp(t1, e), tmp);
    // Back to the caller's t; a hit beyond the largest double (only with an infinite window) is dropped.
    for (Span s : tmp) {
      s.in.t = s.in.prim == kClipped ? t0 : std::ldexp(s.in.t, -e);
      s.out.t = s.out.prim == kClipped ? t1 : std::ldexp(s.out.t, -e);
      if (std::isfinite(s.in.t) && !std::isnan(s.out.t)) out.push_back(s);
    }
    return;
  }
  IntersectScaled(rayIn, t0, t1, out);
}

namespace {

// A ray through a polygon (a thin sheet): a one-point span where it crosses the plane inside the edges.
void IntersectPolygon(const Primitive& prim, const Ray& ray, double t0, double t1, SpanList& out) {
  const double denom = glm::dot(prim.support.n, ray.d);
  if (denom == 0.0) return;  // parallel to, or lying in, the polygon's plane: a miss
  const double t = -prim.support.Eval(ray.o) / denom;
  if (!(t >= t0 && t <= t1)) return;
  const Vec3 p = ray.At(t);
  for (const Plane& e : prim.planes)
    if (e.Eval(p) < 0.0) return;
  const SpanEnd end{t, prim.index, 0, 0, 1};
  out.push_back(Span{end, end});
}

// Clips [t0, t1] by the bounding planes: entering where f increases along the ray, leaving where it
// decreases. False when nothing is left; else the ends (kClipped where the window bounds them).
bool ClipByPlanes(const Primitive& prim, const Ray& ray, double t0, double t1, SpanEnd& planeIn, SpanEnd& planeOut) {
  double lo = t0, hi = t1;
  std::int32_t inPrim = kClipped, outPrim = kClipped;
  std::int16_t inSurf = 0, outSurf = 0;
  const int nPlanes = static_cast<int>(prim.planes.size());
  for (int k = 0; k < nPlanes; ++k) {
    const Plane& pl = prim.planes[static_cast<size_t>(k)];
    const double denom = glm::dot(pl.n, ray.d);
    const double num = pl.Eval(ray.o);
    if (denom == 0.0) {
      // Parallel to the plane: inside or outside it all along. Lying exactly in it, a tie-break on the
      // normal's direction puts the ray in exactly one of two complementary half-spaces (the rule that
      // keeps rasterised triangles from sharing pixels): a ray in the shared face plane of two cubes
      // unioned face to face then hits one of them instead of passing between both (a see-through crack
      // along that line of pixels), and A ∩ B of two abutting solids still shows no phantom face.
      if (num < 0.0 || (num == 0.0 && !PositiveSide(pl.n))) return false;
      continue;
    }
    const double t = -num / denom;
    if (denom > 0.0) {
      if (t > lo) {
        lo = t;
        inPrim = prim.index;
        inSurf = static_cast<std::int16_t>(k);
      }
    } else {
      if (t < hi) {
        hi = t;
        outPrim = prim.index;
        outSurf = static_cast<std::int16_t>(k);
      }
    }
    if (!(lo < hi)) return false;
  }
  planeIn = SpanEnd{lo, inPrim, inSurf, 0, 0};
  planeOut = SpanEnd{hi, outPrim, outSurf, 0, 0};
  return true;
}

// The quadric along a ray: q(tq + s) = a s² + 2 b s + c.
struct QuadricAlongRay {
  double tq, a, b, c;
};

// The quadric along the ray (§3.4.3), in its own frame, expanded about a point of the ray near the surface
// rather than about the ray origin. About a far-away origin (a camera at distance D from a part of size r)
// c would cancel ~D²/r² of its digits (Haines et al., "Precision improvements for ray/sphere intersection",
// Ray Tracing Gems, 2019). First the point closest to the quadric's origin (never farther than the ray
// origin); then, when b² − ac still cancels, the vertex of q along the ray (b = 0 there, c = −disc/a): for
// an anisotropic quadric (a flat ellipsoid, a long thin cylinder, a needle cone) the Euclidean closest
// point can be far from where q is small, and b² − ac would lose ~(size/thickness)² of its digits.
QuadricAlongRay ExpandAlongRay(const Primitive& prim, const Ray& ray) {
  const Quadric& quadric = prim.quadric;
  const Vec3 x0 = quadric.Local(ray.o);
  const Vec3 dl = quadric.frame * ray.d;
  const double dd = glm::dot(dl, dl);
  double tq = dd > 0.0 ? -glm::dot(x0, dl) / dd : 0.0;
  Vec3 xq = x0 + tq * dl;
  const double a = glm::dot(dl, quadric.A * dl);
  Vec3 Axb = quadric.A * xq + quadric.b;
  double b = glm::dot(dl, Axb);
  double c = glm::dot(xq, Axb) + glm::dot(quadric.b, xq) + quadric.c;
  if (a != 0.0 && 16.0 * std::fabs(b * b - a * c) < b * b + std::fabs(a * c)) {
    // b² − ac cancels: re-expand about the vertex, if it lies within the primitive's box size of the
    // closest point (world units; rounding there is then no worse). A far vertex (a ≈ 0: a ray along a
    // cylinder's axis or a cone's generator) would cancel the near root instead.
    const double tv = -b / a;
    const double size = prim.bounds.IsBounded() ? MaxAbsComponent(prim.bounds.Diagonal()) : 0.0;
    const Vec3 closeOffset = ray.o + tq * ray.d - quadric.origin;
    if (MaxAbsComponent(closeOffset + tv * ray.d) <= MaxAbsComponent(closeOffset) + size) {
      xq += tv * dl;
      tq += tv;
      Axb = quadric.A * xq + quadric.b;
      b = glm::dot(dl, Axb);
      c = glm::dot(xq, Axb) + glm::dot(quadric.b, xq) + quadric.c;
    }
  }
  return {tq, a, b, c};
}

// The inside-spans of the quadric along the ray within the planes' span [planeIn, planeOut].
void QuadricSpans(const Primitive& prim, const QuadricAlongRay& q, const SpanEnd& planeIn, const SpanEnd& planeOut,
                  SpanList& out) {
  const double lo = planeIn.t, hi = planeOut.t;
  const double tq = q.tq, a = q.a, b = q.b, c = q.c;
  const auto qs = static_cast<std::int16_t>(prim.QuadricSurface());
  auto emit = [&](double sIn, bool quadIn, double sOut, bool quadOut) {
    SpanEnd in = planeIn, outEnd = planeOut;
    if (quadIn && sIn > lo) in = SpanEnd{sIn, prim.index, qs, 0, 0};
    if (quadOut && sOut < hi) outEnd = SpanEnd{sOut, prim.index, qs, 0, 0};
    if (in.t < outEnd.t) out.push_back(Span{in, outEnd});
  };

  if (a == 0.0) {
    // q is linear (a ray along a cylinder's axis or a cone's generator). Handled before the quadratic
    // formula: with b subnormal, b² − ac underflows to 0 and would read as "no crossing".
    if (b == 0.0) {
      if (c > 0.0) emit(0, false, 0, false);
      return;
    }
    const double r = tq - c / (2.0 * b);  // may be ±inf: emit() then keeps the plane ends
    if (b > 0.0)
      emit(r, true, 0, false);
    else
      emit(0, false, r, true);
    return;
  }
  double r0 = 0, r1 = 0;
  int n = SolveQuadratic(a, b, c, r0, r1);
  r0 += tq;
  r1 += tq;
  // Two roots closer than the resolution of t are a double root: a tangent (a < 0: a miss) or a ray
  // through a cone's apex (a > 0: inside on both sides), not a sliver span or a sliver gap.
  if (n == 2 && !(r1 - r0 > 4.0 * std::numeric_limits<double>::epsilon() * std::fmax(std::fabs(r0), std::fabs(r1))))
    n = 0;
  if (n == 0) {
    // No crossing: q keeps the sign of a along the whole ray.
    if (a > 0.0) emit(0, false, 0, false);
    return;
  }
  if (a < 0.0) {
    emit(r0, true, r1, true);  // inside between the roots (ellipsoid-like)
  } else {
    emit(0, false, r0, true);  // inside outside the roots (two nappes, hyperboloid-like)
    emit(r1, true, 0, false);
  }
}

}  // namespace

void Primitive::IntersectScaled(const Ray& ray, double t0, double t1, SpanList& out) const {
  if (kind == PrimitiveKind::kPolygon) {
    IntersectPolygon(*this, ray, t0, t1, out);
    return;
  }
  SpanEnd planeIn{}, planeOut{};
  if (!ClipByPlanes(*this, ray, t0, t1, planeIn, planeOut)) return;
  if (kind == PrimitiveKind::kPolyhedron) {
    out.push_back(Span{planeIn, planeOut});
    return;
  }
  QuadricSpans(*this, ExpandAlongRay(*this, ray), planeIn, planeOut, out);
}

Vec3 Primitive::OutwardNormal(int surf, const Vec3& p) const {
  if (kind == PrimitiveKind::kPolygon) return support.n;
  if (kind == PrimitiveKind::kPatch) return patch->Normal(surf, p);
  if (surf < static_cast<int>(planes.size())) return -planes[static_cast<size_t>(surf)].n;
  const Vec3 g = quadric.Gradient(p);
  const double len = glm::length(g);
  if (!(len > 0.0) || !std::isfinite(len)) return Vec3(0, 0, 1);  // apex of a cone: any direction
  return -g / len;
}

int Primitive::Classify(const Vec3& p, double tol) const {
  if (kind == PrimitiveKind::kPatch) return patch->Classify(p, tol);
  if (kind == PrimitiveKind::kPolygon) {
    if (std::fabs(support.Eval(p)) > tol) return -1;
    for (const Plane& e : planes)
      if (e.Eval(p) < -tol) return -1;
    return 0;
  }
  double minF = kInf;
  for (const Plane& pl : planes) minF = std::fmin(minF, pl.Eval(p));
  if (kind == PrimitiveKind::kQuadric) {
    const double f = quadric.Eval(p);
    const double g = glm::length(quadric.Gradient(p));
    // f/|∇f| is the first-order distance to the surface; at a singular point (cone apex) use f's sign.
    const double dist = g > 0.0 ? f / g : (f > 0.0 ? kInf : (f < 0.0 ? -kInf : 0.0));
    minF = std::fmin(minF, dist);
  }
  if (minF > tol) return 1;
  if (minF < -tol) return -1;
  return 0;
}

void Primitive::Transform(const Affine& w) {
  if (kind == PrimitiveKind::kPatch) {
    // §3.4.4: the control points move with the surface (Bézier patches are affine invariant).
    patch = std::make_shared<const PatchSurface>(patch->Transformed(w.L, w.t));
    bounds = patch->bounds();
    return;
  }
  for (Plane& pl : planes) pl = TransformPlane(pl, w);
  if (kind == PrimitiveKind::kQuadric) quadric = TransformQuadric(quadric, w);
  if (kind == PrimitiveKind::kPolygon) support = TransformPlane(support, w);
  if (bounds.IsBounded()) {
    Bounds3 b;
    for (int i = 0; i < 8; ++i) b.Extend(w.Apply(bounds.Corner(i)));
    bounds = b;
  } else {
    bounds = Bounds3::Infinite();
  }
  ComputeBounds(bounds);
}

std::vector<Vec3> PolytopeVertices(const std::vector<Plane>& planes, double tol) {
  std::vector<Vec3> verts;
  const size_t n = planes.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      for (size_t k = j + 1; k < n; ++k) {
        const Vec3 &a = planes[i].n, &b = planes[j].n, &c = planes[k].n;
        const Vec3 bc = glm::cross(b, c);
        const double det = glm::dot(a, bc);
        if (std::fabs(det) < 1e-12) continue;
        // Cramer's rule for n·p = −d over the three planes.
        const Vec3 p = (-planes[i].d * bc - planes[j].d * glm::cross(c, a) - planes[k].d * glm::cross(a, b)) / det;
        bool inside = true;
        for (const Plane& pl : planes)
          if (pl.Eval(p) < -tol) {
            inside = false;
            break;
          }
        if (!inside) continue;
        bool dup = false;
        for (const Vec3& v : verts)
          if (glm::length(v - p) <= tol) {
            dup = true;
            break;
          }
        if (!dup) verts.push_back(p);
      }
  return verts;
}

void Primitive::ComputeBounds(const std::optional<Bounds3>& hint) {
  Bounds3 b = hint ? *hint : Bounds3::Infinite();
  if (kind == PrimitiveKind::kPatch) {
    bounds = etalon::Intersect(b, patch->bounds());  // the control points' box (convex hull property)
    return;
  }
  if (kind != PrimitiveKind::kPolygon && planes.size() >= 4) {
    double scale = 1.0;
    for (const Plane& pl : planes) scale = std::fmax(scale, std::fabs(pl.d));
    const std::vector<Vec3> v = PolytopeVertices(planes, 1e-9 * scale);
    if (v.size() >= 4) {
      Bounds3 pb;
      for (const Vec3& p : v) pb.Extend(p);
      b = etalon::Intersect(b, pb);
    }
  }
  if (kind == PrimitiveKind::kQuadric) {
    // Ellipsoid (A negative definite): the box is exact, from the extremal points of the quadric. In the
    // quadric's frame (x − xc)ᵀM(x − xc) ≤ s; with p = origin + G x (G = frame⁻¹) the half-extent along
    // world axis i is √(s (G M⁻¹ Gᵀ)_ii).
    const Mat3 M = -quadric.A;
    const double m00 = M[0][0], d2 = M[0][0] * M[1][1] - M[0][1] * M[1][0], d3 = glm::determinant(M);
    if (m00 > 0 && d2 > 0 && d3 > 0) {
      const Mat3 Minv = glm::inverse(M);
      // A nearly singular M (a paraboloid or cylinder whose rounded coefficients happen to be definite)
      // describes a huge ellipsoid whose box the inverse cannot resolve: keep the box only when the
      // inverse is accurate (residual ‖M M⁻¹ − I‖) and s does not cancel, and widen it by that error.
      const Mat3 R = M * Minv - Mat3(1.0);
      double res = 0.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) res = std::fmax(res, std::fabs(R[i][j]));
      const Vec3 xc = Minv * quadric.b;  // = −A⁻¹b
      const double s = quadric.c + glm::dot(quadric.b, xc);
      const double sErr =
          8.0 * std::numeric_limits<double>::epsilon() * (std::fabs(quadric.c) + std::fabs(glm::dot(quadric.b, xc)));
      if (s > 0 && res < 1e-6 && sErr < 1e-6 * s) {
        const Mat3 G = glm::inverse(quadric.frame);
        const Mat3 S = G * Minv * glm::transpose(G);
        const double widen = 1.0 + 3.0 * res + sErr / s + 16.0 * std::numeric_limits<double>::epsilon();
        const Vec3 half = widen * Vec3(std::sqrt(s * S[0][0]), std::sqrt(s * S[1][1]), std::sqrt(s * S[2][2]));
        const Vec3 center = quadric.origin + G * xc;
        b = etalon::Intersect(b, Bounds3{center - half, center + half});
      }
    }
  }
  bounds = b;
}

}  // namespace etalon
