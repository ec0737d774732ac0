#include "shader.h"

#include <utility>

#include "etalon/core/colour.h"
#include "etalon/renderer/texture.h"

namespace etalon::detail {

Shader::Shader(const Scene& scene, const Lighting& lighting) : scene_(scene), lighting_(lighting), index_(scene) {
  // Mirrors and transparent bodies: the ray tree, only for a scene that has them.
  // Clouds (§6.5.2), only for a scene that has them.
  if (!scene.clouds.empty()) clouds_ = std::make_unique<CloudLayer>(scene.clouds, lighting);
  if (RayTree::Needed(scene)) {
    tree_ = std::make_unique<RayTree>(scene, lighting, index_, clouds_.get());
    transparentBodies_ = RayTree::AnyTransparent(scene);
  }
  partialSun_ = transparentBodies_ || clouds_;
  // A sun below the horizon lights nothing above an opaque ground; without a ground it is still traced. A
  // dark sun (zero irradiance: the sky-only component of the recogniser's photometric fit) lights nothing
  // at all, so its shadow rays are not traced and everything is in its shadow.
  const bool sunBright = lighting.sun && (lighting.sun->irradiance.r > 0.0 || lighting.sun->irradiance.g > 0.0 ||
                                          lighting.sun->irradiance.b > 0.0);
  sunUp_ = sunBright && (!scene.ground || lighting.sun->dirToSun.z > 0.0);
  if (sunUp_ && scene.ground) BuildShadowShells();  // only sun rays use them
  if (lighting.sun) invSunZ_ = 1.0 / lighting.sun->dirToSun.z;
  // Optional physics (docs/physics.md), each tested once per sample only when the scene uses it.
  skyDist_ = lighting.sky.distribution != nullptr;
  groundLight_ = lighting.HasGroundLight();
  haze_ = lighting.haze.IsOn();
  textures_ = scene.HasTextures();
  if (scene.ground && lighting.points.empty()) PrecomputeFlatGround();
}

// Shadow shells of all objects for this sun (§5.3); only ground points inside one need a shadow ray.
void Shader::BuildShadowShells() {
  const Vec3& toSun = lighting_.sun->dirToSun;
  for (const SceneObject& o : scene_.objects()) {
    shadowShells_.push_back(MakeShadowShell(o.bounds, toSun, scene_.ground->height));
    anyEverywhere_ = anyEverywhere_ || shadowShells_.back().everywhere;
    bool covered = true;
    std::vector<ShadowPart> parts = ShadowParts(o, covered);
    if (!covered) parts.clear();
    shadowParts_.push_back(std::move(parts));
    covered_.push_back(covered);
  }
}

// Nested shells (§5.3): the object's parts (a top-level union's operands, else the whole tree), each with
// the shells of the primitives that cover it. A sun ray that misses every shell of a part misses the part;
// only the parts it may meet are searched. `covered` false: some part has no bounded cover.
std::vector<Shader::ShadowPart> Shader::ShadowParts(const SceneObject& o, bool& covered) const {
  const CsgNode& root = o.csg.nodes()[static_cast<size_t>(o.csg.root())];
  std::vector<std::int32_t> partNodes;
  if (root.op == CsgOp::kUnion)
    partNodes = root.children;
  else
    partNodes.push_back(o.csg.root());
  std::vector<ShadowPart> parts;
  for (std::int32_t pn : partNodes) {
    ShadowPart part{pn, {}};
    auto cover = Cover(o.csg, scene_.primitives(), pn);
    if (!cover) {
      covered = false;
      break;
    }
    for (int k : *cover) {
      const Primitive& prim = scene_.primitives()[static_cast<size_t>(k)];
      PartShell ps{MakeShadowShell(prim.bounds, lighting_.sun->dirToSun, scene_.ground->height), k,
                   NeverReentered(prim)};
      covered = covered && !ps.shell.everywhere;
      part.cover.push_back(std::move(ps));
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

// A matte ground under sun and sky alone has two radiances, lit and shadowed (the same sums as Local).
void Shader::PrecomputeFlatGround() {
  const Scene& scene = scene_;
  const Lighting& lighting = lighting_;
  Material gm = scene.materials()[static_cast<size_t>(scene.groundMaterial())];
  // A textured matte ground: both radiances are linear in the albedo, so they are kept for albedo 1 and
  // scaled by the texture's albedo at each point (a relief needs the full shading).
  const Texture* gt = scene.MaterialTexture(scene.groundMaterial());
  groundTextured_ = gt && gt->albedo;
  if (groundTextured_) gm.albedo = Rgb(1.0);
  if (!gm.HasSpecular() && !gm.HasRetro() && !(gt && gt->bump) && !gm.IsOptical() && !partialSun_) {
    const Vec3 up(0, 0, 1);
    groundConst_ = true;
    groundSky_ = Rgb(0.0);
    if (lighting.sky.IsOn()) groundSky_ += SkyRadiance(gm, up, lighting.sky);
    groundLit_ = groundSky_;
    if (sunUp_ && glm::dot(up, lighting.sun->dirToSun) > 0.0)
      groundLit_ += DirectRadiance(gm, up, up, lighting.sun->dirToSun, lighting.sun->irradiance);
  }
}

void Shader::ShadeTile(int x0, int y0, int x1, int y1, const SampleGrid& grid, const SurfaceSample* samples, int aov,
                       Scratch& scratch, cv::Mat& radiance, cv::Mat& shadow, RenderStats& st) const {
  if (tree_ || clouds_)
    ShadeTileOf<true>(x0, y0, x1, y1, grid, samples, aov, scratch, radiance, shadow, st);
  else
    ShadeTileOf<false>(x0, y0, x1, y1, grid, samples, aov, scratch, radiance, shadow, st);
}

template <bool kExtras>
void Shader::ShadeTileOf(int x0, int y0, int x1, int y1, const SampleGrid& grid, const SurfaceSample* samples, int aov,
                         Scratch& scratch, cv::Mat& radiance, cv::Mat& shadow, RenderStats& st) const {
  const int perPixel = grid.perPixel;
  TileState tile;
  // Sun rays tested by shadow shells: all visible points; needs a ground plane to project on.
  tile.byShells = sunUp_ && scene_.settings.shadows && !anyEverywhere_ && !shadowShells_.empty();
  PrepareShadowRays(x0, y0, x1, y1, grid, samples, tile.byShells, scratch);
  const ShadowPrep* pp = scratch.prep.data();
  for (int i = y0; i < y1; ++i)
    for (int j = x0; j < x1; ++j) {
      Rgb sum(0.0);
      bool aovShadow = false;
      for (int s = 0; s < perPixel; ++s, ++pp) {
        bool inShadow = false;
        sum += ShadeSample<kExtras>(samples[grid.Index(i, j, s)], *pp, scratch, tile, st, inShadow);
        if (s == aov) aovShadow = inShadow;
      }
      sum /= static_cast<double>(perPixel);
      radiance.at<cv::Vec3f>(i, j) =
          cv::Vec3f(static_cast<float>(sum.r), static_cast<float>(sum.g), static_cast<float>(sum.b));
      shadow.at<std::uint8_t>(i, j) = (samples[grid.Index(i, j, aov)].id != 0 && aovShadow) ? 255 : 0;
    }
}

// Per sample of the tile (scratch.prep): the shadow-ray origin (offset along the normal) and, when the sun
// rays are tested by shadow shells, its projection along the sun; then the shells that can hold the
// projection of a sun ray of this tile (scratch.tileShells): those overlapping the projections' box.
void Shader::PrepareShadowRays(int x0, int y0, int x1, int y1, const SampleGrid& grid, const SurfaceSample* samples,
                               bool byShells, Scratch& scratch) const {
  const int perPixel = grid.perPixel;
  const int tileSamples = (x1 - x0) * (y1 - y0) * perPixel;
  ShadowPrep* pp = Grow(scratch.prep, static_cast<size_t>(tileSamples));
  Vec2 lo(kInf), hi(-kInf);
  double maxPad = 0.0;
  for (int i = y0; i < y1; ++i)
    for (int j = x0; j < x1; ++j)
      for (int s = 0; s < perPixel; ++s, ++pp) {
        const SurfaceSample& smp = samples[grid.Index(i, j, s)];
        if (smp.id == 0) continue;
        pp->pad = OffsetAt(smp.p);
        pp->origin = smp.p + Vec3(smp.n) * pp->pad;
        if (!byShells) continue;
        pp->q = SunProjection(pp->origin);
        lo = glm::min(lo, pp->q);
        hi = glm::max(hi, pp->q);
        maxPad = std::max(maxPad, pp->pad);
      }
  std::vector<int>& tileShells = scratch.tileShells;
  tileShells.clear();
  if (byShells && lo.x <= hi.x)
    for (size_t k = 0; k < shadowShells_.size(); ++k)
      if (shadowShells_[k].Overlaps(lo, hi, maxPad)) tileShells.push_back(static_cast<int>(k));
}

// The radiance of one primary sample; `inShadow`: its visible point gets no direct sunlight.
template <bool kExtras>
Rgb Shader::ShadeSample(const SurfaceSample& smp, const ShadowPrep& prep, Scratch& scratch, TileState& tile,
                        RenderStats& st, bool& inShadow) const {
  const Scene& scene = scene_;
  inShadow = false;
  if (smp.id == 0) return SkySeen<kExtras>(smp);
  const int mi = smp.id == 1 ? scene.groundMaterial() : scene.primitives()[static_cast<size_t>(smp.prim)].material;
  const Material* mp = &scene.materials()[static_cast<size_t>(mi)];
  Vec3 n(smp.n);
  if (textures_) {
    tile.textured = *mp;
    if (ApplyTexture(scene, mi, smp.id - 2, smp.p, tile.textured, n)) mp = &tile.textured;
  }
  const Material& m = *mp;
  const bool flatGround = smp.id == 1 && groundConst_;  // radiance groundLit_ or groundSky_
  const Vec3 v = flatGround ? n : scene.camera.ViewVector(smp.p);
  auto sunBlocked = [&](const Vec3& u) { return PrimarySunBlocked(smp, prep, u, scratch, tile, st); };
  Rgb L =
      Local<kExtras>(m, smp.p, n, v, prep.origin, prep.pad, flatGround, sunBlocked, tile.lastOccluder, st, inShadow);
  if constexpr (kExtras) L = WithExtras(smp, m, n, v, L, st);  // mirrors, glass, clouds (an instantiation of their own)
  if (haze_) L = lighting_.haze.Apply(L, smp.depth);           // extinction and airlight (§1.7)
  return L;
}

// The sky seen directly along a primary ray that meets nothing.
template <bool kExtras>
Rgb Shader::SkySeen(const SurfaceSample& smp) const {
  const SkyLight& sky = lighting_.sky;
  Rgb L = skyDist_ ? SkyBackground(sky, smp.p) : sky.radiance;
  // Clouds against the sky (the ray's origin: the camera's centre; exact for a single-centre camera).
  if constexpr (kExtras)
    if (clouds_) L = clouds_->Composite(scene_.camera.position(), glm::normalize(smp.p), kInf, L);
  return L;
}

// The sun ray of a primary hit: tested against the shadow shells' casters when it can be.
bool Shader::PrimarySunBlocked(const SurfaceSample& smp, const ShadowPrep& prep, const Vec3& u, Scratch& scratch,
                               TileState& tile, RenderStats& st) const {
  const Scene& scene = scene_;
  if (!scene.settings.shadows || scene.objects().empty()) return false;
  if (!(tile.byShells && prep.origin.z >= scene.ground->height))
    return Occluded(scene, index_, prep.origin, u, kInf, scene.joinGap(), tile.lastOccluder, st);
  // Only the objects whose shadow shell holds the ray's projection, and whose box reaches above its origin,
  // can shadow the point.
  std::vector<Caster>& casters = scratch.casters;
  casters.clear();
  for (int k : scratch.tileShells) AddCasters(k, prep.origin, prep.q, prep.pad, smp.prim, smp.outward != 0, casters);
  if (casters.empty()) {
    ++st.shadowRaysSkipped;
    return false;
  }
  return OccludedBy(scene, casters.data(), static_cast<int>(casters.size()), prep.origin, u, scene.joinGap(),
                    tile.lastPart, st);
}

// Mirrors, glass and clouds around the local shading of a primary hit.
Rgb Shader::WithExtras(const SurfaceSample& smp, const Material& m, const Vec3& n, const Vec3& v, const Rgb& local,
                       RenderStats& st) const {
  Rgb L = local;
  if (tree_ && m.IsOptical()) {
    // Mirror and transparent surfaces: the ray tree (§3.5) around the local shading.
    const bool ground = smp.id == 1,
               thin = !ground && scene_.primitives()[static_cast<size_t>(smp.prim)].kind == PrimitiveKind::kPolygon;
    const Vec3 nOut = ground ? Vec3(0, 0, 1) : (smp.outward || thin ? n : -n);
    L = tree_->Shade(*this, smp.p, -v, nOut, thin, ground, m, L, st);
  }
  if (clouds_) {
    // The clouds in front of the point, blended over it.
    const Vec3 d = -scene_.camera.ViewVector(smp.p);
    const double dist = smp.depth;
    L = clouds_->Composite(smp.p - d * dist, d, dist, L);
  }
  return L;
}

// The local shading of a surface point (the bracket of (1.4.9) summed over the sources): sky, ground light,
// the sun unless `sunBlocked(u)` says its ray is occluded (partially transmitted through transparent bodies
// when the scene has any), point lights with their shadow rays from `origin` (the point offset by `pad`
// along n). `flatGround`: the matte ground's precomputed radiances. The same code for primary hits and for
// the ray tree's secondary hits.
template <bool kExtras, class SunBlocked>
Rgb Shader::Local(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v, const Vec3& origin, double pad,
                  bool flatGround, SunBlocked&& sunBlocked, int& lastOccluder, RenderStats& st, bool& inShadow) const {
  const Lighting& lighting = lighting_;
  Rgb L(0.0);
  if (lighting.sky.IsOn() && !flatGround) L += SkyRadiance(m, n, lighting.sky);
  if (groundLight_) L += GroundReflectedRadiance(m, n, lighting);
  inShadow = true;
  if (sunUp_) {
    const Vec3& u = lighting.sun->dirToSun;
    if (glm::dot(n, u) > 0.0) {
      if (!kExtras || !partialSun_) {
        if (!sunBlocked(u)) {
          if (!flatGround) L += DirectRadiance(m, n, v, u, lighting.sun->irradiance);
          inShadow = false;
        }
      } else {
        // Transparent bodies: an occluded sun ray may still bring part of the light (ray_tree.h); clouds
        // pass the fraction a of each ellipsoid crossed (clouds.h).
        Rgb T(1.0);
        if (sunBlocked(u)) T = transparentBodies_ ? tree_->SunTransmittance(origin, u, st) : Rgb(0.0);
        if (clouds_ && (T.r > 0.0 || T.g > 0.0 || T.b > 0.0)) T *= clouds_->SunTransmittance(origin, u);
        if (T.r > 0.0 || T.g > 0.0 || T.b > 0.0) L += DirectRadiance(m, n, v, u, lighting.sun->irradiance) * T;
        inShadow = Luminance(T) < 0.5;
      }
    }
  }
  const bool shadows = scene_.settings.shadows;
  for (const PointLight& pl : lighting.points) {
    const Vec3 toLight = pl.position - p;
    const double r2 = glm::dot(toLight, toLight);
    if (!(r2 > 0.0)) continue;
    const double r = std::sqrt(r2);
    const Vec3 u = toLight / r;
    if (!(glm::dot(n, u) > 0.0)) continue;
    const double q = glm::dot(glm::normalize(pl.axis), -u);
    const double ind = pl.Indicatrix(q);
    if (!(ind > 0.0)) continue;
    if (shadows && Occluded(scene_, index_, origin, u, r - pad, scene_.joinGap(), lastOccluder, st)) continue;
    L += DirectRadiance(m, n, v, u, pl.intensity * (ind / r2));
  }
  if (flatGround) {
    L = inShadow ? groundSky_ : groundLit_;
    if (groundTextured_) L *= m.albedo;  // groundSky_/groundLit_ are then for albedo 1
  }
  return L;
}

Rgb Shader::LocalRadiance(const Material& m, const Vec3& p, const Vec3& n, const Vec3& v, RenderStats& st) const {
  const double pad = OffsetAt(p);
  const Vec3 origin = p + n * pad;
  int lastOccluder = -1;
  bool inShadow = false;
  auto sunBlocked = [&](const Vec3& u) {
    return scene_.settings.shadows && !scene_.objects().empty() &&
           Occluded(scene_, index_, origin, u, kInf, scene_.joinGap(), lastOccluder, st);
  };
  return Local<true>(m, p, n, v, origin, pad, false, sunBlocked, lastOccluder, st, inShadow);
}

// Appends the parts of object k that a sun ray from `origin` (projection q) may meet: the object's shell
// holds q, and so does the shell of one of the primitives covering the part — other than the visible
// primitive `self` when the ray leaves that one outwards and cannot come back (`selfOutward`).
void Shader::AddCasters(int k, const Vec3& origin, const Vec2& q, double pad, int self, bool selfOutward,
                        std::vector<Caster>& out) const {
  const ShadowShell& sh = shadowShells_[static_cast<size_t>(k)];
  if (!(sh.top >= origin.z - pad)) return;
  if (!covered_[static_cast<size_t>(k)]) {
    if (sh.Inside(q, pad)) out.push_back({k, scene_.objects()[static_cast<size_t>(k)].csg.root()});
    return;
  }
  // A covered object's parts decide (they lie within the object's shell): only its box here.
  if (q.x < sh.lo.x - pad || q.x > sh.hi.x + pad || q.y < sh.lo.y - pad || q.y > sh.hi.y + pad) return;
  for (const ShadowPart& part : shadowParts_[static_cast<size_t>(k)])
    for (const PartShell& ps : part.cover) {
      if (ps.prim == self && selfOutward && ps.neverReentered) continue;
      if (ps.shell.top >= origin.z - pad && ps.shell.Inside(q, pad)) {
        out.push_back({k, part.node});
        break;
      }
    }
}

}  // namespace etalon::detail
