// The statistics of the primitive stress tests (stress_stats.h).
#include "renderer/support/stress_stats.h"

#include <algorithm>
#include <cstddef>

namespace etalon::stress {

void Stats::Merge(const Stats& o) {
  if (o.worstTcond > worstTcond) {
    worstTcond = o.worstTcond;
    worstTcondAt = o.worstTcondAt;
  }
  if (o.worstNcond > worstNcond) {
    worstNcond = o.worstNcond;
    worstNcondAt = o.worstNcondAt;
  }
  errT.insert(errT.end(), o.errT.begin(), o.errT.end());
  errTwc.insert(errTwc.end(), o.errTwc.begin(), o.errTwc.end());
  errTcond.insert(errTcond.end(), o.errTcond.begin(), o.errTcond.end());
  errN.insert(errN.end(), o.errN.begin(), o.errN.end());
  errNwc.insert(errNwc.end(), o.errNwc.begin(), o.errNwc.end());
  errNcond.insert(errNcond.end(), o.errNcond.begin(), o.errNcond.end());
  rays += o.rays;
  hits += o.hits;
  ends += o.ends;
  disagreeCount += o.disagreeCount;
  disagreeSurf += o.disagreeSurf;
  disagreeRandom += o.disagreeRandom;
  maxDelta = std::max(maxDelta, o.maxDelta);
  sensitivityChecked += o.sensitivityChecked;
  nearEventEnds += o.nearEventEnds;
  maxSensRatio = std::max(maxSensRatio, o.maxSensRatio);
  unexplained += o.unexplained;
  outOfBounds += o.outOfBounds;
  nonFinite += o.nonFinite;
  for (const std::string& f : o.failures)
    if (failures.size() < 10) failures.push_back(f);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
double Max(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }

}  // namespace etalon::stress
