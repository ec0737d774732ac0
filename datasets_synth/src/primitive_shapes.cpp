#include "primitive_shapes.h"

#include <cmath>

namespace etalon::synth {
namespace {

bool Near(double a, double b, double tol) { return std::fabs(a - b) <= tol; }

// The Cholesky factor L (M = L Lᵀ, lower triangular) of a symmetric matrix; nullopt when M is not positive
// definite.
std::optional<Mat3> Cholesky(const Mat3& M) {
  Mat3 L(0.0);  // glm is column-major: L[c][r]
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = M[j][i];
      for (int k = 0; k < j; ++k) s -= L[k][i] * L[k][j];
      if (i == j) {
        if (!(s > 0)) return std::nullopt;
        L[i][i] = std::sqrt(s);
      } else {
        L[j][i] = s / L[j][j];
      }
    }
  return L;
}

}  // namespace

WorldQuadric ToWorld(const Quadric& q) {
  const Mat3 Ft = glm::transpose(q.frame);
  return {Ft * q.A * q.frame, Ft * q.b, q.c, q.origin};
}

std::optional<AxisBox> AsAxisBox(const Primitive& p) {
  if (p.kind != PrimitiveKind::kPolyhedron || p.planes.size() != 6) return std::nullopt;
  AxisBox box{Vec3(kInf), Vec3(-kInf)};
  int seen = 0;
  for (const Plane& pl : p.planes) {
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (Near(std::fabs(pl.n[a]), 1.0, 1e-12) && Near(pl.n[(a + 1) % 3], 0, 1e-12) &&
          Near(pl.n[(a + 2) % 3], 0, 1e-12))
        axis = a;
    if (axis < 0) return std::nullopt;
    if (pl.n[axis] > 0) {  // p_a + d ≥ 0
      box.lo[axis] = -pl.d;
      seen |= 1 << (2 * axis);
    } else {  // −p_a + d ≥ 0
      box.hi[axis] = pl.d;
      seen |= 2 << (2 * axis);
    }
  }
  if (seen != 63) return std::nullopt;
  return box;
}

std::optional<SphereShape> AsSphere(const Primitive& p) {
  if (p.kind != PrimitiveKind::kQuadric || !p.planes.empty()) return std::nullopt;
  const WorldQuadric q = ToWorld(p.quadric);
  const Mat3& A = q.A;
  const double s = -A[0][0];
  if (!(s > 0)) return std::nullopt;
  const double tol = 1e-12 * s;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!Near(A[i][j], i == j ? -s : 0.0, tol)) return std::nullopt;
  // −s|x − b/s|² + |b|²/s + c.
  const double r2 = (glm::dot(q.b, q.b) / s + q.c) / s;
  if (!(r2 > 0)) return std::nullopt;
  return SphereShape{q.origin + q.b / s, std::sqrt(r2)};
}

std::optional<EllipsoidShape> AsEllipsoid(const Primitive& p) {
  if (p.kind != PrimitiveKind::kQuadric) return std::nullopt;
  // In the quadric's own frame: with M = −A = L Lᵀ, f = −(x − x₀)ᵀM(x − x₀) + k, x₀ = M⁻¹b, k = c + bᵀM⁻¹b;
  // inside ⇔ |Lᵀ(x − x₀)| ≤ √k, so x = x₀ + √k L⁻ᵀ u, and p = origin + frame⁻¹ x.
  const Quadric& q = p.quadric;
  const Mat3 M = -q.A;
  const auto L = Cholesky(M);
  if (!L) return std::nullopt;
  const Vec3 x0 = glm::inverse(M) * q.b;
  const double k = q.c + glm::dot(q.b, x0);
  if (!(k > 0)) return std::nullopt;
  const Mat3 frameInv = glm::inverse(q.frame);
  return EllipsoidShape{q.origin + frameInv * x0, frameInv * (std::sqrt(k) * glm::inverse(glm::transpose(*L)))};
}

std::optional<ConeFrustum> AsConeFrustum(const Primitive& p) {
  if (p.kind != PrimitiveKind::kQuadric || p.planes.size() != 2) return std::nullopt;
  const Plane& p1 = p.planes[0];
  const Plane& p2 = p.planes[1];
  const Vec3 a = p1.n;  // the axis, pointing from cap 1 into the solid
  if (glm::length(p2.n + a) > 1e-9) return std::nullopt;
  const WorldQuadric wq = ToWorld(p.quadric);
  const Mat3& A = wq.A;
  const double aMa = glm::dot(a, A * a);
  const double lambda = -0.5 * (A[0][0] + A[1][1] + A[2][2] - aMa);  // minus the perpendicular eigenvalue
  if (!(lambda > 0)) return std::nullopt;
  const Mat3 M = A / lambda;
  const double k2 = glm::dot(a, M * a);
  if (k2 < -1e-12) return std::nullopt;
  const Mat3 expect = (std::fmax(k2, 0.0) + 1.0) * glm::outerProduct(a, a) - Mat3(1.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!Near(M[i][j], expect[i][j], 1e-9)) return std::nullopt;
  // Linear term β = δ + ρk a with δ ⟂ a the axis offset from the quadric's origin; constant γ = ρ² − |δ|².
  const Vec3 beta = wq.b / lambda;
  const double gamma = wq.c / lambda;
  const double rhoK = glm::dot(beta, a);
  const Vec3 delta = beta - rhoK * a;
  const double rho2 = gamma + glm::dot(delta, delta);
  if (!(rho2 >= 0)) return std::nullopt;
  const double rho = std::sqrt(rho2);
  const double k = std::sqrt(std::fmax(k2, 0.0));
  const Vec3 q = wq.origin + delta;  // a point on the axis, radius ρ there
  const double s1 = -(glm::dot(p1.n, q) + p1.d);
  const double s2 = -(glm::dot(p2.n, q) + p2.d) / glm::dot(p2.n, a);
  if (!(s2 > s1)) return std::nullopt;
  double r0, r1;
  if (rho > 1e-9 * (std::fabs(s1) + std::fabs(s2) + 1.0)) {
    const double kk = rhoK / rho;  // the slope's sign
    if (!Near(std::fabs(kk), k, 1e-6 * (k + 1.0))) return std::nullopt;
    r0 = rho + kk * s1;
    r1 = rho + kk * s2;
  } else {
    // The apex is at q: pick the nappe that lies between the caps.
    r0 = k * s1;
    r1 = k * s2;
    if (r0 < 0 && r1 <= 0) {
      r0 = -r0;
      r1 = -r1;
    }
  }
  const double scale = std::fmax(std::fabs(r0), std::fabs(r1));
  if (r0 < -1e-9 * scale || r1 < -1e-9 * scale || !(scale > 0)) return std::nullopt;  // crosses the apex
  return ConeFrustum{q + s1 * a, q + s2 * a, std::fmax(r0, 0.0), std::fmax(r1, 0.0)};
}

}  // namespace etalon::synth
