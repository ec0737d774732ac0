// The ray comparison of the primitive stress tests (ray_comparison.h).
#include "renderer/support/ray_comparison.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace etalon::stress {
namespace {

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

}  // namespace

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
  return RunCases(
      KindName(kind), [kind](Case& cs, Rng& rng) { cs = MakeCase(kind, rng); }, nPrims, raysPerPrim, bnd,
      [kind](int i) { return KindSeed(kind, i); });
}

}  // namespace etalon::stress
