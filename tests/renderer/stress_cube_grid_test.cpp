// Scene-level numerical robustness (docs/numerics.md), the cube grid: a 10×10 grid of unit cubes unioned
// face to face, under a sun at 40°, seen obliquely and from above — every pixel is checked against an
// analytic long-double rendering of the block they form (id, normal, radiance, shadow): uniform shading,
// no speckle, no self-shadowing acne, no internal face; the same scene at 10⁻³ … 10⁵ m from the origin and
// scaled to a 1 mm part and a 1 km building; rays lying exactly in the shared face planes of the grid.
// The scene and its analytic rendering: tests/renderer/support/cube_grid.h.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "etalon/renderer/render.h"
#include "renderer/support/cube_grid.h"

namespace etalon::stress {
namespace {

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

}  // namespace
}  // namespace etalon::stress
