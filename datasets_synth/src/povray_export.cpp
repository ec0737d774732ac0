#include "etalon/datasets_synth/povray_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <regex>
#include <sstream>

#include "etalon/core/colour.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/texture.h"
#include "external_process.h"
#include "primitive_shapes.h"

namespace etalon::pov {
namespace {

std::string Num(double v) { return fmt::format("{:.17g}", v); }
std::string V(const Vec3& v) { return fmt::format("<{}, {}, {}>", Num(v.x), Num(v.y), Num(v.z)); }
std::string Rgbs(const Vec3& c) { return fmt::format("rgb <{}, {}, {}>", Num(c.x), Num(c.y), Num(c.z)); }

// POV plane { N, D } is the half-space N·p ≤ D; etalon's n·p + d ≥ 0 is N = −n, D = d.
std::string PovPlane(const Plane& pl) { return fmt::format("plane {{ {}, {} }}", V(-pl.n), Num(pl.d)); }

std::string BoundedBy(const Bounds3& b) {
  const double pad = 1e-6 * glm::length(b.Diagonal()) + 1e-9 * std::fmax(MaxAbsComponent(b.lo), MaxAbsComponent(b.hi));
  return fmt::format(" bounded_by {{ box {{ {}, {} }} }}", V(b.lo - Vec3(pad)), V(b.hi + Vec3(pad)));
}

// The point where three planes meet (nullopt when they are nearly dependent).
std::optional<Vec3> Meet(const Plane& p, const Plane& q, const Plane& r) {
  const Vec3 qr = glm::cross(q.n, r.n);
  const double det = glm::dot(p.n, qr);
  if (std::fabs(det) < 1e-12) return std::nullopt;
  return (-p.d * qr - q.d * glm::cross(r.n, p.n) - r.d * glm::cross(p.n, q.n)) / det;
}

// POV's own box/sphere/cylinder/cone, where the primitive is exactly one of those.
std::optional<std::string> NativeShape(const Primitive& p) {
  if (const auto box = synth::AsAxisBox(p)) return fmt::format("box {{ {}, {} }}", V(box->lo), V(box->hi));
  if (const auto ball = synth::AsSphere(p))
    return fmt::format("sphere {{ {}, {} }}", V(ball->centre), Num(ball->radius));
  if (const auto cone = synth::AsConeFrustum(p)) {
    const double r0 = cone->baseRadius, r1 = cone->topRadius;
    if (std::fabs(r0 - r1) <= 1e-12 * std::fmax(r0, r1))
      return fmt::format("cylinder {{ {}, {}, {} }}", V(cone->base), V(cone->top), Num(r0));
    return fmt::format("cone {{ {}, {}, {}, {} }}", V(cone->base), Num(r0), V(cone->top), Num(r1));
  }
  return std::nullopt;
}

std::string PovQuadric(const Quadric& quadric) {
  // Etalon f = xᵀA x + 2bᵀx + c (x = p − origin, inside f ≥ 0); POV A x² + B y² + C z² + D xy + E xz + F yz
  // + G x + H y + I z + J, inside < 0: negate everything.
  const synth::WorldQuadric q = synth::ToWorld(quadric);
  const Mat3& A = q.A;
  return fmt::format("quadric {{ <{}, {}, {}>, <{}, {}, {}>, <{}, {}, {}>, {} translate {} }}", Num(-A[0][0]),
                     Num(-A[1][1]), Num(-A[2][2]), Num(-2 * A[0][1]), Num(-2 * A[0][2]), Num(-2 * A[1][2]),
                     Num(-2 * q.b.x), Num(-2 * q.b.y), Num(-2 * q.b.z), Num(-q.c), V(q.origin));
}

// An empty solid, for a CSG node whose operands were all dropped as empty.
const char* kEmptySolid = "intersection { plane { x, 0 } plane { -x, -1 } }";

struct Writer {
  const Scene& scene;
  const PovExportOptions& opt;
  std::ostringstream out;

  // kShaded: the display mapping of AutoExposure (a white surface facing the sun and sky maps to 1): the sky's
  // share of that white, POV's ambient.
  double SkyShare() const {
    const Lighting& L = scene.lighting;
    const double sun = L.sun ? Luminance(L.sun->irradiance) : 0.0;
    const double sky = kPi * Luminance(L.sky.radiance);
    return sun + sky > 0 ? sky / (sun + sky) : 1.0;
  }

  std::string Texture(const Material& m) const {
    // kRadiosity: no ambient term; the sky reaches the surface through radiosity gathering.
    std::string f =
        fmt::format("finish {{ ambient {} diffuse 1", opt.mode == PovMode::kRadiosity ? "0" : Num(SkyShare()));
    if (m.HasSpecular()) f += fmt::format(" phong {} phong_size {}", Num(m.specular), Num(m.shininess));
    if (!m.IsOptical()) return fmt::format("texture {{ pigment {{ {} }} {} }} }}", Rgbs(m.albedo), f);
    // The ray tree (renderer/src/ray_tree.h): L = (1 − ρ − τ) L_local + (ρ + τ R) L(r) + τ (1 − R) L(t).
    // POV: transmit τ keeps (1 − τ) of the pigment's shading, so the pigment is scaled by (1 − ρ − τ)/(1 − τ);
    // reflection { ρ, ρ + τ fresnel on } is ρ + τ R; conserve_energy takes the reflected share from the
    // transmitted light; the interior's ior drives refraction and Fresnel.
    const double tau = m.transparency;
    const double keep = tau < 1.0 ? std::max(0.0, 1.0 - m.mirror - tau) / (1.0 - tau) : 0.0;
    const Rgb a = m.albedo * keep;
    if (tau > 0.0)
      f += fmt::format(" reflection {{ {}, {} fresnel on }} conserve_energy", Num(m.mirror), Num(m.mirror + tau));
    else
      f += fmt::format(" reflection {{ {} }}", Num(m.mirror));
    std::string interior;
    if (tau > 0.0) {
      interior = fmt::format(" interior {{ ior {}", Num(m.ior));
      // Bouguer–Lambert e^(−α r): POV's exponential fade (fade_power ≥ 1000) e^(−r/fade_distance), grey only
      // (the mean α of the channels).
      const double alpha = (m.absorption.r + m.absorption.g + m.absorption.b) / 3.0;
      if (alpha > 0.0) interior += fmt::format(" fade_distance {} fade_power 1001 fade_color rgb 0", Num(1.0 / alpha));
      interior += " }";
    }
    return fmt::format("texture {{ pigment {{ rgbt <{}, {}, {}, {}> }} {} }} }}{}", Num(a.r), Num(a.g), Num(a.b),
                       Num(tau), f, interior);
  }

  // A planar checker texture of the ground (texture.h) as POV's checker pigment; "" for any other texture.
  // etalon: s = A (X, Y) + b, a1 where ⌊s₀⌋ + ⌊s₁⌋ is even. POV evaluates its checker (colour 1 where
  // ⌊x⌋ + ⌊y⌋ + ⌊z⌋ is even) at M⁻¹ p for a pigment transformed by M: M⁻¹ p = (A (x, y) + b, z − h + ½), the
  // ground plane in the middle of a layer of cubes.
  std::string GroundChecker() const {
    const etalon::Texture* t = scene.MaterialTexture(scene.groundMaterial());
    if (!t || !t->albedo || t->bump || t->albedo->kind != TextureField::Kind::kChecker ||
        t->mapping != TextureMapping::kPlanar)
      return "";
    const Affine& w = t->toTexture;  // the ground's texture transform: only the identity here
    if (w.L != Mat3(1.0) || w.t != Vec3(0.0)) return "";
    const TextureField& f = *t->albedo;
    const glm::dmat2 A(f.row0.x, f.row1.x, f.row0.y, f.row1.y);  // column-major: A[c][r]
    const glm::dmat2 Ai = glm::inverse(A);
    const glm::dvec2 ti = -(Ai * glm::dvec2(f.row0.z, f.row1.z));
    // POV's matrix maps p (row vector) to p·M + t: the rows of M's linear part are the images of x, y, z.
    const double h = scene.ground->height;
    const std::string m = fmt::format("matrix <{}, {}, 0, {}, {}, 0, 0, 0, 1, {}, {}, {}>", Num(Ai[0][0]),
                                      Num(Ai[0][1]), Num(Ai[1][0]), Num(Ai[1][1]), Num(ti.x), Num(ti.y), Num(h - 0.5));
    return fmt::format("texture {{ pigment {{ checker {}, {} {} }} finish {{ ambient {} diffuse 1 }} }}", Rgbs(f.a1),
                       Rgbs(f.a2), m, Num(SkyShare()));
  }

  std::string FlatTexture(int id) const {
    if (opt.mode == PovMode::kId) {
      const cv::Vec3d c = PovIdColour(id);
      return fmt::format("texture {{ pigment {{ {} }} finish {{ ambient 1 diffuse 0 }} }}",
                         Rgbs(Vec3(c[0], c[1], c[2])));
    }
    return "texture { pigment { rgb 1 } finish { ambient 0 diffuse 1 } }";
  }

  void Node(const CsgTree& tree, std::int32_t ni, int depth) {
    const CsgNode& n = tree.nodes()[static_cast<size_t>(ni)];
    const std::string pad(static_cast<size_t>(2 * depth), ' ');
    if (n.op == CsgOp::kPrimitive) {
      const Primitive& p = scene.primitives()[static_cast<size_t>(n.prim)];
      std::string s = ExportPovPrimitive(p, opt.nativeShapes, opt.boundedBy);
      if (opt.mode == PovMode::kShaded || opt.mode == PovMode::kRadiosity)
        s = fmt::format("object {{ {} {} }}", s, Texture(scene.materials()[static_cast<size_t>(p.material)]));
      out << pad << s << "\n";
      return;
    }
    if (n.children.empty()) {
      out << pad << kEmptySolid << "\n";
      return;
    }
    if (n.op == CsgOp::kComplement) {
      out << pad << "object {\n";
      Node(tree, n.children[0], depth + 1);
      out << pad << "  inverse\n" << pad << "}\n";
      return;
    }
    if (n.children.size() == 1 && n.op != CsgOp::kDifference) {
      Node(tree, n.children[0], depth);
      return;
    }
    const char* op = n.op == CsgOp::kUnion ? "union" : n.op == CsgOp::kIntersection ? "intersection" : "difference";
    out << pad << op << " {\n";
    for (std::int32_t c : n.children) Node(tree, c, depth + 1);
    out << pad << "}\n";
  }

  void WriteScene() {
    const Camera& cam = scene.camera;
    const bool flat = opt.mode == PovMode::kId || opt.mode == PovMode::kShadow;
    const Lighting& L = scene.lighting;
    out << "// Exported from an etalon scene (datasets_synth/src/povray_export.cpp).\n#version 3.7;\n";
    // POV counts the primary ray as level 1; etalon's max_depth counts the secondary generations.
    const int traceLevel = scene.settings.maxDepth + 1;
    if (opt.mode == PovMode::kRadiosity) {
      // Radiosity gathers the sky_sphere and the interreflections; a Lambert surface (pigment ρ, diffuse 1)
      // under a uniform sky of radiance L returns ρ·L — etalon's ρ/π · πL. Two bounces, POV's defaults
      // tightened (count, error bound) for a smooth indirect term on the part's faces.
      out << fmt::format("global_settings {{ assumed_gamma 1.0 max_trace_level {} ambient_light rgb 0\n", traceLevel)
          << "  radiosity { pretrace_start 0.08 pretrace_end 0.01 count 200 nearest_count 10 error_bound 0.5\n"
             "              recursion_limit 2 low_error_factor 0.5 gray_threshold 0 minimum_reuse 0.015\n"
             "              brightness 1 adc_bailout 0.005 always_sample off normal off media off } }\n";
      const double e = AutoExposure(L);
      out << fmt::format("sky_sphere {{ pigment {{ {} }} }}\n", Rgbs(L.sky.radiance * e));
    } else {
      out << fmt::format(
          "global_settings {{ assumed_gamma 1.0 max_trace_level {} adc_bailout {} ambient_light rgb {} }}\n",
          traceLevel, Num(scene.settings.minWeight),
          opt.mode == PovMode::kId       ? 1
          : opt.mode == PovMode::kShadow ? 0
                                         : 1);
      out << fmt::format("background {{ {} }}\n",
                         opt.mode == PovMode::kShaded ? Rgbs(L.sky.radiance * AutoExposure(L)) : std::string("rgb 0"));
    }
    // POV: ray = direction + x0·right + y0·up with x0 = (x − (W−1)/2)/W, y0 = ((H−1)/2 − y)/H;
    // etalon: f·forward + (x − cx)·right − (y − cy)·up.
    if (cam.model() == CameraModel::kOrthographic) {
      // POV's orthographic camera: right and up span the view.
      const double px = cam.spec().viewWidth_m / cam.width();
      out << fmt::format("camera {{ orthographic location {} direction {} right {} up {} }}\n", V(cam.position()),
                         V(cam.forward()), V(px * cam.width() * cam.right()), V(px * cam.height() * cam.up()));
    } else {
      out << fmt::format("camera {{ perspective location {} direction {} right {} up {} }}\n", V(cam.position()),
                         V(cam.focal_px() * cam.forward()), V(static_cast<double>(cam.width()) * cam.right()),
                         V(static_cast<double>(cam.height()) * cam.up()));
    }
    const bool sunUp = L.sun && (!scene.ground || L.sun->dirToSun.z > 0.0);
    if (sunUp && opt.mode != PovMode::kId) {
      Bounds3 b;
      b.Extend(cam.position());
      for (const SceneObject& o : scene.objects())
        if (o.bounds.IsBounded()) b.Extend(o.bounds);
      const Vec3 centre = b.Center();
      // A parallel light casts shadows only from objects between the surface and the plane through its
      // location: put that plane far beyond everything.
      const Vec3 loc = centre + L.sun->dirToSun * (10.0 * (scene.extent() + glm::length(b.Diagonal())) + 1.0);
      const std::string colour =
          opt.mode == PovMode::kShadow ? "rgb 1e4" : Rgbs(L.sun->irradiance * (AutoExposure(L) / kPi));
      out << fmt::format("light_source {{ {}, {} parallel point_at {}{} }}\n", V(loc), colour, V(centre),
                         scene.settings.shadows ? "" : " shadowless");
    }
    if (scene.ground) {
      std::string tex = flat ? FlatTexture(1) : Texture(scene.ground->material);
      if (!flat) {
        const std::string checker = GroundChecker();
        if (!checker.empty()) tex = checker;
      }
      out << fmt::format("plane {{ z, {} {} }}\n", Num(scene.ground->height), tex);
    }
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const SceneObject& o = scene.objects()[i];
      out << "object {\n";
      Node(o.csg, o.csg.root(), 1);
      if (flat) out << "  " << FlatTexture(static_cast<int>(i) + 2) << "\n";
      out << "}\n";
    }
  }
};

double StatSeconds(const std::string& log, const std::string& label) {
  // "  Trace Time:       0 hours  0 minutes  1 seconds (1.234 seconds)"
  const std::regex re(label + R"(:\s+\d+ hours\s+\d+ minutes\s+\d+ seconds \(([0-9.]+) seconds\))");
  std::smatch m;
  if (std::regex_search(log, m, re)) return std::stod(m[1].str());
  return -1;
}

}  // namespace

std::string ExportPovPrimitive(const Primitive& p, bool nativeShapes, bool boundedBy) {
  if (nativeShapes)
    if (auto s = NativeShape(p)) return *s;
  const std::string bound = boundedBy && p.bounds.IsBounded() ? BoundedBy(p.bounds) : "";
  std::ostringstream s;
  switch (p.kind) {
    case PrimitiveKind::kPolygon: {
      // Vertex i + 1 is where edge planes i and i + 1 meet on the support plane.
      const size_t n = p.planes.size();
      std::vector<Vec3> v;
      for (size_t i = 0; i < n; ++i)
        if (auto x = Meet(p.planes[i], p.planes[(i + 1) % n], p.support)) v.push_back(*x);
      s << "polygon { " << v.size() + 1;
      for (const Vec3& x : v) s << ", " << V(x);
      s << ", " << V(v.front()) << " }";
      return s.str();
    }
    case PrimitiveKind::kPolyhedron:
      s << "intersection {";
      for (const Plane& pl : p.planes) s << " " << PovPlane(pl);
      s << bound << " }";
      return s.str();
    case PrimitiveKind::kQuadric:
      if (p.planes.empty()) return "object { " + PovQuadric(p.quadric) + bound + " }";
      s << "intersection { " << PovQuadric(p.quadric);
      for (const Plane& pl : p.planes) s << " " << PovPlane(pl);
      s << bound << " }";
      return s.str();
    case PrimitiveKind::kPatch:
      // POV-Ray's bicubic_patch is tessellated: type 1, u/v_steps 6 = 64×64 quads per patch.
      s << "union {";
      for (int k = 0; k < p.patch->size(); ++k) {
        s << " bicubic_patch { type 1 flatness 0 u_steps 6 v_steps 6";
        for (const auto& row : p.patch->patch(k))
          for (const Vec3& x : row) s << ", " << V(x);
        s << " }";
      }
      s << " }";
      return s.str();
  }
  return kEmptySolid;
}

std::string ExportPovScene(const Scene& scene, const PovExportOptions& options) {
  Writer w{scene, options, {}};
  w.WriteScene();
  return w.out.str();
}

cv::Vec3d PovIdColour(int id) {
  // Three bits per channel, levels k/7: 16-bit output keeps them 9362 codes apart.
  return {((id >> 0) & 7) / 7.0, ((id >> 3) & 7) / 7.0, ((id >> 6) & 7) / 7.0};
}

cv::Mat DecodePovIds(const cv::Mat& rgb) {
  cv::Mat ids(rgb.size(), CV_16U);
  for (int i = 0; i < rgb.rows; ++i)
    for (int j = 0; j < rgb.cols; ++j) {
      const cv::Vec3f c = rgb.at<cv::Vec3f>(i, j);
      int id = 0;
      for (int ch = 0; ch < 3; ++ch)
        id |= static_cast<int>(std::lround(static_cast<double>(c[ch]) / 65535.0 * 7.0)) << (3 * ch);
      ids.at<std::uint16_t>(i, j) = static_cast<std::uint16_t>(id);
    }
  return ids;
}

cv::Mat DecodePovShadow(const cv::Mat& rgb, const cv::Mat& ids) {
  cv::Mat sh(rgb.size(), CV_8U, cv::Scalar(0));
  for (int i = 0; i < rgb.rows; ++i)
    for (int j = 0; j < rgb.cols; ++j) {
      const cv::Vec3f c = rgb.at<cv::Vec3f>(i, j);
      // The light is 10⁴ times white: any lit point with cos > 10⁻⁴ saturates, a shadowed one is black.
      const bool lit = static_cast<double>(c[0] + c[1] + c[2]) > 0.5 * 3 * 65535.0;
      if (ids.at<std::uint16_t>(i, j) != 0 && !lit) sh.at<std::uint8_t>(i, j) = 255;
    }
  return sh;
}

bool PovrayAvailable() { return synth::ProgramOnPath("povray"); }

PovRunResult RunPovray(const std::string& povFile, const std::string& outFile, const PovRunOptions& o) {
  PovRunResult r;
  r.logFile = o.workDir + "/povray.log";
  // POV-Ray's I/O restrictions allow HOME, /tmp and the current directory: run inside workDir.
  const std::string cmd = fmt::format(
      "cd {} && HOME={} povray +I{} {} +W{} +H{} -D {} {} File_Gamma=1.0 Output_Alpha=off +WT{} +V -P > {} 2>&1",
      synth::ShellQuote(o.workDir), synth::ShellQuote(o.workDir), synth::ShellQuote(povFile),
      o.writeImage ? "+O" + synth::ShellQuote(outFile) : std::string("-F"), o.width, o.height,
      o.supersample > 1 ? fmt::format("+A0.0 +AM1 +R{} -J", o.supersample) : std::string("-A"),
      o.output == PovOutput::kHdr ? "+FH" : "+FN16", std::max(1, o.threads), synth::ShellQuote(r.logFile));
  const synth::CommandResult run = synth::RunShellCommand(cmd);
  r.wallSeconds = run.wallSeconds;
  r.exitCode = run.exitCode;
  const std::string log = synth::ReadLog(r.logFile);
  r.parseSeconds = StatSeconds(log, "Parse Time");
  r.traceSeconds = StatSeconds(log, "Trace Time");
  std::smatch m;
  if (std::regex_search(log, m,
                        std::regex(R"(Trace Time:[^\n]*\n\s*using \d+ thread\(s\) with ([0-9.]+) CPU-seconds)")))
    r.traceCpuSeconds = std::stod(m[1].str());
  return r;
}

}  // namespace etalon::pov
