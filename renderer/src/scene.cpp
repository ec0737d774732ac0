#include "etalon/renderer/scene.h"

#include <cmath>

namespace etalon {

Affine PlacementTransform(const Vec3& position, double azimuth_deg) {
  const double a = Radians(azimuth_deg);
  const double c = std::cos(a), s = std::sin(a);
  Affine w;
  // Counter-clockwise about +Z (right-handed): x' = c x − s y, y' = s x + c y. glm is column-major.
  w.L = Mat3(Vec3(c, s, 0), Vec3(-s, c, 0), Vec3(0, 0, 1));
  w.t = position;
  return w;
}

int Scene::AddObject(const Model& model, const Vec3& position, double azimuth_deg) {
  const int objectIndex = static_cast<int>(objects_.size());
  const auto primBase = static_cast<std::int32_t>(primitives_.size());
  const auto matBase = static_cast<std::int32_t>(materials_.size());
  for (size_t i = 0; i < model.materials.size(); ++i) {
    materials_.push_back(model.materials[i]);
    materialTextures_.push_back(i < model.textures.size() ? model.textures[i] : nullptr);
    hasTextures_ = hasTextures_ || materialTextures_.back() != nullptr;
  }
  const Affine w = PlacementTransform(position, azimuth_deg);
  for (const Primitive& p : model.primitives) {
    Primitive q = p;
    q.Transform(w);
    q.index = primBase + p.index;
    q.material = matBase + p.material;
    primitives_.push_back(q);
    primObject_.push_back(objectIndex);
  }
  std::vector<CsgNode> nodes = model.nodes;
  for (CsgNode& n : nodes)
    if (n.op == CsgOp::kPrimitive) n.prim += primBase;
  SceneObject obj;
  obj.name = model.name;
  obj.position = position;
  obj.azimuth_deg = azimuth_deg;
  obj.csg = CsgTree(std::move(nodes), model.root);
  obj.csg.Finalize(primitives_);
  obj.bounds = obj.csg.bounds();
  objects_.push_back(std::move(obj));
  return objectIndex;
}

void Scene::Finalize() {
  Bounds3 b;
  b.Extend(camera.position());
  for (const SceneObject& o : objects_)
    if (o.bounds.IsBounded()) b.Extend(o.bounds);
  if (ground) b.Extend(Vec3(camera.position().x, camera.position().y, ground->height));
  extent_ = std::fmax(glm::length(b.Diagonal()), 1e-6);
  const double coord = std::fmax(MaxAbsComponent(b.lo), MaxAbsComponent(b.hi));
  joinGap_ = 1e-9 * extent_ + 1e-12 * coord;
  if (ground) {
    if (groundMaterial_ < 0) {
      groundMaterial_ = static_cast<int>(materials_.size());
      materials_.push_back(ground->material);
      materialTextures_.push_back(ground->texture);
    } else {
      materials_[static_cast<size_t>(groundMaterial_)] = ground->material;
      materialTextures_[static_cast<size_t>(groundMaterial_)] = ground->texture;
    }
  }
  hasTextures_ = false;
  for (const auto& t : materialTextures_) hasTextures_ = hasTextures_ || t != nullptr;
}

}  // namespace etalon
