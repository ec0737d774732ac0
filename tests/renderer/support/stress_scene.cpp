// The scene-level stress tests' common setup (stress_scene.h).
#include "renderer/support/stress_scene.h"

#include <cmath>
#include <cstdint>
#include <utility>

namespace etalon::stress {

Vec3 SunDirection(double azDeg, double elDeg) {
  const double A = Radians(azDeg), h = Radians(elDeg);
  return {std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h)};
}

Model MakeModel(std::vector<Primitive> prims, CsgOp op, const Material& mat) {
  Model m;
  m.name = "test";
  m.materials.push_back(mat);
  CsgNode root;
  root.op = op;
  for (size_t i = 0; i < prims.size(); ++i) {
    prims[i].index = static_cast<std::int32_t>(i);
    prims[i].material = 0;
    CsgNode leaf;
    leaf.op = CsgOp::kPrimitive;
    leaf.prim = static_cast<std::int32_t>(i);
    m.nodes.push_back(leaf);
    root.children.push_back(static_cast<std::int32_t>(i));
  }
  m.primitives = std::move(prims);
  if (m.primitives.size() == 1) {
    m.root = 0;
  } else {
    m.nodes.push_back(root);
    m.root = static_cast<std::int32_t>(m.nodes.size()) - 1;
  }
  FinalizeBounds(m);
  return m;
}

void FinalizeBounds(Model& m) {
  CsgTree probe(m.nodes, m.root);
  probe.Finalize(m.primitives);
  m.bounds = probe.bounds();
}

}  // namespace etalon::stress
