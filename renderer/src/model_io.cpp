// Model files (docs/file-formats.md "Model file"): the CSG node language → Model.
#include "etalon/renderer/model_io.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "etalon/core/limits.h"
#include "etalon/renderer/shapes.h"
#include "json_values.h"

namespace etalon {
namespace {

using detail::ParsePlanes;
using detail::ParseTransform;

class ModelBuilder {
 public:
  explicit ModelBuilder(Model& m) : m_(m) {}

  std::int32_t Node(const JsonReader& j, const Affine& parent, int parentMaterial, int depth = 0) {
    if (!j.IsObject()) j.Fail(fmt::format("a CSG node must be an object, got {}", j.Describe()));
    if (depth >= kMaxCsgDepth) j.Fail(fmt::format("the CSG tree is nested more than {} levels deep", kMaxCsgDepth));
    if (++visited_ > kMaxCsgNodes)
      j.Fail(fmt::format("the model has more than {} CSG nodes (the limit of one model)", kMaxCsgNodes));
    const std::string kind = NodeKind(j);
    const Affine chain = ChainedTransform(j, parent);
    const int material = NodeMaterial(j, parentMaterial);
    const JsonReader body = j[kind];
    CsgNode node;
    if (kind == "union" || kind == "intersection" || kind == "difference") {
      if (!body.IsArray()) body.Fail(fmt::format("must be an array of CSG nodes, got {}", body.Describe()));
      const size_t minChildren = kind == "difference" ? 2 : 1;
      if (body.Size() < minChildren)
        body.Fail(fmt::format("{} needs at least {} operand{}, got {}", kind, minChildren, minChildren > 1 ? "s" : "",
                              body.Size()));
      node.op = kind == "union" ? CsgOp::kUnion : kind == "intersection" ? CsgOp::kIntersection : CsgOp::kDifference;
      for (size_t i = 0; i < body.Size(); ++i) node.children.push_back(Node(body.At(i), chain, material, depth + 1));
    } else if (kind == "complement") {
      if (!body.IsObject())
        body.Fail(fmt::format("complement takes one CSG node (an object), got {}", body.Describe()));
      node.op = CsgOp::kComplement;
      node.children.push_back(Node(body, chain, material, depth + 1));
    } else {
      node.op = CsgOp::kPrimitive;
      node.prim = PrimitiveNode(kind, body, chain, material);
    }
    m_.nodes.push_back(std::move(node));
    return static_cast<std::int32_t>(m_.nodes.size()) - 1;
  }

 private:
  // The node's one operation or primitive; any other key but transform, material, name and comments is an
  // error naming it.
  static std::string NodeKind(const JsonReader& j) {
    static const char* kOps[] = {"union",      "intersection", "difference", "complement",  "box",
                                 "sphere",     "ellipsoid",    "cylinder",   "cone",        "double_cone",
                                 "polyhedron", "quadric",      "polygon",    "bezier_patch"};
    std::string kind;
    for (const char* op : kOps) {
      if (j.Has(op)) {
        if (!kind.empty())
          j.Fail(fmt::format("a node has one operation or primitive, found both \"{}\" and \"{}\"", kind, op));
        kind = op;
      }
    }
    if (kind.empty()) {
      for (const std::string& k : j.Keys())
        if (k != "transform" && k != "material" && k != "name" && k[0] != '_')
          throw InputError(j.file(), j.path() + "." + k,
                           "unknown node kind (expected union, intersection, difference, complement, box, sphere, "
                           "ellipsoid, cylinder, cone, double_cone, polyhedron, quadric, polygon or bezier_patch)");
      j.Fail("a CSG node needs an operation or a primitive");
    }
    for (const std::string& k : j.Keys()) {
      if (k != kind && k != "transform" && k != "material" && k != "name" && k[0] != '_')
        throw InputError(j.file(), j.path() + "." + k,
                         fmt::format("unexpected key beside \"{}\" (a node holds one operation or primitive, "
                                     "plus optional transform, material, name)",
                                     kind));
    }
    return kind;
  }

  // The node's transform composed with its parents' (model from node); finite and non-singular.
  static Affine ChainedTransform(const JsonReader& j, const Affine& parent) {
    const Affine local = j.Has("transform") ? ParseTransform(j["transform"]) : Affine{};
    const Affine chain = local.Then(parent);
    if (j.Has("transform")) {
      bool finite = IsFinite(chain.t);
      for (int c = 0; c < 3; ++c) finite = finite && IsFinite(chain.L[c]);
      if (!finite) j["transform"].Fail("the transform overflows (composed with its parents it is not finite)");
      if (!(std::fabs(glm::determinant(chain.L)) > 1e-300))
        j["transform"].Fail("the transform is singular (composed with its parents it flattens the solid)");
    }
    return chain;
  }

  // The material index of the node's subtree: its own material (inheriting the parent's keys and texture)
  // or the parent's.
  int NodeMaterial(const JsonReader& j, int parentMaterial) {
    if (!j.Has("material")) return parentMaterial;
    std::shared_ptr<const Texture> texture = m_.textures[static_cast<size_t>(parentMaterial)];  // inherited
    m_.materials.push_back(ParseMaterial(j["material"], m_.materials[static_cast<size_t>(parentMaterial)], &texture));
    m_.textures.push_back(std::move(texture));
    return static_cast<int>(m_.materials.size()) - 1;
  }

  // A primitive leaf moved into the model frame; returns its index.
  std::int32_t PrimitiveNode(const std::string& kind, const JsonReader& body, const Affine& chain, int material) {
    if (!body.IsObject()) body.Fail(fmt::format("must be an object, got {}", body.Describe()));
    Primitive p = MakePrimitiveAt(kind, body);
    try {
      p.Transform(chain);
    } catch (const InputError& e) {  // a patch whose moved control points are not representable
      if (!e.file().empty() || !e.jsonPath().empty()) throw;
      body.Fail(e.problem());
    }
    if (!IsFiniteSurfaces(p))
      body.Fail(
          "out of the representable range: after the transforms its surface equations are not finite (a "
          "size, scale or coordinate too large or too small)");
    p.index = static_cast<std::int32_t>(m_.primitives.size());
    p.material = material;
    m_.primitives.push_back(std::move(p));
    return static_cast<std::int32_t>(m_.primitives.size()) - 1;
  }

  static bool IsFiniteSurfaces(const Primitive& p) {
    auto finitePlane = [](const Plane& q) { return IsFinite(q.n) && std::isfinite(q.d); };
    for (const Plane& q : p.planes)
      if (!finitePlane(q)) return false;
    if (p.kind == PrimitiveKind::kPolygon && !finitePlane(p.support)) return false;
    if (p.kind == PrimitiveKind::kQuadric) {
      const Quadric& q = p.quadric;
      for (int c = 0; c < 3; ++c)
        if (!IsFinite(q.A[c])) return false;
      if (!IsFinite(q.b) || !std::isfinite(q.c) || !IsFinite(q.origin)) return false;
    }
    return true;
  }

  static Primitive MakePrimitiveAt(const std::string& kind, const JsonReader& b) {
    try {
      return MakePrimitive(kind, b);
    } catch (const InputError& e) {
      if (!e.file().empty() || !e.jsonPath().empty()) throw;
      // A geometry problem: name the primitive's path (its vertex or plane list when that is what is wrong).
      const char* list = kind == "polygon" ? "vertices" : kind == "polyhedron" ? "planes" : nullptr;
      if (list && b.Has(list)) b[list].Fail(e.problem());
      b.Fail(e.problem());
    }
  }

  static void CheckAxis(const JsonReader& b) {
    if (!(glm::length(b["top"].Vec3Value() - b["base"].Vec3Value()) > 0))
      b["top"].Fail("must differ from base (the axis has zero length)");
  }

  // 16 points, row-major 4×4 (rows along s).
  static PatchGrid ReadGrid16(const JsonReader& v) {
    if (v.Size() != 16) v.Fail(fmt::format("must hold 16 points (a row-major 4×4 grid), got {}", v.Describe()));
    PatchGrid g{};
    for (size_t i = 0; i < 16; ++i) g[i / 4][i % 4] = v.At(i).Vec3Value();
    return g;
  }

  // {"control_points": [16 points]} (the contract), or several patches, other forms, a B-spline grid.
  static Primitive MakePatchPrimitive(const JsonReader& b) {
    b.CheckKeys({"control_points", "patches", "grid", "form", "closed", "wrap"});
    PatchForm form = PatchForm::kBezier;
    if (b.Has("form")) {
      const std::string f = b["form"].String();
      if (f == "bezier")
        form = PatchForm::kBezier;
      else if (f == "hermite")
        form = PatchForm::kHermite;
      else if (f == "bspline")
        form = PatchForm::kBSpline;
      else
        b["form"].Fail(fmt::format("must be \"bezier\", \"hermite\" or \"bspline\", got \"{}\"", f));
    }
    const int given = int(b.Has("control_points")) + int(b.Has("patches")) + int(b.Has("grid"));
    if (given != 1) b.Fail("needs exactly one of \"control_points\", \"patches\" or \"grid\"");
    std::vector<PatchGrid> patches;
    if (b.Has("control_points")) patches.push_back(ReadGrid16(b["control_points"]));
    if (b.Has("patches")) {
      const JsonReader ps = b["patches"];
      if (ps.Size() == 0) ps.Fail("must hold at least one patch");
      for (size_t k = 0; k < ps.Size(); ++k) patches.push_back(ReadGrid16(ps.At(k)));
    }
    if (b.Has("grid")) {
      if (form != PatchForm::kBSpline) b["grid"].Fail("a control grid needs \"form\": \"bspline\"");
      const JsonReader g = b["grid"];
      std::vector<std::vector<Vec3>> rows;
      for (size_t i = 0; i < g.Size(); ++i) {
        const JsonReader row = g.At(i);
        std::vector<Vec3> r;
        for (size_t j = 0; j < row.Size(); ++j) r.push_back(row.At(j).Vec3Value());
        rows.push_back(std::move(r));
      }
      bool wrapS = false, wrapT = false;
      if (b.Has("wrap")) {
        const JsonReader w = b["wrap"];
        if (w.Size() != 2) w.Fail(fmt::format("must be [wrap_s, wrap_t], got {}", w.Describe()));
        wrapS = w.At(0).Bool();
        wrapT = w.At(1).Bool();
      }
      try {
        patches = BSplineGridPatches(rows, wrapS, wrapT);
      } catch (const InputError& e) {
        g.Fail(e.problem());
      }
    } else if (b.Has("wrap")) {
      b["wrap"].Fail("applies only to a \"grid\"");
    }
    try {
      return MakePatchSurface(form, patches, b.Bool("closed", false));
    } catch (const InputError& e) {
      b.Fail(e.problem());  // e.g. kMaxPatchesPerSurface: named by the file and the JSON path
    }
  }

  static Primitive MakePrimitive(const std::string& kind, const JsonReader& b) {
    if (kind == "box") {
      b.CheckKeys({"min", "max"});
      const Vec3 lo = b["min"].Vec3Value(), hi = b["max"].Vec3Value();
      for (int a = 0; a < 3; ++a)
        if (!(hi[a] > lo[a]))
          b["max"].Fail(fmt::format("must exceed min on every axis, but {} <= {} on {}", hi[a], lo[a], "xyz"[a]));
      return MakeBox(lo, hi);
    }
    if (kind == "sphere") {
      b.CheckKeys({"center", "radius"});
      const Vec3 c = b.Has("center") ? b["center"].Vec3Value() : Vec3(0.0);
      const double r = b["radius"].Number();
      if (!(r > 0)) b["radius"].Fail(fmt::format("must be > 0, got {}", r));
      return MakeSphere(c, r);
    }
    if (kind == "ellipsoid") {
      b.CheckKeys({"center", "radii"});
      const Vec3 c = b.Has("center") ? b["center"].Vec3Value() : Vec3(0.0);
      const Vec3 r = b["radii"].Vec3Value();
      for (int a = 0; a < 3; ++a)
        if (!(r[a] > 0)) b["radii"].Fail(fmt::format("every radius must be > 0, got [{}, {}, {}]", r.x, r.y, r.z));
      return MakeEllipsoid(c, r);
    }
    if (kind == "cylinder") {
      b.CheckKeys({"base", "top", "radius"});
      const double r = b["radius"].Number();
      if (!(r > 0)) b["radius"].Fail(fmt::format("must be > 0, got {}", r));
      CheckAxis(b);
      return MakeCylinder(b["base"].Vec3Value(), b["top"].Vec3Value(), r);
    }
    if (kind == "cone") {
      b.CheckKeys({"base", "base_radius", "top", "top_radius"});
      const double r0 = b["base_radius"].Number();
      if (!(r0 > 0)) b["base_radius"].Fail(fmt::format("must be > 0, got {}", r0));
      const double r1 = b.Has("top_radius") ? b["top_radius"].Number() : 0.0;
      if (r1 < 0) b["top_radius"].Fail(fmt::format("must be >= 0, got {}", r1));
      CheckAxis(b);
      return MakeCone(b["base"].Vec3Value(), r0, b["top"].Vec3Value(), r1);
    }
    if (kind == "double_cone") {
      b.CheckKeys({"base", "top", "radius"});
      const double r = b["radius"].Number();
      if (!(r > 0)) b["radius"].Fail(fmt::format("must be > 0, got {}", r));
      CheckAxis(b);
      return MakeDoubleCone(b["base"].Vec3Value(), b["top"].Vec3Value(), r);
    }
    if (kind == "polyhedron") {
      b.CheckKeys({"planes"});
      return MakePolyhedron(ParsePlanes(b["planes"]));
    }
    if (kind == "quadric") {
      b.CheckKeys({"coefficients", "bounds"});
      const JsonReader c = b["coefficients"];
      if (!c.IsArray() || c.Size() != 10)
        c.Fail(fmt::format("must be an array of 10 numbers [A,B,C,D,E,F,G,H,J,K], got {}", c.Describe()));
      std::array<double, 10> k{};
      for (size_t i = 0; i < 10; ++i) k[i] = c.At(i).Number();
      return MakeQuadric(k, b.Has("bounds") ? ParsePlanes(b["bounds"]) : std::vector<std::array<double, 4>>{});
    }
    if (kind == "polygon") {
      b.CheckKeys({"vertices"});
      const JsonReader v = b["vertices"];
      std::vector<Vec3> verts;
      for (size_t i = 0; i < v.Size(); ++i) verts.push_back(v.At(i).Vec3Value());
      return MakePolygon(verts);
    }
    if (kind == "bezier_patch") return MakePatchPrimitive(b);
    b.Fail(fmt::format("unknown primitive \"{}\"", kind));
  }

  Model& m_;
  int visited_ = 0;  // nodes read so far (kMaxCsgNodes)
};

}  // namespace

Model ParseModel(const JsonReader& j) {
  j.CheckKeys({"name", "symmetry_deg", "material", "csg", "description"});
  Model m;
  m.name = j.Has("name") ? j["name"].String() : std::filesystem::path(j.file()).stem().string();
  if (m.name.empty()) m.name = "model";
  m.symmetry_deg = j.Has("symmetry_deg") ? j["symmetry_deg"].NumberIn(0, 360) : 360.0;
  std::shared_ptr<const Texture> texture;
  m.materials.push_back(j.Has("material") ? ParseMaterial(j["material"], Material{}, &texture) : Material{});
  m.textures.push_back(std::move(texture));
  ModelBuilder b(m);
  m.root = b.Node(j["csg"], Affine{}, 0);
  CsgTree probe(m.nodes, m.root);
  probe.Finalize(m.primitives);
  m.bounds = probe.bounds();
  if (probe.nodes()[static_cast<size_t>(m.root)].empty) j["csg"].Fail("the solid is empty");
  nlohmann::json source = detail::SourceWithAbsoluteImages(j, false);
  if (!j.Has("name")) source["name"] = m.name;  // it came from the file name, which a copy does not share
  m.source = source.dump();
  return m;
}

Model LoadModel(const std::string& file) {
  const JsonDocument doc = JsonDocument::Load(file);
  Model m = ParseModel(doc.Root());
  m.file = std::filesystem::absolute(file).lexically_normal().string();
  return m;
}

}  // namespace etalon
