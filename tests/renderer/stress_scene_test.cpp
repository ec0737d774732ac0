// Scene-level numerical robustness (docs/numerics.md):
//  - a 10×10 grid of unit cubes unioned face to face, under a sun at 40°, seen obliquely and from above:
//    every pixel is checked against an analytic long-double rendering of the block they form (id,
//    normal, radiance, shadow): uniform shading, no speckle, no self-shadowing acne, no internal face;
//  - the same scene at 10⁻³ … 10⁵ m from the origin and scaled to a 1 mm part and a 1 km building;
//  - rays lying exactly in the shared face planes of the grid;
//  - renders of near-degenerate quadrics;
//  - a seeded sweep of random scenes: no NaN or inf in any output.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "etalon/renderer/render.h"
#include "etalon/renderer/shapes.h"

namespace etalon {
namespace {

using LD = long double;
constexpr std::uint64_t kSeed = 20240611;
constexpr double kSunAzimuth = 135, kSunElevation = 40;
constexpr double kSkyRatio = 0.2;  // horizontal sky irradiance / normal sun irradiance
constexpr double kAlbedo = 0.7, kGroundAlbedo = 0.3;

Vec3 SunDirection(double azDeg, double elDeg) {
  const double A = Radians(azDeg), h = Radians(elDeg);
  return {std::sin(A) * std::cos(h), std::cos(A) * std::cos(h), std::sin(h)};
}

// A model made of the given primitives (model frame), combined by one n-ary operation.
Model MakeModel(std::vector<Primitive> prims, CsgOp op = CsgOp::kUnion, const Material& mat = Material{}) {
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
  CsgTree probe(m.nodes, m.root);
  probe.Finalize(m.primitives);
  m.bounds = probe.bounds();
  return m;
}

// n×n cubes of side s, face to face, on the ground, centred on the model origin.
Model CubeGrid(double s, int n) {
  std::vector<Primitive> cubes;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x0 = (i - n / 2) * s, y0 = (j - n / 2) * s;
      cubes.push_back(MakeBox({x0, y0, 0}, {x0 + s, y0 + s, s}));
    }
  Material mat;
  mat.albedo = Rgb(kAlbedo);
  return MakeModel(std::move(cubes), CsgOp::kUnion, mat);
}

struct View {
  const char* name;
  Vec3 eye, look;  // in units of the cube size, relative to the placement
  double hfov;
  int width = 256, height = 256;
};

const View kOblique{"oblique", {-9, -14, 11}, {0, 0, 0.5}, 60};
const View kTop{"top", {0.3, -0.2, 30}, {0.3, -0.2, 0}, 28};

Scene GridScene(double s, const Vec3& at, const View& v, int n = 10) {
  Scene sc;
  CameraSpec cam;
  cam.position = at + s * v.eye;
  cam.lookAt = at + s * v.look;
  cam.up = {0, 0, 1};
  cam.width = v.width;
  cam.height = v.height;
  cam.hfov_deg = v.hfov;
  sc.camera = Camera(cam);
  sc.lighting.sun = SunLight{SunDirection(kSunAzimuth, kSunElevation), Rgb(1.0)};
  sc.lighting.sky.radiance = Rgb(kSkyRatio / kPi);
  Ground g;
  g.height = at.z;
  g.material.albedo = Rgb(kGroundAlbedo);
  sc.ground = g;
  sc.AddObject(CubeGrid(s, n), at, 0);
  sc.Finalize();
  return sc;
}

// The analytic radiance (1.4.9, matte): sky ½ r (1 + n_z) L_sky plus the sun r cos i / π when lit.
double AnalyticRadiance(double albedo, const Vec3& n, bool sunlit) {
  const Vec3 u = SunDirection(kSunAzimuth, kSunElevation);
  double L = albedo * (kSkyRatio / kPi) * 0.5 * (1.0 + n.z);
  if (sunlit && glm::dot(n, u) > 0) L += albedo * glm::dot(n, u) / kPi;
  return L;
}

// Slab test of a long-double ray against a box: entry t and face (0..5 = −x, +x, −y, +y, −z, +z), or −1.
struct BoxHit {
  LD t = 0;
  int face = -1;
};
BoxHit SlabTest(const std::array<LD, 3>& o, const std::array<LD, 3>& d, const std::array<LD, 3>& lo,
                const std::array<LD, 3>& hi) {
  LD t0 = 0, t1 = std::numeric_limits<LD>::infinity();
  int face = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[static_cast<size_t>(a)] == 0) {
      if (o[static_cast<size_t>(a)] < lo[static_cast<size_t>(a)] ||
          o[static_cast<size_t>(a)] > hi[static_cast<size_t>(a)])
        return {};
      continue;
    }
    LD ta = (lo[static_cast<size_t>(a)] - o[static_cast<size_t>(a)]) / d[static_cast<size_t>(a)];
    LD tb = (hi[static_cast<size_t>(a)] - o[static_cast<size_t>(a)]) / d[static_cast<size_t>(a)];
    int fa = 2 * a, fb = 2 * a + 1;
    if (ta > tb) {
      std::swap(ta, tb);
      std::swap(fa, fb);
    }
    if (ta > t0) {
      t0 = ta;
      face = fa;
    }
    t1 = std::min(t1, tb);
    if (!(t0 < t1)) return {};
  }
  return {t0, face};
}

Vec3 FaceNormal(int face) {
  Vec3 n(0.0);
  n[face / 2] = (face & 1) ? 1.0 : -1.0;
  return n;
}

// Per-pixel analytic class: 0 sky, 1 lit ground, 2 shadowed ground, 10 + face of the block.
struct Analytic {
  int width = 0, height = 0;
  std::vector<int> cls;
  int At(int i, int j) const {
    return cls[static_cast<size_t>(i) * static_cast<size_t>(width) + static_cast<size_t>(j)];
  }
  // All 8 neighbours (inside the image) share the class: the pixel is away from every boundary.
  bool Interior(int i, int j) const {
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= height || b >= width) continue;
        if (At(a, b) != At(i, j)) return false;
      }
    return true;
  }
};

Analytic AnalyticGrid(const Scene& sc, double s, const Vec3& at, int n = 10) {
  Analytic an;
  an.width = sc.camera.width();
  an.height = sc.camera.height();
  const LD half = static_cast<LD>(n / 2) * s;
  const std::array<LD, 3> lo{at.x - half, at.y - half, at.z}, hi{at.x + half, at.y + half, at.z + s};
  const Vec3 u = SunDirection(kSunAzimuth, kSunElevation);
  for (int i = 0; i < an.height; ++i)
    for (int j = 0; j < an.width; ++j) {
      const Ray r = sc.camera.PrimaryRay(j, i);
      const std::array<LD, 3> o{r.o.x, r.o.y, r.o.z}, d{r.d.x, r.d.y, r.d.z};
      const BoxHit b = SlabTest(o, d, lo, hi);
      LD tg = std::numeric_limits<LD>::infinity();
      if (d[2] < 0 && o[2] > at.z) tg = (at.z - o[2]) / d[2];
      int c = 0;
      if (b.face >= 0 && b.t <= tg) {
        c = 10 + b.face;
      } else if (std::isfinite(tg)) {
        const std::array<LD, 3> g{o[0] + tg * d[0], o[1] + tg * d[1], at.z};
        const BoxHit sh = SlabTest(g, {u.x, u.y, u.z}, lo, hi);
        c = sh.face >= 0 ? 2 : 1;
      }
      an.cls.push_back(c);
    }
  return an;
}

struct GridReport {
  int blockPixels = 0, topPixels = 0, groundPixels = 0, shadowPixels = 0;
  int boundaryMismatch = 0;  // boundary pixels whose id or normal differ from the analytic class
};

// Checks a render of the grid against the analytic one; returns counts for the caller's assertions.
GridReport CheckGrid(const Scene& sc, const RenderOutput& out, const VisibleSurfaces& vs, double s, const Vec3& at,
                     const std::string& what, int n = 10) {
  SCOPED_TRACE(what);
  GridReport rep;
  const Analytic an = AnalyticGrid(sc, s, at, n);
  const double half = (n / 2) * s;
  const double tol = 1e-9 * (s + MaxAbsComponent(at));
  EXPECT_TRUE(cv::checkRange(out.radiance));
  EXPECT_TRUE(cv::checkRange(out.normal));
  int reported = 0;
  auto report = [&](int i, int j, const std::string& m) {
    if (++reported <= 10) ADD_FAILURE() << "pixel (" << j << ", " << i << "): " << m;
  };
  for (int i = 0; i < an.height; ++i)
    for (int j = 0; j < an.width; ++j) {
      const int c = an.At(i, j);
      const bool interior = an.Interior(i, j);
      const auto id = out.id.at<std::uint16_t>(i, j);
      const cv::Vec3f nf = out.normal.at<cv::Vec3f>(i, j);
      const Vec3 nr(nf[0], nf[1], nf[2]);
      const double L = static_cast<double>(out.radiance.at<cv::Vec3f>(i, j)[1]);
      const bool shadow = out.shadow.at<std::uint8_t>(i, j) == 255;
      const SurfaceSample& smp = vs.At(i, j, 0);
      const int expectId = c == 0 ? 0 : (c < 10 ? 1 : 2);
      if (id == 2) {
        ++rep.blockPixels;
        // Only outer faces are ever seen: the visible point lies on the block's boundary, on the face
        // whose normal the pixel reports, and its radiance is that face's (the block is convex, so no
        // point of it is shadowed by it: any darkening would be acne).
        int face = -1;
        for (int f = 0; f < 6; ++f)
          if (glm::length(nr - FaceNormal(f)) < 1e-6) face = f;
        if (face < 0 || face == 4) {
          report(i, j, fmt::format("normal ({}, {}, {}) is no visible outer face's", nr.x, nr.y, nr.z));
          continue;
        }
        const Vec3 p = smp.p - at;
        const double planeCoord = face == 5 ? s : ((face & 1) ? half : -half);
        const double onFace = std::fabs(p[face / 2] - planeCoord);
        const bool inside =
            std::fabs(p.x) <= half + tol && std::fabs(p.y) <= half + tol && p.z >= -tol && p.z <= s + tol;
        if (!(onFace <= tol) || !inside)
          report(i, j,
                 fmt::format("visible point ({}, {}, {}) is not on the outer face {} (an internal face?)", p.x, p.y,
                             p.z, face));
        const double La = AnalyticRadiance(kAlbedo, FaceNormal(face), true);
        if (!(std::fabs(L - La) <= 1e-6 * La))
          report(i, j, fmt::format("radiance {} vs analytic {} on face {}", L, La, face));
        if (shadow != (glm::dot(FaceNormal(face), SunDirection(kSunAzimuth, kSunElevation)) <= 0))
          report(i, j, fmt::format("shadow flag {} on face {}", shadow, face));
        if (face == 5) ++rep.topPixels;
      } else if (id == 1) {
        ++rep.groundPixels;
        rep.shadowPixels += shadow;
        const double La = AnalyticRadiance(kGroundAlbedo, {0, 0, 1}, !shadow);
        if (!(std::fabs(L - La) <= 1e-6 * La)) report(i, j, fmt::format("ground radiance {} vs {}", L, La));
        if (glm::length(nr - Vec3(0, 0, 1)) > 1e-6) report(i, j, "ground normal is not up");
      } else if (id != 0) {
        report(i, j, fmt::format("unexpected id {}", id));
      }
      if (interior) {
        if (id != expectId) report(i, j, fmt::format("id {} where the analytic class is {}", id, c));
        if (c >= 10 && glm::length(nr - FaceNormal(c - 10)) > 1e-6)
          report(i, j, fmt::format("normal of face {} expected", c - 10));
        if (c == 1 && shadow) report(i, j, "shadow on lit ground away from the shadow's boundary");
        if (c == 2 && !shadow) report(i, j, "lit ground inside the analytic shadow");
      } else {
        const bool idOk = id == expectId;
        const bool nOk = c < 10 || glm::length(nr - FaceNormal(c - 10)) < 1e-6;
        rep.boundaryMismatch += !(idOk && nOk);
      }
    }
  return rep;
}

void RenderAndCheckGrid(double s, const Vec3& at, const View& v, cv::Mat* idOut, GridReport* repOut) {
  const Scene sc = GridScene(s, at, v);
  const RenderOutput out = Render(sc);
  const VisibleSurfaces vs = TraceVisible(sc, RenderWindow::Full(sc.camera));
  const GridReport rep =
      CheckGrid(sc, out, vs, s, at, fmt::format("{} view, cube {} m at ({}, {}, {})", v.name, s, at.x, at.y, at.z));
  std::printf(
      "GRID %-7s s=%-6g at |%-8g|: block %5d px (top %5d), ground %5d px (shadow %4d), boundary mismatches %d\n",
      v.name, s, MaxAbsComponent(at), rep.blockPixels, rep.topPixels, rep.groundPixels, rep.shadowPixels,
      rep.boundaryMismatch);
  if (idOut) *idOut = out.id.clone();
  if (repOut) *repOut = rep;
}

int CountDifferent(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}

class CubeGridTest : public testing::TestWithParam<int> {};

// The grid at the origin, then translated (camera with it) and scaled; each render is checked
// analytically, and its id image is compared with the origin one.
TEST_P(CubeGridTest, UniformShadingNoAcneAnywhere) {
  const View& v = GetParam() == 0 ? kOblique : kTop;
  cv::Mat ref;
  GridReport r0;
  RenderAndCheckGrid(1.0, Vec3(0.0), v, &ref, &r0);
  EXPECT_GT(r0.topPixels, 5000);
  EXPECT_GT(r0.shadowPixels, v.name[0] == 'o' ? 500 : 1000);
  EXPECT_LE(r0.boundaryMismatch, 0.001 * ref.total());
  const Vec3 dir = glm::normalize(Vec3(0.8, -0.53, 0.27));
  struct Variant {
    double s, dist;
  };
  const Variant variants[] = {{1, 1e-3}, {1, 1},      {1, 1e3},    {1, 1e5},               // translated
                              {1e-3, 0}, {1e-3, 1e3}, {1e-3, 1e5}, {1e2, 0}, {1e2, 1e5}};  // 1 mm part, 1 km building
  for (const Variant& x : variants) {
    cv::Mat id;
    GridReport r;
    RenderAndCheckGrid(x.s, x.dist * dir, v, &id, &r);
    const int diff = CountDifferent(id, ref);
    EXPECT_LE(diff, static_cast<int>(0.001 * static_cast<double>(ref.total())))
        << v.name << " view, cube " << x.s << " m at distance " << x.dist << ": " << diff << " id pixels differ";
    std::printf("     id image vs origin: %d pixels differ\n", diff);
  }
}

INSTANTIATE_TEST_SUITE_P(Views, CubeGridTest, testing::Values(0, 1));

// Rays lying exactly in the shared face planes of the union: a camera above the grid lines x = 0 and
// y = 0 with an odd image size puts the centre column and row of rays in those planes.
TEST(CubeGrid, RaysInSharedFacePlanesDoNotSeeThrough) {
  for (const View& v : {View{"exact-top", {0, 0, 30}, {0, 0, 0}, 28, 257, 257},
                        View{"exact-oblique", {0, -14, 11}, {0, 0, 0.5}, 60, 257, 257}}) {
    const Scene sc = GridScene(1.0, Vec3(0.0), v);
    const RenderOutput out = Render(sc);
    const VisibleSurfaces vs = TraceVisible(sc, RenderWindow::Full(sc.camera));
    const GridReport rep = CheckGrid(sc, out, vs, 1.0, Vec3(0.0), v.name);
    std::printf("GRID %-13s: block %5d px, boundary mismatches %d\n", v.name, rep.blockPixels, rep.boundaryMismatch);
    // The centre column's rays lie in x = 0: none may reach the ground inside the block's footprint.
    int seeThrough = 0;
    for (int i = 0; i < out.id.rows; ++i) {
      const SurfaceSample& smp = vs.At(i, 128, 0);
      if (smp.id == 1 && std::fabs(smp.p.x) < 5 && std::fabs(smp.p.y) < 5) ++seeThrough;
    }
    EXPECT_EQ(seeThrough, 0) << v.name << ": rays in the shared plane x = 0 pass between the cubes";
  }
}

// ---------------------------------------------------------------------------------------------------
// Near-degenerate quadrics, rendered: no NaN/inf, and every visible point is on its primitive.

TEST(NearDegenerateRenders, FiniteAndOnTheSurface) {
  struct Part {
    const char* name;
    Primitive prim;
    Vec3 eye, look;  // a close-up, so that many pixels see the thin part
    double hfov;
    std::function<double(const Vec3&)> trueDistance = nullptr;  // from the definition, model frame
  };
  // Distance to an ellipsoid (first order, f/|∇f| of 1 − Σ(x/r)²), and to a capped cone's lateral
  // surface or caps, from their definitions (long double).
  auto ellipsoidDistance = [](const Vec3& c, const Vec3& r) {
    return [c, r](const Vec3& p) {
      LD f = 1, g2 = 0;
      for (int a = 0; a < 3; ++a) {
        const LD u = (static_cast<LD>(p[a]) - c[a]) / r[a];
        f -= u * u;
        g2 += 4 * u * u / (static_cast<LD>(r[a]) * r[a]);
      }
      return static_cast<double>(std::fabs(f) / std::sqrt(g2));
    };
  };
  auto coneDistance = [](const Vec3& b, double r0, const Vec3& t, double r1) {
    return [b, r0, t, r1](const Vec3& p) {
      const LD h = glm::length(t - b);
      const std::array<LD, 3> a{(t.x - b.x) / h, (t.y - b.y) / h, (t.z - b.z) / h};
      std::array<LD, 3> x{static_cast<LD>(p.x) - b.x, static_cast<LD>(p.y) - b.y, static_cast<LD>(p.z) - b.z};
      const LD s = x[0] * a[0] + x[1] * a[1] + x[2] * a[2];
      LD q2 = 0;
      for (int k = 0; k < 3; ++k)
        q2 += (x[static_cast<size_t>(k)] - s * a[static_cast<size_t>(k)]) *
              (x[static_cast<size_t>(k)] - s * a[static_cast<size_t>(k)]);
      const LD rad = r0 + (static_cast<LD>(r1) - r0) * s / h;
      const LD lateral = std::fabs(std::sqrt(q2) - rad) / std::sqrt(1 + (r1 - r0) * (r1 - r0) / (h * h));
      return static_cast<double>(std::min(lateral, std::min(std::fabs(s), std::fabs(s - h))));
    };
  };
  auto closeUp = [](const Vec3& p, const Vec3& axis, double dist) {  // a viewpoint beside an axis point
    const Vec3 w = glm::normalize(AnyPerpendicular(axis) + 0.3 * glm::normalize(axis));
    return p + dist * w;
  };
  std::vector<Part> parts;
  parts.push_back({"flat ellipsoid 1e-6 x 1 x 1 (standing)",
                   MakeEllipsoid({0, 0, 1}, {1e-6, 1, 1}),
                   {-2.2, -3.1, 2.4},
                   {0, 0, 0.5},
                   50,
                   ellipsoidDistance({0, 0, 1}, {1e-6, 1, 1})});
  parts.push_back({"flat ellipsoid rim, edge-on",
                   MakeEllipsoid({0, 0, 1}, {1e-6, 1, 1}),
                   {3e-6, 1.0 + 4e-6, 1.0},
                   {0, 1.0, 1.0},
                   90,
                   ellipsoidDistance({0, 0, 1}, {1e-6, 1, 1})});
  {
    const Vec3 b(-300, -200, 1), t(400, 500, 300);
    const Vec3 m = 0.5 * (b + t);
    parts.push_back({"cylinder r 1e-6 length 1e3", MakeCylinder(b, t, 1e-6), closeUp(m, t - b, 1e-4), m, 8,
                     coneDistance(b, 1e-6, t, 1e-6)});
    parts.push_back({"cylinder r 1e-6 length 1e3, end cap", MakeCylinder(b, t, 1e-6),
                     t + 3e-5 * glm::normalize(t - b) + Vec3(2e-6, 0, 0), t, 20, coneDistance(b, 1e-6, t, 1e-6)});
  }
  {
    const Vec3 b(0, 0, 0), t(0.2, 0.1, 1);
    const Vec3 m = 0.5 * (b + t);
    parts.push_back(
        {"cone half-angle 1e-9", MakeCone(b, 1e-9, t, 0), closeUp(m, t - b, 1e-8), m, 20, coneDistance(b, 1e-9, t, 0)});
    const Vec3 nearTip = t - 0.01 * (t - b);  // radius 1e-11
    parts.push_back({"cone half-angle 1e-9, near the apex", MakeCone(b, 1e-9, t, 0), closeUp(nearTip, t - b, 1e-10),
                     nearTip, 20, coneDistance(b, 1e-9, t, 0)});
    parts.push_back(
        {"needle cone 1e-3", MakeCone(b, 1e-3, t, 0), closeUp(m, t - b, 1e-2), m, 10, coneDistance(b, 1e-3, t, 0)});
  }
  parts.push_back({"frustum r 1 -> 1 - 1e-12",
                   MakeCone({0, 0, 0}, 1, {0, 0.2, 2}, 1 - 1e-12),
                   {-4, -6, 5},
                   {0, 0, 1},
                   50,
                   coneDistance({0, 0, 0}, 1, {0, 0.2, 2}, 1 - 1e-12)});
  parts.push_back({"hyperboloid waist 1e-6",
                   MakeQuadric({-1, -1, 1, 0, 0, 0, 0, 0, 0, 1e-12}, {{0, 0, 1, 1}, {0, 0, -1, 1}}),
                   {3e-5, -4e-5, 1e-5},
                   {0, 0, 0},
                   20});
  parts.push_back({"hyperboloid waist 1e-6, whole",
                   MakeQuadric({-1, -1, 1, 0, 0, 0, 0, 0, 0, 1e-12}, {{0, 0, 1, 1}, {0, 0, -1, 1}}),
                   {-2.2, -3.1, 2.4},
                   {0, 0, 0},
                   60});
  {
    std::array<double, 10> k = {-1e-12, -1e-12, -1e-12, 0, 0, 0, 0, 0, 0, 1e-12};
    std::mt19937_64 g(kSeed);
    for (double& c : k) c += 1e-22 * (static_cast<double>(g() % 2001) / 1000.0 - 1.0);
    parts.push_back({"1e-12 x sphere + noise", MakeQuadric(k, {}), {-2.2, -3.1, 2.4}, {0, 0, 0}, 50});
  }
  for (Part& part : parts) {
    SCOPED_TRACE(part.name);
    for (const double azimuth : {0.0, 33.0}) {
      Scene sc;
      const Affine place = PlacementTransform(Vec3(0.0), azimuth);
      CameraSpec cam;
      cam.position = place.Apply(part.eye);
      cam.lookAt = place.Apply(part.look);
      cam.width = cam.height = 128;
      cam.hfov_deg = part.hfov;
      sc.camera = Camera(cam);
      sc.lighting.sun = SunLight{SunDirection(kSunAzimuth, kSunElevation), Rgb(1.0)};
      sc.lighting.sky.radiance = Rgb(kSkyRatio / kPi);
      sc.ground = Ground{};
      sc.ground->height = -1;
      Material m;
      m.specular = 0.3;
      sc.AddObject(MakeModel({part.prim}, CsgOp::kUnion, m), Vec3(0.0), azimuth);
      sc.Finalize();
      const RenderOutput out = Render(sc);
      EXPECT_TRUE(cv::checkRange(out.radiance));
      EXPECT_TRUE(cv::checkRange(out.normal));
      const VisibleSurfaces vs = TraceVisible(sc, RenderWindow::Full(sc.camera));
      int onObject = 0, offSurface = 0, offTrue = 0;
      double worst = 0, worstTrue = 0;
      const Affine unplace{glm::transpose(place.L), Vec3(0.0)};  // the inverse rotation about z
      for (const SurfaceSample& smp : vs.samples) {
        EXPECT_FALSE(std::isnan(smp.depth));
        if (smp.id != 2) continue;
        ++onObject;
        EXPECT_TRUE(IsFinite(smp.p));
        // On the primitive's boundary to rounding: 32ε of the coordinates and of the distance travelled
        // (Classify measures the first-order distance f/|∇f|, or a plane's distance).
        const double tol = 32 * std::numeric_limits<double>::epsilon() *
                           (MaxAbsComponent(smp.p) + glm::length(smp.p - sc.camera.position()));
        const Primitive& pr = sc.primitives()[static_cast<size_t>(smp.prim)];
        if (pr.Classify(smp.p, tol) != 0) {
          ++offSurface;
          worst = std::max(worst, glm::length(smp.p - sc.camera.position()));
        }
        // And on the true (definition) surface, to the same tolerance: the kernels' frames keep thin
        // rotated parts exact (a baked rotation would move them by ε·aspect² of their size).
        if (part.trueDistance) {
          const double dist = part.trueDistance(unplace.Apply(smp.p));
          worstTrue = std::max(worstTrue, dist / tol);
          offTrue += !(dist <= tol);
        }
      }
      std::printf(
          "DEGENERATE RENDER %-40s az %2.0f: %5d object pixels, %d off the surface, %d off the true surface "
          "(worst %.2g of the tolerance)\n",
          part.name, azimuth, onObject, offSurface, offTrue, worstTrue);
      EXPECT_GT(onObject, 100);
      EXPECT_EQ(offSurface, 0);
      EXPECT_EQ(offTrue, 0);
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// A seeded sweep of random scenes: radiance and normals finite everywhere, depth finite or +inf.

struct SceneRng {
  std::mt19937_64 g;
  explicit SceneRng(std::uint64_t s) : g(s) {}
  double U(double a = 0, double b = 1) {
    return a + (b - a) * static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0);
  }
  int I(int n) { return static_cast<int>(g() % static_cast<std::uint64_t>(n)); }
  Vec3 V(double r) { return {U(-r, r), U(-r, r), U(-r, r)}; }
  Vec3 Unit() {
    for (;;) {
      const Vec3 v = V(1);
      const double l = glm::length(v);
      if (l > 1e-3 && l <= 1) return v / l;
    }
  }
};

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
  CsgTree probe(m.nodes, m.root);
  probe.Finalize(m.primitives);
  m.bounds = probe.bounds();
  return m;
}

TEST(NanInfSweep, RandomScenes) {
  for (int sceneIndex = 0; sceneIndex < 60; ++sceneIndex) {
    const std::uint64_t seed = kSeed + 7919ULL * static_cast<std::uint64_t>(sceneIndex);
    SCOPED_TRACE(fmt::format("scene {} (seed {})", sceneIndex, seed));
    SceneRng r(seed);
    Scene sc;
    const double scale = std::pow(10.0, r.U(-3, 3));
    const Vec3 offset = r.U() < 0.3 ? r.Unit() * std::pow(10.0, r.U(0, 5)) : Vec3(0.0);
    CameraSpec cam;
    const int camKind = r.I(5);
    cam.position = offset + scale * (camKind == 0 ? r.V(1.5) + Vec3(0, 0, 1.5)  // possibly inside an object
                                                  : r.Unit() * r.U(3, 30) + Vec3(0, 0, 2));
    cam.lookAt = offset + scale * (camKind == 1 ? Vec3(cam.position - offset) / scale - Vec3(0, 0, 5)  // straight down
                                                : r.V(1) + Vec3(0, 0, 1));
    cam.width = 64;
    cam.height = 48;
    cam.hfov_deg = r.U(5, 120);
    sc.camera = Camera(cam);
    if (r.U() < 0.85) {
      Vec3 u = r.Unit();
      if (r.U() < 0.1) u = Vec3(0, 0, 1);  // the sun at the zenith
      sc.lighting.sun = SunLight{u, Rgb(r.U(0.1, 2))};
    }
    if (r.U() < 0.7) sc.lighting.sky.radiance = Rgb(r.U(0, 0.3));
    const int nLights = r.I(3);
    for (int k = 0; k < nLights; ++k) {
      PointLight pl;
      pl.position = offset + scale * (r.V(3) + Vec3(0, 0, 2));
      pl.intensity = Rgb(r.U(0, 10));
      pl.axis = r.Unit();
      pl.exponent = r.U() < 0.5 ? 0 : r.U(0.5, 20);
      sc.lighting.points.push_back(pl);
    }
    if (r.U() < 0.8) {
      Ground g;
      g.height = offset.z + scale * r.U(-1, 0.5);
      sc.ground = g;
    } else {
      sc.ground.reset();
    }
    sc.settings.shadows = r.U() < 0.8;
    sc.settings.samplesPerPixel = r.U() < 0.3 ? 4 : 1;
    const int nObjects = 1 + r.I(4);
    for (int k = 0; k < nObjects; ++k) {
      Model m = RandomModel(r);
      // Scale the model about its origin, then place it.
      for (Primitive& p : m.primitives) p.Transform(Affine{Mat3(scale), Vec3(0.0)});
      CsgTree probe(m.nodes, m.root);
      probe.Finalize(m.primitives);
      m.bounds = probe.bounds();
      sc.AddObject(m, offset + scale * Vec3(r.U(-2, 2), r.U(-2, 2), 0), r.U(0, 360));
    }
    sc.Finalize();
    const RenderOutput out = Render(sc);
    ASSERT_TRUE(cv::checkRange(out.radiance)) << "NaN/inf radiance";
    ASSERT_TRUE(cv::checkRange(out.normal)) << "NaN/inf normal";
    for (int i = 0; i < out.depth.rows; ++i)
      for (int j = 0; j < out.depth.cols; ++j) {
        const float dpt = out.depth.at<float>(i, j);
        ASSERT_TRUE(std::isfinite(dpt) || dpt == std::numeric_limits<float>::infinity()) << "depth " << dpt;
        ASSERT_GE(dpt, 0.0f);
      }
    // TraceRay with degenerate rays must not produce NaN either.
    for (const Vec3 d : {Vec3(0.0), Vec3(1e-310, 0, 0), Vec3(0, 0, -1e-300), Vec3(1e300, 1e300, -1e300)}) {
      const SurfaceSample smp = TraceRay(sc, Ray{sc.camera.position(), d});
      EXPECT_FALSE(std::isnan(smp.depth));
      EXPECT_TRUE(std::isfinite(smp.n.x) && std::isfinite(smp.n.y) && std::isfinite(smp.n.z));
    }
  }
}

}  // namespace
}  // namespace etalon
