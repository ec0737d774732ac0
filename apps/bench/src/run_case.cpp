#include "etalon/bench/run_case.h"

#include <chrono>

namespace etalon {

namespace {

// A part's keys: type, azimuth_deg, symmetry_deg, position_px and, when present, span_px.
InstanceTruth ParseInstance(const JsonReader& r) {
  InstanceTruth t;
  t.type = r["type"].String();
  t.azimuth_deg = r["azimuth_deg"].Number();
  t.symmetry_deg = r["symmetry_deg"].Number();
  const JsonReader p = r["position_px"];
  t.position_px = Vec2(p.At(0).Number(), p.At(1).Number());
  t.diameter_px = r.Number("span_px", 0);
  return t;
}

}  // namespace

Truth ParseTruth(const JsonReader& r) {
  Truth t;
  t.objectFree = r["object_free"].Bool();
  if (!t.objectFree) {
    const InstanceTruth first = ParseInstance(r);
    t.type = first.type;
    t.azimuth_deg = first.azimuth_deg;
    t.symmetry_deg = first.symmetry_deg;
    t.position_px = first.position_px;
  }
  // A truth without "instances" (a single-part set) has one instance, or none when it is object-free.
  if (r.Has("instances")) {
    const JsonReader list = r["instances"];
    for (size_t i = 0; i < list.Size(); ++i) t.instances.push_back(ParseInstance(list.At(i)));
  } else if (!t.objectFree) {
    t.instances.push_back(ParseInstance(r));
  }
  return t;
}

ScoredRun RecognizeAndScore(const cv::Mat& photo, int bitDepth, const Conditions& conditions,
                            const std::vector<LoadedModel>& models, const RecognizeOptions& options,
                            const Truth& truth) {
  ScoredRun run;
  const auto t0 = std::chrono::steady_clock::now();
  run.result = Recognize(photo, bitDepth, conditions, models, options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  run.outcome = Score(run.result, truth, ms);
  return run;
}

nlohmann::json MetricsJson(const Metrics& m) {
  return {{"photos", m.photos},
          {"object_photos", m.objectPhotos},
          {"object_free_photos", m.objectFreePhotos},
          {"type_accuracy", m.typeAccuracy},
          {"azimuth_median_deg", m.azimuthMedian_deg},
          {"azimuth_p95_deg", m.azimuthP95_deg},
          {"position_median_px", m.positionMedian_px},
          {"position_p95_px", m.positionP95_px},
          {"false_alarm_rate", m.falseAlarmRate},
          {"miss_rate", m.missRate},
          {"latency_median_ms", m.latencyMedian_ms},
          {"latency_p95_ms", m.latencyP95_ms}};
}

nlohmann::json InstanceMetricsJson(const InstanceMetrics& m) {
  return {{"photos", m.photos},
          {"reported", m.reported},
          {"truths", m.truths},
          {"matched", m.matched},
          {"precision", m.precision},
          {"recall", m.recall},
          {"f1", m.f1},
          {"azimuth_median_deg", m.azimuthMedian_deg},
          {"azimuth_p95_deg", m.azimuthP95_deg},
          {"position_median_px", m.positionMedian_px},
          {"position_p95_px", m.positionP95_px},
          {"empty_photos", m.emptyPhotos},
          {"empty_report_rate", m.emptyReportRate}};
}

}  // namespace etalon
