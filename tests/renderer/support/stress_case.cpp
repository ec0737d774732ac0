// Random and near-degenerate test primitives of the primitive stress tests (stress_case.h).
#include "renderer/support/stress_case.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "etalon/renderer/shapes.h"

namespace etalon::stress {
namespace {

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

}  // namespace

L3 RandomPerp(Rng& rng, const L3& n) {
  const L3 u = AnyPerp(n), v = Unit(Cross(n, u));
  const double phi = static_cast<double>(rng.U(0, 2 * 3.14159265358979323846L));
  return static_cast<LD>(std::cos(phi)) * u + static_cast<LD>(std::sin(phi)) * v;
}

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

std::uint64_t KindSeed(Kind kind, int i) {
  return kSeed ^ (static_cast<std::uint64_t>(kind) << 40) ^ static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL;
}

const char* DegenerateName(int which) {
  static const char* const names[kDegenerateCount] = {"ellipsoid radii 1, 1, 1e-6", "cylinder r 1e-6, length 1e3",
                                                      "cone half-angle 1e-9",       "frustum r 1 -> 1 - 1e-12",
                                                      "hyperboloid waist 1e-6",     "1e-12 x sphere + noise"};
  return names[which];
}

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

}  // namespace etalon::stress
