// Bicubic patches (§3.4.4): Hermite, Bézier and B-spline forms, the ray–patch intersection by Newton's
// method seeded from a hierarchy of sub-patch boxes, and the normal from the Jacobian (3.4.16).
//
// Every form is converted exactly to Bézier control points on input (a change of polynomial basis), so
// the kernels work on one form. A patch surface is a set of patches that is either a thin surface (each
// hit is a zero-thickness span, like a polygon) or, when `closed`, the boundary of a solid (the hits along
// the ray pair up into inside-spans), usable in CSG like any other primitive.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "etalon/core/math.h"
#include "etalon/renderer/bounds.h"
#include "etalon/renderer/bvh.h"
#include "etalon/renderer/span.h"

namespace etalon {

enum class PatchForm : std::uint8_t { kBezier, kHermite, kBSpline };

// The 16 geometric values of one patch, g[i][j] with i along s and j along t: the book's 4×4 matrices
// (P for Bézier and B-spline control points; Q for Hermite: rows (P(0,·), P(1,·), ∂P/∂s(0,·),
// ∂P/∂s(1,·)), columns (value at t = 0, at t = 1, ∂/∂t at 0, at 1)).
using PatchGrid = std::array<std::array<Vec3, 4>, 4>;

// The Bézier control points of the patch given in `form`: B = K G Kᵀ with K = M_B⁻¹ M_form (exact).
PatchGrid ToBezier(PatchForm form, const PatchGrid& g);

// The patch in the book's polynomial form X(s, t) = S M G Mᵀ Tᵀ, S = [s³ s² s 1] (3.4.15); for tests.
Vec3 EvalForm(PatchForm form, const PatchGrid& g, double s, double t);

struct PatchPoint {
  Vec3 p, ps, pt;  // the point and its partial derivatives ∂P/∂s, ∂P/∂t
};
PatchPoint EvalBezier(const PatchGrid& b, double s, double t);

// The Bézier control points of the part [s0, s1] × [t0, t1] of a patch (de Casteljau).
PatchGrid SubPatch(const PatchGrid& b, double s0, double s1, double t0, double t1);

struct PatchHit {
  double t;     // ray parameter γ
  int patch;    // patch index in the surface
  double s, u;  // patch parameters (s, t) of the hit
};

// Counters of the Newton search (per thread; the stress test reads them).
struct PatchStats {
  std::int64_t seeds = 0;      // Newton starts
  std::int64_t converged = 0;  // roots found inside their sub-patch
  std::int64_t failed = 0;     // starts that did not converge (divergence, singular Jacobian, iteration cap)
};
PatchStats& ThreadPatchStats();

class PatchSurface {
 public:
  // `bezier`: the patches' Bézier control points. Throws InputError for a degenerate (zero-area) patch.
  PatchSurface(std::vector<PatchGrid> bezier, bool closed);

  bool closed() const { return closed_; }
  int size() const { return static_cast<int>(patches_.size()); }
  const PatchGrid& patch(int k) const { return patches_[static_cast<size_t>(k)]; }
  const Bounds3& bounds() const { return bounds_; }
  // +1 when (3.4.16) N = ∂P/∂s × ∂P/∂t points out of the solid (or for a thin surface), −1 when it points in.
  int orientation() const { return orientation_; }

  // Every intersection with γ in [t0, t1], sorted by γ; a hit on a seam between patches is reported once.
  // `out` is cleared first.
  void Hits(const Ray& ray, double t0, double t1, std::vector<PatchHit>& out) const;

  // Spans of the ray within [t0, t1] in the Primitive::Intersect convention (`prim` stored in the ends).
  void Intersect(const Ray& ray, double t0, double t1, std::int32_t prim, SpanList& out) const;

  // The outward unit normal of patch `k` at (or nearest to) the point p.
  Vec3 Normal(int k, const Vec3& p) const;

  // φ of §3.2.4 for a closed surface; for a thin one 0 within `tol` of the surface, −1 elsewhere.
  int Classify(const Vec3& p, double tol) const;

  // The surface moved by p' = L p + t: the control points are moved (Bézier patches are affine invariant).
  PatchSurface Transformed(const Mat3& L, const Vec3& t) const;

 private:
  struct Leaf {
    Bounds3 box;
    std::int32_t patch;
    double s0, s1, t0, t1;  // parameter range
    Vec3 normal;            // unit normal of the sub-patch's corner quadrilateral
    double flatness;        // control-net deviation from bilinear / sub-patch size
  };
  void Build();
  bool Newton(const PatchGrid& b, const Ray& ray, const Vec3& n1, const Vec3& n2, double& s, double& t,
              double tol) const;
  bool Closest(int k, const Vec3& p, double& s, double& t) const;

  std::vector<PatchGrid> patches_;
  std::vector<Leaf> leaves_;
  Bvh bvh_;  // over the leaves
  Bounds3 bounds_;
  double scale_ = 1;  // the surface's size (box diagonal), the scale of the distance tolerances
  bool closed_ = false;
  int orientation_ = 1;
};

}  // namespace etalon
