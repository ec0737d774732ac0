// etalon_render_bench: etalon's CSG ray tracer against POV-Ray 3.7 on the book's headline scene class —
// ≈500 primitives, ≈2000 surfaces (half the primitives quadric, half planar), sun shadows, specular
// highlights, 1024×1024, one sample per pixel (docs/benchmarks.md, "Renderer vs POV-Ray").
//
// It generates a seeded "plant" of parts (tanks, halls, machines, pipe racks: boxes, cylinders, cones,
// prisms, spheres, with unions and differences), writes the scene JSON and its POV-Ray export, renders it
// in-process with etalon (all cores, best of N, then one thread) and with `povray` (same size, no AA, all
// cores), and prints the times, their ratio and etalon's rays per second per core. `--kernels` times the
// ray–primitive kernels in float and in double on the same rays (the precision decision).
#include <fmt/format.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bench_scene.h"
#include "etalon/core/atomic_file.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"
#include "kernel_bench.h"

namespace etalon::bench {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// --- Measurements --------------------------------------------------------------------------------------------

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// CPU time of the whole process (all threads), ms: robust against other load on the machine.
double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct EtalonTiming {
  double bestMs = 0, medianMs = 0, bestCpuMs = 0;
  RenderStats stats;
  RenderOutput output;
};

// `pool`: the frames' buffers, reused from render to render (the bench renders many frames of one size).
EtalonTiming TimeEtalon(const Scene& scene, int threads, int runs, FramePool& pool) {
  RenderOptions opt;
  opt.threads = threads;
  opt.framePool = &pool;
  EtalonTiming t;
  runs = std::max(runs, 1);
  std::vector<double> ms(static_cast<size_t>(runs)), cpu(static_cast<size_t>(runs));
  for (int r = 0; r < runs; ++r) {
    const double c0 = CpuMs();
    const auto a = Clock::now();
    RenderOutput out = Render(scene, RenderWindow::Full(scene.camera), opt);
    ms[static_cast<size_t>(r)] = Ms(a, Clock::now());
    cpu[static_cast<size_t>(r)] = CpuMs() - c0;
    if (r == 0) t.output = std::move(out);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  t.bestMs = ms.front();
  t.medianMs = ms[ms.size() / 2];
  t.bestCpuMs = cpu.front();
  t.stats = t.output.stats;
  return t;
}

struct SceneCounts {
  int objects = 0, primitives = 0, quadricPrims = 0, planarPrims = 0, planes = 0, quadrics = 0;
};

SceneCounts Count(const Scene& s) {
  SceneCounts c;
  c.objects = static_cast<int>(s.objects().size());
  for (const Primitive& p : s.primitives()) {
    ++c.primitives;
    c.planes += static_cast<int>(p.planes.size());
    if (p.kind == PrimitiveKind::kQuadric) {
      ++c.quadricPrims;
      ++c.quadrics;
    } else {
      ++c.planarPrims;
    }
  }
  return c;
}

// --- Driver --------------------------------------------------------------------------------------------------

struct Args {
  int size = 1024, runs = 3, povRuns = 1, objects = 60;
  std::uint64_t seed = 1995;
  bool quick = false, noPovray = false, kernels = false, exactPov = true;
  std::string out = "render_bench_out";
};

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

// etalon in process, all cores then one: times, rays, and the image it drew.
EtalonTiming TimeEtalonRender(const Args& args, const Scene& scene, int cores, const std::string& outDir,
                              double buildMs, json& results) {
  FramePool pool;
  RenderOptions warm;
  warm.framePool = &pool;
  Render(scene, RenderWindow::Full(scene.camera), warm);
  const EtalonTiming all = TimeEtalon(scene, 0, args.runs, pool);
  const EtalonTiming one = TimeEtalon(scene, 1, std::max(1, args.runs / 2), pool);
  const double rays = static_cast<double>(all.stats.primaryRays + all.stats.shadowRays);
  const double raysPerSecPerCore = rays / (all.bestMs * 1e-3) / cores;
  const double raysPerSecOneThread = rays / (one.bestMs * 1e-3);
  const double raysPerCpuSec = rays / (all.bestCpuMs * 1e-3);
  std::cout << fmt::format(
      "  etalon  {} threads: best {:.1f} ms wall (median {:.1f}) of {}, {:.1f} CPU-ms; {} primary + "
      "{} shadow rays ({} skipped by shadow shells) → {:.3g} rays/s/core (wall), {:.3g} rays per "
      "CPU-second\n",
      cores, all.bestMs, all.medianMs, args.runs, all.bestCpuMs, all.stats.primaryRays, all.stats.shadowRays,
      all.stats.shadowRaysSkipped, raysPerSecPerCore, raysPerCpuSec);
  std::cout << fmt::format(
      "  etalon  primary rays: {:.3f} part searches per ray (screen-tile candidates whose box the ray "
      "enters before the best hit)\n",
      static_cast<double>(all.stats.objectTests) / static_cast<double>(all.stats.primaryRays));
  std::cout << fmt::format(
      "  etalon  1 thread:  best {:.1f} ms wall, {:.1f} CPU-ms → {:.3g} rays/s; parallel speed-up "
      "{:.2f}×\n",
      one.bestMs, one.bestCpuMs, raysPerSecOneThread, one.bestMs / all.bestMs);
  WriteImage(outDir + "/etalon.png", EncodeDisplay(all.output.radiance, AutoExposure(scene.lighting), 8));
  results["etalon"] = {{"threads", cores},
                       {"best_ms", all.bestMs},
                       {"median_ms", all.medianMs},
                       {"best_cpu_ms", all.bestCpuMs},
                       {"one_thread_best_cpu_ms", one.bestCpuMs},
                       {"rays_per_cpu_s", raysPerCpuSec},
                       {"runs", args.runs},
                       {"one_thread_best_ms", one.bestMs},
                       {"primary_rays", all.stats.primaryRays},
                       {"shadow_rays", all.stats.shadowRays},
                       {"shadow_rays_skipped", all.stats.shadowRaysSkipped},
                       {"object_tests", all.stats.objectTests},
                       {"rays_per_s_per_core", raysPerSecPerCore},
                       {"rays_per_s_one_thread", raysPerSecOneThread},
                       {"scene_build_ms", buildMs}};

  return all;
}

// POV-Ray: POV's native box/sphere/cylinder/cone (its fastest objects) and the exact plane/quadric export.
// Returns false when povray failed.
bool TimePovray(const Args& args, const Scene& scene, int cores, const std::string& outDir, const EtalonTiming& all,
                json& results) {
  if (!args.noPovray && pov::PovrayAvailable()) {
    struct Variant {
      const char* name;
      bool native;
    };
    std::vector<Variant> variants = {{"native", true}};
    if (args.exactPov) variants.push_back({"exact", false});
    json pov = json::object();
    double bestTrace = 0, bestCpu = 0;
    for (const Variant& v : variants) {
      pov::PovExportOptions opt;
      opt.mode = pov::PovMode::kShaded;
      opt.nativeShapes = v.native;
      const std::string povPath = outDir + fmt::format("/bench_{}.pov", v.name);
      WriteFileAtomically(povPath, pov::ExportPovScene(scene, opt));
      pov::PovRunOptions run;
      run.width = run.height = args.size;
      run.threads = cores;
      run.workDir = outDir;
      double trace = 1e300, wall = 1e300, parse = 0, cpu = 1e300;
      for (int r = 0; r < args.povRuns; ++r) {
        // The last run writes the image (after the trace: the trace time excludes the file output).
        run.writeImage = r + 1 == args.povRuns;
        const pov::PovRunResult res = pov::RunPovray(povPath, outDir + fmt::format("/povray_{}.png", v.name), run);
        if (res.exitCode != 0) {
          std::cerr << "povray failed (" << res.exitCode << "), see " << res.logFile << "\n";
          return false;
        }
        trace = std::min(trace, res.traceSeconds * 1e3);
        cpu = std::min(cpu, res.traceCpuSeconds * 1e3);
        wall = std::min(wall, res.wallSeconds * 1e3);
        parse = res.parseSeconds * 1e3;
      }
      std::cout << fmt::format(
          "  povray  {:<6} +WT{}: trace {:.1f} ms wall, {:.1f} CPU-ms (best of {}); parse {:.1f} ms; "
          "process {:.1f} ms wall → etalon {:.2f}× faster (trace wall), {:.2f}× (CPU), {:.2f}× "
          "(process wall)\n",
          v.name, cores, trace, cpu, args.povRuns, parse, wall, trace / all.bestMs, cpu / all.bestCpuMs,
          wall / all.bestMs);
      pov[v.name] = {{"trace_ms", trace},
                     {"trace_cpu_ms", cpu},
                     {"parse_ms", parse},
                     {"wall_ms", wall},
                     {"ratio_trace", trace / all.bestMs},
                     {"ratio_cpu", cpu / all.bestCpuMs},
                     {"ratio_wall", wall / all.bestMs}};
      if (bestTrace == 0 || trace < bestTrace) bestTrace = trace;
      if (bestCpu == 0 || cpu < bestCpu) bestCpu = cpu;
    }
    results["povray"] = pov;
    results["ratio_vs_fastest_povray_trace"] = bestTrace / all.bestMs;
    results["ratio_vs_fastest_povray_cpu"] = bestCpu / all.bestCpuMs;
    std::cout << fmt::format("  ratio (fastest POV-Ray variant / etalon render): {:.2f}× wall, {:.2f}× CPU time\n",
                             bestTrace / all.bestMs, bestCpu / all.bestCpuMs);
  } else {
    std::cout << "  povray: skipped" << (args.noPovray ? "" : " (not installed)") << "\n";
  }

  return true;
}

int Run(const Args& args) {
  fs::create_directories(args.out);
  const std::string outDir = fs::absolute(args.out).string();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::cout << fmt::format("etalon_render_bench: {}×{}, seed {}, {} cores ({})\n", args.size, args.size, args.seed,
                           cores, CpuModel());

  // The scene, through the file format (the parser builds exactly what `etalon render` would).
  const json sceneJson = MakeBenchScene(args.seed, args.size, args.objects);
  const std::string scenePath = outDir + "/bench_scene.json";
  WriteFileAtomically(scenePath, sceneJson.dump(1) + "\n");
  const auto tb = Clock::now();
  const Scene scene = BuildScene(ParseSceneDescription(ReadJson(sceneJson, scenePath, "")));
  const double buildMs = Ms(tb, Clock::now());
  const SceneCounts n = Count(scene);
  std::cout << fmt::format(
      "  scene: {} objects, {} primitives ({} quadric, {} planar), {} surfaces ({} quadric, {} "
      "planes); built in {:.1f} ms\n",
      n.objects, n.primitives, n.quadricPrims, n.planarPrims, n.planes + n.quadrics, n.quadrics, n.planes, buildMs);

  json results = {{"size", args.size},
                  {"seed", args.seed},
                  {"cores", cores},
                  {"cpu", CpuModel()},
                  {"scene",
                   {{"objects", n.objects},
                    {"primitives", n.primitives},
                    {"quadric_primitives", n.quadricPrims},
                    {"planar_primitives", n.planarPrims},
                    {"surfaces", n.planes + n.quadrics},
                    {"quadric_surfaces", n.quadrics},
                    {"planes", n.planes}}}};

  const EtalonTiming all = TimeEtalonRender(args, scene, cores, outDir, buildMs, results);
  if (!TimePovray(args, scene, cores, outDir, all, results)) return 1;
  if (args.kernels) {
    std::cout << "  ray–primitive kernels, float vs double (same rays, same primitives, one thread):\n";
    results["kernels"] = KernelBenchmark(scene, args.quick ? 32 : 128, true);
  }
  WriteFileAtomically(outDir + "/results.json", results.dump(2) + "\n");
  std::cout << "  wrote " << outDir << "/results.json\n";
  return 0;
}

}  // namespace
}  // namespace etalon::bench

int main(int argc, char** argv) {
  CLI::App app{"etalon_render_bench — etalon's renderer against POV-Ray 3.7 on a ≈500-primitive plant scene"};
  etalon::bench::Args a;
  app.add_flag("--quick", a.quick, "smoke test: 256×256, one run of each");
  app.add_option("--size", a.size, "image width = height in pixels")->check(CLI::Range(16, 8192));
  app.add_option("--runs", a.runs, "etalon renders to time (the best is reported)")->check(CLI::Range(1, 100));
  app.add_option("--pov-runs", a.povRuns, "POV-Ray renders to time per variant")->check(CLI::Range(1, 20));
  app.add_option("--objects", a.objects, "parts in the plant (≈8.3 primitives each)")->check(CLI::Range(1, 64));
  app.add_option("--seed", a.seed, "scene generator seed");
  app.add_option("--out", a.out, "output directory (scene JSON, .pov files, images, results.json)");
  app.add_flag("--no-povray", a.noPovray, "time etalon only");
  bool nativeOnly = false;
  app.add_flag("--native-only", nativeOnly, "time POV-Ray only with its native shapes (skip the exact export)");
  app.add_flag("--kernels", a.kernels, "also time the ray–primitive kernels in float and in double");
  CLI11_PARSE(app, argc, argv);
  a.exactPov = !nativeOnly;
  if (a.quick) {
    a.size = 256;
    a.runs = 1;
    a.povRuns = 1;
  }
  try {
    return etalon::bench::Run(a);
  } catch (const std::exception& e) {
    std::cerr << "etalon_render_bench: " << e.what() << "\n";
    return 1;
  }
}
