// The candidates that go on from the coarse passes to the finer levels.
#include <algorithm>
#include <cmath>

#include "search.h"

namespace etalon::search {
namespace {

void SortByScore(std::vector<Candidate>& v) {
  std::stable_sort(v.begin(), v.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
}

}  // namespace

std::vector<Candidate> Search::SelectCandidates(std::vector<Candidate> pool) const {
  for (Candidate& c : pool) c.levelScores = {c.score};
  SortByScore(pool);
  // Keep every type's best placements (a coarse level cannot yet tell similar types apart), then fill up
  // to top-K with the next best; near-duplicates (same type, azimuth and place) add nothing.
  std::vector<Candidate> keep;
  auto sameAzimuth = [](const Candidate& a, const Candidate& b) {
    return a.model == b.model && AzimuthError(a.azimuth_deg, b.azimuth_deg, 360) < 1e-6;
  };
  auto isDuplicate = [&](const Candidate& c) {
    for (const Candidate& k : keep)
      if (sameAzimuth(k, c) && glm::length(k.position_px - c.position_px) < std::ldexp(2.0, coarsestLevel_))
        return true;
    return false;
  };
  for (size_t m = 0; m < models_.size(); ++m) {
    int taken = 0;
    for (const Candidate& c : pool)
      if (c.model == static_cast<int>(m) && !isDuplicate(c)) {
        if (std::any_of(keep.begin(), keep.end(), [&](const Candidate& k) { return sameAzimuth(k, c); })) continue;
        keep.push_back(c);
        if (++taken >= options_.perType) break;
      }
  }
  const int limit = options_.topK + options_.perType * static_cast<int>(models_.size());
  for (const Candidate& c : pool) {
    if (static_cast<int>(keep.size()) >= limit) break;
    if (!isDuplicate(c)) keep.push_back(c);
  }
  SortByScore(keep);
  // Early stop: a near-perfect coarse match of one type, clearly ahead of every other type.
  if (!keep.empty() && keep[0].score >= options_.earlyStopScore) {
    double otherType = -1;
    for (const Candidate& c : keep)
      if (c.model != keep[0].model) otherType = std::max(otherType, c.score);
    if (keep[0].score - otherType > 0.1) keep.resize(std::min<size_t>(keep.size(), 2));
  }
  return keep;
}

}  // namespace etalon::search
