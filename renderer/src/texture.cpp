#include "etalon/renderer/texture.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "etalon/core/colour.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_reader.h"
#include "etalon/renderer/scene.h"
#include "etalon/renderer/surface_sample.h"

namespace etalon {
namespace {

// 32-bit integer mix (a bijective avalanche of the lattice point and the seed).
std::uint32_t Hash(std::int64_t x, std::int64_t y, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^ (static_cast<std::uint64_t>(seed) << 17);
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return static_cast<std::uint32_t>(h);
}

// Quintic fade 6t⁵ − 15t⁴ + 10t³: zero first and second derivatives at the lattice.
double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Wraps an image coordinate (pixel units) onto [0, n) (repeat) or leaves it (clamp is done on indices).
double WrapRepeat(double x, int n) { return x - n * std::floor(x / n); }

Rgb Pixel(const cv::Mat& m, int c, int r) {
  const cv::Vec3f v = m.at<cv::Vec3f>(r, c);
  return {v[0], v[1], v[2]};
}

Rgb Bilinear(const TextureField& f, const Vec2& s) {
  const cv::Mat& m = f.image->rgb;
  const int W = m.cols, H = m.rows;
  double x = s.x, y = s.y;
  if (!(std::isfinite(x) && std::isfinite(y))) return f.outside;
  if (f.wrap == TextureWrap::kNone && (x < 0.0 || y < 0.0 || x > W || y > H)) return f.outside;
  if (f.wrap == TextureWrap::kRepeat) {
    x = WrapRepeat(x, W);
    y = WrapRepeat(y, H);
  }
  // Between pixel centres: pixel (c, r) is centred at (c + ½, r + ½).
  x = std::clamp(x - 0.5, -1.0, static_cast<double>(W));
  y = std::clamp(y - 0.5, -1.0, static_cast<double>(H));
  const double fx0 = std::floor(x), fy0 = std::floor(y);
  const double tx = x - fx0, ty = y - fy0;
  int c0 = static_cast<int>(fx0), r0 = static_cast<int>(fy0), c1 = c0 + 1, r1 = r0 + 1;
  if (f.wrap == TextureWrap::kRepeat) {
    c0 = (c0 + W) % W, c1 = (c1 + W) % W;
    r0 = (r0 + H) % H, r1 = (r1 + H) % H;
  } else {
    c0 = std::clamp(c0, 0, W - 1), c1 = std::clamp(c1, 0, W - 1);
    r0 = std::clamp(r0, 0, H - 1), r1 = std::clamp(r1, 0, H - 1);
  }
  const Rgb top = Pixel(m, c0, r0) * (1.0 - tx) + Pixel(m, c1, r0) * tx;
  const Rgb bottom = Pixel(m, c0, r1) * (1.0 - tx) + Pixel(m, c1, r1) * tx;
  return top * (1.0 - ty) + bottom * ty;
}

// fBm of gradient noise in [0, 1]: ½ + ½ Σ g^k n(2^k s + o_k) / (√½ Σ g^k) (|n| ≤ √½ in 2-D).
double Fbm(const TextureField& f, const Vec2& s) {
  double sum = 0.0, amp = 1.0, total = 0.0, freq = 1.0;
  for (int k = 0; k < f.octaves; ++k) {
    const Vec2 o(17.31 * k, 9.73 * k);  // octave offsets: the lattices do not line up
    sum += amp * GradientNoise(s * freq + o, f.seed + 0x9E3779B9u * static_cast<std::uint32_t>(k));
    total += amp;
    amp *= f.gain;
    freq *= 2.0;
  }
  const double v = 0.5 + 0.5 * sum / (total * std::sqrt(0.5));
  return std::clamp(v, 0.0, 1.0);
}

}  // namespace

double GradientNoise(const Vec2& s, std::uint32_t seed) {
  // Beyond 2⁵⁰ lattice cells the lattice index would not be exact (nor representable as an integer).
  if (!(std::fabs(s.x) < 0x1p50 && std::fabs(s.y) < 0x1p50)) return 0.0;
  // 16 unit gradients at equal angles; the lattice cell's corners pick one each by hash.
  static const Vec2* const kGrad = [] {
    static Vec2 g[16];
    for (int i = 0; i < 16; ++i)
      g[i] = Vec2(std::cos(2.0 * kPi * (i + 0.5) / 16), std::sin(2.0 * kPi * (i + 0.5) / 16));
    return g;
  }();
  const double fx = std::floor(s.x), fy = std::floor(s.y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double dx = s.x - fx, dy = s.y - fy;
  auto corner = [&](std::int64_t cx, std::int64_t cy, double ox, double oy) {
    const Vec2& g = kGrad[Hash(ix + cx, iy + cy, seed) & 15u];
    return g.x * ox + g.y * oy;
  };
  const double n00 = corner(0, 0, dx, dy), n10 = corner(1, 0, dx - 1, dy);
  const double n01 = corner(0, 1, dx, dy - 1), n11 = corner(1, 1, dx - 1, dy - 1);
  const double u = Fade(dx), v = Fade(dy);
  const double a = n00 + u * (n10 - n00), b = n01 + u * (n11 - n01);
  return a + v * (b - a);
}

std::shared_ptr<const TextureImage> LoadTextureImage(const std::string& file, bool srgb) {
  int bits = 32;
  const cv::Mat raw = ReadImage(file, &bits);
  auto img = std::make_shared<TextureImage>();
  img->file = file;
  img->rgb.create(raw.rows, raw.cols, CV_32FC3);
  const int nch = raw.channels();
  const double scale = bits == 8 ? 1.0 / 255.0 : bits == 16 ? 1.0 / 65535.0 : 1.0;
  const bool decode = srgb && bits != 32;
  // An 8/16-bit channel has at most 65536 codes: decode through a table.
  std::vector<float> lut;
  if (bits != 32) {
    const int codes = bits == 8 ? 256 : 65536;
    lut.resize(static_cast<size_t>(codes));
    for (int k = 0; k < codes; ++k)
      lut[static_cast<size_t>(k)] = static_cast<float>(decode ? SrgbDecode(k * scale) : k * scale);
  }
  for (int r = 0; r < raw.rows; ++r) {
    const float* src = raw.ptr<float>(r);
    cv::Vec3f* dst = img->rgb.ptr<cv::Vec3f>(r);
    for (int c = 0; c < raw.cols; ++c) {
      float v[3];
      for (int k = 0; k < 3; ++k) {
        const int ch = nch >= 3 ? k : 0;  // grey (and grey + alpha): the one channel
        const float x = src[c * nch + ch];
        if (lut.empty())
          v[k] = std::isfinite(x) ? std::max(x, 0.0f) : 0.0f;
        else
          v[k] = lut[static_cast<size_t>(
              std::clamp(static_cast<int>(std::lround(x)), 0, static_cast<int>(lut.size()) - 1))];
      }
      dst[c] = cv::Vec3f(v[0], v[1], v[2]);
    }
  }
  return img;
}

void TextureField::SetFrame(const Vec2& size, const Vec2& origin, double rotate_deg) {
  // s = R(−θ)(uw − origin) / size.
  const double c = std::cos(Radians(rotate_deg)), sn = std::sin(Radians(rotate_deg));
  const Vec2 r0(c / size.x, sn / size.x), r1(-sn / size.y, c / size.y);
  row0 = Vec3(r0.x, r0.y, -glm::dot(r0, origin));
  row1 = Vec3(r1.x, r1.y, -glm::dot(r1, origin));
}

Rgb TextureField::Value(const Vec2& uw) const {
  const Vec2 s = PatternCoords(uw);
  switch (kind) {
    case Kind::kChecker: {
      if (!(std::isfinite(s.x) && std::isfinite(s.y))) return a1;
      const double k = std::floor(s.x) + std::floor(s.y);
      return std::fmod(std::fabs(k), 2.0) < 0.5 ? a1 : a2;
    }
    case Kind::kImage:
      return Bilinear(*this, s);
    case Kind::kNoise:
      return a1 + (a2 - a1) * Fbm(*this, s);
  }
  return a1;
}

double TextureField::Scalar(const Vec2& uw) const {
  switch (kind) {
    case Kind::kChecker:
      return Value(uw) == a1 ? 0.0 : 1.0;
    case Kind::kImage:
      return Luminance(Bilinear(*this, PatternCoords(uw)));
    case Kind::kNoise:
      return Fbm(*this, PatternCoords(uw));
  }
  return 0.0;
}

void SetTextureTransform(Texture& t, const Affine& textureToModel) {
  const Mat3 inv = glm::inverse(textureToModel.L);
  t.toTexture = Affine{inv, -(inv * textureToModel.t)};
  t.normalToTexture = glm::transpose(textureToModel.L);  // (L_toTexture⁻¹)ᵀ = Lᵀ of texture → model
  t.normalFromTexture = glm::transpose(inv);
}

Vec2 Texture::Map(const Vec3& q) const {
  switch (mapping) {
    case TextureMapping::kPlanar:
      return {q.x, q.y};
    case TextureMapping::kCylindrical:
      return {radius * std::atan2(q.y, q.x), q.z};
    case TextureMapping::kSpherical:
      return {radius * std::atan2(q.y, q.x), radius * std::atan2(q.z, std::hypot(q.x, q.y))};
    case TextureMapping::kConical: {
      const double rho = glm::length(q), psi = std::atan2(q.y, q.x) * sinHalfAngle;
      return {rho * std::cos(psi), rho * std::sin(psi)};
    }
  }
  return {q.x, q.y};
}

void Texture::MapGradients(const Vec3& q, Vec3& gu, Vec3& gw) const {
  const double r2 = q.x * q.x + q.y * q.y;
  // ∇φ of φ = atan2(y, x): (−y, x, 0)/(x² + y²); zero on the axis (no gradient: the bump is skipped there).
  const Vec3 gphi = r2 > 0.0 ? Vec3(-q.y, q.x, 0.0) / r2 : Vec3(0.0);
  switch (mapping) {
    case TextureMapping::kPlanar:
      gu = Vec3(1, 0, 0), gw = Vec3(0, 1, 0);
      return;
    case TextureMapping::kCylindrical:
      gu = radius * gphi, gw = Vec3(0, 0, 1);
      return;
    case TextureMapping::kSpherical: {
      // λ = atan2(z, ρ): ∇λ = (−z x/ρ, −z y/ρ, ρ)/|q|².
      const double rho = std::sqrt(r2), q2 = r2 + q.z * q.z;
      gu = radius * gphi;
      gw = rho > 0.0 ? radius * Vec3(-q.z * q.x / rho, -q.z * q.y / rho, rho) / q2 : Vec3(0.0);
      return;
    }
    case TextureMapping::kConical: {
      // u = ρ cos ψ, w = ρ sin ψ, ρ = |q|, ψ = φ sin α: ∇u = cos ψ ∇ρ − ρ sin ψ ∇ψ, ∇w = sin ψ ∇ρ + ρ cos ψ ∇ψ.
      const double rho = glm::length(q), psi = std::atan2(q.y, q.x) * sinHalfAngle;
      const Vec3 grho = rho > 0.0 ? q / rho : Vec3(0.0), gpsi = sinHalfAngle * gphi;
      gu = std::cos(psi) * grho - rho * std::sin(psi) * gpsi;
      gw = std::sin(psi) * grho + rho * std::cos(psi) * gpsi;
      return;
    }
  }
}

Vec3 Texture::BumpedNormal(const Vec3& pm, const Vec3& nModel) const {
  const Vec3 q = toTexture.Apply(pm);
  const Vec3 n = glm::normalize(normalToTexture * nModel);
  Vec3 gu(0.0), gw(0.0);
  MapGradients(q, gu, gw);
  // The tangents Q_u = ∂Q/∂u, Q_w = ∂Q/∂w of the surface: Q_u·∇u = 1, Q_u·∇w = 0, Q_u·n = 0 (and likewise
  // Q_w), i.e. the first two columns of the inverse of the matrix with rows ∇u, ∇w, n.
  const Mat3 M = glm::transpose(Mat3(gu, gw, n));
  const double det = glm::determinant(M);
  const double scale = glm::length(gu) * glm::length(gw);
  if (!(std::fabs(det) > 1e-9 * scale) || !std::isfinite(det)) return nModel;
  const Mat3 Mi = glm::inverse(M);
  const Vec3 Qu = Mi[0], Qw = Mi[1];
  const Vec3 N = glm::cross(Qu, Qw);
  const double lenN = glm::length(N);
  if (!(lenN > 0.0)) return nModel;
  // F_u, F_w by central differences, a step of ½ pixel (image) or 10⁻³ of the noise lattice in pattern units.
  const Vec2 uw = Map(q);
  const double hs = bump->kind == TextureField::Kind::kImage ? 0.5 : 1e-3;
  const double rowNorm = std::max(std::hypot(bump->row0.x, bump->row0.y), std::hypot(bump->row1.x, bump->row1.y));
  const double h = hs / rowNorm;
  const double Fu = (Height(uw + Vec2(h, 0)) - Height(uw - Vec2(h, 0))) / (2 * h);
  const double Fw = (Height(uw + Vec2(0, h)) - Height(uw - Vec2(0, h))) / (2 * h);
  // Displaced surface Q′ = Q + F n: Q′_u ≈ Q_u + F_u n, Q′_w ≈ Q_w + F_w n (the F ∂n term dropped for a small
  // relief), so Q′_u × Q′_w = N + F_u (n × Q_w) + F_w (Q_u × n) — the book's formula with n = N/|N|. The sign σ
  // of N·n keeps the result on n's side.
  const double sigma = glm::dot(N, n) >= 0.0 ? 1.0 : -1.0;
  const Vec3 np = n + sigma * (Fu * glm::cross(n, Qw) + Fw * glm::cross(Qu, n)) / lenN;
  const Vec3 out = normalFromTexture * np;
  const double len = glm::length(out);
  if (!(len > 0.0) || !std::isfinite(len)) return nModel;
  return out / len;
}

bool ApplyTexture(const Scene& scene, int material, int object, const Vec3& p, Material& m, Vec3& n) {
  const Texture* t = scene.MaterialTexture(material);
  if (!t) return false;
  // World → model frame: the inverse of PlacementTransform (rotate by −azimuth about z after subtracting
  // the position). The ground's textures are in the world frame.
  Vec3 pm = p, nm = n;
  double c = 1.0, s = 0.0;
  if (object >= 0) {
    const SceneObject& o = scene.objects()[static_cast<size_t>(object)];
    const double a = Radians(o.azimuth_deg);
    c = std::cos(a), s = std::sin(a);
    const Vec3 d = p - o.position;
    pm = Vec3(c * d.x + s * d.y, -s * d.x + c * d.y, d.z);
    nm = Vec3(c * n.x + s * n.y, -s * n.x + c * n.y, n.z);
  }
  if (t->albedo) m.albedo = t->AlbedoAt(pm);
  if (t->bump) {
    const Vec3 b = t->BumpedNormal(pm, nm);
    n = object >= 0 ? Vec3(c * b.x - s * b.y, s * b.x + c * b.y, b.z) : b;
  }
  return true;
}

bool ApplyTexture(const Scene& scene, const SurfaceSample& s, Material& m, Vec3& n) {
  if (s.id == 0) return false;
  if (s.id == 1) return ApplyTexture(scene, scene.groundMaterial(), -1, s.p, m, n);
  const int material = scene.primitives()[static_cast<size_t>(s.prim)].material;
  return ApplyTexture(scene, material, s.id - 2, s.p, m, n);
}

}  // namespace etalon
