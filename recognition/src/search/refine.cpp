// Coarse to fine (§6.2.3): every finer level re-renders each surviving candidate at the ground point its
// match implies (perspective changes the appearance across the image) and re-correlates nearby; then the
// azimuth is climbed below the sweep's step.
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "etalon/recognition/correlation.h"
#include "search.h"

namespace etalon::search {
namespace {

void SortByScore(std::vector<Candidate>& v) {
  std::stable_sort(v.begin(), v.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
}

}  // namespace

void Search::RefineAt(Candidate& c, int level, int samplesPerSide, double radius_px, bool fitLight) {
  const auto g = GroundPointAt(stage_.camera, groundZ_, c.position_px);
  if (!g) {
    c.score = -1;
    return;
  }
  const bool twin = fitLight && fitLight_ && (level == 0 || options_.photometricFitClimb);
  MatchAndFit(c, RenderAt(c.model, Pose{*g, c.azimuth_deg}, level, samplesPerSide, twin), level, radius_px);
}

void Search::MatchAndFit(Candidate& c, const Reference& ref, int level, double radius_px) {
  MatchNear(c, ref, level, radius_px);
  if (ref.skyImage.empty() || c.score < 0) return;
  const PhotometricFit fit =
      FitLightComponents(ref, ref.skyImage, pyramid_[static_cast<size_t>(level)], level, c.position_px);
  if (!fit.ok) return;
  Reference fitted = ref;
  fitted.image = fit.image;
  Candidate again = c;
  MatchNear(again, fitted, level, std::min(radius_px, std::ldexp(2.0, level)));
  // The climb compares fitted scores only. The full-resolution confirmation keeps the fitted template's
  // match only when it explains the photo better by more than kFitGain: where the reference as rendered
  // already matches (photos of our own shading model) the fit only re-weighs noise, and its match moved the
  // position by 0.02 px (set2026 position median 0.022 → 0.043 px; with this rule 0.024), while on
  // path-traced photos it gains 0.01–0.05 and is kept.
  constexpr double kFitGain = 0.002;
  if (level > 0 || again.score > c.score + kFitGain) c = again;
}

void Search::MatchNear(Candidate& c, const Reference& ref, int level, double radius_px) {
  const cv::Rect2d around(c.position_px.x - radius_px, c.position_px.y - radius_px, 2 * radius_px, 2 * radius_px);
  const std::vector<Match> m =
      MatchReference(ref, pyramid_[static_cast<size_t>(level)], level, around, 1, counters_, nullptr, SupportAt(level));
  if (m.empty()) {
    c.score = -1;
    return;
  }
  c.score = m[0].score;
  c.position_px = m[0].origin_px;
  const auto g = GroundPointAt(stage_.camera, groundZ_, c.position_px);
  if (g) c.ground = *g;
}

void Search::RefineLevels(std::vector<Candidate>& keep) {
  for (int level = coarsestLevel_ - 1; level >= ClimbLevel(); --level) {
    const double radius = 2.5 * std::ldexp(1.0, level + 1);
    tbb::parallel_for(size_t(0), keep.size(), [&](size_t i) { RefineAt(keep[i], level, 1, radius); });
    for (Candidate& c : keep) c.levelScores.push_back(c.score);
    SortByScore(keep);
    // Prune: finer levels confirm fewer candidates — half of them, never fewer than two, never one whose
    // score is within `pruneMargin` of the best, and never a type's best within `typePruneMargin` of it (a
    // coarser level cannot yet tell a thin part from a similar one: the type decision is left to the
    // finer levels).
    const size_t n = std::max<size_t>(2, keep.size() / 2);
    std::vector<Candidate> kept;
    std::vector<bool> typeSeen(models_.size(), false);
    for (size_t i = 0; i < keep.size(); ++i) {
      const double behind = keep[0].score - keep[i].score;
      const bool typeBest = !typeSeen[static_cast<size_t>(keep[i].model)];
      typeSeen[static_cast<size_t>(keep[i].model)] = true;
      if (i < n || behind <= options_.pruneMargin || (typeBest && behind <= options_.typePruneMargin))
        kept.push_back(keep[i]);
    }
    keep = std::move(kept);
  }
}

void Search::ClimbAzimuth(Candidate& b, int level, int samplesPerSide) {
  const SearchSpec& search = conditions_.search;
  if (!options_.refineAzimuth || ModelOf(b.model).symmetry_deg <= 0 || AzimuthFixed()) return;
  // Hill-climb in steps of the sweep's increment (the coarse levels may be a step or two off), then a
  // parabola through the three best-bracketing scores (§6.2.2 sweeps in steps), halving the spacing down to
  // step/8.
  const double radius = 2.0 * std::ldexp(1.0, level);
  std::vector<Candidate> cache;  // every evaluated azimuth, re-used when the climb revisits it
  std::mutex cacheMutex;         // the two sides of a bracket are evaluated concurrently
  // The climb compares scores of one kind: the start re-rendered and re-matched at the climb's level too.
  RefineAt(b, level, samplesPerSide, radius, true);
  cache.push_back(b);
  auto eval = [&](double az) {
    Candidate c;
    {
      const std::lock_guard<std::mutex> lock(cacheMutex);
      for (const Candidate& k : cache)
        if (std::fabs(k.azimuth_deg - az) < 1e-9) return k;
      c = b;
    }
    c.azimuth_deg = az;
    RefineAt(c, level, samplesPerSide, radius, true);
    const std::lock_guard<std::mutex> lock(cacheMutex);
    cache.push_back(c);
    return c;
  };
  double delta = search.azimuthStep_deg;
  for (int iter = 0, moves = 0; iter < 12 && delta >= search.azimuthStep_deg / 8.0; ++iter) {
    Candidate lo, hi;
    const double a = b.azimuth_deg;
    tbb::parallel_invoke([&] { lo = eval(a - delta); }, [&] { hi = eval(a + delta); });
    if ((lo.score > b.score || hi.score > b.score) && moves < 6) {
      b = lo.score >= hi.score ? lo : hi;  // the maximum lies outside the bracket: move towards it
      ++moves;
      continue;
    }
    double off, val;
    ParabolaVertex(lo.score, b.score, hi.score, delta, off, val);
    if (std::fabs(off) > 1e-9) {
      const Candidate v = eval(a + off);
      if (v.score >= b.score) b = v;
    }
    delta *= 0.5;
  }
  if (!b.levelScores.empty()) b.levelScores.back() = b.score;
}

void Search::ClimbAndConfirm(std::vector<Candidate>& keep) {
  if (keep.empty()) return;
  // The azimuth climb at the climb level, for the best survivors of distinct types.
  // Types close to the best are all climbed: at most 3 with typePruneMargin (a thin part and its look-alikes),
  // else 2 within pruneMargin.
  const double climbMargin = std::max(options_.pruneMargin, options_.typePruneMargin);
  const size_t climbTypes = options_.typePruneMargin > 0 ? 3 : 2;
  std::vector<size_t> climb = {0};
  for (size_t i = 1; i < keep.size() && climb.size() < climbTypes; ++i) {
    const bool newType =
        std::none_of(climb.begin(), climb.end(), [&](size_t j) { return keep[j].model == keep[i].model; });
    if (newType && keep[i].score >= keep[0].score - climbMargin) climb.push_back(i);
  }
  const int climbLevel = ClimbLevel();
  tbb::parallel_for(size_t(0), climb.size(), [&](size_t i) { ClimbAzimuth(keep[climb[i]], climbLevel, 1); });
  // The full-resolution confirmation: the survivors re-rendered at level 0 with the final sensor-area
  // sampling, at their refined azimuths and the positions their matches imply.
  if (coarsestLevel_ > 0) {
    // Only the survivors close to the best reach full resolution (never only one), and the best of another
    // type: the type decision and its margin compare full-resolution scores.
    size_t k = std::min<size_t>(keep.size(), 2);
    for (size_t i : climb) k = std::max(k, i + 1);
    const auto other =
        std::find_if(keep.begin(), keep.end(), [&](const Candidate& c) { return c.model != keep[0].model; });
    if (other != keep.end() && static_cast<size_t>(other - keep.begin()) >= k) {
      std::rotate(keep.begin() + static_cast<std::ptrdiff_t>(k), other, other + 1);  // to position k, the rest in order
      ++k;
    }
    keep.resize(k);
    tbb::parallel_for(size_t(0), keep.size(), [&](size_t i) {
      if (options_.reuseSamples)
        ConfirmAt(keep[i], 3.0);
      else
        RefineAt(keep[i], 0, options_.finalSamplesPerSide, 3.0, true);
    });
    for (Candidate& c : keep) c.levelScores.push_back(c.score);
  } else {
    RefineAt(keep[0], 0, options_.finalSamplesPerSide, 2.0, true);
    keep[0].levelScores.push_back(keep[0].score);
  }
  SortByScore(keep);
}

}  // namespace etalon::search
