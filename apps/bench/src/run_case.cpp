#include "etalon/bench/run_case.h"

#include <chrono>

namespace etalon {

Truth ParseTruth(const JsonReader& r) {
  Truth t;
  t.objectFree = r["object_free"].Bool();
  if (!t.objectFree) {
    t.type = r["type"].String();
    t.azimuth_deg = r["azimuth_deg"].Number();
    t.symmetry_deg = r["symmetry_deg"].Number();
    const JsonReader p = r["position_px"];
    t.position_px = Vec2(p.At(0).Number(), p.At(1).Number());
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

}  // namespace etalon
