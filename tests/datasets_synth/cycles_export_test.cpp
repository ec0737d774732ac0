// The Cycles export without Blender: the meshes of the primitives (closed, outward, of the right volume and
// fineness), the material and sky mappings, and the clear refusal of what it does not support.
#include "etalon/datasets_synth/cycles_export.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

using cycles::MeshPrimitive;
using cycles::MeshView;
using cycles::PolyMesh;

// Divergence theorem over fan triangles: positive for outward faces.
double SignedVolume(const PolyMesh& m) {
  double v = 0;
  for (const auto& f : m.faces)
    for (size_t k = 1; k + 1 < f.size(); ++k)
      v += glm::dot(m.vertices[static_cast<size_t>(f[0])],
                    glm::cross(m.vertices[static_cast<size_t>(f[k])], m.vertices[static_cast<size_t>(f[k + 1])])) /
           6.0;
  return v;
}

// Every edge is used once in each direction: the mesh is closed and consistently oriented.
bool ClosedAndOriented(const PolyMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : m.faces)
    for (size_t k = 0; k < f.size(); ++k) ++edges[{f[k], f[(k + 1) % f.size()]}];
  for (const auto& [e, n] : edges)
    if (n != 1 || edges.count({e.second, e.first}) != 1) return false;
  return true;
}

Scene SceneOf(const std::string& csg) {
  const std::string json = R"({"camera": {"position": [0.3, -0.4, 0.5], "look_at": [0, 0, 0.02], "hfov_deg": 30,
    "width": 320, "height": 240}, "sun": {"azimuth_deg": 135, "elevation_deg": 40}, "ground": {"height": 0},
    "objects": [{"model": {"name": "part", "csg": )" +
                           csg + "}}]}";
  return BuildScene(ParseSceneDescription(ReadJson(nlohmann::json::parse(json), "test.json", "")));
}

MeshView ViewOf(const Scene& s) {
  MeshView v;
  v.eye = s.camera.position();
  v.focal_px = s.camera.focal_px();
  v.clip = s.objects()[0].csg.bounds();
  return v;
}

TEST(CyclesMesh, BoxIsExact) {
  const Scene s = SceneOf(R"({"box": {"min": [-0.03, -0.02, 0], "max": [0.03, 0.02, 0.05]}})");
  std::string why;
  const auto m = MeshPrimitive(s.primitives()[0], ViewOf(s), why);
  ASSERT_TRUE(m) << why;
  EXPECT_EQ(m->vertices.size(), 8u);
  EXPECT_EQ(m->faces.size(), 6u);
  EXPECT_TRUE(ClosedAndOriented(*m));
  EXPECT_NEAR(SignedVolume(*m), 0.06 * 0.04 * 0.05, 1e-15);
}

TEST(CyclesMesh, PolyhedronVerticesFromItsHalfSpaces) {
  // The prism of the bank: a triangle of circumradius 40 mm, 50 mm tall.
  const Scene s = SceneOf(
      R"({"polyhedron": {"planes": [[0, 0, 1, 0], [0, 0, -1, 0.05], [-1, 0, 0, 0.02],
          [0.5, 0.8660254037844386, 0, 0.02], [0.5, -0.8660254037844386, 0, 0.02]]}})");
  std::string why;
  const auto m = MeshPrimitive(s.primitives()[0], ViewOf(s), why);
  ASSERT_TRUE(m) << why;
  EXPECT_EQ(m->vertices.size(), 6u);
  EXPECT_EQ(m->faces.size(), 5u);
  EXPECT_TRUE(ClosedAndOriented(*m));
  const double side = 0.04 * std::sqrt(3.0);
  EXPECT_NEAR(SignedVolume(*m), std::sqrt(3.0) / 4 * side * side * 0.05, 1e-12);
}

TEST(CyclesMesh, CylinderFineEnoughForTheSilhouetteTolerance) {
  const Scene s = SceneOf(R"({"cylinder": {"base": [0, 0, 0], "top": [0, 0, 0.03], "radius": 0.04}})");
  const MeshView view = ViewOf(s);
  std::string why;
  const auto m = MeshPrimitive(s.primitives()[0], view, why);
  ASSERT_TRUE(m) << why;
  EXPECT_TRUE(ClosedAndOriented(*m));
  const int n = static_cast<int>(m->faces.size()) - 2;
  // The radius in pixels at the nearest point of the cylinder's box, and the polygon's worst deviation there.
  const Bounds3& b = s.primitives()[0].bounds;
  const double r_px = 0.04 * view.focal_px / glm::length(view.eye - glm::clamp(view.eye, b.lo, b.hi));
  EXPECT_LE(r_px * std::pow(std::tan(kPi / (2 * n)), 2), 0.1) << n << " segments for r = " << r_px << " px";
  EXPECT_EQ(n, cycles::CircleSegments(r_px, 0.1));
  // Inscribed and circumscribed by the same amount: the volume is the cylinder's within (π/n)²/4-ish.
  EXPECT_NEAR(SignedVolume(*m), kPi * 0.04 * 0.04 * 0.03, 2e-3 * kPi * 0.04 * 0.04 * 0.03);
}

TEST(CyclesMesh, ConeToAnApexAndSkewedEllipsoid) {
  const Scene cone = SceneOf(R"({"cone": {"base": [0, 0, 0], "base_radius": 0.035, "top": [0, 0, 0.07],
      "top_radius": 0}})");
  std::string why;
  const auto c = MeshPrimitive(cone.primitives()[0], ViewOf(cone), why);
  ASSERT_TRUE(c) << why;
  EXPECT_TRUE(ClosedAndOriented(*c));
  EXPECT_NEAR(SignedVolume(*c), kPi * 0.035 * 0.035 * 0.07 / 3, 3e-3 * kPi * 0.035 * 0.035 * 0.07 / 3);
  const Scene egg = SceneOf(R"({"sphere": {"center": [0, 0, 0], "radius": 1},
      "transform": {"scale": [0.035, 0.015, 0.02], "rotate_deg": [0, 30, 40], "translate": [0, 0, 0.03]}})");
  const auto e = MeshPrimitive(egg.primitives()[0], ViewOf(egg), why);
  ASSERT_TRUE(e) << why;
  EXPECT_TRUE(ClosedAndOriented(*e));
  const double volume = 4.0 / 3.0 * kPi * 0.035 * 0.015 * 0.02;
  EXPECT_NEAR(SignedVolume(*e), volume, 3e-3 * volume);
}

// Smooth shading gives a vertex the mean of the normals of the faces that meet at it within the auto-smooth
// angle (30°, as the script sets). Near a cone's point those normals must follow the cone's sides: one apex
// vertex shared by every side face would get the axis as its normal and shade the cone like a dome.
TEST(CyclesMesh, SmoothNormalsNearAConesPointFollowItsSides) {
  const Scene cone = SceneOf(R"({"cone": {"base": [0, 0, 0], "base_radius": 0.035, "top": [0, 0, 0.07],
      "top_radius": 0}})");
  std::string why;
  const auto m = MeshPrimitive(cone.primitives()[0], ViewOf(cone), why);
  ASSERT_TRUE(m) << why;
  std::vector<Vec3> faceNormal;
  for (const auto& f : m->faces) {
    Vec3 n(0.0);
    for (size_t k = 1; k + 1 < f.size(); ++k) {
      const Vec3& a = m->vertices[static_cast<size_t>(f[0])];
      n += glm::cross(m->vertices[static_cast<size_t>(f[k])] - a, m->vertices[static_cast<size_t>(f[k + 1])] - a);
    }
    faceNormal.push_back(glm::length(n) > 0 ? glm::normalize(n) : n);
  }
  const double sideNz = 0.035 / std::hypot(0.035, 0.07);  // the true normal's z on the sides: sin(atan(r/h))
  int checked = 0;
  for (size_t v = 0; v < m->vertices.size(); ++v) {
    if (m->vertices[v].z < 0.069) continue;  // the vertices at the point
    for (size_t f = 0; f < m->faces.size(); ++f) {
      const auto& face = m->faces[f];
      if (std::find(face.begin(), face.end(), static_cast<int>(v)) == face.end()) continue;
      if (faceNormal[f].z > 0.99) continue;  // the point's cap: sharp against the sides, not smoothed with them
      Vec3 smooth(0.0);
      for (size_t g = 0; g < m->faces.size(); ++g) {
        const auto& other = m->faces[g];
        if (std::find(other.begin(), other.end(), static_cast<int>(v)) == other.end()) continue;
        if (glm::dot(faceNormal[g], faceNormal[f]) >= std::cos(30.0 * kPi / 180.0)) smooth += faceNormal[g];
      }
      smooth = glm::normalize(smooth);
      EXPECT_NEAR(smooth.z, sideNz, 0.01) << "vertex " << v << " face " << f;
      ++checked;
    }
  }
  EXPECT_GT(checked, 8);
}

TEST(CyclesExport, UnsupportedPrimitiveIsAClearError) {
  const Scene s = SceneOf(R"({"polygon": {"vertices": [[-0.02, 0, 0.01], [0.02, 0, 0.01], [0, 0, 0.04]]}})");
  cycles::CyclesExportOptions o;
  try {
    cycles::ExportCyclesScript(s, o);
    FAIL() << "a polygon was exported";
  } catch (const InputError& e) {
    EXPECT_EQ(e.jsonPath(), "objects[0] (part)");
    EXPECT_NE(e.problem().find("polygon"), std::string::npos) << e.problem();
    EXPECT_NE(e.problem().find("not supported by the Cycles export"), std::string::npos) << e.problem();
  }
}

TEST(CyclesExport, ScriptCarriesTheSceneAndItsMappings) {
  const Scene s = SceneOf(R"({"difference": [{"box": {"min": [-0.03, -0.03, 0], "max": [0.03, 0.03, 0.06]}},
      {"cylinder": {"base": [0, 0, -0.01], "top": [0, 0, 0.07], "radius": 0.01}}]})");
  cycles::CyclesExportOptions o;
  o.tau0 = 0.3;
  const std::string script = cycles::ExportCyclesScript(s, o);
  EXPECT_NE(script.find("SCENE = json.loads(r'''"), std::string::npos);
  EXPECT_NE(script.find("\"op\":\"DIFFERENCE\""), std::string::npos);
  EXPECT_NE(script.find("NISHITA"), std::string::npos);
  EXPECT_NE(script.find("\"pass_index\":2"), std::string::npos);
  EXPECT_NE(script.find("main()"), std::string::npos);
  EXPECT_NEAR(cycles::NishitaDustDensity(0.3), 0.2 / 0.02664, 1e-9);
  EXPECT_EQ(cycles::NishitaDustDensity(0.05), 0.0);
  EXPECT_EQ(cycles::NishitaDustDensity(2.0), 10.0);
  Material m;
  m.albedo = Rgb(0.7);
  m.specular = 0.2;
  m.shininess = 40;
  const cycles::PrincipledParams p = cycles::PrincipledFromMaterial(m);
  EXPECT_NEAR(p.roughness, std::pow(2.0 / 42.0, 0.25), 1e-12);
  EXPECT_NEAR(p.specular, 0.5, 1e-12);
}

}  // namespace
}  // namespace etalon
