#include "reference_match.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "etalon/recognition/correlation.h"

namespace etalon::search {
namespace {

// The template's top-left corners (level px) of the extreme placements of a region.
struct PlacementRange {
  int u0, v0, u1, v1;
};

// The largest cut ≤ need (in steps of at most 1/16 of it) that keeps ≥ `bodyNeed` object pixels of the
// template; cutRect(c) is the template window left by a cut of c pixels.
template <typename CutRect>
int LargestCut(const cv::Mat& body, double bodyNeed, int need, int extent, CutRect&& cutRect) {
  int cut = std::clamp(need, 0, extent - 4);
  const int step = std::max(1, cut / 16);
  while (cut > 0 && cv::countNonZero(body(cutRect(cut))) < bodyNeed) cut = std::max(0, cut - step);
  return cut;
}

// The part of the template that placements over the photo's border keep: each side is cut by what the
// region's extreme placement needs, but never so far that the template loses more than 40 % of the object
// itself (the object, not object ∪ shadow: a low sun's shadow can be several times the object's area).
cv::Rect CutWindow(const Reference& ref, const PlacementRange& p, int W, int H) {
  cv::Rect keep(0, 0, ref.image.cols, ref.image.rows);
  const cv::Mat& body = ref.objectMask.empty() ? ref.mask : ref.objectMask;
  const double bodyNeed = 0.6 * cv::countNonZero(body);
  const int cutL = LargestCut(body, bodyNeed, -p.u0, keep.width,
                              [&](int c) { return cv::Rect(keep.x + c, keep.y, keep.width - c, keep.height); });
  keep.x += cutL;
  keep.width -= cutL;
  const int cutT = LargestCut(body, bodyNeed, -p.v0, keep.height,
                              [&](int c) { return cv::Rect(keep.x, keep.y + c, keep.width, keep.height - c); });
  keep.y += cutT;
  keep.height -= cutT;
  keep.width -= LargestCut(body, bodyNeed, p.u1 + cutL + keep.width - W, keep.width,
                           [&](int c) { return cv::Rect(keep.x, keep.y, keep.width - c, keep.height); });
  keep.height -= LargestCut(body, bodyNeed, p.v1 + cutT + keep.height - H, keep.height,
                            [&](int c) { return cv::Rect(keep.x, keep.y, keep.width, keep.height - c); });
  return keep;
}

// A placement must keep this share of the template's own pixels in view of the photo's support (the rest
// hidden by fixed content) to be scored.
constexpr double kMinSupportedOverlap = 0.5;

// Correlates the template window `k` over the region's placements and appends its peaks to `out`.
// `reach` holds the origins the whole template reaches (set by the whole template's call); a cut window
// (`addOnly`) keeps only the peaks outside it.
void CorrelateWindow(const Reference& ref, const cv::Mat& photoLevel, const MatchSupport& support, int level,
                     const PlacementRange& p, const cv::Rect& k, bool addOnly, int maxPeaks,
                     std::optional<cv::Rect2d>& reach, cv::Mat* corrOut, std::vector<Match>& out) {
  const double s = std::ldexp(1.0, level);
  const Vec2 d = ref.origin_px - Vec2(ref.rect.x, ref.rect.y);  // origin relative to the template's corner
  const Vec2 dk = d - Vec2(k.x * s, k.y * s);
  const cv::Mat templ = ref.image(k);
  const cv::Rect want(p.u0 + k.x, p.v0 + k.y, p.u1 - p.u0 + templ.cols, p.v1 - p.v0 + templ.rows);
  const cv::Rect search = want & cv::Rect(0, 0, photoLevel.cols, photoLevel.rows);
  if (search.width < templ.cols || search.height < templ.rows) return;
  // Known fixed content is left out on both sides: in the photo where it stands (and shades the ground),
  // in the template where the reference has it — at any other placement than the reference's own the two
  // would not coincide, and its pixels would pull every placement towards that one.
  cv::Mat corr;
  const cv::Mat* photoSupport = support.photo;
  const bool photoHasFixed = photoSupport && cv::countNonZero((*photoSupport)(search)) < search.area();
  if (photoHasFixed || !ref.fixedMask.empty() || support.margin >= 0) {
    cv::Mat templSupport(templ.size(), CV_8U, cv::Scalar(255));
    if (support.margin >= 0 && !ref.mask.empty()) {
      const int side = 2 * support.margin + 1;
      cv::dilate(ref.mask(k), templSupport, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(side, side)));
    }
    if (!ref.fixedMask.empty()) templSupport.setTo(0, ref.fixedMask(k));
    const cv::Mat imageSupport =
        photoSupport ? (*photoSupport)(search) : cv::Mat(search.size(), CV_8U, cv::Scalar(255));
    corr = CorrelateNormedMasked(photoLevel(search), templ, imageSupport, templSupport, kMinSupportedOverlap);
  } else {
    corr = CorrelateNormed(photoLevel(search), templ);
  }
  if (corr.empty()) return;
  if (corrOut && corrOut->empty()) *corrOut = corr;
  const Vec2 first = Vec2(search.x * s, search.y * s) + dk;
  if (!addOnly) reach = cv::Rect2d(first.x - 0.5 * s, first.y - 0.5 * s, corr.cols * s, corr.rows * s);
  for (const Peak& pk : FindPeaks(corr, maxPeaks + (addOnly ? 4 : 0), 3)) {
    Match m;
    m.score = pk.score;
    m.origin_px = Vec2((search.x + pk.at.x) * s, (search.y + pk.at.y) * s) + dk;
    if (addOnly && reach && reach->contains(cv::Point2d(m.origin_px.x, m.origin_px.y))) continue;
    out.push_back(m);
  }
}

}  // namespace

std::vector<Match> MatchReference(const Reference& ref, const cv::Mat& photoLevel, int level,
                                  const cv::Rect2d& originRegion, int maxPeaks, WorkCounters& counters,
                                  cv::Mat* corrOut, const MatchSupport& support) {
  std::vector<Match> out;
  if (!ref.visible || ref.image.empty()) return out;
  const auto t0 = std::chrono::steady_clock::now();
  const double s = std::ldexp(1.0, level);
  const Vec2 d = ref.origin_px - Vec2(ref.rect.x, ref.rect.y);  // origin relative to the template's corner
  // Template top-left (level px) for the region's extreme origins.
  const PlacementRange p{static_cast<int>(std::floor((originRegion.x - d.x) / s)),
                         static_cast<int>(std::floor((originRegion.y - d.y) / s)),
                         static_cast<int>(std::ceil((originRegion.x + originRegion.width - d.x) / s)),
                         static_cast<int>(std::ceil((originRegion.y + originRegion.height - d.y) / s))};
  // The whole template is correlated wherever it fits in the photo. Placements that would push it over
  // the photo's border are searched with a cut template, the part that stays inside: a part near the
  // border is still found, also when its shadow runs out of the image. The cut template only adds
  // placements the whole one cannot reach, so it never replaces the whole template's shadow evidence
  // where that fits.
  const cv::Rect whole(0, 0, ref.image.cols, ref.image.rows);
  const cv::Rect keep = CutWindow(ref, p, photoLevel.cols, photoLevel.rows);
  std::optional<cv::Rect2d> reach;
  CorrelateWindow(ref, photoLevel, support, level, p, whole, false, maxPeaks, reach, corrOut, out);
  if (keep != whole) CorrelateWindow(ref, photoLevel, support, level, p, keep, true, maxPeaks, reach, corrOut, out);
  std::stable_sort(out.begin(), out.end(), [](const Match& a, const Match& b) { return a.score > b.score; });
  if (static_cast<int>(out.size()) > maxPeaks) out.resize(static_cast<size_t>(maxPeaks));
  counters.correlateNs +=
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace etalon::search
