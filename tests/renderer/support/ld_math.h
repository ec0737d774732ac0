// Long-double vector algebra for the stress tests' reference solvers: the reference never touches glm or
// etalon's math, so that it cannot share a bug with the code it checks. Only the conversions at the edge
// (ToL, ToD, FromGlm, ToGlm) see etalon's types.
#pragma once

#include <cmath>
#include <limits>

#include "etalon/core/math.h"

namespace etalon::stress {

using LD = long double;

inline constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2.22e-16: the unit of the error bounds

struct L3 {
  LD x = 0, y = 0, z = 0;
  LD operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  LD& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};
inline L3 operator+(const L3& a, const L3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline L3 operator-(const L3& a, const L3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline L3 operator-(const L3& a) { return {-a.x, -a.y, -a.z}; }
inline L3 operator*(LD s, const L3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline L3 operator/(const L3& a, LD s) { return {a.x / s, a.y / s, a.z / s}; }
inline LD Dot(const L3& a, const L3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline L3 Cross(const L3& a, const L3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline LD Norm(const L3& a) { return std::sqrt(Dot(a, a)); }
inline L3 Unit(const L3& a) { return a / Norm(a); }
inline L3 ToL(const Vec3& v) { return {v.x, v.y, v.z}; }
inline Vec3 ToD(const L3& v) { return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)}; }
// A unit vector perpendicular to n.
inline L3 AnyPerp(const L3& n) {
  const L3 a = std::fabs(n.x) < 0.9L * Norm(n) ? L3{1, 0, 0} : L3{0, 1, 0};
  return Unit(Cross(n, a));
}

struct M3 {
  LD m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // row-major
};
inline L3 Mul(const M3& a, const L3& v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z, a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}
inline M3 Mul(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
  return r;
}
inline M3 Transpose(const M3& a) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
  return r;
}
inline LD Det(const M3& a) {
  return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1]) -
         a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0]) +
         a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}
inline M3 Inverse(const M3& a) {
  M3 r;
  const LD det = Det(a);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      r.m[i][j] = (a.m[i1][j1] * a.m[i2][j2] - a.m[i1][j2] * a.m[i2][j1]) / det;
    }
  return r;
}
inline M3 FromGlm(const Mat3& g) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = g[j][i];  // glm is column-major: g[col][row]
  return r;
}
inline Mat3 ToGlm(const M3& a) {
  Mat3 g;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g[j][i] = static_cast<double>(a.m[i][j]);
  return g;
}

}  // namespace etalon::stress
