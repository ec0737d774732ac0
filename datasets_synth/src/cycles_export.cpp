// The Cycles export: the scene's values as the data of a Blender Python script (cycles_export_script.h holds the
// script's code), every CSG tree as a tree of meshes and Boolean operations.
#include "etalon/datasets_synth/cycles_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "cycles_export_script.h"
#include "etalon/core/error.h"
#include "etalon/renderer/texture.h"

namespace etalon::cycles {
namespace {

constexpr double kSunDiameter_deg = 0.53;
constexpr double kSensorWidth_mm = 36.0;  // any width: Blender's lens is focal_px·sensor/W

nlohmann::json Json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

nlohmann::json MeshJson(const PolyMesh& m, int material) {
  nlohmann::json xyz = nlohmann::json::array();
  for (const Vec3& v : m.vertices) {
    xyz.push_back(v.x);
    xyz.push_back(v.y);
    xyz.push_back(v.z);
  }
  return {{"vertices", std::move(xyz)}, {"faces", m.faces}, {"material", material}};
}

nlohmann::json Operation(const char* op, nlohmann::json children) {
  if (children.size() == 1) return std::move(children[0]);
  return {{"op", op}, {"children", std::move(children)}};
}

// One object's CSG tree as meshes and Boolean operations (Blender's UNION, DIFFERENCE, INTERSECT).
struct TreeWriter {
  const Scene& scene;
  const CsgTree& tree;
  const MeshView& view;
  std::string where;                  // "objects[i] (name)", for messages
  std::map<int, int>& materialSlots;  // scene material → the script's material list

  [[noreturn]] void Unsupported(const std::string& what) const {
    throw InputError("", where, what + " is not supported by the Cycles export");
  }

  int MaterialSlot(int sceneMaterial) {
    const auto it = materialSlots.find(sceneMaterial);
    if (it != materialSlots.end()) return it->second;
    const etalon::Material& m = scene.materials()[static_cast<size_t>(sceneMaterial)];
    if (m.IsOptical()) Unsupported("a mirror or transparent material");
    if (scene.MaterialTexture(sceneMaterial)) Unsupported("a textured material");
    const int slot = static_cast<int>(materialSlots.size());
    materialSlots[sceneMaterial] = slot;
    return slot;
  }

  nlohmann::json Leaf(const Primitive& p) {
    std::string why;
    std::optional<PolyMesh> cut;
    const std::optional<PolyMesh> mesh = MeshPrimitive(p, view, why, &cut);
    if (!mesh) Unsupported(why);
    const int material = MaterialSlot(p.material);
    if (!cut) return MeshJson(*mesh, material);
    return Operation("INTERSECT", {MeshJson(*mesh, material), MeshJson(*cut, material)});
  }

  nlohmann::json Node(std::int32_t ni) {
    const CsgNode& n = tree.nodes()[static_cast<size_t>(ni)];
    if (n.op == CsgOp::kPrimitive) return Leaf(scene.primitives()[static_cast<size_t>(n.prim)]);
    if (n.op == CsgOp::kComplement) Unsupported("a complement outside an intersection");
    nlohmann::json children = nlohmann::json::array(), subtract = nlohmann::json::array();
    for (size_t k = 0; k < n.children.size(); ++k) {
      const CsgNode& c = tree.nodes()[static_cast<size_t>(n.children[k])];
      if (c.empty && n.op == CsgOp::kUnion) continue;                    // adds nothing
      if (c.empty && n.op == CsgOp::kDifference && k > 0) continue;      // removes nothing
      if (c.op == CsgOp::kComplement && n.op == CsgOp::kIntersection) {  // A ∩ ¬B = A − B
        subtract.push_back(Node(c.children[0]));
        continue;
      }
      (k > 0 && n.op == CsgOp::kDifference ? subtract : children).push_back(Node(n.children[k]));
    }
    if (children.empty()) Unsupported("an empty solid or a complement without a positive operand");
    nlohmann::json positive = Operation(n.op == CsgOp::kUnion ? "UNION" : "INTERSECT", std::move(children));
    if (subtract.empty()) return positive;
    subtract.insert(subtract.begin(), std::move(positive));
    return {{"op", "DIFFERENCE"}, {"children", std::move(subtract)}};
  }
};

nlohmann::json MaterialJson(const Material& m, const std::string& name) {
  const PrincipledParams p = PrincipledFromMaterial(m);
  return {{"name", name},
          {"kind", "principled"},
          {"base", Json(p.baseColour)},
          {"roughness", p.roughness},
          {"specular", p.specular}};
}

nlohmann::json CameraJson(const Camera& cam) {
  if (cam.model() != CameraModel::kPerspective)
    throw InputError("", "camera.model", "only the perspective camera is supported by the Cycles export");
  return {{"position", Json(cam.position())},
          {"right", Json(cam.right())},
          {"up", Json(cam.up())},
          {"forward", Json(cam.forward())},
          {"sensor_mm", kSensorWidth_mm},
          {"lens_mm", cam.focal_px() * kSensorWidth_mm / cam.width()}};
}

// The Nishita sky and the sun's direction (photo mode).
nlohmann::json SkyJson(const Scene& scene, const CyclesExportOptions& o) {
  const auto& sun = scene.lighting.sun;
  if (!sun || !(sun->dirToSun.z > 0))
    throw InputError("", "sun", "the Cycles export needs a sun above the horizon (its sky is Nishita's daylight)");
  if (!scene.lighting.points.empty())
    throw InputError("", "lights", "point lights are not supported by the Cycles export");
  if (!scene.clouds.empty()) throw InputError("", "clouds", "clouds are not supported by the Cycles export");
  const Vec3 d = sun->dirToSun;
  return {{"dir_to_sun", Json(d)},
          {"sun_elevation", std::asin(std::clamp(d.z, -1.0, 1.0))},
          {"sun_rotation", std::atan2(d.x, d.y)},  // Blender's: clockwise from +y
          {"sun_size", Radians(kSunDiameter_deg)},
          {"altitude", 0.0},
          {"air_density", 1.0},
          {"dust_density", NishitaDustDensity(o.tau0)},
          {"ozone_density", 1.0}};
}

nlohmann::json GroundJson(const Scene& scene) {
  if (!scene.ground) return nullptr;
  if (scene.ground->texture) throw InputError("", "ground.texture", "is not supported by the Cycles export");
  // Far beyond anything the camera sees below the horizon, and beyond every shadow that falls into view.
  const double halfSize = 1e3 * (scene.extent() + MaxAbsComponent(scene.camera.position()));
  return {{"height", scene.ground->height},
          {"half_size", halfSize},
          {"material", {{"name", "ground"}, {"kind", "diffuse"}, {"base", Json(scene.ground->material.albedo)}}}};
}

}  // namespace

PrincipledParams PrincipledFromMaterial(const Material& m) {
  PrincipledParams p;
  p.baseColour = m.albedo;
  // Phong exponent n ↔ Beckmann α = √(2/(n + 2)) (Walter et al. 2007); Blender's roughness r has α = r².
  p.roughness = std::pow(2.0 / (std::max(m.shininess, 0.0) + 2.0), 0.25);
  p.specular = m.HasSpecular() ? std::clamp(m.specular / 0.4, 0.0, 1.0) : 0.0;
  return p;
}

double NishitaDustDensity(double tau0) {
  const double aerosolPerDensity = 2e-5 * 1.11 * 1200.0;
  return std::clamp((tau0 - 0.1) / aerosolPerDensity, 0.0, 10.0);
}

std::string ExportCyclesScript(const Scene& scene, const CyclesExportOptions& o) {
  const bool photo = o.mode == CyclesMode::kPhoto;
  nlohmann::json data;
  data["mode"] = photo ? "photo" : "id";
  data["width"] = scene.camera.width();
  data["height"] = scene.camera.height();
  data["samples"] = photo ? o.samples : 1;
  data["threads"] = std::max(1, o.threads);
  data["seed"] = o.seed;
  data["bounces"] = photo ? o.bounces : 0;
  data["work_dir"] = o.workDir;
  data["photo_file"] = o.photoFile;
  data["index_file"] = o.indexFile;
  data["clip_start"] = 1e-5 * scene.extent();
  data["clip_end"] = 1e5 * (scene.extent() + MaxAbsComponent(scene.camera.position()));
  data["camera"] = CameraJson(scene.camera);
  data["sky"] = photo ? SkyJson(scene, o) : nlohmann::json(nullptr);
  data["ground"] = GroundJson(scene);
  // Every object's tree, with its curved surfaces meshed for the camera.
  MeshView view;
  view.eye = scene.camera.position();
  view.focal_px = scene.camera.focal_px();
  view.tolerance_px = o.silhouetteTolerance_px;
  std::map<int, int> slots;
  nlohmann::json objects = nlohmann::json::array();
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const SceneObject& obj = scene.objects()[i];
    view.clip = obj.csg.bounds().Expanded(0.01 * glm::length(obj.csg.bounds().Diagonal()));
    TreeWriter w{scene, obj.csg, view, fmt::format("objects[{}] ({})", i, obj.name), slots};
    if (!obj.csg.bounds().IsBounded()) w.Unsupported("an unbounded solid");
    objects.push_back({{"name", obj.name}, {"pass_index", static_cast<int>(i) + 2}, {"csg", w.Node(obj.csg.root())}});
  }
  nlohmann::json materials = nlohmann::json::array();
  std::vector<std::pair<int, int>> bySlot(slots.begin(), slots.end());
  std::sort(bySlot.begin(), bySlot.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  for (const auto& [sceneMaterial, slot] : bySlot)
    materials.push_back(MaterialJson(scene.materials()[static_cast<size_t>(sceneMaterial)], fmt::format("m{}", slot)));
  data["materials"] = std::move(materials);
  data["objects"] = std::move(objects);
  // JSON in a raw Python string: a single quote can only stand inside a JSON string, where \u0027 means it too.
  std::string text = data.dump();
  for (size_t at = text.find('\''); at != std::string::npos; at = text.find('\'', at)) text.replace(at, 1, "\\u0027");
  return fmt::format(
      "# A scene exported from etalon for Blender Cycles (datasets_synth/src/cycles_export.cpp).\n"
      "import json\n\nSCENE = json.loads(r'''{}''')\n\n{}\nmain()\n",
      text, CyclesRuntimeScript());
}

}  // namespace etalon::cycles
