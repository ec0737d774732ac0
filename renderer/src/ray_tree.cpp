#include "ray_tree.h"

#include <algorithm>
#include <cmath>

#include "etalon/renderer/optics.h"
#include "etalon/renderer/sun_position.h"
#include "etalon/renderer/texture.h"

namespace etalon::detail {
namespace {

double MaxOf(const Rgb& c) { return std::max(c.r, std::max(c.g, c.b)); }

// A sun ray crosses at most this many transparent surfaces before it is counted as blocked.
constexpr int kMaxSunCrossings = 64;

}  // namespace

bool RayTree::Needed(const Scene& scene) {
  return std::any_of(scene.materials().begin(), scene.materials().end(),
                     [](const Material& m) { return m.IsOptical(); });
}

bool RayTree::AnyTransparent(const Scene& scene) {
  for (size_t i = 0; i < scene.materials().size(); ++i)
    if (static_cast<int>(i) != scene.groundMaterial() && scene.materials()[i].transparency > 0.0) return true;
  return false;
}

RayTree::RayTree(const Scene& scene, const Lighting& lighting, const ObjectIndex& index, const CloudLayer* clouds)
    : scene_(scene),
      lighting_(lighting),
      index_(index),
      clouds_(clouds),
      maxDepth_(scene.settings.maxDepth),
      minWeight_(scene.settings.minWeight) {
  // The sun seen along a secondary ray (a mirror image of the sun): a disc of angular radius ρ_sun and
  // uniform radiance E⊥/Ω, Ω = 2π(1 − cos ρ_sun), so that the disc delivers the sun's irradiance E⊥.
  if (lighting.sun && (!scene.ground || lighting.sun->dirToSun.z > 0.0)) {
    sunVisible_ = true;
    cosSun_ = std::cos(kSpaSunRadiusDeg * kPi / 180.0);
    sunRadiance_ = lighting.sun->irradiance / (2.0 * kPi * (1.0 - cosSun_));
  }
}

std::optional<RayTree::Hit> RayTree::Nearest(const Ray& ray, RenderStats& st) const {
  double tBest = kInf;
  bool ground = false;
  if (scene_.ground && ray.d.z < 0.0 && ray.o.z > scene_.ground->height) {
    tBest = (scene_.ground->height - ray.o.z) / ray.d.z;
    ground = true;
  }
  const RayInv ri(ray);
  const double gap = scene_.joinGap();
  const std::vector<Primitive>& prims = scene_.primitives();
  std::optional<SpanEnd> best;
  auto visit = [&](int k, double& tMax, bool boxTested) {
    const SceneObject& obj = scene_.objects()[static_cast<size_t>(k)];
    double a = 0.0, b = tMax;
    if (!boxTested && !ClipToBox(obj.bounds, ri, a, b)) return;
    ++st.objectTests;
    // From inside a solid (a refracted ray) FirstHit returns the exit point.
    auto h = obj.csg.FirstHit(prims, ray, ri, 0.0, tMax, gap, /*boxTested=*/true);
    if (h && h->t < tMax) {
      tMax = h->t;
      best = h;
    }
  };
  for (int k : index_.unbounded) visit(k, tBest, false);
  index_.bvh.Traverse(ri, 0.0, tBest, [&](std::int32_t item, double& tMax, bool boxTested) {
    visit(index_.items[static_cast<size_t>(item)], tMax, boxTested);
    return true;
  });
  if (best) {
    const Primitive& prim = prims[static_cast<size_t>(best->prim)];
    Vec3 n = prim.OutwardNormal(best->surf, ray.At(best->t));
    if (best->flip) n = -n;
    const bool thin = prim.kind == PrimitiveKind::kPolygon;
    return Hit{best->t, best->prim, n, thin};
  }
  if (ground) return Hit{tBest, -1, Vec3(0, 0, 1), false};
  return std::nullopt;
}

Rgb RayTree::Escape(const Vec3& d) const {
  Rgb L = SkyBackground(lighting_.sky, d);
  if (sunVisible_ && glm::dot(d, lighting_.sun->dirToSun) >= cosSun_) L += sunRadiance_;
  return L;
}

Rgb RayTree::Radiance(const LocalShading& host, const Ray& ray, const Rgb& weight, int depth, const Material* medium,
                      RenderStats& st) const {
  const std::optional<Hit> hit = Nearest(ray, st);
  if (!hit) {  // (a ray leaving the scene from inside a body: an unbounded solid only)
    const Rgb sky = Escape(ray.d);
    return clouds_ ? clouds_->Composite(ray.o, ray.d, kInf, sky) : sky;
  }
  // Bouguer–Lambert along the path inside the medium (ray.d is a unit vector: t is the distance).
  const Rgb atten = medium ? BouguerLambert(medium->absorption, hit->t) : Rgb(1.0);
  const Vec3 p = ray.At(hit->t);
  const bool ground = hit->prim < 0;
  const int mi = ground ? scene_.groundMaterial() : scene_.primitives()[static_cast<size_t>(hit->prim)].material;
  const Material* mp = &scene_.materials()[static_cast<size_t>(mi)];
  Vec3 nf = glm::dot(ray.d, hit->nOut) > 0.0 ? -hit->nOut : hit->nOut;  // facing the incoming ray
  Material textured;
  if (scene_.HasTextures()) {
    // The same texture hook as primary hits (texture.h): albedo and bumped normal for the local shading;
    // the branches keep the geometric normal.
    textured = *mp;
    if (ApplyTexture(scene_, mi, ground ? -1 : scene_.ObjectOfPrimitive(hit->prim), p, textured, nf)) mp = &textured;
  }
  const Material& m = *mp;
  const double tau = ground ? 0.0 : m.transparency;
  const double localWeight = std::max(0.0, 1.0 - m.mirror - tau);
  Rgb L(0.0);
  if (localWeight > 0.0) L += localWeight * host.LocalRadiance(m, p, nf, -ray.d, st);
  if (m.mirror > 0.0 || tau > 0.0)
    L += Branches(host, p, ray.d, hit->nOut, hit->thin, ground, m, weight * atten, depth, medium, st);
  return clouds_ ? clouds_->Composite(ray.o, ray.d, hit->t, atten * L) : atten * L;
}

Rgb RayTree::Branches(const LocalShading& host, const Vec3& p, const Vec3& d, const Vec3& nOut, bool thin, bool ground,
                      const Material& m, const Rgb& weight, int depth, const Material* medium, RenderStats& st) const {
  if (depth >= maxDepth_) return Rgb(0.0);
  const bool entering = !(glm::dot(d, nOut) > 0.0);
  const Vec3 nf = entering ? nOut : -nOut;  // facing the incoming ray
  const double tau = ground ? 0.0 : m.transparency;
  const double pad = Offset(p);
  double R = 0.0;  // the Fresnel reflectance of the transparent part
  Vec3 tDir = d;
  const Material* tMedium = medium;
  if (tau > 0.0) {
    const double c = -glm::dot(d, nf);
    if (thin) {
      R = FresnelReflectance(c, 1.0, m.ior);  // a sheet: the transmitted light goes on unbent
    } else {
      const double n1 = entering ? (medium ? medium->ior : 1.0) : m.ior;
      const double n2 = entering ? m.ior : 1.0;
      const std::optional<Vec3> t = RefractDir(d, nf, n1, n2);
      if (t) {
        R = FresnelReflectance(c, n1, n2);
        tDir = *t;
        tMedium = entering ? &m : nullptr;
      } else {
        R = 1.0;  // total internal reflection: all the transparent part's energy is reflected
      }
    }
  }
  const double wr = m.mirror + tau * R, wt = tau * (1.0 - R);
  Rgb L(0.0);
  if (wr > 0.0) {
    const Rgb w = weight * wr;
    if (MaxOf(w) >= minWeight_)
      L += wr * Radiance(host, Ray{p + nf * pad, ReflectDir(d, nf)}, w, depth + 1, medium, st);
  }
  if (wt > 0.0) {
    const Rgb w = weight * wt;
    if (MaxOf(w) >= minWeight_) L += wt * Radiance(host, Ray{p - nf * pad, tDir}, w, depth + 1, tMedium, st);
  }
  return L;
}

Rgb RayTree::Shade(const LocalShading& host, const Vec3& p, const Vec3& d, const Vec3& nOut, bool thin, bool ground,
                   const Material& m, const Rgb& local, RenderStats& st) const {
  const double tau = ground ? 0.0 : m.transparency;
  const double localWeight = std::max(0.0, 1.0 - m.mirror - tau);
  // A primary ray starts in air (a camera inside a body sees it as air too).
  return localWeight * local + Branches(host, p, d, nOut, thin, ground, m, Rgb(1.0), 0, nullptr, st);
}

Rgb RayTree::SunTransmittance(const Vec3& origin, const Vec3& u, RenderStats& st) const {
  Rgb T(1.0);
  Vec3 o = origin;
  const Material* medium = nullptr;  // the body the sun ray is inside (the origin is taken to be in air)
  for (int k = 0; k < kMaxSunCrossings; ++k) {
    ++st.shadowRays;
    const Ray ray{o, u};
    std::optional<Hit> hit = Nearest(ray, st);
    if (hit && hit->prim < 0) hit.reset();  // the ground: only met by a sun below the horizon (not lit anyway)
    if (!hit) return T;
    const Material& m =
        scene_.materials()[static_cast<size_t>(scene_.primitives()[static_cast<size_t>(hit->prim)].material)];
    if (!(m.transparency > 0.0)) return Rgb(0.0);
    const bool exiting = glm::dot(u, hit->nOut) > 0.0;
    if (!hit->thin) {
      const Material* in = medium ? medium : (exiting ? &m : nullptr);
      if (in) T *= BouguerLambert(in->absorption, hit->t);
      medium = exiting ? nullptr : &m;
    }
    T *= m.transparency;
    if (MaxOf(T) < minWeight_) return Rgb(0.0);
    const Vec3 p = ray.At(hit->t);
    o = p + (exiting ? hit->nOut : -hit->nOut) * Offset(p);
  }
  return Rgb(0.0);
}

}  // namespace etalon::detail
