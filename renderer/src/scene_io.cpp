#include "etalon/renderer/scene_io.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "etalon/core/json_reader.h"
#include "etalon/renderer/shapes.h"
#include "etalon/renderer/texture.h"
#include "sun_from_json.h"

namespace etalon {
namespace {

// Scale, rotate about X, then Y, then Z, then translate (the contract's order), as p' = L p + t.
Affine ParseTransform(const JsonReader& j) {
  j.CheckKeys({"scale", "rotate_deg", "translate"});
  Vec3 scale(1.0), rot(0.0), tr(0.0);
  if (j.Has("scale")) {
    const JsonReader s = j["scale"];
    scale = s.IsNumber() ? Vec3(s.Number()) : s.Vec3Value();
    for (int a = 0; a < 3; ++a)
      if (scale[a] == 0.0) s.Fail("scale factors must be non-zero (a zero scale flattens the solid)");
  }
  if (j.Has("rotate_deg")) rot = j["rotate_deg"].Vec3Value();
  if (j.Has("translate")) tr = j["translate"].Vec3Value();
  auto rx = [](double d) {
    const double c = std::cos(Radians(d)), s = std::sin(Radians(d));
    return Mat3(Vec3(1, 0, 0), Vec3(0, c, s), Vec3(0, -s, c));  // columns (glm)
  };
  auto ry = [](double d) {
    const double c = std::cos(Radians(d)), s = std::sin(Radians(d));
    return Mat3(Vec3(c, 0, -s), Vec3(0, 1, 0), Vec3(s, 0, c));
  };
  auto rz = [](double d) {
    const double c = std::cos(Radians(d)), s = std::sin(Radians(d));
    return Mat3(Vec3(c, s, 0), Vec3(-s, c, 0), Vec3(0, 0, 1));
  };
  Mat3 S(0.0);
  S[0][0] = scale.x;
  S[1][1] = scale.y;
  S[2][2] = scale.z;
  return Affine{rz(rot.z) * ry(rot.y) * rx(rot.x) * S, tr};
}

// An albedo value in [0, 1] (grey or [r, g, b]).
Rgb AlbedoValue(const JsonReader& v) {
  const Rgb a = v.RgbValue();
  for (int c = 0; c < 3; ++c)
    if (a[c] < 0 || a[c] > 1) v.Fail(fmt::format("must be in [0, 1], got {}", a[c]));
  return a;
}

// A size: one positive number (both axes) or [su, sw].
Vec2 SizeValue(const JsonReader& v) {
  if (v.IsNumber()) {
    const double x = v.Positive();
    return {x, x};
  }
  if (!v.IsArray() || v.Size() != 2) v.Fail(fmt::format("must be a positive number or [su, sw], got {}", v.Describe()));
  return {v.At(0).Positive(), v.At(1).Positive()};
}

Vec2 Vec2Value(const JsonReader& v) {
  if (!v.IsArray() || v.Size() != 2) v.Fail(fmt::format("must be [x, y], got {}", v.Describe()));
  return {v.At(0).Number(), v.At(1).Number()};
}

std::shared_ptr<const TextureImage> TextureImageAt(const JsonReader& v, bool srgb) {
  const std::string name = v.String();
  if (name.empty()) v.Fail("the image file name is empty");
  std::filesystem::path path(name);
  if (path.is_relative()) path = std::filesystem::path(v.file()).parent_path() / path;
  try {
    return LoadTextureImage(path.string(), srgb);
  } catch (const InputError& e) {
    v.Fail(fmt::format("{}: {}", path.string(), e.problem()));
  }
}

// The pattern of a texture or of its bump: "type" and the keys of that type (docs/file-formats.md).
TextureField ParseTextureField(const JsonReader& j, bool ground, bool bump, const Rgb& base) {
  TextureField f;
  const std::string type = j["type"].String();
  if (type == "checker" && !bump)
    f.kind = TextureField::Kind::kChecker;
  else if (type == "image")
    f.kind = TextureField::Kind::kImage;
  else if (type == "noise")
    f.kind = TextureField::Kind::kNoise;
  else
    j["type"].Fail(fmt::format("must be {}, got \"{}\"",
                               bump ? "\"noise\" or \"image\"" : "\"checker\", \"image\" or \"noise\"", type));
  const Vec2 origin = j.Has("origin") ? Vec2Value(j["origin"]) : Vec2(0.0);
  const double rot = j.Number("rotate_deg", 0.0);
  if (!bump) {
    f.a1 = j.Has("albedo") ? AlbedoValue(j["albedo"]) : base;
    if (f.kind != TextureField::Kind::kImage) {
      if (!j.Has("albedo2")) j.Fail(fmt::format("a \"{}\" texture needs \"albedo2\" (the second albedo)", type));
      f.a2 = AlbedoValue(j["albedo2"]);
    }
  }
  if (f.kind == TextureField::Kind::kNoise) {
    f.seed = static_cast<std::uint32_t>(j.Has("seed") ? j["seed"].IntIn(0, 2147483647) : 1);
    f.octaves = j.Has("octaves") ? j["octaves"].IntIn(1, 16) : 4;
    f.gain = j.Has("gain") ? j["gain"].NumberIn(0.0, 1.0) : 0.5;
  }
  if (f.kind != TextureField::Kind::kImage) {
    f.SetFrame(SizeValue(j["size"]), origin, rot);
    return f;
  }
  f.image = TextureImageAt(j["image"], j.Bool("srgb", !bump));
  const int W = f.image->rgb.cols, H = f.image->rgb.rows;
  f.outside = j.Has("outside_albedo") ? AlbedoValue(j["outside_albedo"]) : base;
  std::string wrap = j.Has("georef") ? "none" : "repeat";
  if (j.Has("wrap")) wrap = j["wrap"].String();
  if (wrap == "repeat")
    f.wrap = TextureWrap::kRepeat;
  else if (wrap == "clamp")
    f.wrap = TextureWrap::kClamp;
  else if (wrap == "none")
    f.wrap = TextureWrap::kNone;
  else
    j["wrap"].Fail(fmt::format("must be \"repeat\", \"clamp\" or \"none\", got \"{}\"", wrap));
  if (j.Has("georef")) {
    // §6.5.1: the aerial image laid on the ground. GDAL's geo-transform: X = g0 + c g1 + r g2,
    // Y = g3 + c g4 + r g5 for the pixel-corner coordinates (c, r); north up is g2 = g4 = 0, g5 < 0.
    const JsonReader g = j["georef"];
    if (!ground) g.Fail("\"georef\" is for the ground's texture only (use \"size\" on a model)");
    if (j.Has("size") || j.Has("origin") || j.Has("rotate_deg"))
      g.Fail("give either \"georef\" or \"size\"/\"origin\"/\"rotate_deg\", not both");
    g.CheckKeys({"corner", "pixel_size_m", "geotransform"});
    double gt[6];
    if (g.Has("geotransform")) {
      if (g.Has("corner") || g.Has("pixel_size_m"))
        g.Fail("give either \"geotransform\" or \"corner\" + \"pixel_size_m\"");
      const JsonReader t = g["geotransform"];
      if (!t.IsArray() || t.Size() != 6) t.Fail(fmt::format("must be an array of 6 numbers, got {}", t.Describe()));
      for (size_t k = 0; k < 6; ++k) gt[k] = t.At(k).Number();
    } else {
      const Vec2 corner = Vec2Value(g["corner"]);  // world X, Y of the image's top-left (north-west) corner
      const Vec2 px = SizeValue(g["pixel_size_m"]);
      const double ds[6] = {corner.x, px.x, 0.0, corner.y, 0.0, -px.y};
      std::copy(ds, ds + 6, gt);
    }
    const double det = gt[1] * gt[5] - gt[2] * gt[4];
    const double scale = std::fabs(gt[1]) + std::fabs(gt[2]) + std::fabs(gt[4]) + std::fabs(gt[5]);
    if (!(std::fabs(det) > 1e-12 * scale * scale)) g.Fail("the geo-transform is singular (pixels of zero area)");
    // (c, r) = A⁻¹ ((X, Y) − (g0, g3)).
    const double i00 = gt[5] / det, i01 = -gt[2] / det, i10 = -gt[4] / det, i11 = gt[1] / det;
    f.row0 = Vec3(i00, i01, -(i00 * gt[0] + i01 * gt[3]));
    f.row1 = Vec3(i10, i11, -(i10 * gt[0] + i11 * gt[3]));
    return f;
  }
  // One copy of the image covers size = [su, sw] of (u, w), its bottom-left corner at the origin (u right,
  // w up, image row 0 at the top): c = W s₀, r = H (1 − s₁) with s = R(−θ)((u, w) − origin)/size.
  f.SetFrame(SizeValue(j["size"]), origin, rot);
  f.row0 *= static_cast<double>(W);
  f.row1 *= -static_cast<double>(H);
  f.row1.z += H;
  return f;
}

}  // namespace

std::shared_ptr<const Texture> ParseTexture(const JsonReader& j, bool ground, const Rgb& base) {
  j.ExpectObject();
  if (ground)
    j.CheckKeys({"type", "size", "albedo", "albedo2", "origin", "rotate_deg", "image", "srgb", "wrap", "outside_albedo",
                 "georef", "seed", "octaves", "gain", "bump"});
  else
    j.CheckKeys({"type", "size", "albedo", "albedo2", "origin", "rotate_deg", "image", "srgb", "wrap", "outside_albedo",
                 "seed", "octaves", "gain", "bump", "mapping", "radius", "half_angle_deg", "transform"});
  auto t = std::make_shared<Texture>();
  if (!j.Has("type") && !j.Has("bump")) j.Fail("a texture needs a \"type\" (checker, image, noise) or a \"bump\"");
  if (j.Has("type")) {
    t->albedo = ParseTextureField(j, ground, false, base);
    const TextureField& f = *t->albedo;
    if (f.kind == TextureField::Kind::kImage)
      t->mean = Rgb(cv::mean(f.image->rgb)[0], cv::mean(f.image->rgb)[1], cv::mean(f.image->rgb)[2]);
    else
      t->mean = 0.5 * (f.a1 + f.a2);
  } else {
    t->mean = base;
  }
  if (j.Has("bump")) {
    const JsonReader b = j["bump"];
    b.ExpectObject();
    b.CheckKeys({"type", "height", "size", "origin", "rotate_deg", "image", "srgb", "wrap", "seed", "octaves", "gain"});
    t->bump = ParseTextureField(b, ground, true, Rgb(0.5));
    t->bumpHeight = b["height"].Number();
  }
  if (!ground) {
    const std::string mapping = j.Has("mapping") ? j["mapping"].String() : "planar";
    if (mapping == "planar")
      t->mapping = TextureMapping::kPlanar;
    else if (mapping == "cylindrical")
      t->mapping = TextureMapping::kCylindrical;
    else if (mapping == "spherical")
      t->mapping = TextureMapping::kSpherical;
    else if (mapping == "conical")
      t->mapping = TextureMapping::kConical;
    else
      j["mapping"].Fail(
          fmt::format("must be \"planar\", \"cylindrical\", \"spherical\" or \"conical\", got \"{}\"", mapping));
    if (j.Has("radius")) {
      if (t->mapping != TextureMapping::kCylindrical && t->mapping != TextureMapping::kSpherical)
        j["radius"].Fail("\"radius\" is for the cylindrical and spherical mappings");
      t->radius = j["radius"].Positive();
    }
    if (j.Has("half_angle_deg")) {
      if (t->mapping != TextureMapping::kConical)
        j["half_angle_deg"].Fail("\"half_angle_deg\" is for the conical mapping");
      t->sinHalfAngle = std::sin(Radians(j["half_angle_deg"].NumberIn(1e-3, 90.0)));
    } else if (t->mapping == TextureMapping::kConical) {
      j.Fail("the conical mapping needs \"half_angle_deg\" (the cone's half-angle at its apex)");
    }
    SetTextureTransform(*t, j.Has("transform") ? ParseTransform(j["transform"]) : Affine{});
  }
  return t;
}

namespace {

std::vector<std::array<double, 4>> ParsePlanes(const JsonReader& j) {
  std::vector<std::array<double, 4>> out;
  for (size_t i = 0; i < j.Size(); ++i) {
    const JsonReader p = j.At(i);
    if (!p.IsArray() || p.Size() != 4) p.Fail(fmt::format("a plane must be [a, b, c, d], got {}", p.Describe()));
    out.push_back({p.At(0).Number(), p.At(1).Number(), p.At(2).Number(), p.At(3).Number()});
    const double n = std::hypot(out.back()[0], out.back()[1], out.back()[2]);
    if (!(n > 0) || !std::isfinite(n)) p.Fail("a plane needs a non-zero (and finite) normal (a, b, c)");
  }
  return out;
}

class ModelBuilder {
 public:
  explicit ModelBuilder(Model& m) : m_(m) {}

  // Deeper trees are certainly mistakes, and they would exhaust the stack of the recursive tree code.
  static constexpr int kMaxDepth = 256;

  std::int32_t Node(const JsonReader& j, const Affine& parent, int parentMaterial, int depth = 0) {
    if (!j.IsObject()) j.Fail(fmt::format("a CSG node must be an object, got {}", j.Describe()));
    if (depth >= kMaxDepth) j.Fail(fmt::format("the CSG tree is nested more than {} levels deep", kMaxDepth));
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
    const Affine local = j.Has("transform") ? ParseTransform(j["transform"]) : Affine{};
    const Affine chain = local.Then(parent);
    if (j.Has("transform")) {
      bool finite = IsFinite(chain.t);
      for (int c = 0; c < 3; ++c) finite = finite && IsFinite(chain.L[c]);
      if (!finite) j["transform"].Fail("the transform overflows (composed with its parents it is not finite)");
      if (!(std::fabs(glm::determinant(chain.L)) > 1e-300))
        j["transform"].Fail("the transform is singular (composed with its parents it flattens the solid)");
    }
    int material = parentMaterial;
    if (j.Has("material")) {
      std::shared_ptr<const Texture> texture = m_.textures[static_cast<size_t>(parentMaterial)];  // inherited
      m_.materials.push_back(ParseMaterial(j["material"], m_.materials[static_cast<size_t>(parentMaterial)], &texture));
      m_.textures.push_back(std::move(texture));
      material = static_cast<int>(m_.materials.size()) - 1;
    }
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
      node.prim = static_cast<std::int32_t>(m_.primitives.size()) - 1;
    }
    m_.nodes.push_back(std::move(node));
    return static_cast<std::int32_t>(m_.nodes.size()) - 1;
  }

 private:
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
    return MakePatchSurface(form, patches, b.Bool("closed", false));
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
};

}  // namespace

Material ParseMaterial(const JsonReader& j, const Material& base, std::shared_ptr<const Texture>* texture) {
  j.CheckKeys({"albedo", "specular", "shininess", "retro", "retro_exponent", "mirror", "transparency", "ior",
               "absorption", "fresnel", "texture"});
  if (j.Has("texture") && !texture)
    j["texture"].Fail("a material texture is not allowed here (the ground takes ground.texture)");
  Material m = base;
  if (j.Has("albedo")) {
    m.albedo = j["albedo"].RgbValue();
    for (int c = 0; c < 3; ++c)
      if (m.albedo[c] < 0 || m.albedo[c] > 1) j["albedo"].Fail(fmt::format("must be in [0, 1], got {}", m.albedo[c]));
  }
  if (j.Has("specular")) m.specular = j["specular"].NonNegative();
  if (j.Has("shininess")) m.shininess = j["shininess"].Positive();
  if (j.Has("retro")) m.retro = j["retro"].NonNegative();
  if (j.Has("retro_exponent")) m.retroExponent = j["retro_exponent"].Positive();
  if (j.Has("mirror")) m.mirror = j["mirror"].NumberIn(0, 1);
  if (j.Has("transparency")) m.transparency = j["transparency"].NumberIn(0, 1);
  if (j.Has("ior")) m.ior = j["ior"].Positive();
  if (j.Has("absorption")) {
    // A number (the same α for every channel) or [r, g, b].
    m.absorption = j["absorption"].RgbValue();
    for (int c = 0; c < 3; ++c)
      if (!(m.absorption[c] >= 0) || !std::isfinite(m.absorption[c]))
        j["absorption"].Fail(fmt::format("must be finite and >= 0, got {}", m.absorption[c]));
  }
  if (m.mirror + m.transparency > 1.0)
    j.Fail(fmt::format("mirror + transparency must be <= 1 (the fractions of the surface), got {} + {}", m.mirror,
                       m.transparency));
  if (j.Has("fresnel")) {
    const std::string f = j["fresnel"].String();
    if (f == "none")
      m.fresnel = Fresnel::kNone;
    else if (f == "schlick")
      m.fresnel = Fresnel::kSchlick;
    else if (f == "dielectric")
      m.fresnel = Fresnel::kDielectric;
    else
      j["fresnel"].Fail(fmt::format("must be \"none\", \"schlick\" or \"dielectric\", got \"{}\"", f));
    // A Fresnel lobe of a smooth surface: ρ_s(θ) itself unless `specular` scales it.
    if (m.fresnel != Fresnel::kNone && !j.Has("specular") && !(m.specular > 0.0)) m.specular = 1.0;
  }
  if (j.Has("texture")) *texture = ParseTexture(j["texture"], false, m.albedo);
  return m;
}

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
  return m;
}

Model LoadModel(const std::string& file) {
  const JsonDocument doc = JsonDocument::Load(file);
  return ParseModel(doc.Root());
}

std::optional<SunSpec> ParseSun(const JsonReader& j) {
  if (j.IsNull()) return std::nullopt;
  if (!j.IsObject()) j.Fail(fmt::format("must be an object or null, got {}", j.Describe()));
  j.CheckKeys({"azimuth_deg", "elevation_deg", "direction", "latitude_deg", "longitude_deg", "time", "elevation_m",
               "pressure_hpa", "temperature_c"});
  const bool angles = j.Has("azimuth_deg") || j.Has("elevation_deg");
  const bool direction = j.Has("direction");
  const bool place = j.Has("latitude_deg") || j.Has("longitude_deg") || j.Has("time") || j.Has("elevation_m") ||
                     j.Has("pressure_hpa") || j.Has("temperature_c");
  static const char* kForms =
      "azimuth_deg + elevation_deg, or direction, or latitude_deg + longitude_deg + time (or null for no sun)";
  if (int(angles) + int(direction) + int(place) > 1) j.Fail(fmt::format("give one of {}, not a mix", kForms));
  if (!angles && !direction && !place) j.Fail(fmt::format("empty; give {}", kForms));
  SunSpec s;
  if (direction) {
    const Vec3 d = j["direction"].Vec3Value();
    if (!(glm::length(d) > 0) || !IsFinite(d / glm::length(d)))
      j["direction"].Fail("must be a non-zero vector (towards the sun)");
    s.dirToSun = glm::normalize(d);
    s.elevation_deg = Degrees(std::asin(std::clamp(s.dirToSun.z, -1.0, 1.0)));
    s.azimuth_deg = std::fmod(Degrees(std::atan2(s.dirToSun.x, s.dirToSun.y)) + 360.0, 360.0);
    return s;
  }
  if (place) return SunFromPlaceAndTime(j);
  s.azimuth_deg = j["azimuth_deg"].Number();
  s.elevation_deg = j["elevation_deg"].NumberIn(-90, 90);
  const double A = Radians(s.azimuth_deg), h = Radians(s.elevation_deg);
  s.dirToSun = Vec3(std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h));
  return s;
}

namespace {

CameraSpec ParseCamera(const JsonReader& j) {
  j.CheckKeys({"position", "look_at", "up", "width", "height", "focal_length_mm", "pixel_pitch_um", "hfov_deg",
               "projection", "view_width_m", "line_spacing_m", "optics"});
  CameraSpec c;
  c.position = j["position"].Vec3Value();
  c.lookAt = j["look_at"].Vec3Value();
  const Vec3 view = c.lookAt - c.position;
  if (!(glm::length(view) > 0)) j["look_at"].Fail("must differ from camera.position");
  if (!IsFinite(view / glm::length(view))) j["look_at"].Fail("too far from camera.position (the distance overflows)");
  if (j.Has("up")) {
    c.up = j["up"].Vec3Value();
    if (!(glm::length(c.up) > 0) || !IsFinite(c.up / glm::length(c.up))) j["up"].Fail("must be a non-zero vector");
  }
  c.width = j["width"].IntIn(1, 32768);
  c.height = j["height"].IntIn(1, 32768);
  std::string projection = "perspective";
  if (j.Has("projection")) {
    projection = j["projection"].String();
    if (projection == "orthographic" || projection == "isometric")
      c.model = CameraModel::kOrthographic;
    else if (projection == "pushbroom")
      c.model = CameraModel::kPushbroom;
    else if (projection == "panoramic")
      c.model = CameraModel::kPanoramic;
    else if (projection != "perspective")
      j["projection"].Fail(
          fmt::format("must be \"perspective\", \"orthographic\", \"isometric\", \"pushbroom\" or "
                      "\"panoramic\", got \"{}\"",
                      projection));
  }
  if (projection == "isometric") {
    // §1.5.1: the view along a cube diagonal, so that X, Y and Z appear at 120° with equal scale; the
    // octant is the one the given position lies in (seen from look_at).
    const Vec3 v = c.position - c.lookAt;
    const Vec3 diag(v.x < 0 ? -1 : 1, v.y < 0 ? -1 : 1, v.z < 0 ? -1 : 1);
    c.position = c.lookAt + glm::length(v) * diag / std::sqrt(3.0);
  }
  const bool ortho = c.model == CameraModel::kOrthographic;
  if (j.Has("view_width_m") != ortho)
    ortho ? j.Fail("an orthographic or isometric camera needs view_width_m (the width of the view in metres)")
          : j["view_width_m"].Fail("applies only to an orthographic or isometric camera");
  if (j.Has("line_spacing_m") != (c.model == CameraModel::kPushbroom))
    c.model == CameraModel::kPushbroom
        ? j.Fail("a pushbroom camera needs line_spacing_m (the platform's travel between image rows, metres)")
        : j["line_spacing_m"].Fail("applies only to a pushbroom camera");
  if (ortho) {
    if (j.Has("hfov_deg") || j.Has("focal_length_mm") || j.Has("pixel_pitch_um"))
      j.Fail("an orthographic camera has no field of view: give view_width_m only");
    c.viewWidth_m = j["view_width_m"].Positive();
    return c;
  }
  if (c.model == CameraModel::kPushbroom) c.lineSpacing_m = j["line_spacing_m"].Positive();
  if (j.Has("hfov_deg")) {
    if (j.Has("focal_length_mm") || j.Has("pixel_pitch_um"))
      j.Fail("give either hfov_deg or focal_length_mm + pixel_pitch_um, not both");
    const double f = j["hfov_deg"].Number();
    const double maxFov = c.model == CameraModel::kPanoramic ? 360.0 : 180.0;
    const bool ok = c.model == CameraModel::kPanoramic ? (f > 0 && f <= maxFov) : (f > 0 && f < maxFov);
    if (!ok)
      j["hfov_deg"].Fail(fmt::format("must be in (0, {}{} degrees, got {}", maxFov,
                                     c.model == CameraModel::kPanoramic ? "]" : ")", f));
    c.hfov_deg = f;
  } else {
    if (!j.Has("focal_length_mm") && !j.Has("pixel_pitch_um"))
      j.Fail("needs hfov_deg, or focal_length_mm and pixel_pitch_um");
    if (!j.Has("pixel_pitch_um"))
      throw InputError(j.file(), j.path() + ".pixel_pitch_um",
                       "required with focal_length_mm (or give hfov_deg instead)");
    if (!j.Has("focal_length_mm"))
      throw InputError(j.file(), j.path() + ".focal_length_mm",
                       "required with pixel_pitch_um (or give hfov_deg instead)");
    c.focalLength_mm = j["focal_length_mm"].Positive();
    c.pixelPitch_um = j["pixel_pitch_um"].Positive();
  }
  return c;
}

CameraOptics ParseOptics(const JsonReader& j) {
  j.CheckKeys({"f_number", "transmittance", "exposure_s", "cos4", "vignetting"});
  CameraOptics o;
  if (j.Has("f_number")) o.fNumber = j["f_number"].NumberIn(0.5, 1000);
  if (j.Has("transmittance")) {
    o.transmittance = j["transmittance"].NumberIn(0, 1);
    if (!(o.transmittance > 0)) j["transmittance"].Fail("must be > 0 (no light would reach the image)");
  }
  if (j.Has("exposure_s")) o.exposure_s = j["exposure_s"].NumberIn(0, 1e6);
  o.cos4 = j.Bool("cos4", true);
  if (j.Has("vignetting")) {
    o.vignetting = j["vignetting"].NumberIn(0, 1);
    if (!(o.vignetting < 1)) j["vignetting"].Fail("must be < 1 (1 would black out the image corners)");
  }
  return o;
}

// An extended source sampled as points (§1.2.3): `lights[i]` with `shape` {"rectangle": {"u", "v"}} (a
// parallelogram centred on `position` with edge vectors u, v) or {"disc": {"radius"}} (normal to `axis`),
// and `samples` points sharing I₀ equally. Rectangles use a √N × √N grid of cell centres; discs the
// equal-area Vogel spiral r_k = R √((k + ½)/N), φ_k = k·137.5°.
void AppendExtendedSource(const JsonReader& l, const PointLight& p, std::vector<PointLight>& out) {
  const JsonReader shape = l["shape"];
  shape.CheckKeys({"rectangle", "disc"});
  const int n = l.Has("samples") ? l["samples"].IntIn(1, 4096) : 16;
  if (shape.Has("rectangle") == shape.Has("disc")) shape.Fail("give one of \"rectangle\" or \"disc\"");
  std::vector<Vec3> offsets;
  if (shape.Has("rectangle")) {
    const JsonReader r = shape["rectangle"];
    r.CheckKeys({"u", "v"});
    const Vec3 u = r["u"].Vec3Value(), v = r["v"].Vec3Value();
    if (!(glm::length(glm::cross(u, v)) > 0)) r.Fail("u and v must be non-zero and not parallel");
    const int k = static_cast<int>(std::lround(std::sqrt(n)));
    if (k * k != n)
      l["samples"].Fail(fmt::format("a rectangle's samples form a k x k grid: give a square number, got {}", n));
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) offsets.push_back(((a + 0.5) / k - 0.5) * u + ((b + 0.5) / k - 0.5) * v);
  } else {
    const JsonReader d = shape["disc"];
    d.CheckKeys({"radius"});
    const double radius = d["radius"].Positive();
    const Vec3 e1 = AnyPerpendicular(p.axis), e2 = glm::cross(p.axis, e1);
    for (int k = 0; k < n; ++k) {
      const double r = radius * std::sqrt((k + 0.5) / n), phi = Radians(137.50776405003785) * k;
      offsets.push_back(r * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
  }
  for (const Vec3& o : offsets) {
    PointLight q = p;
    q.position = p.position + o;
    q.intensity = p.intensity / static_cast<double>(offsets.size());
    out.push_back(q);
  }
}

// `objects[i].model` as a file path: resolved against the scene file's directory; a file shared by several
// objects is read once.
std::shared_ptr<const Model> LoadReferencedModel(const JsonReader& m, const std::filesystem::path& sceneDir,
                                                 std::map<std::string, std::shared_ptr<const Model>>& cache) {
  const std::string given = m.String();
  if (given.empty()) m.Fail("must be a model file path or an inline model object, got an empty string");
  std::filesystem::path p = given;
  if (p.is_relative()) p = (sceneDir / p).lexically_normal();
  const std::string file = p.string();
  if (auto it = cache.find(file); it != cache.end()) return it->second;
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  if (!std::filesystem::exists(st)) m.Fail(fmt::format("cannot open model file {}: no such file", file));
  if (std::filesystem::is_directory(st)) m.Fail(fmt::format("model file {} is a directory", file));
  try {
    auto model = std::make_shared<const Model>(LoadModel(file));
    cache.emplace(file, model);
    return model;
  } catch (const InputError& e) {
    if (e.file() == file && e.jsonPath().empty() && e.problem().rfind("cannot open", 0) == 0)
      m.Fail(fmt::format("cannot open model file {}: {}", file, e.problem().substr(e.problem().find(':') + 2)));
    // The problem is inside the model file: name it (and its path there), and where it was referenced.
    throw InputError(e.file(), e.jsonPath(), fmt::format("{} (model of {}: {})", e.problem(), m.file(), m.path()));
  }
}

}  // namespace

namespace {

// "clouds": [{"ellipsoids": [{"center", "radii"}, ...], "albedo", "texture_share", "terms", "frequency",
// "contrast", "threshold_centre", "threshold_edge", "range"}, ...] (§6.5.2, docs/file-formats.md).
std::vector<Cloud> ParseClouds(const JsonReader& j) {
  j.ExpectArray();
  std::vector<Cloud> clouds;
  size_t total = 0;
  for (size_t i = 0; i < j.Size(); ++i) {
    const JsonReader c = j.At(i);
    c.CheckKeys({"ellipsoids", "albedo", "texture_share", "terms", "frequency", "contrast", "threshold_centre",
                 "threshold_edge", "range"});
    Cloud cl;
    const JsonReader es = c["ellipsoids"];
    es.ExpectArray();
    if (es.Size() == 0) es.Fail("must list at least one ellipsoid");
    for (size_t k = 0; k < es.Size(); ++k) {
      const JsonReader e = es.At(k);
      e.CheckKeys({"center", "radii"});
      CloudEllipsoid ce;
      ce.center = e["center"].Vec3Value();
      ce.radii = e["radii"].Vec3Value();
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(ce.center[a])) e["center"].Fail("must be finite");
        if (!(ce.radii[a] > 0) || !std::isfinite(ce.radii[a]))
          e["radii"].Fail(fmt::format("must be finite and > 0, got {}", ce.radii[a]));
      }
      cl.ellipsoids.push_back(ce);
    }
    total += cl.ellipsoids.size();
    if (total > static_cast<size_t>(kMaxCloudEllipsoids))
      es.Fail(fmt::format("too many cloud ellipsoids in the scene (at most {} in all)", kMaxCloudEllipsoids));
    if (c.Has("albedo")) {
      cl.albedo = c["albedo"].RgbValue();
      for (int a = 0; a < 3; ++a)
        if (!(cl.albedo[a] >= 0 && cl.albedo[a] <= 1))
          c["albedo"].Fail(fmt::format("must be in [0, 1], got {}", cl.albedo[a]));
    }
    if (c.Has("texture_share")) cl.textureShare = c["texture_share"].NumberIn(0, 1);
    if (c.Has("terms")) cl.terms = c["terms"].IntIn(1, 12);
    if (c.Has("frequency")) cl.frequency = c["frequency"].Positive();
    if (c.Has("threshold_centre")) cl.thresholdCentre = c["threshold_centre"].NumberIn(-10, 10);
    if (c.Has("threshold_edge")) cl.thresholdEdge = c["threshold_edge"].NumberIn(-10, 10);
    if (c.Has("range")) cl.range = c["range"].Positive();
    double sumC = 0.0, amp = 1.0;
    for (int t = 0; t < cl.terms; ++t, amp /= std::sqrt(2.0)) sumC += amp;
    if (c.Has("contrast")) cl.contrast = c["contrast"].NumberIn(0, 1e6);
    if (cl.contrast < sumC / cl.terms)
      (c.Has("contrast") ? c["contrast"] : c)
          .Fail(fmt::format(
              "contrast T0 = {} must be >= {:.4f} (the sum of the {} amplitudes / {}) so that the texture is >= 0",
              cl.contrast, sumC / cl.terms, cl.terms, cl.terms));
    clouds.push_back(std::move(cl));
  }
  return clouds;
}

}  // namespace

SceneDescription ParseSceneDescription(const JsonReader& j, std::initializer_list<const char*> extraKeys,
                                       bool allowObjects) {
  j.ExpectObject();
  std::vector<const char*> keys = {"camera", "sun", "sky", "atmosphere", "ground", "lights", "render", "clouds"};
  if (allowObjects) keys.push_back("objects");
  for (const char* k : extraKeys) keys.push_back(k);
  for (const std::string& k : j.Keys()) {
    bool ok = k[0] == '_';
    for (const char* a : keys) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : keys) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(j.file(), k, fmt::format("unknown key (expected one of: {})", list));
    }
  }
  SceneDescription d;
  d.file = j.file();
  d.camera = ParseCamera(j["camera"]);
  if (j["camera"].Has("optics")) d.optics = ParseOptics(j["camera"]["optics"]);
  if (j.Has("sun")) d.sun = ParseSun(j["sun"]);
  if (j.Has("sky") && !j["sky"].IsNull()) {
    const JsonReader s = j["sky"];
    s.CheckKeys({"diffuse_ratio", "distribution", "color_temperature_k", "cloud_cover"});
    if (s.Has("diffuse_ratio")) d.diffuseRatio = s["diffuse_ratio"].NumberIn(0, 100);
    if (s.Has("distribution")) {
      const JsonReader t = s["distribution"];
      if (t.IsNumber()) {
        d.cieSkyType = t.IntIn(1, 15);
      } else {
        const std::string name = t.String();
        if (name == "cie_overcast")
          d.cieSkyType = 1;
        else if (name == "cie_intermediate")
          d.cieSkyType = 7;
        else if (name == "cie_clear")
          d.cieSkyType = 12;
        else if (name != "uniform")
          t.Fail(
              fmt::format("must be \"uniform\", \"cie_overcast\", \"cie_intermediate\", \"cie_clear\" or a CIE "
                          "standard sky type 1 ... 15, got \"{}\"",
                          name));
      }
    }
    if (s.Has("color_temperature_k")) d.skyTemperatureK = s["color_temperature_k"].NumberIn(1000, 100000);
    if (s.Has("cloud_cover")) d.cloudCover = s["cloud_cover"].NumberIn(0, 1);
  }
  if (j.Has("atmosphere") && !j["atmosphere"].IsNull()) {
    const JsonReader a = j["atmosphere"];
    a.CheckKeys({"tau0", "spectral", "sun_temperature_k", "pressure_hpa", "ozone_cm", "water_cm", "extinction_per_km",
                 "visibility_km", "airlight", "length_unit_m"});
    if (a.Has("tau0")) d.tau0 = a["tau0"].NumberIn(0, 5);
    d.spectral = a.Bool("spectral", false);
    if (a.Has("sun_temperature_k")) d.sunTemperatureK = a["sun_temperature_k"].NumberIn(1000, 100000);
    if (a.Has("pressure_hpa")) d.clearSky.pressure_hpa = a["pressure_hpa"].NumberIn(1, 1100);
    if (a.Has("ozone_cm")) d.clearSky.ozone_cm = a["ozone_cm"].NumberIn(0, 1);
    if (a.Has("water_cm")) d.clearSky.water_cm = a["water_cm"].NumberIn(0, 10);
    if (a.Has("extinction_per_km") && a.Has("visibility_km"))
      a.Fail("give extinction_per_km or visibility_km, not both");
    if (a.Has("extinction_per_km")) {
      const Rgb b = a["extinction_per_km"].RgbValue();
      for (int c = 0; c < 3; ++c)
        if (!(b[c] >= 0 && b[c] <= 1000))
          a["extinction_per_km"].Fail(fmt::format("must be in [0, 1000], got {}", b[c]));
      d.extinctionPerKm = b;
    }
    if (a.Has("visibility_km")) d.extinctionPerKm = Rgb(3.912 / a["visibility_km"].NumberIn(1e-3, 1e4));  // Koschmieder
    if (a.Has("airlight")) {
      const Rgb l = a["airlight"].RgbValue();
      for (int c = 0; c < 3; ++c)
        if (!(l[c] >= 0)) a["airlight"].Fail("must be >= 0");
      d.airlight = l;
    }
    if (a.Has("length_unit_m")) d.lengthUnit_m = a["length_unit_m"].Positive();
  }
  if (j.Has("ground")) {
    const JsonReader g = j["ground"];
    if (g.IsNull()) {
      d.ground.reset();
    } else {
      g.CheckKeys({"height", "albedo", "material", "reflected_light", "texture"});
      d.groundReflection = g.Bool("reflected_light", false);
      Ground gr;
      gr.material.albedo = Rgb(0.3);
      if (g.Has("material")) gr.material = ParseMaterial(g["material"], gr.material);
      if (g.Has("height")) gr.height = g["height"].Number();
      if (g.Has("albedo")) {
        gr.material.albedo = g["albedo"].RgbValue();
        for (int c = 0; c < 3; ++c)
          if (gr.material.albedo[c] < 0 || gr.material.albedo[c] > 1) g["albedo"].Fail("must be in [0, 1]");
      }
      if (g.Has("texture")) gr.texture = ParseTexture(g["texture"], true, gr.material.albedo);
      d.ground = gr;
    }
  }
  if (j.Has("clouds")) d.clouds = ParseClouds(j["clouds"]);
  if (j.Has("lights")) {
    const JsonReader L = j["lights"];
    for (size_t i = 0; i < L.Size(); ++i) {
      const JsonReader l = L.At(i);
      l.CheckKeys({"position", "intensity", "axis", "exponent", "shape", "samples"});
      PointLight p;
      p.position = l["position"].Vec3Value();
      if (l.Has("intensity")) {
        p.intensity = l["intensity"].RgbValue();
        for (int c = 0; c < 3; ++c)
          if (p.intensity[c] < 0) l["intensity"].Fail("must be >= 0");
      }
      if (l.Has("axis")) {
        p.axis = l["axis"].Vec3Value();
        if (!(glm::length(p.axis) > 0)) l["axis"].Fail("must be a non-zero vector");
        p.axis = glm::normalize(p.axis);
      }
      if (l.Has("exponent")) p.exponent = l["exponent"].NonNegative();
      if (l.Has("shape"))
        AppendExtendedSource(l, p, d.lights);
      else if (l.Has("samples"))
        l["samples"].Fail("needs a \"shape\" (an extended source)");
      else
        d.lights.push_back(p);
    }
  }
  if (j.Has("render")) {
    const JsonReader r = j["render"];
    r.CheckKeys({"shadows", "samples_per_pixel", "exposure", "response", "max_depth", "min_weight"});
    if (r.Has("response")) {
      const JsonReader c = r["response"];
      ResponseCurve curve;
      if (c.IsString()) {
        const std::string k = c.String();
        if (k == "srgb")
          curve.kind = ResponseCurve::Kind::kSrgb;
        else if (k == "linear")
          curve.kind = ResponseCurve::Kind::kLinear;
        else
          c.Fail(fmt::format("must be \"srgb\", \"linear\", {{\"gamma\": g}} or {{\"film\": {{...}}}}, got \"{}\"", k));
      } else {
        c.CheckKeys({"gamma", "film"});
        if (c.Has("gamma") == c.Has("film")) c.Fail("give one of \"gamma\" or \"film\"");
        if (c.Has("gamma")) {
          curve.kind = ResponseCurve::Kind::kGamma;
          curve.gamma = c["gamma"].NumberIn(0.1, 10);
        } else {
          const JsonReader f = c["film"];
          f.CheckKeys({"d_fog", "d_max", "gamma", "lg_h_mid"});
          curve.kind = ResponseCurve::Kind::kFilm;
          if (f.Has("d_fog")) curve.dFog = f["d_fog"].NumberIn(0, 10);
          if (f.Has("d_max")) curve.dMax = f["d_max"].NumberIn(0, 10);
          if (!(curve.dMax > curve.dFog)) f.Fail("d_max must exceed d_fog");
          if (f.Has("gamma")) curve.filmGamma = f["gamma"].NumberIn(0.01, 10);
          if (f.Has("lg_h_mid")) curve.lgHMid = f["lg_h_mid"].NumberIn(-20, 20);
        }
      }
      d.settings.response = curve;
    }
    d.settings.shadows = r.Bool("shadows", true);
    if (r.Has("samples_per_pixel")) {
      const int spp = r["samples_per_pixel"].IntIn(1, 1024);
      const int n = static_cast<int>(std::lround(std::sqrt(spp)));
      if (n * n != spp)
        r["samples_per_pixel"].Fail(
            fmt::format("must be a square number (1, 4, 9, 16, ...): the samples form an n x n grid, got {}", spp));
      d.settings.samplesPerPixel = spp;
    }
    if (r.Has("exposure")) d.settings.exposure = r["exposure"].Positive();
    if (r.Has("max_depth")) d.settings.maxDepth = r["max_depth"].IntIn(0, 64);
    if (r.Has("min_weight")) d.settings.minWeight = r["min_weight"].NumberIn(0, 1);
  }
  if (allowObjects && j.Has("objects")) {
    const JsonReader objs = j["objects"];
    const std::filesystem::path dir = std::filesystem::path(j.file()).parent_path();
    std::map<std::string, std::shared_ptr<const Model>> cache;
    for (size_t i = 0; i < objs.Size(); ++i) {
      const JsonReader o = objs.At(i);
      o.CheckKeys({"model", "position", "azimuth_deg"});
      PlacedModel pm;
      const JsonReader m = o["model"];
      if (m.IsString()) {
        pm.model = LoadReferencedModel(m, dir, cache);
      } else if (m.IsObject()) {
        pm.model = std::make_shared<const Model>(ParseModel(m));
      } else {
        m.Fail(fmt::format("must be a model file path or an inline model object, got {}", m.Describe()));
      }
      pm.position = o.Has("position") ? o["position"].Vec3Value() : Vec3(0.0);
      pm.azimuth_deg = o.Has("azimuth_deg") ? o["azimuth_deg"].Number() : 0.0;
      d.objects.push_back(pm);
    }
  }
  return d;
}

SceneDescription LoadSceneDescription(const std::string& file) {
  const JsonDocument doc = JsonDocument::Load(file);
  return ParseSceneDescription(doc.Root());
}

namespace {

// The CIE sky tables of the last few (type, sun) pairs: recognition builds one scene per hypothesis under
// the same conditions, and a table costs ~2.5·10⁷ multiply-adds. Immutable once built, so shared freely.
std::shared_ptr<const SkyDistribution> CachedSkyDistribution(int type, const Vec3& toSun) {
  struct Entry {
    int type;
    Vec3 sun;
    std::shared_ptr<const SkyDistribution> dist;
  };
  static std::mutex mutex;
  static std::vector<Entry> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const Entry& e : cache)
      if (e.type == type && e.sun == toSun) return e.dist;
  }
  auto dist = std::make_shared<const SkyDistribution>(CieStandardSky(type), toSun);
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.push_back({type, toSun, dist});
  return dist;
}

}  // namespace

Lighting MakeLighting(const SceneDescription& d) {
  Lighting L;
  const bool sunUp = d.sun && d.sun->elevation_deg > 0.0;
  // The sun's irradiance normal to the beam: 1 in relative units, or (atmosphere.spectral) the Planck
  // colour of a 5770 K blackbody attenuated by exp(−τ(λ) m) per band, with the extraterrestrial G band = 1.
  Rgb sunIrr(1.0);
  if (d.spectral && d.sun)
    sunIrr = PlanckBandWeights(d.sunTemperatureK) * DirectBeamTransmittance(d.tau0, d.sun->elevation_deg);
  // Horizontal sky irradiance, as a fraction of the sun's (G band) normal irradiance. Without a direct sun
  // the scale is arbitrary (exposure normalises it), so the sky alone is given unit irradiance.
  double eSky;
  if (d.diffuseRatio)
    eSky = *d.diffuseRatio;
  else if (sunUp)
    eSky = EstimateDiffuseRatio(d.tau0, d.sun->elevation_deg);
  else
    eSky = 1.0;
  if (!sunUp && d.diffuseRatio && *d.diffuseRatio == 0.0 && d.lights.empty()) eSky = 0.0;
  if (d.spectral && sunUp) eSky *= sunIrr.g;
  if (d.cloudCover > 0.0 && sunUp) {
    const ClearSkyIrradiance clear{sunIrr.g, eSky};
    const ClearSkyIrradiance cloudy = CloudCorrected(clear, d.cloudCover, d.sun->elevation_deg);
    sunIrr *= clear.directNormal > 0.0 ? cloudy.directNormal / clear.directNormal : 0.0;
    eSky = cloudy.diffuseHorizontal;
  }
  if (d.sun) L.sun = SunLight{d.sun->dirToSun, sunIrr};
  Rgb skyColour(1.0);
  if (d.skyTemperatureK)
    skyColour = PlanckBandWeights(*d.skyTemperatureK);
  else if (d.spectral)
    skyColour = PlanckBandWeights(12000.0);
  L.sky.radiance = skyColour * (eSky / kPi);
  if (d.cieSkyType && L.sky.IsOn()) {
    // A sun below the horizon still orients the sky's brightness (twilight); no sun: the zenith.
    const Vec3 toSun = d.sun ? d.sun->dirToSun : Vec3(0, 0, 1);
    L.sky.distribution = CachedSkyDistribution(*d.cieSkyType, toSun);
  }
  L.points = d.lights;
  if (d.groundReflection && d.ground) {
    // The ground's unshadowed horizontal irradiance: the beam on the horizontal plus the whole sky.
    Rgb eg = kPi * L.sky.radiance;
    if (sunUp) eg += sunIrr * d.sun->dirToSun.z;
    const Rgb albedo = d.ground->texture ? d.ground->texture->mean : d.ground->material.albedo;  // a texture: its mean
    L.groundRadiance = albedo * eg / kPi;
  }
  if (d.extinctionPerKm) {
    L.haze.beta = *d.extinctionPerKm * (d.lengthUnit_m / 1000.0);
    if (d.airlight)
      L.haze.airlight = *d.airlight;
    else
      L.haze.airlight = L.sky.radiance * (L.sky.distribution ? L.sky.distribution->HorizonScale() : 1.0);
  }
  return L;
}

Scene BuildScene(const SceneDescription& d) {
  Scene s;
  s.camera = Camera(d.camera);
  s.lighting = MakeLighting(d);
  s.ground = d.ground;
  s.settings = d.settings;
  s.optics = d.optics;
  s.clouds = d.clouds;
  for (const PlacedModel& pm : d.objects) s.AddObject(*pm.model, pm.position, pm.azimuth_deg);
  s.Finalize();
  return s;
}

}  // namespace etalon
