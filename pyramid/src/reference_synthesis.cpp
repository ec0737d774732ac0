#include "etalon/pyramid/reference_synthesis.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "etalon/core/colour.h"
#include "etalon/renderer/render.h"

namespace etalon {

double NodeLevelSigma(double psfSigma_px, int level) {
  const double s = std::ldexp(1.0, level);
  // Photo level: PSF shrunk by 2^k plus the block's box aperture (variance 1/12 level px²); the node
  // cubature already carries 1/8 (weights ¼, ½, ¼ at −h, 0, h with h = ½ level px): the Gaussian adds the
  // difference, which cannot be negative (a residual of at most 1/24 level px² remains then).
  return std::sqrt(std::max(0.0, psfSigma_px * psfSigma_px / (s * s) - 1.0 / 24.0));
}

struct ReferenceSynthesizer::Impl {
  ReferenceRequest req;
  SynthesisOptions opt;
  Scene scene;
  cv::Rect footprint;
  Vec2 origin{0.0};
  bool originSeen = false;
  // The last level's node grid: node (a, b) at half-pixel coordinates U = 2·x0 + a·s, V = 2·y0 + b·s
  // (U = 2x + 1 for image coordinate x, so pixel corners have even U).
  int level = -1, x0 = 0, y0 = 0, gw = 0, gh = 0;
  std::vector<float> lum;
  std::vector<std::uint16_t> id;
  std::vector<std::uint8_t> shadow;
};

ReferenceSynthesizer::ReferenceSynthesizer(const ReferenceRequest& req, SynthesisOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.req = req;
  m.opt = options;
  SceneDescription d = *req.conditions;
  d.objects.clear();
  d.settings.samplesPerPixel = 1;
  m.scene = BuildScene(d);
  m.scene.AddObject(*req.model, req.pose.ground, req.pose.azimuth_deg);
  m.scene.Finalize();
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
  const cv::Rect& r = m.footprint;
  if (r.empty()) return ref;
  const int s = 1 << level;
  const int W = m.scene.camera.width(), H = m.scene.camera.height();
  const int x0 = (r.x / s) * s, y0 = (r.y / s) * s;
  const int x1 = std::min(((r.x + r.width + s - 1) / s) * s, (W / s) * s);
  const int y1 = std::min(((r.y + r.height + s - 1) / s) * s, (H / s) * s);
  if (x1 - x0 < 2 * s || y1 - y0 < 2 * s) return ref;
  ref.rect = cv::Rect(x0, y0, x1 - x0, y1 - y0);
  const int ow = (x1 - x0) / s, oh = (y1 - y0) / s;
  const int gw = 2 * ow + 1, gh = 2 * oh + 1;
  const size_t nodes = static_cast<size_t>(gw) * static_cast<size_t>(gh);
  std::vector<float> lum(nodes, 0.f);
  std::vector<std::uint16_t> id(nodes, 0);
  std::vector<std::uint8_t> shadow(nodes, 0);
  std::vector<std::uint8_t> trace(nodes, 1);

  // Reuse and the four-corner rule, from the previous (coarser) level's grid.
  const bool havePrev = m.opt.reuse && m.level > level && m.gw > 0;
  const int ps = havePrev ? (1 << m.level) : 1;  // the coarse node spacing in half-pixel units
  auto prevAt = [&](int a, int b) {
    return static_cast<size_t>(b) * static_cast<size_t>(m.gw) + static_cast<size_t>(a);
  };
  // A coarse cell (ca, cb) is uniform when its four corners see the same surface with the same sun
  // visibility and nearly the same luminance.
  auto uniform = [&](int ca, int cb) {
    if (ca < 0 || cb < 0 || ca + 1 >= m.gw || cb + 1 >= m.gh) return false;
    const size_t c[4] = {prevAt(ca, cb), prevAt(ca + 1, cb), prevAt(ca, cb + 1), prevAt(ca + 1, cb + 1)};
    float lo = m.lum[c[0]], hi = lo;
    double sum = 0;
    for (size_t k : c) {
      if (m.id[k] != m.id[c[0]] || m.shadow[k] != m.shadow[c[0]]) return false;
      lo = std::min(lo, m.lum[k]);
      hi = std::max(hi, m.lum[k]);
      sum += static_cast<double>(m.lum[k]);
    }
    const double mean = sum / 4.0;
    return static_cast<double>(hi - lo) <= m.opt.tolerance * std::max(mean, 1e-6);
  };
  std::int64_t reused = 0, interpolated = 0;
  if (havePrev) {
    for (int b = 0; b < gh; ++b)
      for (int a = 0; a < gw; ++a) {
        const size_t k = static_cast<size_t>(b) * static_cast<size_t>(gw) + static_cast<size_t>(a);
        const int du = 2 * x0 + a * s - 2 * m.x0, dv = 2 * y0 + b * s - 2 * m.y0;  // relative to the coarse grid
        if (du < 0 || dv < 0) continue;
        const int ca = du / ps, cb = dv / ps, ru = du % ps, rv = dv % ps;
        if (ru == 0 && rv == 0) {
          if (ca < m.gw && cb < m.gh) {  // a coarse node: its sample is taken over as it is
            const size_t p = prevAt(ca, cb);
            lum[k] = m.lum[p];
            id[k] = m.id[p];
            shadow[k] = m.shadow[p];
            trace[k] = 0;
            ++reused;
          }
          continue;
        }
        if (!m.opt.adaptive) continue;
        // The coarse cells the node touches: on a coarse edge, both cells beside it must be uniform.
        bool ok = uniform(ca, cb);
        if (ok && ru == 0) ok = ca == 0 || uniform(ca - 1, cb);
        if (ok && rv == 0) ok = cb == 0 || uniform(ca, cb - 1);
        if (!ok) continue;
        const double tu = static_cast<double>(ru) / ps, tv = static_cast<double>(rv) / ps;
        const double l00 = m.lum[prevAt(ca, cb)], l10 = m.lum[prevAt(ca + 1, cb)];
        const double l01 = m.lum[prevAt(ca, cb + 1)], l11 = m.lum[prevAt(ca + 1, cb + 1)];
        lum[k] = static_cast<float>((1 - tv) * ((1 - tu) * l00 + tu * l10) + tv * ((1 - tu) * l01 + tu * l11));
        id[k] = m.id[prevAt(ca, cb)];
        shadow[k] = m.shadow[prevAt(ca, cb)];
        trace[k] = 0;
        ++interpolated;
      }
  }

  // Trace the remaining nodes: what each ray sees, then its shading (sun visibility, sky, material).
  std::vector<size_t> todo;
  for (size_t k = 0; k < nodes; ++k)
    if (trace[k]) todo.push_back(k);
  if (!todo.empty()) {
    VisibleSurfaces vs;
    vs.width = static_cast<int>(todo.size());
    vs.height = 1;
    vs.samplesPerSide = 1;
    vs.window = RenderWindow{0, 0, vs.width, 1, 1};
    vs.samples.resize(todo.size());
    tbb::parallel_for(size_t(0), todo.size(), [&](size_t t) {
      const size_t k = todo[t];
      const int a = static_cast<int>(k % static_cast<size_t>(gw)), b = static_cast<int>(k / static_cast<size_t>(gw));
      const double x = x0 - 0.5 + 0.5 * a * s, y = y0 - 0.5 + 0.5 * b * s;
      vs.samples[t] = TraceRay(m.scene, m.scene.camera.PrimaryRay(x, y));
    });
    const ShadedImage sh = Shade(m.scene, m.scene.lighting, vs);
    const float* rad = sh.radiance.ptr<float>(0);
    for (size_t t = 0; t < todo.size(); ++t) {
      const size_t k = todo[t];
      lum[k] = Luminance(rad[3 * t], rad[3 * t + 1], rad[3 * t + 2]);
      id[k] = vs.samples[t].id;
      shadow[k] = sh.shadow.at<std::uint8_t>(0, static_cast<int>(t));
    }
    ref.stats.primaryRays = static_cast<std::int64_t>(todo.size());
    ref.stats.shadowRays = sh.stats.shadowRays;
    ref.stats.shadowRaysSkipped = sh.stats.shadowRaysSkipped;
  }
  nodesTraced_ += static_cast<std::int64_t>(todo.size());
  nodesReused_ += reused;
  nodesInterpolated_ += interpolated;
  raysTraced_ += ref.stats.primaryRays + ref.stats.shadowRays;

  // The level's pixels: the 3 × 3 node cubature over each block; the mask from the block's centre node.
  cv::Mat img(oh, ow, CV_32F);
  ref.mask = cv::Mat(oh, ow, CV_8U);
  static const float w[3] = {0.25f, 0.5f, 0.25f};
  for (int i = 0; i < oh; ++i)
    for (int j = 0; j < ow; ++j) {
      float v = 0;
      for (int di = 0; di < 3; ++di)
        for (int dj = 0; dj < 3; ++dj)
          v += w[di] * w[dj] *
               lum[static_cast<size_t>(2 * i + di) * static_cast<size_t>(gw) + static_cast<size_t>(2 * j + dj)];
      img.at<float>(i, j) = v;
      const size_t c = static_cast<size_t>(2 * i + 1) * static_cast<size_t>(gw) + static_cast<size_t>(2 * j + 1);
      ref.mask.at<std::uint8_t>(i, j) = (id[c] >= 2 || (id[c] == 1 && shadow[c])) ? 255 : 0;
    }
  ref.image = GaussianBlurSigma(img, NodeLevelSigma(m.req.psfSigma_px, level));
  ref.visible = m.originSeen && cv::countNonZero(ref.mask) > 0;

  m.level = level;
  m.x0 = x0;
  m.y0 = y0;
  m.gw = gw;
  m.gh = gh;
  m.lum = std::move(lum);
  m.id = std::move(id);
  m.shadow = std::move(shadow);
  return ref;
}

}  // namespace etalon
