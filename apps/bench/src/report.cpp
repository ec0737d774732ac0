#include "etalon/bench/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "etalon/bench/run_case.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/error.h"
#include "etalon/core/image_io.h"

namespace etalon {
namespace {

const char* MethodName(BenchMethod m) {
  switch (m) {
    case BenchMethod::kFixedBank:
      return "fixed_bank";
    case BenchMethod::kRotated2D:
      return "rotate_2d";
    default:
      return "recognize";
  }
}

double Step(const BenchConfig& c, double conditionsStep) {
  return c.azimuthStep_deg > 0 ? c.azimuthStep_deg : conditionsStep;
}

std::string RatioText(double r) { return r < 0 ? "—" : fmt::format("{:.2f}", r); }

// Nice tick step for a linear axis of `span` with about `n` ticks.
double NiceStep(double span, int n) {
  const double raw = span / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// A set's figures in results.json.
nlohmann::json SetJson(const Metrics& m) {
  return {{"type_accuracy", m.typeAccuracy},
          {"azimuth_median_deg", m.azimuthMedian_deg},
          {"position_median_px", m.positionMedian_px},
          {"false_alarm_rate", m.falseAlarmRate},
          {"latency_median_ms", m.latencyMedian_ms}};
}

// The figures of `set` in r; all zero when r has no such set.
Metrics SetOf(const BenchRecord& r, const std::string& set) {
  const Metrics* m = FindSetMetrics(r, set);
  return m ? *m : Metrics{};
}

bool IsExtraSet(const std::string& set) { return set != "conveyor" && set != "landmark"; }

// The top-level "sets" of results.json: the photo counts (conveyor and landmark under their own keys,
// every other set as <name>_photos, <name>_object_free) and each set's source.
nlohmann::json SetCountsJson(const BenchRunInfo& info) {
  nlohmann::json j = {{"conveyor_photos", info.conveyorPhotos},
                      {"conveyor_object_free", info.conveyorEmpty},
                      {"landmark_photos", info.landmarkPhotos},
                      {"landmark_object_free", info.landmarkEmpty}};
  nlohmann::json sources = nlohmann::json::object();
  for (const BenchSetInfo& s : info.sets) {
    if (IsExtraSet(s.name)) {
      j[s.name + "_photos"] = s.photos;
      j[s.name + "_object_free"] = s.objectFree;
    }
    sources[s.name] = s.source;
  }
  if (!info.sets.empty()) j["sources"] = sources;
  return j;
}

}  // namespace

std::vector<std::string> ExtraSetNames(const std::vector<BenchRecord>& records) {
  std::vector<std::string> names;
  for (const BenchRecord& r : records)
    for (const SetMetrics& sm : r.sets)
      if (IsExtraSet(sm.set) && std::find(names.begin(), names.end(), sm.set) == names.end()) names.push_back(sm.set);
  return names;
}

std::string SetsMarkdown(const std::vector<BenchRecord>& records) {
  std::vector<std::string> names;
  for (const BenchRecord& r : records)
    for (const SetMetrics& sm : r.sets)
      if (std::find(names.begin(), names.end(), sm.set) == names.end()) names.push_back(sm.set);
  if (names.empty()) return "";
  std::string s =
      "\n## Per set\n\nPer set: type accuracy, azimuth median (°), position median (px), false-alarm rate.\n\n";
  std::string head = "| configuration |", rule = "|---|";
  for (const std::string& n : names) {
    head += fmt::format(" {0} type acc. | {0} azimuth med. ° | {0} position med. px | {0} false alarms |", n);
    rule += "---:|---:|---:|---:|";
  }
  s += head + "\n" + rule + "\n";
  for (const BenchRecord& r : records) {
    s += fmt::format("| {} |", r.config.name == "default" ? "**default**" : r.config.name);
    for (const std::string& n : names) {
      const Metrics* m = FindSetMetrics(r, n);
      s += m ? fmt::format(" {:.2f} | {:.2f} | {:.2f} | {:.2f} |", m->typeAccuracy, m->azimuthMedian_deg,
                           m->positionMedian_px, m->falseAlarmRate)
             : std::string(" | | | |");
    }
    s += "\n";
  }
  return s;
}

ParetoStatus DefaultParetoStatus(const std::vector<BenchRecord>& records, ErrorMeasure measure) {
  ParetoStatus s;
  const BenchRecord* def = nullptr;
  for (const BenchRecord& r : records)
    if (r.config.name == "default") def = &r;
  if (!def) return s;
  auto onFront = [&](const BenchRecord& r) {
    return measure == ErrorMeasure::kWrongAnswers ? r.pareto : r.paretoAzimuth;
  };
  s.onFront = onFront(*def);
  const double e0 = ErrorOf(*def, measure);
  double tBest = TimeOf(*def), eBest = e0;
  for (const BenchRecord& r : records) {
    if (!onFront(r)) continue;
    if (ErrorOf(r, measure) <= e0) tBest = std::min(tBest, TimeOf(r));
    if (TimeOf(r) <= TimeOf(*def)) eBest = std::min(eBest, ErrorOf(r, measure));
  }
  s.timeGap = tBest > 0 ? TimeOf(*def) / tBest - 1.0 : 0.0;
  s.errorGap = e0 - eBest;
  s.withinTenPercent = s.onFront || s.timeGap <= 0.10 * (1 + 1e-9);
  return s;
}

ParetoStatus DefaultJointParetoStatus(const std::vector<BenchRecord>& records) {
  ParetoStatus s;
  const BenchRecord* def = nullptr;
  for (const BenchRecord& r : records)
    if (r.config.name == "default") def = &r;
  if (!def) return s;
  s.onFront = def->paretoJoint;
  double tBest = TimeOf(*def);
  for (const BenchRecord& r : records)
    if (r.paretoJoint && AtMostAsWrong(r, *def)) tBest = std::min(tBest, TimeOf(r));
  s.timeGap = tBest > 0 ? TimeOf(*def) / tBest - 1.0 : 0.0;
  s.withinTenPercent = s.onFront || s.timeGap <= 0.10 * (1 + 1e-9);
  return s;
}

nlohmann::json KnobsJson(const BenchConfig& c, double conditionsStep) {
  const RecognizeOptions& o = c.options;
  return {{"method", MethodName(c.method)},
          {"pyramid", o.pyramid},
          {"coarsest_level", o.coarsestLevel},
          {"max_level", o.maxLevel},
          {"top_k", o.topK},
          {"per_type", o.perType},
          {"early_stop_score", o.earlyStopScore},
          {"psf_adaptation", o.psfAdaptation},
          {"final_samples_per_side", o.finalSamplesPerSide},
          {"refine_azimuth", o.refineAzimuth},
          {"azimuth_step_deg", Step(c, conditionsStep)},
          {"localise_step_deg", o.localiseStep_deg},
          {"sweep_step_deg", o.sweepStep_deg},
          {"detect_threshold", o.detectThreshold},
          {"kernel_precision", "fixed: double (renderer), float (images, correlation); not sweepable"}};
}

nlohmann::json RecordJson(const BenchRecord& r, double conditionsStep) {
  const Metrics& m = r.metrics;
  auto ratio = [](double v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json j = MetricsJson(m);
  j.update({{"name", r.config.name},
            {"baseline", r.config.baseline.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.config.baseline)},
            {"knob", r.config.knob},
            {"knobs", KnobsJson(r.config, conditionsStep)},
            {"error", r.error},
            {"conveyor", SetJson(SetOf(r, "conveyor"))},
            {"landmark", SetJson(SetOf(r, "landmark"))},
            {"cpu_median_ms", r.cpuMedian_ms},
            {"cpu_p95_ms", r.cpuP95_ms},
            {"time_ratio", r.timeRatio},
            {"latency_ratio", r.latencyRatio},
            {"error_ratio", ratio(r.errorRatio)},
            {"error_delta", r.errorDelta},
            {"azimuth_ratio", ratio(r.azimuthRatio)},
            {"setup_ms", r.setupMs},
            {"pareto", r.pareto},
            {"pareto_type_accuracy", r.paretoAccuracy},
            {"pareto_azimuth", r.paretoAzimuth},
            {"pareto_joint", r.paretoJoint}});
  nlohmann::json sets = nlohmann::json::object();
  for (const SetMetrics& sm : r.sets) sets[sm.set] = SetJson(sm.metrics);
  j["sets"] = sets;
  return j;
}

nlohmann::json ResultsJson(const std::vector<BenchRecord>& records, const BenchRunInfo& info) {
  nlohmann::json configs = nlohmann::json::array();
  for (const BenchRecord& r : records) configs.push_back(RecordJson(r, info.conditionsAzimuthStep_deg));
  nlohmann::json unswept = nlohmann::json::array();
  for (const UnsweptKnob& k : UnsweptKnobs()) unswept.push_back({{"knob", k.knob}, {"reason", k.reason}});
  const ParetoStatus ps = DefaultParetoStatus(records);
  const ParetoStatus pz = DefaultParetoStatus(records, ErrorMeasure::kAzimuthMedian);
  const ParetoStatus pj = DefaultJointParetoStatus(records);
  return {
      {"mode", info.mode},
      {"command", info.command},
      {"machine", info.machine},
      {"seed", info.seed},
      {"image_size", {info.width, info.height}},
      {"sets", SetCountsJson(info)},
      {"error_definition", fmt::format("fraction of photos answered wrongly: an object photo is right when detected "
                                       "with the right type, azimuth within {} deg (mod symmetry) and position "
                                       "within {} px; an object-free photo when nothing is detected",
                                       kAzimuthTolerance_deg, kPositionTolerance_px)},
      {"pareto_definition",
       "pareto: non-dominated in (cpu_median_ms, error); pareto_type_accuracy: in "
       "(cpu_median_ms, 1 - type_accuracy); pareto_azimuth: in (cpu_median_ms, "
       "azimuth_median_deg, 180 when no photo is typed right); pareto_joint: in (cpu_median_ms, error, "
       "1 - type_accuracy, azimuth_median_deg, azimuth_p95_deg, position_median_px, "
       "false_alarm_rate, miss_rate) jointly"},
      {"default_pareto",
       {{"on_front", ps.onFront},
        {"time_gap", ps.timeGap},
        {"error_gap", ps.errorGap},
        {"within_10_percent", ps.withinTenPercent}}},
      {"default_pareto_azimuth",
       {{"on_front", pz.onFront},
        {"time_gap", pz.timeGap},
        {"error_gap", pz.errorGap},
        {"within_10_percent", pz.withinTenPercent}}},
      {"default_pareto_joint",
       {{"on_front", pj.onFront}, {"time_gap", pj.timeGap}, {"within_10_percent", pj.withinTenPercent}}},
      {"unswept_knobs", unswept},
      {"sets_ms", info.setsMs},
      {"total_ms", info.totalMs},
      {"configurations", configs}};
}

std::string ResultsCsv(const std::vector<BenchRecord>& records, const BenchRunInfo& info) {
  std::string s =
      "name,baseline,knob,method,pyramid,coarsest_level,max_level,top_k,per_type,early_stop_score,psf_adaptation,"
      "final_samples_per_side,refine_azimuth,azimuth_step_deg,localise_step_deg,sweep_step_deg,kernel_precision,photos,"
      "latency_median_ms,"
      "latency_p95_ms,cpu_median_ms,cpu_p95_ms,type_accuracy,azimuth_median_deg,azimuth_p95_deg,position_median_px,"
      "position_p95_px,"
      "false_alarm_rate,miss_rate,error,time_ratio,latency_ratio,error_ratio,error_delta,setup_ms,pareto,pareto_type_"
      "accuracy,"
      "pareto_azimuth,pareto_joint";
  const std::vector<std::string> extra = ExtraSetNames(records);
  for (const std::string& n : extra)
    s += fmt::format(",{0}_type_accuracy,{0}_azimuth_median_deg,{0}_position_median_px,{0}_false_alarm_rate", n);
  s += "\n";
  for (const BenchRecord& r : records) {
    const RecognizeOptions& o = r.config.options;
    const Metrics& m = r.metrics;
    s += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f},{:.3f},{:.3f},{:.3f},"
        "{:.3f},"
        "{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.4f},{:.1f},{},{},{},{}",
        r.config.name, r.config.baseline, r.config.knob, MethodName(r.config.method), o.pyramid, o.coarsestLevel,
        o.maxLevel, o.topK, o.perType, o.earlyStopScore, o.psfAdaptation, o.finalSamplesPerSide, o.refineAzimuth,
        Step(r.config, info.conditionsAzimuthStep_deg), o.localiseStep_deg, o.sweepStep_deg, "fixed", m.photos,
        m.latencyMedian_ms, m.latencyP95_ms, r.cpuMedian_ms, r.cpuP95_ms, m.typeAccuracy, m.azimuthMedian_deg,
        m.azimuthP95_deg, m.positionMedian_px, m.positionP95_px, m.falseAlarmRate, m.missRate, r.error, r.timeRatio,
        r.latencyRatio, r.errorRatio < 0 ? std::string() : fmt::format("{:.4f}", r.errorRatio), r.errorDelta, r.setupMs,
        r.pareto, r.paretoAccuracy, r.paretoAzimuth, r.paretoJoint);
    for (const std::string& n : extra) {
      const Metrics* sm = FindSetMetrics(r, n);
      s += sm ? fmt::format(",{:.4f},{:.3f},{:.3f},{:.4f}", sm->typeAccuracy, sm->azimuthMedian_deg,
                            sm->positionMedian_px, sm->falseAlarmRate)
              : std::string(",,,,");
    }
    s += "\n";
  }
  return s;
}

std::string ResultsMarkdown(const std::vector<BenchRecord>& records, const BenchRunInfo& info) {
  std::string s = fmt::format("# etalon bench --{}\n\n", info.mode);
  s += fmt::format("- command: `{}`\n- machine: {}\n", info.command, info.machine);
  s += fmt::format(
      "- sets (seed {}, {}x{} px): conveyor {} part photos + {} object-free; landmark {} photos + {} "
      "object-free; generated in {:.1f} s; whole run {:.1f} s\n",
      info.seed, info.width, info.height, info.conveyorPhotos, info.conveyorEmpty, info.landmarkPhotos,
      info.landmarkEmpty, info.setsMs / 1000, info.totalMs / 1000);
  for (const BenchSetInfo& set : info.sets)
    if (IsExtraSet(set.name))
      s += fmt::format("- set {}: {} object photos + {} object-free; {}\n", set.name, set.photos, set.objectFree,
                       set.source);
  s += fmt::format(
      "- error = wrong-answer rate over all photos (object photo right: detected, right type, azimuth "
      "within {} deg mod symmetry, position within {} px; object-free photo right: nothing detected)\n",
      kAzimuthTolerance_deg, kPositionTolerance_px);
  s += "- time = process CPU time per photo (with one worker thread: the latency's work without other programs' "
       "load); latency = wall time; ratios are against `default`; Pareto = not dominated in (median CPU time, "
       "error), in (median CPU time, azimuth median), and jointly in (median CPU time, every error measure)\n\n";
  s += "| configuration | CPU med. ms | CPU p95 ms | latency med. ms | latency p95 ms | time ratio | type acc. | "
       "azimuth med. ° | azimuth p95 ° | position med. px "
       "| false alarms | misses | error | Δerror | Pareto (error) | Pareto (azimuth) | Pareto (joint) |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:-:|:-:|:-:|\n";
  for (const BenchRecord& r : records) {
    const Metrics& m = r.metrics;
    const std::string name = r.config.name == "default" ? "**default**" : r.config.name;
    s += fmt::format(
        "| {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | "
        "{:.2f} | "
        "{:+.2f} | {} | {} | {} |\n",
        name, r.cpuMedian_ms, r.cpuP95_ms, m.latencyMedian_ms, m.latencyP95_ms, r.timeRatio, m.typeAccuracy,
        m.azimuthMedian_deg, m.azimuthP95_deg, m.positionMedian_px, m.falseAlarmRate, m.missRate, r.error, r.errorDelta,
        r.pareto ? "yes" : "", r.paretoAzimuth ? "yes" : "", r.paretoJoint ? "yes" : "");
  }
  s += "\n## Baselines against the default\n\n| baseline | time ratio (CPU) | latency ratio | error ratio | Δerror | "
       "azimuth ratio | setup ms |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const BenchRecord& r : records)
    if (!r.config.baseline.empty())
      s += fmt::format("| {} | {:.2f} | {:.2f} | {} | {:+.2f} | {} | {:.0f} |\n", r.config.baseline, r.timeRatio,
                       r.latencyRatio, RatioText(r.errorRatio), r.errorDelta, RatioText(r.azimuthRatio), r.setupMs);
  s += "\n## The default against the Pareto fronts\n\n";
  for (const auto& [measure, label] : {std::pair{ErrorMeasure::kWrongAnswers, "wrong-answer rate"},
                                       std::pair{ErrorMeasure::kAzimuthMedian, "azimuth median error (deg)"}}) {
    const ParetoStatus ps = DefaultParetoStatus(records, measure);
    s += fmt::format(
        "- CPU time against {}: {} (time gap to the fastest front point at most as wrong: {:+.0f} %; "
        "error gap to the least wrong front point at most as slow: {:+.2f}); within 10 %: {}\n",
        label, ps.onFront ? "on the front" : "not on the front", 100 * ps.timeGap, ps.errorGap,
        ps.withinTenPercent ? "yes" : "no");
  }
  const ParetoStatus pj = DefaultJointParetoStatus(records);
  s += fmt::format(
      "- CPU time against every error measure jointly (wrong answers, type accuracy, azimuth median and "
      "p95, position median, false alarms, misses): {} (time gap to the fastest front point at most as "
      "wrong in every measure: {:+.0f} %); within 10 %: {}\n",
      pj.onFront ? "on the front" : "not on the front", 100 * pj.timeGap, pj.withinTenPercent ? "yes" : "no");
  s += "\n## Knobs that cannot be swept\n\n";
  for (const UnsweptKnob& k : UnsweptKnobs()) s += fmt::format("- {}: {}\n", k.knob, k.reason);
  return s + SetsMarkdown(records);
}

cv::Mat ParetoPlot(const std::vector<BenchRecord>& records, const BenchRunInfo& info) {
  constexpr int W = 960, H = 600, left = 80, right = 250, top = 50, bottom = 70;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(150, 150, 150), light(225, 225, 225), blue(200, 90, 20), red(30, 30, 220),
      orange(0, 140, 255);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  double tMin = 1e300, tMax = 0, eMax = 0;
  for (const BenchRecord& r : records) {
    tMin = std::min(tMin, std::max(1e-3, TimeOf(r)));
    tMax = std::max(tMax, std::max(1e-3, TimeOf(r)));
    eMax = std::max(eMax, r.error);
  }
  if (records.empty()) tMin = 1, tMax = 10;
  const double lx0 = std::log10(tMin / 1.4), lx1 = std::log10(tMax * 1.4);
  const double yMax = std::min(1.0, std::max(0.1, eMax * 1.15 + 0.02));
  const int pw = W - left - right, ph = H - top - bottom;
  auto X = [&](double t) {
    return left + static_cast<int>(std::lround((std::log10(std::max(1e-3, t)) - lx0) / (lx1 - lx0) * pw));
  };
  auto Y = [&](double e) { return top + ph - static_cast<int>(std::lround(e / yMax * ph)); };

  // Grid, ticks and tick labels: x at 1, 2, 5 × 10^k ms, y at a nice step.
  for (int k = static_cast<int>(std::floor(lx0)); k <= static_cast<int>(std::ceil(lx1)); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double t = m * std::pow(10.0, k);
      if (std::log10(t) < lx0 || std::log10(t) > lx1) continue;
      const int x = X(t);
      cv::line(img, {x, top}, {x, top + ph}, light, 1);
      cv::line(img, {x, top + ph}, {x, top + ph + 5}, black, 1);
      const std::string label = t >= 1000 ? fmt::format("{:g}k", t / 1000) : fmt::format("{:g}", t);
      cv::putText(img, label, {x - 10, top + ph + 22}, font, 0.45, black, 1, cv::LINE_AA);
    }
  const double ys = NiceStep(yMax, 6);
  for (double e = 0; e <= yMax + 1e-9; e += ys) {
    const int y = Y(e);
    cv::line(img, {left, y}, {left + pw, y}, light, 1);
    cv::line(img, {left - 5, y}, {left, y}, black, 1);
    cv::putText(img, fmt::format("{:.2f}", e), {left - 48, y + 5}, font, 0.45, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {left + pw, top + ph}, black, 1);
  cv::putText(img, "median CPU time per photo, ms (log scale; 1 worker thread)", {left + pw / 2 - 240, H - 20}, font,
              0.55, black, 1, cv::LINE_AA);
  {
    cv::Mat label(24, 300, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, "error (wrong-answer rate)", {10, 18}, font, 0.55, black, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, top + ph / 2 - rotated.rows / 2);
    rotated.copyTo(img(cv::Rect(4, y0, rotated.cols, std::min(rotated.rows, H - y0))));
  }
  cv::putText(img,
              fmt::format("etalon bench --{}: run time against error ({} photos)", info.mode,
                          records.empty() ? 0 : records[0].metrics.photos),
              {left, 30}, font, 0.6, black, 1, cv::LINE_AA);

  // The Pareto front as a staircase through its points in order of latency.
  std::vector<const BenchRecord*> front;
  for (const BenchRecord& r : records)
    if (r.pareto) front.push_back(&r);
  std::sort(front.begin(), front.end(),
            [](const BenchRecord* a, const BenchRecord* b) { return TimeOf(*a) < TimeOf(*b); });
  for (size_t i = 1; i < front.size(); ++i) {
    const cv::Point a(X(TimeOf(*front[i - 1])), Y(front[i - 1]->error));
    const cv::Point b(X(TimeOf(*front[i])), Y(front[i]->error));
    cv::line(img, a, {b.x, a.y}, blue, 2, cv::LINE_AA);
    cv::line(img, {b.x, a.y}, b, blue, 2, cv::LINE_AA);
  }
  // Points: baselines as squares, knob variations as circles; the front filled blue; the default ringed red.
  for (const BenchRecord& r : records) {
    const cv::Point p(X(TimeOf(r)), Y(r.error));
    const cv::Scalar c = r.pareto ? blue : (r.config.baseline.empty() ? grey : orange);
    if (!r.config.baseline.empty())
      cv::rectangle(img, {p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, c, r.pareto ? cv::FILLED : 2, cv::LINE_AA);
    else
      cv::circle(img, p, 5, c, r.pareto ? cv::FILLED : 2, cv::LINE_AA);
    if (r.config.name == "default") cv::circle(img, p, 11, red, 2, cv::LINE_AA);
    cv::putText(img, r.config.name, {p.x + 8, p.y - 6}, font, 0.38, r.config.name == "default" ? red : black, 1,
                cv::LINE_AA);
  }
  // Legend.
  const int lx = left + pw + 15;
  int ly = top + 15;
  cv::circle(img, {lx + 6, ly}, 5, grey, 2, cv::LINE_AA);
  cv::putText(img, "knob variation", {lx + 20, ly + 5}, font, 0.45, black, 1, cv::LINE_AA);
  ly += 24;
  cv::rectangle(img, {lx + 1, ly - 5}, {lx + 11, ly + 5}, orange, 2, cv::LINE_AA);
  cv::putText(img, "baseline", {lx + 20, ly + 5}, font, 0.45, black, 1, cv::LINE_AA);
  ly += 24;
  cv::circle(img, {lx + 6, ly}, 5, blue, cv::FILLED, cv::LINE_AA);
  cv::line(img, {lx - 4, ly}, {lx + 16, ly}, blue, 2, cv::LINE_AA);
  cv::putText(img, "Pareto front", {lx + 20, ly + 5}, font, 0.45, black, 1, cv::LINE_AA);
  ly += 24;
  cv::circle(img, {lx + 6, ly}, 10, red, 2, cv::LINE_AA);
  cv::putText(img, "default", {lx + 20, ly + 5}, font, 0.45, black, 1, cv::LINE_AA);
  ly += 34;
  for (const std::string& line : {fmt::format("error: wrong answer (type, az>{:g}deg,", kAzimuthTolerance_deg),
                                  fmt::format("pos>{:g}px, false alarm) per photo", kPositionTolerance_px)}) {
    cv::putText(img, line, {lx - 4, ly}, font, 0.38, black, 1, cv::LINE_AA);
    ly += 16;
  }
  return img;
}

void WriteBenchOutputs(const std::string& dir, const std::vector<BenchRecord>& records, const BenchRunInfo& info) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  WriteFileAtomically((d / "results.csv").string(), ResultsCsv(records, info));
  WriteFileAtomically((d / "results.json").string(), ResultsJson(records, info).dump(2) + "\n");
  WriteFileAtomically((d / "results.md").string(), ResultsMarkdown(records, info));
  cv::Mat rgb;
  cv::cvtColor(ParetoPlot(records, info), rgb, cv::COLOR_BGR2RGB);  // drawn in OpenCV's B, G, R
  WriteImage((d / "pareto.png").string(), rgb);
}

}  // namespace etalon
