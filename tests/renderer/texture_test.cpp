// Textures (renderer/src/texture.cpp, docs/textures.md): the checker, image and noise fields, the (u, w)
// mappings and their gradients, bump mapping against the finite-difference normal of the displaced surface,
// the placement carrying a model's texture, and textured grounds in renders.
#include "etalon/renderer/texture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "etalon/core/colour.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "support/scene_json.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;

using test::SceneFromText;

// A camera 10 m above the origin looking straight down (image up = +Y), 64×64, 90° field.
const char* kTopCamera =
    R"("camera": {"position": [0, 0, 10], "look_at": [0, 0, 0], "up": [0, 1, 0], "width": 64, "height": 64, "hfov_deg": 90})";

// A field of `kind` between albedos a1 and a2 with square cells of side `size` at the origin.
TextureField Field(TextureField::Kind kind, double a1, double a2, double size) {
  TextureField f;
  f.kind = kind;
  f.a1 = Rgb(a1);
  f.a2 = Rgb(a2);
  f.SetFrame({size, size}, {0.0, 0.0}, 0.0);
  return f;
}

TEST(Texture, CheckerCellsAlternateAndFollowOriginAndRotation) {
  TextureField f = Field(TextureField::Kind::kChecker, 0.1, 0.9, 2.0);
  EXPECT_EQ(f.Value({0.5, 0.5}).r, 0.1);
  EXPECT_EQ(f.Value({2.5, 0.5}).r, 0.9);
  EXPECT_EQ(f.Value({2.5, 2.5}).r, 0.1);
  EXPECT_EQ(f.Value({-0.5, 0.5}).r, 0.9);
  EXPECT_EQ(f.Value({-0.5, -0.5}).r, 0.1);
  // Origin (1, 0): the cell [1, 3) × [0, 2) is the a1 cell.
  f.SetFrame({2.0, 2.0}, {1.0, 0.0}, 0.0);
  EXPECT_EQ(f.Value({1.5, 0.5}).r, 0.1);
  EXPECT_EQ(f.Value({0.5, 0.5}).r, 0.9);
  // Rotated by 90°: the pattern's s₀ axis is +w, so moving 2 along +u changes s₁ by −1 cell.
  f.SetFrame({2.0, 2.0}, {0.0, 0.0}, 90.0);
  const Vec2 s = f.PatternCoords({1.0, 3.0});
  EXPECT_NEAR(s.x, 1.5, 1e-12);
  EXPECT_NEAR(s.y, -0.5, 1e-12);
}

TEST(Texture, MappingGradientsMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (TextureMapping mp :
       {TextureMapping::kPlanar, TextureMapping::kCylindrical, TextureMapping::kSpherical, TextureMapping::kConical}) {
    Texture t;
    t.mapping = mp;
    t.radius = 1.7;
    t.sinHalfAngle = std::sin(Radians(30));
    for (int k = 0; k < 50; ++k) {
      const Vec3 q(U(rng), U(rng), U(rng));
      if (std::hypot(q.x, q.y) < 0.2) continue;        // away from the axis
      if (std::fabs(q.y) < 0.05 && q.x < 0) continue;  // away from the seam φ = ±π
      Vec3 gu(0.0), gw(0.0);
      t.MapGradients(q, gu, gw);
      const double h = 1e-6;
      for (int a = 0; a < 3; ++a) {
        Vec3 e(0.0);
        e[a] = h;
        const Vec2 d = (t.Map(q + e) - t.Map(q - e)) / (2 * h);
        EXPECT_NEAR(gu[a], d.x, 1e-6) << "mapping " << static_cast<int>(mp) << " seed 7 sample " << k;
        EXPECT_NEAR(gw[a], d.y, 1e-6) << "mapping " << static_cast<int>(mp) << " seed 7 sample " << k;
      }
    }
  }
}

TEST(Texture, CylindricalMappingUnrollsArcLength) {
  // §6.1: the cylinder's development: u is the arc length R φ, w the height.
  Texture t;
  t.mapping = TextureMapping::kCylindrical;
  t.radius = 2.0;
  const Vec2 a = t.Map({2.0, 0.0, 0.5}), b = t.Map({0.0, 2.0, 1.5});
  EXPECT_NEAR(b.x - a.x, 2.0 * kPi / 2, 1e-12);
  EXPECT_NEAR(b.y - a.y, 1.0, 1e-12);
}

TEST(Texture, ConicalMappingPreservesLengthsOnTheCone) {
  // A developable surface unrolls isometrically: the distance between two nearby points of the cone
  // equals the distance of their images in the plane.
  Texture t;
  t.mapping = TextureMapping::kConical;
  const double alpha = Radians(25);
  t.sinHalfAngle = std::sin(alpha);
  auto onCone = [&](double s, double phi) {  // slant distance s, azimuth φ; apex at 0, axis −z
    return Vec3(s * std::sin(alpha) * std::cos(phi), s * std::sin(alpha) * std::sin(phi), -s * std::cos(alpha));
  };
  const Vec3 p = onCone(3.0, 0.4), q = onCone(3.001, 0.4003);
  EXPECT_NEAR(glm::length(t.Map(p) - t.Map(q)), glm::length(p - q), 1e-9);
}

// The normal of the displaced surface Q′ = Q + F(u, w) n by finite differences along the surface,
// compared with BumpedNormal. The surface here: the sphere of radius R with the spherical mapping.
TEST(Texture, BumpedNormalMatchesDisplacedSurfaceOnASphere) {
  Texture t;
  t.mapping = TextureMapping::kSpherical;
  t.radius = 1.0;
  TextureField f;
  f.kind = TextureField::Kind::kNoise;
  f.seed = 3;
  f.SetFrame({0.3, 0.3}, {0, 0}, 0);
  t.bump = f;
  t.bumpHeight = 0.02;  // |F| ≤ 0.01 = 0.01 R: the formula drops F ∂n, a relative error ~|F|/R of the tilt
  const double R = 1.0;
  auto Q = [&](double phi, double lam) {
    const Vec3 n(std::cos(lam) * std::cos(phi), std::cos(lam) * std::sin(phi), std::sin(lam));
    return R * n + t.Height({R * phi, R * lam}) * n;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> P(-2.5, 2.5), L(-1.0, 1.0);
  double meanTilt = 0;
  for (int k = 0; k < 40; ++k) {
    const double phi = P(rng), lam = L(rng);
    const Vec3 n(std::cos(lam) * std::cos(phi), std::cos(lam) * std::sin(phi), std::sin(lam));
    const double h = 1e-5;
    const Vec3 du = (Q(phi + h, lam) - Q(phi - h, lam)), dw = (Q(phi, lam + h) - Q(phi, lam - h));
    Vec3 ref = glm::normalize(glm::cross(du, dw));
    if (glm::dot(ref, n) < 0) ref = -ref;
    const Vec3 got = t.BumpedNormal(R * n, n);
    const double tilt = glm::length(ref - n);
    // Tolerance: 5 % of the tilt (the dropped term, ≤ 1 %, and the finite differences), plus rounding.
    EXPECT_LT(glm::length(got - ref), 0.05 * tilt + 1e-6) << "seed 11 sample " << k << " tilt " << tilt;
    meanTilt += tilt / 40;
  }
  EXPECT_GT(meanTilt, 0.02);  // the relief does tilt the normal
}

TEST(Texture, BumpedNormalOfAPlaneIsTheHeightFieldNormal) {
  // Planar mapping of z = 0 displaced to z = F(x, y): the normal is (−F_x, −F_y, 1)/|·| exactly.
  Texture t;
  TextureField f;
  f.kind = TextureField::Kind::kNoise;
  f.SetFrame({0.5, 0.5}, {0, 0}, 0);
  t.bump = f;
  t.bumpHeight = 0.05;
  for (double x : {0.1, 0.77, -1.3})
    for (double y : {0.2, -0.45}) {
      const double h = 1e-6;
      const double Fx = (t.Height({x + h, y}) - t.Height({x - h, y})) / (2 * h);
      const double Fy = (t.Height({x, y + h}) - t.Height({x, y - h})) / (2 * h);
      const Vec3 ref = glm::normalize(Vec3(-Fx, -Fy, 1));
      const Vec3 got = t.BumpedNormal({x, y, 0}, {0, 0, 1});
      // The implementation differentiates F with a step of 10⁻³ of the noise lattice: O(h²) ≈ 10⁻⁵ of F''.
      EXPECT_NEAR(glm::length(got - ref), 0.0, 1e-4) << x << " " << y;
      EXPECT_GT(glm::length(ref - Vec3(0, 0, 1)), 1e-2);
    }
}

TEST(Texture, NoiseIsDeterministicSeededAndInRange) {
  const TextureField f = Field(TextureField::Kind::kNoise, 0.0, 1.0, 1.0);
  TextureField g = f;
  g.seed = 2;
  double lo = 1, hi = 0, diff = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(0.37 * i, 0.11 * i - 40.0);
    const double v = f.Scalar(p);
    EXPECT_EQ(v, f.Scalar(p));
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    diff += std::fabs(v - g.Scalar(p));
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_GT(hi - lo, 0.3);                        // it varies
  EXPECT_GT(diff / 2000, 0.02);                   // another seed, another field
  EXPECT_EQ(GradientNoise({3.0, -5.0}, 9), 0.0);  // zero on the lattice
}

// A 4×2 8-bit test image with known codes, written to a temporary PNG.
std::string WriteTestImage(const fs::path& dir) {
  cv::Mat m(2, 4, CV_8UC3);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 4; ++c) m.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>(40 * c + 100 * r), 128, 255);
  const std::string p = (dir / "tex.png").string();
  WriteImage(p, m);
  return p;
}

TEST(Texture, ImageIsSrgbDecodedAndBilinear) {
  const test::TempDir dir("texture");
  const auto img = LoadTextureImage(WriteTestImage(dir.path()));
  ASSERT_EQ(img->rgb.cols, 4);
  EXPECT_NEAR(img->rgb.at<cv::Vec3f>(1, 2)[0], SrgbDecode((80 + 100) / 255.0), 1e-6);
  EXPECT_NEAR(img->rgb.at<cv::Vec3f>(0, 0)[2], 1.0, 1e-6);
  TextureField f;
  f.kind = TextureField::Kind::kImage;
  f.image = img;
  f.row0 = Vec3(1, 0, 0);  // (u, w) = pixel coordinates directly
  f.row1 = Vec3(0, 1, 0);
  const auto px = [&](int c, int r) { return static_cast<double>(img->rgb.at<cv::Vec3f>(r, c)[0]); };
  EXPECT_NEAR(f.Value({2.5, 1.5}).r, px(2, 1), 1e-7);                     // a pixel centre
  EXPECT_NEAR(f.Value({2.0, 0.5}).r, 0.5 * (px(1, 0) + px(2, 0)), 1e-7);  // between two centres
  EXPECT_NEAR(f.Value({2.5 + 4.0, 1.5 - 6.0}).r, px(2, 1), 1e-6);         // repeat
  f.wrap = TextureWrap::kClamp;
  EXPECT_NEAR(f.Value({100.0, 0.2}).r, px(3, 0), 1e-7);
  f.wrap = TextureWrap::kNone;
  f.outside = Rgb(0.123);
  EXPECT_EQ(f.Value({-0.1, 1.0}).r, 0.123);
}

// The checkered ground (ground.texture type "checker") in a render: each cell's radiance is that of an
// untextured ground of the cell's albedo, lit and in shadow alike (the constant-ground fast path scaled).
TEST(Texture, CheckerGroundRendersEachCellAsAPlainGroundOfItsAlbedo) {
  const std::string sun = R"("sun": {"azimuth_deg": 30, "elevation_deg": 50}, "sky": {"diffuse_ratio": 0.2})";
  const std::string box =
      R"("objects": [{"model": {"csg": {"box": {"min": [-1, -1, 0], "max": [1, 1, 3]}}}, "position": [0, 0, 0]}])";
  auto render = [&](const std::string& ground) {
    return Render(
        BuildScene(SceneFromText(std::string("{") + kTopCamera + "," + sun + "," + ground + "," + box + "}")));
  };
  const RenderOutput tex =
      render(R"("ground": {"texture": {"type": "checker", "size": 2.5, "albedo": 0.2, "albedo2": [0.6, 0.5, 0.4]}})");
  const RenderOutput a = render(R"("ground": {"albedo": 0.2})");
  const RenderOutput b = render(R"("ground": {"albedo": [0.6, 0.5, 0.4]})");
  const Camera cam(SceneFromText(std::string("{") + kTopCamera + "}").camera);
  int cellsA = 0, cellsB = 0, shadowed = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      if (tex.id.at<std::uint16_t>(i, j) != 1) continue;
      const Ray r = cam.PrimaryRay(j + 0.5, i + 0.5);
      const Vec3 p = r.At((0.0 - r.o.z) / r.d.z);
      const double fu = p.x / 2.5 - std::floor(p.x / 2.5), fw = p.y / 2.5 - std::floor(p.y / 2.5);
      if (std::min({fu, 1 - fu, fw, 1 - fw}) < 0.02) continue;  // on a cell edge
      const bool even = static_cast<long>(std::floor(p.x / 2.5) + std::floor(p.y / 2.5)) % 2 == 0;
      const RenderOutput& ref = even ? a : b;
      (even ? cellsA : cellsB)++;
      shadowed += tex.shadow.at<std::uint8_t>(i, j) != 0;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(tex.radiance.at<cv::Vec3f>(i, j)[c], ref.radiance.at<cv::Vec3f>(i, j)[c], 1e-6) << i << "," << j;
    }
  EXPECT_GT(cellsA, 200);
  EXPECT_GT(cellsB, 200);
  EXPECT_GT(shadowed, 20);
  EXPECT_TRUE(cv::checkRange(tex.radiance));
}

TEST(Texture, RendersAreTheSameWhateverTheThreadCount) {
  const SceneDescription d =
      SceneFromText(std::string("{") + kTopCamera + R"(, "sun": {"azimuth_deg": 10, "elevation_deg": 40},
      "ground": {"texture": {"type": "noise", "size": 1.5, "albedo": 0.1, "albedo2": 0.7, "seed": 4,
                             "bump": {"type": "noise", "size": 0.7, "height": 0.05}}},
      "render": {"samples_per_pixel": 4},
      "objects": [{"model": {"csg": {"sphere": {"center": [0, 0, 1], "radius": 1},
        "material": {"texture": {"type": "checker", "mapping": "spherical", "size": 0.4, "albedo": 0.9, "albedo2": 0.1,
                                 "bump": {"type": "noise", "size": 0.2, "height": 0.01}}}}}, "position": [1, 2, 0],
        "azimuth_deg": 33}]})");
  const Scene s = BuildScene(d);
  RenderOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const RenderOutput a = Render(s, RenderWindow::Full(s.camera), one), b = Render(s, RenderWindow::Full(s.camera), two);
  EXPECT_EQ(cv::norm(a.radiance, b.radiance, cv::NORM_INF), 0.0);
  EXPECT_TRUE(cv::checkRange(a.radiance));
  // The split path (trace once, shade later: recognition's re-lighting) gives the same textured image.
  const ShadedImage split = Shade(s, s.lighting, TraceVisible(s, RenderWindow::Full(s.camera), two), two);
  EXPECT_EQ(cv::norm(a.radiance, split.radiance, cv::NORM_INF), 0.0);
}

TEST(Texture, PlacementCarriesTheModelsTexture) {
  // The same model placed at two positions and azimuths: corresponding points (the same model-frame point)
  // get the same albedo.
  const SceneDescription d = SceneFromText(std::string("{") + kTopCamera + R"(, "objects": [
      {"model": {"csg": {"box": {"min": [-1, -1, 0], "max": [1, 1, 1]}},
                 "material": {"texture": {"type": "noise", "size": 0.3, "albedo": 0, "albedo2": 1}}}, "position": [0, 0, 0]},
      {"model": {"csg": {"box": {"min": [-1, -1, 0], "max": [1, 1, 1]}},
                 "material": {"texture": {"type": "noise", "size": 0.3, "albedo": 0, "albedo2": 1}}}, "position": [5, -3, 0],
       "azimuth_deg": 70}]})");
  const Scene s = BuildScene(d);
  const Affine w0 = PlacementTransform({0, 0, 0}, 0), w1 = PlacementTransform({5, -3, 0}, 70);
  for (const Vec3 pm : {Vec3(0.3, 0.2, 1.0), Vec3(-0.7, 0.9, 1.0), Vec3(0.1, -0.4, 1.0)}) {
    Material m0 = s.materials()[static_cast<size_t>(s.primitives()[0].material)], m1 = m0;
    Vec3 n0(0, 0, 1), n1(0, 0, 1);
    const int mat1 = s.primitives()[static_cast<size_t>(s.primitives().size() - 1)].material;
    ASSERT_TRUE(ApplyTexture(s, s.primitives()[0].material, 0, w0.Apply(pm), m0, n0));
    ASSERT_TRUE(ApplyTexture(s, mat1, 1, w1.Apply(pm), m1, n1));
    EXPECT_NEAR(m0.albedo.r, m1.albedo.r, 1e-12);
    EXPECT_GT(std::fabs(m0.albedo.r - 0.5), 1e-6);  // not a constant
  }
}

TEST(Texture, GeoreferencedAerialImageGround) {
  // §6.5.1: ground albedo a(X, Y) from an image with its north-west corner at (−2, 1) and 0.5 m pixels.
  const test::TempDir dir("texture");
  WriteTestImage(dir.path());  // 4 × 2 pixels: X ∈ [−2, 0], Y ∈ [0, 1]
  const std::string file = dir.File("s.json");
  const SceneDescription d = SceneFromText(std::string("{") + kTopCamera + R"(, "ground": {"albedo": 0.25,
      "texture": {"type": "image", "image": "tex.png", "georef": {"corner": [-2, 1], "pixel_size_m": 0.5}}}})",
                                           file);
  const Scene s = BuildScene(d);
  const auto img = LoadTextureImage(dir.File("tex.png"));
  auto albedo = [&](double X, double Y) {
    Material m = s.materials()[static_cast<size_t>(s.groundMaterial())];
    Vec3 n(0, 0, 1);
    EXPECT_TRUE(ApplyTexture(s, s.groundMaterial(), -1, Vec3(X, Y, 0), m, n));
    return m.albedo.r;
  };
  // Pixel (c, r) = (2, 1) is centred at X = −2 + 2.5·0.5 = −0.75, Y = 1 − 1.5·0.5 = 0.25.
  EXPECT_NEAR(albedo(-0.75, 0.25), img->rgb.at<cv::Vec3f>(1, 2)[0], 1e-6);
  EXPECT_NEAR(albedo(-1.75, 0.75), img->rgb.at<cv::Vec3f>(0, 0)[0], 1e-6);
  EXPECT_EQ(albedo(0.5, 0.5), 0.25);    // east of the image: the ground's albedo
  EXPECT_EQ(albedo(-1.0, -0.1), 0.25);  // south of it
  // The same by GDAL's six numbers.
  const SceneDescription g = SceneFromText(std::string("{") + kTopCamera + R"(, "ground": {"albedo": 0.25,
      "texture": {"type": "image", "image": "tex.png", "georef": {"geotransform": [-2, 0.5, 0, 1, 0, -0.5]}}}})",
                                           file);
  const Scene sg = BuildScene(g);
  Material m = sg.materials()[static_cast<size_t>(sg.groundMaterial())];
  Vec3 n(0, 0, 1);
  ApplyTexture(sg, sg.groundMaterial(), -1, Vec3(-0.75, 0.25, 0), m, n);
  EXPECT_NEAR(m.albedo.r, img->rgb.at<cv::Vec3f>(1, 2)[0], 1e-6);
}

TEST(Texture, SupersamplingAveragesTheCheckerAcrossAPixel) {
  // A checker much finer than a pixel: with 5×5 samples every ground pixel is near the cells' mean albedo
  // (the texture is integrated over the pixel), not one cell's albedo.
  const std::string base =
      std::string(kTopCamera) + R"(, "sun": {"azimuth_deg": 0, "elevation_deg": 90}, "sky": {"diffuse_ratio": 0})";
  auto render = [&](const std::string& extra) {
    return Render(BuildScene(SceneFromText(std::string("{").append(base).append(extra).append("}"))));
  };
  const RenderOutput fine = render(R"(, "render": {"samples_per_pixel": 25},
      "ground": {"texture": {"type": "checker", "size": 0.0371, "albedo": 0.0, "albedo2": 1.0}})");
  const RenderOutput mean = render(R"(, "ground": {"albedo": 0.5})");
  double worst = 0;
  for (int i = 20; i < 44; ++i)
    for (int j = 20; j < 44; ++j)
      worst = std::max(worst, std::fabs(static_cast<double>(fine.radiance.at<cv::Vec3f>(i, j)[1] /
                                                            mean.radiance.at<cv::Vec3f>(i, j)[1]) -
                                        1.0));
  EXPECT_LT(worst, 0.45);  // one sample per pixel would give 1 (0 or 2× the mean)
}

}  // namespace
}  // namespace etalon
