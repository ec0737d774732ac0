// A scene: camera, lights, ground and placed objects, with the primitives baked into the world frame.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "etalon/renderer/camera.h"
#include "etalon/renderer/camera_physics.h"
#include "etalon/renderer/clouds.h"
#include "etalon/renderer/csg.h"
#include "etalon/renderer/lighting.h"
#include "etalon/renderer/material.h"

namespace etalon {

struct Texture;  // texture.h

// One candidate object type: its CSG solid in model coordinates (origin = placement point on the ground).
struct Model {
  std::string name;
  double symmetry_deg = 360;                             // azimuth period (360: none, 0: a body of revolution)
  std::vector<Primitive> primitives;                     // model frame; Primitive::index and ::material are local
  std::vector<Material> materials;                       // materials[0] is the model's default
  std::vector<std::shared_ptr<const Texture>> textures;  // per material (null or absent: untextured)
  std::vector<CsgNode> nodes;
  std::int32_t root = -1;
  Bounds3 bounds;  // model-frame box of the solid
  // Where it came from, so that a scene writer (scene_writer.h) can say it again: `file` the model file it
  // was loaded from (absolute, lexically normal; empty when it was inline in a scene file), `source` the
  // model object as parsed (compact JSON) with its name made explicit and texture image names resolved to
  // absolute paths. The compiled values above cannot be turned back into the CSG language.
  std::string file;
  std::string source;
};

struct Ground {
  double height = 0.0;
  Material material;                       // albedo of the ground plane
  std::shared_ptr<const Texture> texture;  // ground.texture (world X/Y), replaces the albedo where set
};

struct SceneObject {
  std::string name;
  CsgTree csg;
  Vec3 position{0.0};
  double azimuth_deg = 0;
  Bounds3 bounds;
};

struct RenderSettings {
  bool shadows = true;
  int samplesPerPixel = 1;
  double exposure = 0;  // display scale: 0 = automatic (a white surface facing the sun and sky maps to 1)
  std::optional<ResponseCurve> response;  // render.response: the display curve of .png/.tif output (absent: sRGB)
  // The ray tree of mirror/transparent surfaces (§3.5, docs/optics.md): at most `maxDepth` generations of
  // secondary rays; a branch whose weight falls below `minWeight` is not traced.
  int maxDepth = 5;
  double minWeight = 1.0 / 255.0;
};

class Scene {
 public:
  Camera camera;
  Lighting lighting;
  std::optional<Ground> ground = Ground{};
  RenderSettings settings;
  std::optional<CameraOptics> optics;  // camera.optics: output image irradiance / exposure (1.7.4)
  std::vector<Cloud> clouds;           // cumulus clouds (§6.5.2): not objects, no id

  // Places a model: rotate by azimuth about +Z (counter-clockwise seen from above), then translate.
  // Returns the object's index (its id image value is index + 2).
  int AddObject(const Model& model, const Vec3& position, double azimuth_deg);

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  // Primitive index → object index.
  int ObjectOfPrimitive(std::int32_t prim) const { return primObject_[static_cast<size_t>(prim)]; }

  // The scene's length scale (box diagonal of objects and camera) and its largest coordinate magnitude:
  // together they set the tolerances below.
  double extent() const { return extent_; }
  // Spans closer than this are joined (coincident faces); see SpanUnion.
  double joinGap() const { return joinGap_; }
  // Shadow-ray origin offset along the normal at p: 1e-9·extent + 1e-10·|p|∞ (well above the double
  // rounding of a hit point, ~1e-15 of the coordinates, and far below any modelled detail).
  double OffsetAt(const Vec3& p) const { return 1e-9 * extent_ + 1e-10 * MaxAbsComponent(p); }

  // The texture of material i (nullptr: none; see texture.h ApplyTexture), and whether any material has one.
  const Texture* MaterialTexture(int i) const {
    return static_cast<size_t>(i) < materialTextures_.size() ? materialTextures_[static_cast<size_t>(i)].get()
                                                             : nullptr;
  }
  bool HasTextures() const { return hasTextures_; }

  // Ground albedo material index in materials() (the ground's material is stored there too).
  int groundMaterial() const { return groundMaterial_; }

  // Recomputes extents and tolerances; call after adding objects or changing the camera/ground.
  void Finalize();

 private:
  std::vector<Primitive> primitives_;
  std::vector<int> primObject_;
  std::vector<Material> materials_;
  std::vector<std::shared_ptr<const Texture>> materialTextures_;  // parallel to materials_
  bool hasTextures_ = false;
  std::vector<SceneObject> objects_;
  double extent_ = 1, joinGap_ = 1e-9;
  int groundMaterial_ = -1;
};

// Azimuth rotation and placement as an affine map (model → world).
Affine PlacementTransform(const Vec3& position, double azimuth_deg);

}  // namespace etalon
