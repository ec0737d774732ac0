// The long-double reference of the primitive stress tests (reference_primitive.h).
#include "renderer/support/reference_primitive.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace etalon::stress {

const char* KindName(Kind k) {
  static const char* names[] = {
      "box",          "polyhedron", "sphere",      "ellipsoid",           "cylinder",
      "cone frustum", "cone apex",  "double cone", "hyperboloid 1 sheet", "hyperboloid 2 sheets",
      "paraboloid",   "polygon"};
  return names[static_cast<int>(k)];
}

void RefPrim::Along(const L3& o, const L3& d, LD& qa, LD& qb, LD& qc) const {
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

L3 RefPrim::Grad(const L3& x) const {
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

M3 RefPrim::Hessian() const {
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

L3 RefPrim::OutNormalLocal(int surf, const L3& x) const {
  if (polygon) return {0, 0, 1};
  if (surf < QuadSurf()) return -planes[static_cast<size_t>(surf)].first;
  return -Grad(x);
}

LD RefPrim::Eval(const L3& x) const {
  LD qa, qb, qc;
  Along(x, {0, 0, 0}, qa, qb, qc);
  return qc;
}

RSpans RefPrim::Spans(const L3& o, const L3& d) const {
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

}  // namespace etalon::stress
