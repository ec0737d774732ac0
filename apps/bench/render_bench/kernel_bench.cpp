#include "kernel_bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include "etalon/renderer/render.h"

namespace etalon::bench {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// --- Float vs double ray–primitive kernels ----------------------------------------------------------------
// The same clip-by-planes + quadratic kernel as Primitive::Intersect, templated on the scalar type, run on
// the same rays against the same (converted) primitives.

template <class T>
struct KVec {
  T x, y, z;
};
template <class T>
inline T Dot(const KVec<T>& a, const KVec<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
struct KPrim {
  bool quadric = false;
  std::vector<KVec<T>> n;  // planes
  std::vector<T> d;
  T A[3][3];
  KVec<T> b, o;
  T c;
};

template <class T>
KVec<T> Conv(const Vec3& v) {
  return {static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)};
}

// The quadric in world axes about its origin (a Quadric with its own frame is expanded: Fᵀ A F, Fᵀ b).
template <class Q>
void WorldQuadric(const Q& q, Mat3& A, Vec3& b) {
  if constexpr (requires { q.frame; }) {
    A = glm::transpose(q.frame) * q.A * q.frame;
    b = glm::transpose(q.frame) * q.b;
  } else {
    A = q.A;
    b = q.b;
  }
}

template <class T>
KPrim<T> Convert(const Primitive& p) {
  KPrim<T> k;
  Mat3 A;
  Vec3 b;
  WorldQuadric(p.quadric, A, b);
  k.quadric = p.kind == PrimitiveKind::kQuadric;
  for (const Plane& pl : p.planes) {
    k.n.push_back(Conv<T>(pl.n));
    k.d.push_back(static_cast<T>(pl.d));
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k.A[i][j] = static_cast<T>(A[j][i]);  // row i, column j
  k.b = Conv<T>(b);
  k.o = Conv<T>(p.quadric.origin);
  k.c = static_cast<T>(p.quadric.c);
  return k;
}

// Returns true with the entry parameter when the ray enters the primitive within [0, tMax].
template <class T>
inline bool KernelIntersect(const KPrim<T>& p, const KVec<T>& o, const KVec<T>& dir, T tMax, T& tHit) {
  T lo = 0, hi = tMax;
  const size_t np = p.n.size();
  for (size_t k = 0; k < np; ++k) {
    const T denom = Dot(p.n[k], dir);
    const T num = Dot(p.n[k], o) + p.d[k];
    if (denom == T(0)) {
      if (num <= T(0)) return false;
      continue;
    }
    const T t = -num / denom;
    if (denom > T(0))
      lo = t > lo ? t : lo;
    else
      hi = t < hi ? t : hi;
    if (!(lo < hi)) return false;
  }
  if (!p.quadric) {
    tHit = lo;
    return true;
  }
  const KVec<T> x0{o.x - p.o.x, o.y - p.o.y, o.z - p.o.z};
  const KVec<T> Ad{Dot(KVec<T>{p.A[0][0], p.A[0][1], p.A[0][2]}, dir),
                   Dot(KVec<T>{p.A[1][0], p.A[1][1], p.A[1][2]}, dir),
                   Dot(KVec<T>{p.A[2][0], p.A[2][1], p.A[2][2]}, dir)};
  const KVec<T> Ax{Dot(KVec<T>{p.A[0][0], p.A[0][1], p.A[0][2]}, x0) + p.b.x,
                   Dot(KVec<T>{p.A[1][0], p.A[1][1], p.A[1][2]}, x0) + p.b.y,
                   Dot(KVec<T>{p.A[2][0], p.A[2][1], p.A[2][2]}, x0) + p.b.z};
  const T a = Dot(dir, Ad), bb = Dot(dir, Ax), c = Dot(x0, Ax) + Dot(p.b, x0) + p.c;
  const T disc = bb * bb - a * c;
  if (!(disc > T(0))) return false;
  const T q = -(bb + std::copysign(std::sqrt(disc), bb));
  T r0 = q / a, r1 = c / q;
  if (r0 > r1) std::swap(r0, r1);
  if (a < T(0)) {  // inside between the roots
    lo = r0 > lo ? r0 : lo;
    hi = r1 < hi ? r1 : hi;
    if (!(lo < hi)) return false;
    tHit = lo;
    return true;
  }
  // Inside outside the roots: the first inside part of [lo, hi].
  if (lo < r0) {
    tHit = lo;
    return true;
  }
  if (r1 < hi) {
    tHit = std::max(lo, r1);
    return true;
  }
  return false;
}

struct KernelResult {
  double nsPerTest = 0;
  std::int64_t tests = 0, hits = 0;
  double checksum = 0;
};

template <class T>
KernelResult RunKernel(const std::vector<KPrim<T>>& prims, const std::vector<KVec<T>>& origins,
                       const std::vector<KVec<T>>& dirs, std::vector<T>* tOut, int repeat) {
  KernelResult r;
  const auto a = Clock::now();
  for (int rep = 0; rep < repeat; ++rep)
    for (size_t i = 0; i < dirs.size(); ++i)
      for (size_t k = 0; k < prims.size(); ++k) {
        T t = 0;
        ++r.tests;
        if (KernelIntersect(prims[k], origins[i], dirs[i], T(1e30), t)) {
          ++r.hits;
          r.checksum += static_cast<double>(t);
          if (tOut && rep == 0) (*tOut)[i * prims.size() + k] = t;
        } else if (tOut && rep == 0) {
          (*tOut)[i * prims.size() + k] = T(-1);
        }
      }
  r.nsPerTest = Ms(a, Clock::now()) * 1e6 / static_cast<double>(r.tests);
  return r;
}

}  // namespace

json KernelBenchmark(const Scene& scene, int raysPerSide, bool verbose) {
  json out = json::object();
  for (const bool quadrics : {false, true}) {
    for (const double offset : {0.0, 1e4}) {
      // The same scene moved by `offset` in x and y: its primitives and the camera rays.
      const Affine shift{Mat3(1.0), Vec3(offset, offset, 0)};
      std::vector<Primitive> prims;
      for (const Primitive& p : scene.primitives()) {
        if ((p.kind == PrimitiveKind::kQuadric) != quadrics || p.kind == PrimitiveKind::kPolygon) continue;
        Primitive q = p;
        q.Transform(shift);
        prims.push_back(q);
      }
      std::vector<KPrim<float>> pf;
      std::vector<KPrim<double>> pd;
      for (const Primitive& p : prims) {
        pf.push_back(Convert<float>(p));
        pd.push_back(Convert<double>(p));
      }
      std::vector<KVec<float>> of, df;
      std::vector<KVec<double>> od, dd;
      const Camera& cam = scene.camera;
      for (int i = 0; i < raysPerSide; ++i)
        for (int j = 0; j < raysPerSide; ++j) {
          const Ray r = cam.PrimaryRay((j + 0.5) * cam.width() / raysPerSide, (i + 0.5) * cam.height() / raysPerSide);
          const Vec3 o = r.o + shift.t;
          of.push_back(Conv<float>(o));
          df.push_back(Conv<float>(r.d));
          od.push_back(Conv<double>(o));
          dd.push_back(Conv<double>(r.d));
        }
      std::vector<float> tf(of.size() * pf.size());
      std::vector<double> td(od.size() * pd.size());
      RunKernel(pf, of, df, &tf, 1);  // warm-up and results
      RunKernel(pd, od, dd, &td, 1);
      const KernelResult rf = RunKernel<float>(pf, of, df, nullptr, 3);
      const KernelResult rd = RunKernel<double>(pd, od, dd, nullptr, 3);
      // Accuracy of the float kernel: hit/miss disagreements and the hit-distance error (metres).
      std::int64_t disagree = 0, both = 0;
      double maxErr = 0, sumErr = 0;
      for (size_t i = 0; i < td.size(); ++i) {
        const bool hf = tf[i] >= 0, hd = td[i] >= 0;
        if (hf != hd) ++disagree;
        if (hf && hd) {
          const double e = std::fabs(static_cast<double>(tf[i]) - td[i]);
          maxErr = std::max(maxErr, e);
          sumErr += e;
          ++both;
        }
      }
      const std::string key = fmt::format("{}_offset_{:g}", quadrics ? "quadric" : "polyhedron", offset);
      out[key] = {{"primitives", prims.size()},
                  {"rays", of.size()},
                  {"float_ns_per_test", rf.nsPerTest},
                  {"double_ns_per_test", rd.nsPerTest},
                  {"double_over_float", rd.nsPerTest / rf.nsPerTest},
                  {"float_hit_miss_disagreements", disagree},
                  {"float_mean_abs_t_error_m", both ? sumErr / static_cast<double>(both) : 0.0},
                  {"float_max_abs_t_error_m", maxErr},
                  {"checksum", rf.checksum + rd.checksum}};
      if (verbose)
        std::cout << fmt::format(
            "  kernels {:<10} offset {:>6g} m: float {:6.2f} ns/test, double {:6.2f} ns/test (double/float {:.3f}); "
            "float vs double: {} hit/miss flips of {}, t error mean {:.2e} m, max {:.2e} m\n",
            quadrics ? "quadric" : "polyhedron", offset, rf.nsPerTest, rd.nsPerTest, rd.nsPerTest / rf.nsPerTest,
            disagree, td.size(), both ? sumErr / static_cast<double>(both) : 0.0, maxErr);
    }
  }
  return out;
}

}  // namespace etalon::bench
