// Random primitives and models for the scene-level NaN/inf sweep (random_scene.h).
#include "renderer/support/random_scene.h"

#include <array>
#include <cmath>
#include <exception>
#include <functional>
#include <vector>

#include "etalon/renderer/shapes.h"
#include "renderer/support/stress_scene.h"

namespace etalon::stress {

Primitive RandomPrimitive(SceneRng& r) {
  for (;;) {
    try {
      const Vec3 c = r.V(1.5) + Vec3(0, 0, 1.5);
      const Vec3 ax = r.Unit();
      const double h = r.U(0.2, 1.2), rad = r.U(0.1, 1);
      Primitive p;
      switch (r.I(11)) {
        case 0:
          p = MakeBox(c - Vec3(r.U(0.1, 1), r.U(0.1, 1), r.U(0.1, 1)), c + Vec3(r.U(0.1, 1), r.U(0.1, 1), r.U(0.1, 1)));
          break;
        case 1:
          p = MakeSphere(c, rad);
          break;
        case 2:
          p = MakeEllipsoid(c, {r.U(0.05, 1), r.U(0.05, 1), r.U(1e-4, 1)});
          break;
        case 3:
          p = MakeCylinder(c - h * ax, c + h * ax, rad);
          break;
        case 4:
          p = MakeCone(c - h * ax, rad, c + h * ax, r.U(0, 1) < 0.5 ? 0.0 : r.U(0.01, 1));
          break;
        case 5:
          p = MakeDoubleCone(c - h * ax, c + h * ax, rad);
          break;
        case 6: {
          std::vector<std::array<double, 4>> pl;
          for (int k = 0; k < 4 + r.I(6); ++k) {
            const Vec3 n = r.Unit();
            pl.push_back({-n.x, -n.y, -n.z, glm::dot(n, c) + r.U(0.2, 1)});
          }
          for (int a = 0; a < 3; ++a)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
              Vec3 n(0.0);
              n[a] = sgn;
              pl.push_back({-n.x, -n.y, -n.z, glm::dot(n, c) + 1.2});
            }
          p = MakePolyhedron(pl);
          break;
        }
        case 7:
          p = MakeQuadric({-1, -1, 1, 0, 0, 0, 0, 0, 0, r.U(0, 1) < 0.3 ? 1e-12 : 0.3}, {{0, 0, 1, 1}, {0, 0, -1, 1}});
          break;
        case 8:
          p = MakeQuadric({-1, -1, 0, 0, 0, 0, 0, 0, 0.5, 0}, {{0, 0, -1, 1}});
          break;
        case 9:
          p = MakeQuadric({-1, -1, 1, 0, 0, 0, 0, 0, 0, -0.1}, {{0, 0, 1, 1}, {0, 0, -1, 1}});
          break;
        default: {
          std::vector<Vec3> v;
          const int n = 3 + r.I(5);
          const Vec3 u = AnyPerpendicular(ax), w = glm::cross(ax, u);
          for (int k = 0; k < n; ++k) {
            const double phi = 2 * kPi * k / n;
            v.push_back(c + rad * (std::cos(phi) * u + std::sin(phi) * w));
          }
          p = MakePolygon(v);
        }
      }
      // A random affine placement (rotation, anisotropic scale, sometimes a mirror), as model transforms do.
      Affine w;
      const Vec3 ra = r.Unit();
      const double ang = r.U(0, 2 * kPi);
      const Mat3 R = RotationAbout(ra, ang);
      Mat3 S(1.0);
      for (int a = 0; a < 3; ++a) S[a][a] = r.U(0.3, 2) * (r.U() < 0.1 ? -1 : 1);
      w.L = R * S;
      w.t = r.V(1);
      p.Transform(w);
      return p;
    } catch (const std::exception&) {
      continue;  // a degenerate random draw: draw again
    }
  }
}

Model RandomModel(SceneRng& r) {
  Model m;
  m.name = "random";
  Material mat;
  mat.albedo = Rgb(r.U(0, 1), r.U(0, 1), r.U(0, 1));
  if (r.U() < 0.5) {
    mat.specular = r.U(0, 1);
    mat.shininess = r.U(1, 200);
  }
  if (r.U() < 0.3) {
    mat.retro = r.U(0, 1);
    mat.retroExponent = r.U(0.5, 50);
  }
  m.materials.push_back(mat);
  // A random tree of depth ≤ 3.
  std::function<std::int32_t(int)> node = [&](int depth) -> std::int32_t {
    CsgNode n;
    if (depth >= 3 || r.U() < 0.35) {
      Primitive p = RandomPrimitive(r);
      p.index = static_cast<std::int32_t>(m.primitives.size());
      p.material = 0;
      m.primitives.push_back(p);
      n.op = CsgOp::kPrimitive;
      n.prim = p.index;
    } else {
      const int k = r.I(10);
      n.op = k < 4 ? CsgOp::kUnion : (k < 6 ? CsgOp::kIntersection : (k < 9 ? CsgOp::kDifference : CsgOp::kComplement));
      const int nc = n.op == CsgOp::kComplement ? 1 : 2 + r.I(n.op == CsgOp::kUnion ? 6 : 2);
      for (int c = 0; c < nc; ++c) n.children.push_back(node(depth + 1));
    }
    m.nodes.push_back(n);
    return static_cast<std::int32_t>(m.nodes.size()) - 1;
  };
  m.root = node(0);
  FinalizeBounds(m);
  return m;
}

}  // namespace etalon::stress
