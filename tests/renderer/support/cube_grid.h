// The cube-grid stress scene: n×n unit cubes unioned face to face on the ground under the stress sun,
// and its analytic long-double rendering (the block they form: id, normal, radiance, shadow) that every
// pixel of a render is checked against.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "etalon/renderer/render.h"
#include "etalon/renderer/scene.h"

namespace etalon::stress {

inline constexpr double kAlbedo = 0.7, kGroundAlbedo = 0.3;

// n×n cubes of side s, face to face, on the ground, centred on the model origin.
Model CubeGrid(double s, int n);

struct View {
  const char* name;
  Vec3 eye, look;  // in units of the cube size, relative to the placement
  double hfov;
  int width = 256, height = 256;
};

const View kOblique{"oblique", {-9, -14, 11}, {0, 0, 0.5}, 60};
const View kTop{"top", {0.3, -0.2, 30}, {0.3, -0.2, 0}, 28};

// The grid of side-s cubes placed at `at`, seen from v (camera placed with it), sun and sky, ground.
Scene GridScene(double s, const Vec3& at, const View& v, int n = 10);

// The analytic radiance (1.4.9, matte): sky ½ r (1 + n_z) L_sky plus the sun r cos i / π when lit.
double AnalyticRadiance(double albedo, const Vec3& n, bool sunlit);

// The outward normal of block face 0..5 = −x, +x, −y, +y, −z, +z.
Vec3 FaceNormal(int face);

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

Analytic AnalyticGrid(const Scene& sc, double s, const Vec3& at, int n = 10);

struct GridReport {
  int blockPixels = 0, topPixels = 0, groundPixels = 0, shadowPixels = 0;
  int boundaryMismatch = 0;  // boundary pixels whose id or normal differ from the analytic class
};

// Checks a render of the grid against the analytic one (test failures for the first pixels that differ);
// returns counts for the caller's assertions.
GridReport CheckGrid(const Scene& sc, const RenderOutput& out, const VisibleSurfaces& vs, double s, const Vec3& at,
                     const std::string& what, int n = 10);

// Renders GridScene(s, at, v), checks it and prints its counts; the id image and counts to the caller.
void RenderAndCheckGrid(double s, const Vec3& at, const View& v, cv::Mat* idOut, GridReport* repOut);

// The number of pixels where a and b differ.
int CountDifferent(const cv::Mat& a, const cv::Mat& b);

}  // namespace etalon::stress
