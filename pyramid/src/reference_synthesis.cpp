#include "etalon/pyramid/reference_synthesis.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "etalon/core/colour.h"
#include "etalon/core/gaussian.h"
#include "etalon/renderer/camera_physics.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/stage.h"

namespace etalon {

double NodeLevelSigma(double psfSigma_px, int level) {
  const double s = std::ldexp(1.0, level);
  // Photo level: PSF shrunk by 2^k plus the block's box aperture (variance 1/12 level px²); the node
  // cubature already carries 1/8 (weights ¼, ½, ¼ at −h, 0, h with h = ½ level px): the Gaussian adds the
  // difference, which cannot be negative (a residual of at most 1/24 level px² remains then).
  return std::sqrt(std::max(0.0, psfSigma_px * psfSigma_px / (s * s) - 1.0 / 24.0));
}

namespace {

// The node samples of one level: node (a, b) at half-pixel coordinates U = 2·x0 + a·s, V = 2·y0 + b·s
// (U = 2x + 1 for image coordinate x, so pixel corners have even U), s = 2^level.
struct NodeGrid {
  int level = -1, x0 = 0, y0 = 0, gw = 0, gh = 0;
  std::vector<float> lum;
  std::vector<float> skyLum;  // the sky-only twin's luminance (ReferenceRequest::skyTwin), else empty
  std::vector<std::uint16_t> id;
  std::vector<std::uint8_t> shadow;
  std::vector<std::uint8_t> trace;  // 1: still to be traced
  size_t At(int a, int b) const { return static_cast<size_t>(b) * static_cast<size_t>(gw) + static_cast<size_t>(a); }
  // Node k's image point (pixel centres at integer coordinates).
  Vec2 Point(size_t k) const {
    const int s = 1 << level;
    const int a = static_cast<int>(k % static_cast<size_t>(gw)), b = static_cast<int>(k / static_cast<size_t>(gw));
    return {x0 - 0.5 + 0.5 * a * s, y0 - 0.5 + 0.5 * b * s};
  }
};

NodeGrid NewGrid(int level, const cv::Rect& window, bool skyTwin) {
  const int s = 1 << level;
  NodeGrid g;
  g.level = level;
  g.x0 = window.x;
  g.y0 = window.y;
  g.gw = 2 * (window.width / s) + 1;
  g.gh = 2 * (window.height / s) + 1;
  const size_t nodes = static_cast<size_t>(g.gw) * static_cast<size_t>(g.gh);
  g.lum.assign(nodes, 0.f);
  if (skyTwin) g.skyLum.assign(nodes, 0.f);
  g.id.assign(nodes, 0);
  g.shadow.assign(nodes, 0);
  g.trace.assign(nodes, 1);
  return g;
}

// A coarse cell (ca, cb) is uniform when its four corners see the same surface with the same sun
// visibility and nearly the same luminance (the four-corner rule of §1.6).
bool UniformCell(const NodeGrid& c, int ca, int cb, double tolerance) {
  if (ca < 0 || cb < 0 || ca + 1 >= c.gw || cb + 1 >= c.gh) return false;
  const size_t k4[4] = {c.At(ca, cb), c.At(ca + 1, cb), c.At(ca, cb + 1), c.At(ca + 1, cb + 1)};
  float lo = c.lum[k4[0]], hi = lo;
  double sum = 0;
  for (size_t k : k4) {
    if (c.id[k] != c.id[k4[0]] || c.shadow[k] != c.shadow[k4[0]]) return false;
    lo = std::min(lo, c.lum[k]);
    hi = std::max(hi, c.lum[k]);
    sum += static_cast<double>(c.lum[k]);
  }
  const double mean = sum / 4.0;
  return static_cast<double>(hi - lo) <= tolerance * std::max(mean, 1e-6);
}

struct TakeOver {
  std::int64_t reused = 0, interpolated = 0;
};

// Fills the nodes of `g` that the coarser grid `c` already holds (taken over as they are) and, with the
// adaptive rule, those inside uniform coarse cells (interpolated bilinearly).
TakeOver TakeOverCoarse(const NodeGrid& c, NodeGrid& g, const SynthesisOptions& opt) {
  TakeOver n;
  const int s = 1 << g.level;
  const int ps = 1 << c.level;  // the coarse node spacing in half-pixel units
  for (int b = 0; b < g.gh; ++b)
    for (int a = 0; a < g.gw; ++a) {
      const size_t k = g.At(a, b);
      const int du = 2 * g.x0 + a * s - 2 * c.x0, dv = 2 * g.y0 + b * s - 2 * c.y0;  // relative to the coarse grid
      if (du < 0 || dv < 0) continue;
      const int ca = du / ps, cb = dv / ps, ru = du % ps, rv = dv % ps;
      if (ru == 0 && rv == 0) {
        if (ca < c.gw && cb < c.gh) {  // a coarse node: its sample is taken over as it is
          const size_t p = c.At(ca, cb);
          g.lum[k] = c.lum[p];
          if (!g.skyLum.empty()) g.skyLum[k] = c.skyLum[p];
          g.id[k] = c.id[p];
          g.shadow[k] = c.shadow[p];
          g.trace[k] = 0;
          ++n.reused;
        }
        continue;
      }
      if (!opt.adaptive) continue;
      // The coarse cells the node touches: on a coarse edge, both cells beside it must be uniform.
      bool ok = UniformCell(c, ca, cb, opt.tolerance);
      if (ok && ru == 0) ok = ca == 0 || UniformCell(c, ca - 1, cb, opt.tolerance);
      if (ok && rv == 0) ok = cb == 0 || UniformCell(c, ca, cb - 1, opt.tolerance);
      if (!ok) continue;
      const double tu = static_cast<double>(ru) / ps, tv = static_cast<double>(rv) / ps;
      auto bilinear = [&](const std::vector<float>& v) {
        const double l00 = v[c.At(ca, cb)], l10 = v[c.At(ca + 1, cb)];
        const double l01 = v[c.At(ca, cb + 1)], l11 = v[c.At(ca + 1, cb + 1)];
        return static_cast<float>((1 - tv) * ((1 - tu) * l00 + tu * l10) + tv * ((1 - tu) * l01 + tu * l11));
      };
      g.lum[k] = bilinear(c.lum);
      if (!g.skyLum.empty()) g.skyLum[k] = bilinear(c.skyLum);  // the sunlit image's decision, followed
      g.id[k] = c.id[c.At(ca, cb)];
      g.shadow[k] = c.shadow[c.At(ca, cb)];
      g.trace[k] = 0;
      ++n.interpolated;
    }
  return n;
}

// Traces the nodes still marked: what each ray sees, then its shading (sun visibility, sky, material).
RenderStats TraceNodes(const Scene& scene, NodeGrid& g) {
  RenderStats stats;
  std::vector<size_t> todo;
  for (size_t k = 0; k < g.trace.size(); ++k)
    if (g.trace[k]) todo.push_back(k);
  if (todo.empty()) return stats;
  VisibleSurfaces vs;
  vs.width = static_cast<int>(todo.size());
  vs.height = 1;
  vs.samplesPerSide = 1;
  vs.window = RenderWindow{0, 0, vs.width, 1, 1};
  vs.samples.resize(todo.size());
  tbb::parallel_for(size_t(0), todo.size(), [&](size_t t) {
    const Vec2 p = g.Point(todo[t]);
    vs.samples[t] = TraceRay(scene, scene.camera.PrimaryRay(p.x, p.y));
  });
  // The nodes are not a window's receptors: shaded before the optics, each then scaled by the optics'
  // factor at its own image point.
  const ShadedImage sh = ShadeSurfaces(scene, scene.lighting, vs);
  const float* rad = sh.radiance.ptr<float>(0);
  ShadedImage sky;
  if (!g.skyLum.empty() && scene.lighting.sun) {
    Lighting skyOnly = scene.lighting;
    skyOnly.sun->irradiance = Rgb(0.0);
    sky = ShadeSurfaces(scene, skyOnly, vs);
  }
  for (size_t t = 0; t < todo.size(); ++t) {
    const size_t k = todo[t];
    const float optics =
        scene.optics ? static_cast<float>(CameraOpticsFactorAt(scene.camera, *scene.optics, g.Point(k))) : 1.f;
    g.lum[k] = optics * Luminance(rad[3 * t], rad[3 * t + 1], rad[3 * t + 2]);
    if (!sky.radiance.empty()) {
      const float* r = sky.radiance.ptr<float>(0) + 3 * t;
      g.skyLum[k] = optics * Luminance(r[0], r[1], r[2]);
    } else if (!g.skyLum.empty()) {
      g.skyLum[k] = g.lum[k];  // no sun: the sky is all the light
    }
    g.id[k] = vs.samples[t].id;
    g.shadow[k] = sh.shadow.at<std::uint8_t>(0, static_cast<int>(t));
  }
  stats.primaryRays = static_cast<std::int64_t>(todo.size());
  stats.shadowRays = sh.stats.shadowRays;
  stats.shadowRaysSkipped = sh.stats.shadowRaysSkipped;
  return stats;
}

// The level's pixels: the 3 × 3 node cubature over each block; the mask from the block's centre node.
void Cubature(const NodeGrid& g, int ow, int oh, cv::Mat& image, cv::Mat& mask, cv::Mat& objectMask, cv::Mat& fixedMask,
              cv::Mat& skyImage) {
  image.create(oh, ow, CV_32F);
  if (!g.skyLum.empty()) skyImage.create(oh, ow, CV_32F);
  mask.create(oh, ow, CV_8U);
  objectMask.create(oh, ow, CV_8U);
  fixedMask.create(oh, ow, CV_8U);
  static const float w[3] = {0.25f, 0.5f, 0.25f};
  for (int i = 0; i < oh; ++i)
    for (int j = 0; j < ow; ++j) {
      float v = 0;
      for (int di = 0; di < 3; ++di)
        for (int dj = 0; dj < 3; ++dj) v += w[di] * w[dj] * g.lum[g.At(2 * j + dj, 2 * i + di)];
      image.at<float>(i, j) = v;
      if (!g.skyLum.empty()) {
        float u = 0;
        for (int di = 0; di < 3; ++di)
          for (int dj = 0; dj < 3; ++dj) u += w[di] * w[dj] * g.skyLum[g.At(2 * j + dj, 2 * i + di)];
        skyImage.at<float>(i, j) = u;
      }
      const size_t c = g.At(2 * j + 1, 2 * i + 1);
      mask.at<std::uint8_t>(i, j) = (g.id[c] == kCandidateId || (g.id[c] == 1 && g.shadow[c])) ? 255 : 0;
      objectMask.at<std::uint8_t>(i, j) = g.id[c] == kCandidateId ? 255 : 0;
      fixedMask.at<std::uint8_t>(i, j) = g.id[c] > kCandidateId ? 255 : 0;
    }
}

}  // namespace

struct ReferenceSynthesizer::Impl {
  ReferenceRequest req;
  SynthesisOptions opt;
  Scene scene;
  cv::Rect footprint;
  Vec2 origin{0.0};
  bool originSeen = false;
  NodeGrid last;  // the last level's node grid (level −1: none yet)
};

ReferenceSynthesizer::ReferenceSynthesizer(const ReferenceRequest& req, SynthesisOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.req = req;
  m.opt = options;
  m.scene = PlaceOnStage(*req.stage, PlacementsOf(req));
  m.scene.settings.samplesPerPixel = 1;
  if (auto o = m.scene.camera.Project(req.pose.ground)) {
    m.origin = *o;
    m.originSeen = true;
  }
  m.footprint = ProjectedFootprint(m.scene, 0, req.includeShadow, req.margin_px);
}

ReferenceSynthesizer::~ReferenceSynthesizer() = default;

std::int64_t ReferenceSynthesizer::raysSaved() const {
  if (nodesTraced_ == 0) return 0;
  const double perNode = static_cast<double>(raysTraced_) / static_cast<double>(nodesTraced_);
  return static_cast<std::int64_t>(std::llround(perNode * static_cast<double>(nodesReused_ + nodesInterpolated_)));
}

Reference ReferenceSynthesizer::Level(int level) {
  Impl& m = *impl_;
  Reference ref;
  ref.origin_px = m.origin;
  if (m.footprint.empty()) return ref;
  ref.rect = LevelWindow(m.footprint, level, m.scene.camera.width(), m.scene.camera.height());
  if (ref.rect.empty()) return ref;
  NodeGrid g = NewGrid(level, ref.rect, m.req.skyTwin);
  // Reuse and the four-corner rule, from the previous (coarser) level's grid.
  TakeOver taken;
  if (m.opt.reuse && m.last.level > level && m.last.gw > 0) taken = TakeOverCoarse(m.last, g, m.opt);
  ref.stats = TraceNodes(m.scene, g);
  nodesTraced_ += ref.stats.primaryRays;
  nodesReused_ += taken.reused;
  nodesInterpolated_ += taken.interpolated;
  raysTraced_ += ref.stats.primaryRays + ref.stats.shadowRays;
  cv::Mat image, skyImage;
  Cubature(g, ref.rect.width >> level, ref.rect.height >> level, image, ref.mask, ref.objectMask, ref.fixedMask,
           skyImage);
  if (cv::countNonZero(ref.fixedMask) == 0) ref.fixedMask.release();
  ref.image = GaussianBlur(image, NodeLevelSigma(m.req.psfSigma_px, level));
  if (!skyImage.empty()) ref.skyImage = GaussianBlur(skyImage, NodeLevelSigma(m.req.psfSigma_px, level));
  ref.visible = m.originSeen && cv::countNonZero(ref.mask) > 0;
  g.trace.clear();
  m.last = std::move(g);
  return ref;
}

}  // namespace etalon
