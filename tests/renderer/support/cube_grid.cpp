// The cube-grid stress scene and its analytic rendering (cube_grid.h).
#include "renderer/support/cube_grid.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <utility>

#include "etalon/renderer/shapes.h"
#include "renderer/support/ld_math.h"
#include "renderer/support/stress_scene.h"

namespace etalon::stress {
namespace {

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

}  // namespace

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

Scene GridScene(double s, const Vec3& at, const View& v, int n) {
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

double AnalyticRadiance(double albedo, const Vec3& n, bool sunlit) {
  const Vec3 u = SunDirection(kSunAzimuth, kSunElevation);
  double L = albedo * (kSkyRatio / kPi) * 0.5 * (1.0 + n.z);
  if (sunlit && glm::dot(n, u) > 0) L += albedo * glm::dot(n, u) / kPi;
  return L;
}

Vec3 FaceNormal(int face) {
  Vec3 n(0.0);
  n[face / 2] = (face & 1) ? 1.0 : -1.0;
  return n;
}

Analytic AnalyticGrid(const Scene& sc, double s, const Vec3& at, int n) {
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

// Checks a render of the grid against the analytic one; returns counts for the caller's assertions.
GridReport CheckGrid(const Scene& sc, const RenderOutput& out, const VisibleSurfaces& vs, double s, const Vec3& at,
                     const std::string& what, int n) {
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

}  // namespace etalon::stress
