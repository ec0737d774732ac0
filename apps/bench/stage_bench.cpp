// etalon_stage_bench: what building the stage once per photo saves (Google Benchmark).
//
// Every reference of a recognition places one candidate on the photo's stage (camera, lighting with its sky
// table, ground, settings). Before the stage existed, the whole scene — the lighting and, for a CIE sky, its
// table — was rebuilt from the conditions for every reference. The benchmark times both per reference on
// the same conditions and model: "rebuild" (BuildStage + PlaceOnStage, what every reference paid) against
// "place" (PlaceOnStage on a stage built once), for the uniform sky of the synthetic sets and for a CIE
// standard sky. Multiply the difference by the references per photo (`work_median.references` of `etalon
// evaluate`) for the time saved per photo.
#include <benchmark/benchmark.h>

#include <string>

#include "etalon/core/json_interop.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

SceneDescription Conditions(bool cieSky) {
  nlohmann::json j = {
      {"camera",
       {{"position", {0.05, -0.45, 0.55}}, {"look_at", {0, 0, 0}}, {"width", 640}, {"height", 480}, {"hfov_deg", 40}}},
      {"sun", {{"azimuth_deg", 140}, {"elevation_deg", 45}}},
      {"atmosphere", {{"tau0", 0.3}}},
      {"ground", {{"height", 0}, {"albedo", 0.3}}}};
  if (cieSky)
    j["sky"] = {{"distribution", 12}};
  else
    j["sky"] = {{"diffuse_ratio", 0.2}};
  return ParseSceneDescription(ReadJson(j, "stage_bench", ""), {}, false);
}

const Model& Bracket() {
  static const Model m = LoadModel(ETALON_SOURCE_DIR "/models/parts/bracket.json");
  return m;
}

void RebuildPerReference(benchmark::State& state) {
  const SceneDescription d = Conditions(state.range(0) != 0);
  const Placement candidate{&Bracket(), Vec3(0.0), 30.0};
  for (auto _ : state) {
    const Scene s = PlaceOnStage(BuildStage(d), {&candidate, 1});
    benchmark::DoNotOptimize(s.primitives().data());
  }
}

void PlaceOnPrebuiltStage(benchmark::State& state) {
  const Stage stage = BuildStage(Conditions(state.range(0) != 0));
  const Placement candidate{&Bracket(), Vec3(0.0), 30.0};
  for (auto _ : state) {
    const Scene s = PlaceOnStage(stage, {&candidate, 1});
    benchmark::DoNotOptimize(s.primitives().data());
  }
}

BENCHMARK(RebuildPerReference)->Arg(0)->Arg(1)->ArgName("cie_sky")->Unit(benchmark::kMicrosecond);
BENCHMARK(PlaceOnPrebuiltStage)->Arg(0)->Arg(1)->ArgName("cie_sky")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace etalon

BENCHMARK_MAIN();
