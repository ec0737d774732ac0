#include "etalon/renderer/patch.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "etalon/core/error.h"
#include "etalon/core/limits.h"

namespace etalon {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

using Mat4x4 = std::array<std::array<double, 4>, 4>;

// K = M_B⁻¹ M_form, derived from the book's matrices (§3.4.4) so that S M_B (K G Kᵀ) M_Bᵀ Tᵀ = S M G Mᵀ Tᵀ:
// for a Hermite curve (P(0), P(1), P′(0), P′(1)) the Bézier points are P(0), P(0) + P′(0)/3, P(1) − P′(1)/3,
// P(1); a uniform cubic B-spline segment on (P0…P3) has the Bézier points (P0 + 4P1 + P2)/6, (4P1 + 2P2)/6,
// (2P1 + 4P2)/6, (P1 + 4P2 + P3)/6. EvalForm evaluates the book's form directly, and a test compares.
constexpr Mat4x4 kHermiteToBezier = {{{1, 0, 0, 0}, {1, 0, 1.0 / 3, 0}, {0, 1, 0, -1.0 / 3}, {0, 1, 0, 0}}};
constexpr Mat4x4 kBSplineToBezier = {{{1.0 / 6, 4.0 / 6, 1.0 / 6, 0},
                                      {0, 4.0 / 6, 2.0 / 6, 0},
                                      {0, 2.0 / 6, 4.0 / 6, 0},
                                      {0, 1.0 / 6, 4.0 / 6, 1.0 / 6}}};

// The book's basis matrices M_B, M_h, M_S.
constexpr Mat4x4 kMB = {{{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0}}};
constexpr Mat4x4 kMH = {{{2, -2, 1, 1}, {-3, 3, -2, -1}, {0, 0, 1, 0}, {1, 0, 0, 0}}};
constexpr Mat4x4 kMS = {{{-1.0 / 6, 3.0 / 6, -3.0 / 6, 1.0 / 6},
                         {3.0 / 6, -6.0 / 6, 3.0 / 6, 0},
                         {-3.0 / 6, 0, 3.0 / 6, 0},
                         {1.0 / 6, 4.0 / 6, 1.0 / 6, 0}}};

// Bernstein cubics and their derivatives at u.
inline void Bernstein(double u, double b[4], double db[4]) {
  const double v = 1.0 - u;
  b[0] = v * v * v;
  b[1] = 3.0 * u * v * v;
  b[2] = 3.0 * u * u * v;
  b[3] = u * u * u;
  db[0] = -3.0 * v * v;
  db[1] = 3.0 * v * v - 6.0 * u * v;
  db[2] = 6.0 * u * v - 3.0 * u * u;
  db[3] = 3.0 * u * u;
}

// de Casteljau split of a cubic at u into [0, u] and [u, 1].
void Split(const Vec3 c[4], double u, Vec3 left[4], Vec3 right[4]) {
  const Vec3 a = glm::mix(c[0], c[1], u), b = glm::mix(c[1], c[2], u), d = glm::mix(c[2], c[3], u);
  const Vec3 e = glm::mix(a, b, u), f = glm::mix(b, d, u);
  const Vec3 g = glm::mix(e, f, u);
  left[0] = c[0], left[1] = a, left[2] = e, left[3] = g;
  right[0] = g, right[1] = f, right[2] = d, right[3] = c[3];
}

// The control points of the cubic's part [a, b].
void SubCurve(const Vec3 c[4], double a, double b, Vec3 out[4]) {
  Vec3 l[4], r[4];
  if (b < 1.0)
    Split(c, b, l, r);
  else
    std::copy(c, c + 4, l);
  if (a > 0.0)
    Split(l, a / b, r, out);
  else
    std::copy(l, l + 4, out);
}

// 8-point Gauss–Legendre on [0, 1].
constexpr double kGaussX[8] = {0.019855071751231856, 0.10166676129318664, 0.2372337950418355, 0.4082826787521751,
                               0.5917173212478249,   0.7627662049581645,  0.8983332387068134, 0.9801449282487681};
constexpr double kGaussW[8] = {0.050614268145188129, 0.11119051722668724, 0.15685332293894364, 0.18134189168918099,
                               0.18134189168918099,  0.15685332293894364, 0.11119051722668724, 0.050614268145188129};

// The last hits of this thread, the seeds of the normal's parameter search (the renderer asks for the
// normal of a hit it has just found).
struct HitCache {
  struct Entry {
    const void* surface = nullptr;
    int patch = -1;
    double s = 0, t = 0;
    Vec3 p{0.0};
  };
  static constexpr int kSize = 16;
  Entry e[kSize];
  int next = 0;
  void Put(const void* surf, int patch, double s, double t, const Vec3& p) {
    e[next] = {surf, patch, s, t, p};
    next = (next + 1) % kSize;
  }
};
HitCache& Cache() {
  thread_local HitCache c;
  return c;
}

}  // namespace

PatchStats& ThreadPatchStats() {
  thread_local PatchStats s;
  return s;
}

PatchGrid ToBezier(PatchForm form, const PatchGrid& g) {
  if (form == PatchForm::kBezier) return g;
  const Mat4x4& k = form == PatchForm::kHermite ? kHermiteToBezier : kBSplineToBezier;
  PatchGrid tmp{}, out{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Vec3 v(0.0);
      for (int a = 0; a < 4; ++a)
        v += k[static_cast<size_t>(i)][static_cast<size_t>(a)] * g[static_cast<size_t>(a)][static_cast<size_t>(j)];
      tmp[static_cast<size_t>(i)][static_cast<size_t>(j)] = v;
    }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Vec3 v(0.0);
      for (int b = 0; b < 4; ++b)
        v += tmp[static_cast<size_t>(i)][static_cast<size_t>(b)] * k[static_cast<size_t>(j)][static_cast<size_t>(b)];
      out[static_cast<size_t>(i)][static_cast<size_t>(j)] = v;
    }
  return out;
}

Vec3 EvalForm(PatchForm form, const PatchGrid& g, double s, double t) {
  const Mat4x4& m = form == PatchForm::kBezier ? kMB : form == PatchForm::kHermite ? kMH : kMS;
  const double S[4] = {s * s * s, s * s, s, 1.0}, T[4] = {t * t * t, t * t, t, 1.0};
  double sm[4] = {0, 0, 0, 0}, tm[4] = {0, 0, 0, 0};  // S M and T M (so that X = (S M) G (T M)ᵀ)
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      sm[j] += S[i] * m[static_cast<size_t>(i)][static_cast<size_t>(j)];
      tm[j] += T[i] * m[static_cast<size_t>(i)][static_cast<size_t>(j)];
    }
  Vec3 x(0.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) x += sm[i] * tm[j] * g[static_cast<size_t>(i)][static_cast<size_t>(j)];
  return x;
}

PatchPoint EvalBezier(const PatchGrid& b, double s, double t) {
  double bs[4], dbs[4], bt[4], dbt[4];
  Bernstein(s, bs, dbs);
  Bernstein(t, bt, dbt);
  PatchPoint r{Vec3(0.0), Vec3(0.0), Vec3(0.0)};
  for (int i = 0; i < 4; ++i) {
    Vec3 row(0.0), drow(0.0);
    for (int j = 0; j < 4; ++j) {
      row += bt[j] * b[static_cast<size_t>(i)][static_cast<size_t>(j)];
      drow += dbt[j] * b[static_cast<size_t>(i)][static_cast<size_t>(j)];
    }
    r.p += bs[i] * row;
    r.ps += dbs[i] * row;
    r.pt += bs[i] * drow;
  }
  return r;
}

PatchGrid SubPatch(const PatchGrid& b, double s0, double s1, double t0, double t1) {
  PatchGrid tmp{}, out{};
  for (int j = 0; j < 4; ++j) {  // along s, column by column
    Vec3 c[4], o[4];
    for (int i = 0; i < 4; ++i) c[i] = b[static_cast<size_t>(i)][static_cast<size_t>(j)];
    SubCurve(c, s0, s1, o);
    for (int i = 0; i < 4; ++i) tmp[static_cast<size_t>(i)][static_cast<size_t>(j)] = o[i];
  }
  for (int i = 0; i < 4; ++i) {  // along t, row by row
    Vec3 o[4];
    SubCurve(tmp[static_cast<size_t>(i)].data(), t0, t1, o);
    for (int j = 0; j < 4; ++j) out[static_cast<size_t>(i)][static_cast<size_t>(j)] = o[j];
  }
  return out;
}

PatchSurface::PatchSurface(std::vector<PatchGrid> bezier, bool closed) : patches_(std::move(bezier)), closed_(closed) {
  if (patches_.empty()) throw InputError("", "", "a bicubic patch surface needs at least one patch");
  if (patches_.size() > static_cast<size_t>(kMaxPatchesPerSurface))
    throw InputError("", "", fmt::format("too many patches in one surface (at most {})", kMaxPatchesPerSurface));
  Build();
}

void PatchSurface::Build() {
  bounds_ = Bounds3{};
  for (const PatchGrid& g : patches_)
    for (const auto& row : g)
      for (const Vec3& p : row) {
        if (!IsFinite(p)) throw InputError("", "", "a bicubic patch control point is not finite");
        bounds_.Extend(p);
      }
  const double diag = glm::length(bounds_.Diagonal());
  const double coordMax = std::max(MaxAbsComponent(bounds_.lo), MaxAbsComponent(bounds_.hi));
  if (!(diag > 1e-9 * coordMax) || !(diag > 0.0))
    throw InputError("", "", "the bicubic patch surface is degenerate (all its control points coincide)");
  scale_ = diag;
  // Subdivision rounds control points by a few ulp of the coordinates: the leaf boxes are widened by that.
  const double pad = 16.0 * kEps * (coordMax + scale_);

  // Area (degeneracy) and signed volume (orientation) by Gauss–Legendre quadrature, about the box centre.
  const Vec3 c = bounds_.Center();
  double volume = 0.0;
  for (size_t k = 0; k < patches_.size(); ++k) {
    double area = 0.0;
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b) {
        const PatchPoint pp = EvalBezier(patches_[k], kGaussX[a], kGaussX[b]);
        const Vec3 n = glm::cross(pp.ps, pp.pt);
        const double w = kGaussW[a] * kGaussW[b];
        area += w * glm::length(n);
        volume += w * glm::dot(pp.p - c, n) / 3.0;
      }
    if (!(area > 1e-12 * scale_ * scale_) || !std::isfinite(area))
      throw InputError("", "", fmt::format("bicubic patch {} is degenerate (zero area)", k));
  }
  orientation_ = closed_ && volume < 0.0 ? -1 : 1;

  // Leaves: sub-patches split until their control net is nearly bilinear (Newton then starts close to the
  // root: a nearly flat sub-patch has at most one crossing of a ray that enters its box, away from
  // grazing), at least 4×4 per patch, at most 64×64.
  leaves_.clear();
  struct Item {
    double s0, s1, t0, t1;
    int depth;
  };
  for (size_t k = 0; k < patches_.size(); ++k) {
    std::vector<Item> stack{{0, 1, 0, 1, 0}};
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const PatchGrid sub = SubPatch(patches_[k], it.s0, it.s1, it.t0, it.t1);
      Bounds3 box;
      for (const auto& row : sub)
        for (const Vec3& p : row) box.Extend(p);
      double dev = 0.0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const double u = i / 3.0, v = j / 3.0;
          const Vec3 bil = (1 - u) * ((1 - v) * sub[0][0] + v * sub[0][3]) + u * ((1 - v) * sub[3][0] + v * sub[3][3]);
          dev = std::max(dev, glm::length(sub[static_cast<size_t>(i)][static_cast<size_t>(j)] - bil));
        }
      const double size = glm::length(box.Diagonal());
      if (it.depth < 2 || (it.depth < 6 && dev > 0.02 * size)) {
        const double sm = 0.5 * (it.s0 + it.s1), tm = 0.5 * (it.t0 + it.t1);
        stack.push_back({it.s0, sm, it.t0, tm, it.depth + 1});
        stack.push_back({sm, it.s1, it.t0, tm, it.depth + 1});
        stack.push_back({it.s0, sm, tm, it.t1, it.depth + 1});
        stack.push_back({sm, it.s1, tm, it.t1, it.depth + 1});
        continue;
      }
      const Vec3 ln = glm::cross(sub[3][3] - sub[0][0], sub[0][3] - sub[3][0]);  // the corner diagonals' normal
      const double lnLen = glm::length(ln);
      leaves_.push_back({box.Expanded(pad), static_cast<std::int32_t>(k), it.s0, it.s1, it.t0, it.t1,
                         lnLen > 0.0 ? ln / lnLen : Vec3(0.0), dev / std::max(size, 1e-300)});
    }
  }
  std::vector<Bounds3> boxes;
  boxes.reserve(leaves_.size());
  for (const Leaf& l : leaves_) boxes.push_back(l.box);
  bvh_.Build(boxes, 2);
}

bool PatchSurface::Newton(const PatchGrid& b, const Ray& ray, const Vec3& n1, const Vec3& n2, double& s, double& t,
                          double tol) const {
  // The ray as the intersection of the planes n_k·(X − o) = 0 (n1, n2 ⊥ d): two equations in (s, t), the
  // book's three in (s, t, γ) with γ eliminated; γ = (P − o)·d / d·d afterwards.
  PatchStats& st = ThreadPatchStats();
  ++st.seeds;
  for (int it = 0; it < 24; ++it) {
    const PatchPoint pp = EvalBezier(b, s, t);
    const Vec3 r = pp.p - ray.o;
    const double f1 = glm::dot(n1, r), f2 = glm::dot(n2, r);
    if (std::fabs(f1) <= tol && std::fabs(f2) <= tol) {
      ++st.converged;
      return true;
    }
    const double a = glm::dot(n1, pp.ps), bb = glm::dot(n1, pp.pt), c = glm::dot(n2, pp.ps), d = glm::dot(n2, pp.pt);
    const double det = a * d - bb * c;
    if (!(std::fabs(det) > 1e-300) || !std::isfinite(det)) break;
    const double ds = (-f1 * d + f2 * bb) / det, dt = (-a * f2 + c * f1) / det;
    s += ds;
    t += dt;
    if (!(s > -0.5 && s < 1.5 && t > -0.5 && t < 1.5)) break;  // diverged (or NaN)
  }
  ++st.failed;
  return false;
}

void PatchSurface::Hits(const Ray& ray, double t0, double t1, std::vector<PatchHit>& out) const {
  out.clear();
  if (!IsFinite(ray.o) || !IsFinite(ray.d)) return;
  const double dd = glm::dot(ray.d, ray.d);
  if (!(dd > 0.0) || !std::isfinite(dd)) return;
  const Vec3 du = ray.d / std::sqrt(dd);
  const Vec3 n1 = AnyPerpendicular(du);
  const Vec3 n2 = glm::normalize(glm::cross(du, n1));
  const double coordMax = std::max({MaxAbsComponent(bounds_.lo), MaxAbsComponent(bounds_.hi), MaxAbsComponent(ray.o)});
  // |F| can be driven to the rounding of P − o: a few ulp of the coordinates.
  const double tol = 64.0 * kEps * (coordMax + scale_);
  const double domainPad = 1e-9;
  const RayInv ri(ray);
  double tMax = t1;
  HitCache& cache = Cache();
  bvh_.Traverse(ri, t0, tMax, [&](std::int32_t item, double&) {
    const Leaf& leaf = leaves_[static_cast<size_t>(item)];
    double a = t0, b = t1;
    if (!ClipToBox(leaf.box, ri, a, b)) return true;
    const PatchGrid& g = patches_[static_cast<size_t>(leaf.patch)];
    const double ws = leaf.s1 - leaf.s0, wt = leaf.t1 - leaf.t0;
    // Seeds: the sub-patch's centre, then its quarter points (a start that runs off is retried nearby).
    const double seeds[5][2] = {{0.5, 0.5}, {0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
    for (const auto& sd : seeds) {
      double s = leaf.s0 + sd[0] * ws, t = leaf.t0 + sd[1] * wt;
      if (!Newton(g, ray, n1, n2, s, t, tol)) continue;
      if (!(s >= -domainPad && s <= 1 + domainPad && t >= -domainPad && t <= 1 + domainPad)) continue;
      s = std::clamp(s, 0.0, 1.0);
      t = std::clamp(t, 0.0, 1.0);
      const Vec3 p = EvalBezier(g, s, t).p;
      const double gamma = glm::dot(p - ray.o, ray.d) / dd;
      if (gamma >= t0 && gamma <= t1) {
        out.push_back({gamma, leaf.patch, s, t});
        cache.Put(this, leaf.patch, s, t, p);
      }
      // A root in this sub-patch found: a second one would need the ray to cross the nearly flat sub-patch
      // twice, which needs it to run nearly along it (|cos| of its angle to the sub-patch's plane below
      // ~4× the relative flatness deviation). Grazing rays try every seed.
      if (s >= leaf.s0 - domainPad && s <= leaf.s1 + domainPad && t >= leaf.t0 - domainPad &&
          t <= leaf.t1 + domainPad && std::fabs(glm::dot(leaf.normal, du)) > 4.0 * leaf.flatness + 0.05)
        break;
    }
    return true;
  });
  if (out.size() < 2) return;
  std::sort(out.begin(), out.end(), [](const PatchHit& x, const PatchHit& y) {
    if (x.t != y.t) return x.t < y.t;
    if (x.patch != y.patch) return x.patch < y.patch;
    return x.s != y.s ? x.s < y.s : x.u < y.u;
  });
  // The same point found from neighbouring sub-patches, or on a seam from both patches: one hit.
  const double merge = 1e-9 * scale_ + tol;
  size_t m = 1;
  for (size_t i = 1; i < out.size(); ++i) {
    const PatchHit& prev = out[m - 1];
    const Vec3 pa = EvalBezier(patches_[static_cast<size_t>(prev.patch)], prev.s, prev.u).p;
    const Vec3 pb = EvalBezier(patches_[static_cast<size_t>(out[i].patch)], out[i].s, out[i].u).p;
    if (glm::length(pa - pb) <= merge) continue;
    out[m++] = out[i];
  }
  out.resize(m);
}

void PatchSurface::Intersect(const Ray& ray, double t0, double t1, std::int32_t prim, SpanList& out) const {
  thread_local std::vector<PatchHit> hits;
  auto end = [&](const PatchHit& h, std::uint8_t thin) {
    return SpanEnd{h.t, prim, static_cast<std::int16_t>(h.patch), 0, thin};
  };
  if (!closed_) {
    Hits(ray, t0, t1, hits);
    for (const PatchHit& h : hits) out.push_back(Span{end(h, 1), end(h, 1)});
    return;
  }
  // A closed surface: the crossings along the whole line alternate out → in → out.
  Hits(ray, -kSpanInf, kSpanInf, hits);
  const SpanEnd lo{t0, kClipped, 0, 0, 0}, hi{t1, kClipped, 0, 0, 0};
  auto emit = [&](const SpanEnd& a, const SpanEnd& b) {
    if (b.t < t0 || a.t > t1) return;
    const SpanEnd ea = a.t < t0 ? lo : a, eb = b.t > t1 ? hi : b;
    if (ea.t < eb.t) out.push_back(Span{ea, eb});
  };
  if (hits.size() % 2 == 0) {
    for (size_t i = 0; i + 1 < hits.size(); i += 2) emit(end(hits[i], 0), end(hits[i + 1], 0));
    return;
  }
  // An odd count (a tangent or grazing crossing counted once): decide each crossing by the normal.
  bool inside = false;
  SpanEnd start{-kSpanInf, kClipped, 0, 0, 0};
  for (const PatchHit& h : hits) {
    const PatchPoint pp = EvalBezier(patches_[static_cast<size_t>(h.patch)], h.s, h.u);
    const bool entering = orientation_ * glm::dot(glm::cross(pp.ps, pp.pt), ray.d) < 0.0;
    if (entering && !inside) {
      start = end(h, 0);
      inside = true;
    } else if (!entering) {
      emit(inside ? start : SpanEnd{-kSpanInf, kClipped, 0, 0, 0}, end(h, 0));
      inside = false;
    }
  }
  if (inside) emit(start, SpanEnd{kSpanInf, kClipped, 0, 0, 0});
}

bool PatchSurface::Closest(int k, const Vec3& p, double& s, double& t) const {
  const PatchGrid& g = patches_[static_cast<size_t>(k)];
  // Start from the nearest of a 9×9 grid of parameters, then Gauss–Newton on |P(s, t) − p|², clamped.
  double best = kInf;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      const double d = glm::length(EvalBezier(g, i / 8.0, j / 8.0).p - p);
      if (d < best) best = d, s = i / 8.0, t = j / 8.0;
    }
  for (int it = 0; it < 30; ++it) {
    const PatchPoint pp = EvalBezier(g, s, t);
    const Vec3 r = pp.p - p;
    const double a = glm::dot(pp.ps, pp.ps), b = glm::dot(pp.ps, pp.pt), c = glm::dot(pp.pt, pp.pt);
    const double gs = glm::dot(pp.ps, r), gt = glm::dot(pp.pt, r);
    const double det = a * c - b * b;
    if (!(det > 0.0)) break;
    const double ds = -(c * gs - b * gt) / det, dt = -(a * gt - b * gs) / det;
    const double ns = std::clamp(s + ds, 0.0, 1.0), nt = std::clamp(t + dt, 0.0, 1.0);
    const bool done = std::fabs(ns - s) + std::fabs(nt - t) < 1e-15;
    s = ns;
    t = nt;
    if (done) break;
  }
  return true;
}

Vec3 PatchSurface::Normal(int k, const Vec3& p) const {
  double s = 0.5, t = 0.5;
  bool found = false;
  const HitCache& cache = Cache();
  const double near = 1e-9 * scale_ + 64.0 * kEps * (MaxAbsComponent(p) + scale_);
  for (const HitCache::Entry& e : cache.e)
    if (e.surface == this && e.patch == k && glm::length(e.p - p) <= near) {
      s = e.s, t = e.t, found = true;
      break;
    }
  if (!found) Closest(k, p, s, t);
  const PatchGrid& g = patches_[static_cast<size_t>(k)];
  const PatchPoint at = EvalBezier(g, s, t);
  Vec3 n = glm::cross(at.ps, at.pt);
  // A singular point (a collapsed edge: ∂P/∂s or ∂P/∂t vanishes): the normal of a point just inside.
  for (double h = 1e-7; !(glm::length(n) > 1e-30 * scale_ * scale_) && h < 0.2; h *= 10.0) {
    const PatchPoint q = EvalBezier(g, s + (s < 0.5 ? h : -h), t + (t < 0.5 ? h : -h));
    n = glm::cross(q.ps, q.pt);
  }
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return Vec3(0, 0, 1);
  return (static_cast<double>(orientation_) / len) * n;
}

int PatchSurface::Classify(const Vec3& p, double tol) const {
  if (!closed_) {
    for (int k = 0; k < size(); ++k) {
      double s, t;
      Closest(k, p, s, t);
      if (glm::length(EvalBezier(patches_[static_cast<size_t>(k)], s, t).p - p) <= tol) return 0;
    }
    return -1;
  }
  // Parity of the crossings of a ray from p in a fixed direction that no model is likely to align with.
  const Ray ray{p, glm::normalize(Vec3(0.5773502691896258, 0.5773812691896257, 0.5772902691896251))};
  std::vector<PatchHit> hits;
  Hits(ray, -kSpanInf, kSpanInf, hits);
  int ahead = 0;
  for (const PatchHit& h : hits) {
    if (std::fabs(h.t) <= tol) return 0;
    if (h.t > 0) ++ahead;
  }
  return ahead % 2 == 1 ? 1 : -1;
}

PatchSurface PatchSurface::Transformed(const Mat3& L, const Vec3& t) const {
  std::vector<PatchGrid> moved = patches_;
  for (PatchGrid& g : moved)
    for (auto& row : g)
      for (Vec3& p : row) p = L * p + t;
  return PatchSurface(std::move(moved), closed_);
}

}  // namespace etalon
