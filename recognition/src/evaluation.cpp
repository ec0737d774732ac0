#include "etalon/recognition/evaluation.h"

#include <algorithm>
#include <cmath>

namespace etalon {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

Outcome Score(const RecognitionResult& r, const Truth& t, double latency_ms) {
  Outcome o;
  o.truth = t;
  o.detected = r.detected;
  o.latency_ms = latency_ms;
  if (!r.candidates.empty()) {
    o.type = r.best.type;
    o.azimuth_deg = r.best.azimuth_deg;
    o.position_px = r.best.position_px;
    o.score = r.best.score;
  }
  if (t.objectFree) {
    o.falseAlarm = r.detected;
    return o;
  }
  o.miss = !r.detected;
  o.typeCorrect = r.detected && o.type == t.type;
  if (o.typeCorrect) {
    o.azimuthError_deg = AzimuthError(o.azimuth_deg, t.azimuth_deg, t.symmetry_deg);
    o.positionError_px = glm::length(o.position_px - t.position_px);
  }
  return o;
}

Metrics Summarize(const std::vector<Outcome>& outcomes) {
  Metrics m;
  std::vector<double> az, pos, lat;
  int correct = 0, falseAlarms = 0, misses = 0;
  for (const Outcome& o : outcomes) {
    ++m.photos;
    lat.push_back(o.latency_ms);
    if (o.truth.objectFree) {
      ++m.objectFreePhotos;
      falseAlarms += o.falseAlarm;
      continue;
    }
    ++m.objectPhotos;
    misses += o.miss;
    if (!o.typeCorrect) continue;
    ++correct;
    if (o.truth.symmetry_deg > 0) az.push_back(o.azimuthError_deg);
    pos.push_back(o.positionError_px);
  }
  m.typeAccuracy = m.objectPhotos ? double(correct) / m.objectPhotos : 0;
  m.missRate = m.objectPhotos ? double(misses) / m.objectPhotos : 0;
  m.falseAlarmRate = m.objectFreePhotos ? double(falseAlarms) / m.objectFreePhotos : 0;
  m.azimuthMedian_deg = Quantile(az, 0.5);
  m.azimuthP95_deg = Quantile(az, 0.95);
  m.positionMedian_px = Quantile(pos, 0.5);
  m.positionP95_px = Quantile(pos, 0.95);
  m.latencyMedian_ms = Quantile(lat, 0.5);
  m.latencyP95_ms = Quantile(lat, 0.95);
  return m;
}

double MatchRadius_px(const InstanceTruth& t) { return std::max(kInstanceMinRadius_px, 0.25 * t.diameter_px); }

int InstanceOutcome::Matched() const {
  return static_cast<int>(
      std::count_if(reports.begin(), reports.end(), [](const InstanceMatch& m) { return m.truth >= 0; }));
}

InstanceOutcome ScoreInstances(const std::vector<Candidate>& reports, const std::vector<InstanceTruth>& truths) {
  InstanceOutcome o;
  o.truths = static_cast<int>(truths.size());
  std::vector<bool> taken(truths.size(), false);
  for (const Candidate& r : reports) {
    InstanceMatch m;
    for (size_t i = 0; i < truths.size(); ++i) {
      const InstanceTruth& t = truths[i];
      if (taken[i] || t.type != r.type) continue;
      const double pos = glm::length(r.position_px - t.position_px);
      const double az = AzimuthError(r.azimuth_deg, t.azimuth_deg, t.symmetry_deg);
      if (pos > MatchRadius_px(t) || az > kInstanceAzimuthTolerance_deg) continue;
      if (m.truth < 0 || pos < m.positionError_px) {
        m.truth = static_cast<int>(i);
        m.positionError_px = pos;
        m.azimuthError_deg = az;
        m.oriented = t.symmetry_deg > 0;
      }
    }
    if (m.truth >= 0) taken[static_cast<size_t>(m.truth)] = true;
    o.reports.push_back(m);
  }
  return o;
}

InstanceMetrics SummarizeInstances(const std::vector<InstanceOutcome>& outcomes) {
  InstanceMetrics m;
  std::vector<double> az, pos;
  int emptyWithReport = 0;
  for (const InstanceOutcome& o : outcomes) {
    ++m.photos;
    m.reported += static_cast<int>(o.reports.size());
    m.truths += o.truths;
    m.matched += o.Matched();
    for (const InstanceMatch& r : o.reports) {
      if (r.truth < 0) continue;
      if (r.oriented) az.push_back(r.azimuthError_deg);
      pos.push_back(r.positionError_px);
    }
    if (o.truths == 0) {
      ++m.emptyPhotos;
      emptyWithReport += !o.reports.empty();
    }
  }
  m.precision = m.reported ? double(m.matched) / m.reported : 0;
  m.recall = m.truths ? double(m.matched) / m.truths : 0;
  m.f1 = m.precision + m.recall > 0 ? 2 * m.precision * m.recall / (m.precision + m.recall) : 0;
  m.azimuthMedian_deg = Quantile(az, 0.5);
  m.azimuthP95_deg = Quantile(az, 0.95);
  m.positionMedian_px = Quantile(pos, 0.5);
  m.positionP95_px = Quantile(pos, 0.95);
  m.emptyReportRate = m.emptyPhotos ? double(emptyWithReport) / m.emptyPhotos : 0;
  return m;
}

}  // namespace etalon
