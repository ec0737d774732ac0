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

#include "etalon/core/atomic_file.h"
#include "etalon/core/image_io.h"
#include "etalon/core/json_interop.h"
#include "etalon/core/rng.h"
#include "etalon/datasets_synth/povray_export.h"
#include "etalon/renderer/frame_pool.h"
#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon::bench {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// --- CSG node builders (the model file format, docs/file-formats.md) ----------------------------------------

json A(double x, double y, double z) { return json::array({x, y, z}); }
json Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {{"box", {{"min", A(x0, y0, z0)}, {"max", A(x1, y1, z1)}}}};
}
json Cyl(json base, json top, double r) { return {{"cylinder", {{"base", base}, {"top", top}, {"radius", r}}}}; }
json Cone(json base, double r0, json top, double r1) {
  return {{"cone", {{"base", base}, {"base_radius", r0}, {"top", top}, {"top_radius", r1}}}};
}
json Sphere(json c, double r) { return {{"sphere", {{"center", c}, {"radius", r}}}}; }
// A gable prism along x over [x0, x1], half-width w, eaves at z0, ridge h above them (5 planes).
json Prism(double x0, double x1, double w, double z0, double h) {
  return {
      {"polyhedron",
       {{"planes", json::array({json::array({1, 0, 0, -x0}), json::array({-1, 0, 0, x1}), json::array({0, 0, 1, -z0}),
                                json::array({0, h, -w, h * w + w * z0}), json::array({0, -h, -w, h * w + w * z0})})}}}};
}
json Union(std::vector<json> c) { return {{"union", std::move(c)}}; }
json Difference(std::vector<json> c) { return {{"difference", std::move(c)}}; }
json WithMaterial(json node, const json& m) {
  node["material"] = m;
  return node;
}

json RandomMaterial(Rng& rng, double specular) {
  return {{"albedo", A(rng.Uniform(0.35, 0.85), rng.Uniform(0.35, 0.85), rng.Uniform(0.35, 0.85))},
          {"specular", specular * rng.Uniform(0.7, 1.3)},
          {"shininess", rng.Uniform(20, 90)}};
}

// Tank: 6 quadric primitives + 1 planar (a banded cylinder with a conical roof, a ladder, a pipe, a valve).
json Tank(Rng& rng) {
  const double r = rng.Uniform(1.0, 1.6), h = rng.Uniform(1.8, 3.5), zb = 0.4 * h;
  return Union({Cyl(A(0, 0, 0), A(0, 0, h), r), Cone(A(0, 0, h), 1.02 * r, A(0, 0, h + 0.6 * r), 0.15 * r),
                WithMaterial(Difference({Cyl(A(0, 0, zb), A(0, 0, zb + 0.25), r + 0.08),
                                         Cyl(A(0, 0, zb - 0.1), A(0, 0, zb + 0.35), r - 0.02)}),
                             RandomMaterial(rng, 0.6)),
                Box(r - 0.05, -0.15, 0, r + 0.15, 0.15, h), Cyl(A(0, -r - 0.6, 0.3), A(0, r + 0.6, 0.3), 0.12),
                Sphere(A(0, r + 0.6, 0.3), 0.22)});
}

// Hall: 7 planar + 2 quadric (a box with three windows and a door cut out, a gable roof, chimney, vent, lamp).
json Hall(Rng& rng) {
  const double L = rng.Uniform(3.0, 4.5), W = rng.Uniform(2.0, 3.0), H = rng.Uniform(1.8, 3.0),
               roof = rng.Uniform(0.6, 1.2);
  std::vector<json> body = {Box(-L / 2, -W / 2, 0, L / 2, W / 2, H)};
  for (int i = 0; i < 3; ++i) {
    const double x = -L / 2 + L * (i + 1) / 4.0;
    body.push_back(Box(x - 0.3, -W / 2 - 0.1, 0.45 * H, x + 0.3, -W / 2 + 0.15, 0.75 * H));
  }
  body.push_back(Box(-0.35, W / 2 - 0.15, 0, 0.35, W / 2 + 0.1, 0.6 * H));
  return Union({Difference(body),
                WithMaterial(Prism(-L / 2 - 0.1, L / 2 + 0.1, W / 2 + 0.15, H, roof), RandomMaterial(rng, 0.3)),
                Box(L / 4 - 0.2, 0.1, H, L / 4 + 0.2, 0.5, H + roof + 0.6),
                Cyl(A(-L / 4, 0, H), A(-L / 4, 0, H + roof + 0.4), 0.15), Sphere(A(0, -W / 2 - 0.25, 0.85 * H), 0.18)});
}

// Machine: 4 planar + 4 quadric (a base, a horizontal drum, a dome, a funnel, a drilled bracket, a hopper,
// a cabinet).
json Machine(Rng& rng) {
  const double s = rng.Uniform(0.8, 1.15);
  auto P = [&](double x, double y, double z) { return A(s * x, s * y, s * z); };
  return Union({Box(-1.5 * s, -1 * s, 0, 1.5 * s, 1 * s, 0.6 * s), Cyl(P(-1.2, 0, 1.3), P(1.2, 0, 1.3), 0.7 * s),
                Sphere(P(-0.9, 0, 1.9), 0.5 * s), Cone(P(1.0, 0, 1.9), 0.2 * s, P(1.0, 0, 2.7), 0.5 * s),
                Difference({Box(-0.3 * s, -1.3 * s, 0, 0.3 * s, -1.0 * s, 1.6 * s),
                            Cyl(P(0, -1.4, 1.2), P(0, -0.9, 1.2), 0.15 * s)}),
                WithMaterial(Prism(-0.6 * s, 0.4 * s, 0.45 * s, 1.2 * s, 0.5 * s), RandomMaterial(rng, 0.4)),
                Box(1.6 * s, -0.5 * s, 0, 2.0 * s, 0.5 * s, 1.4 * s)});
}

// Pipe rack: 6 planar + 3 quadric (four posts, two beams, three pipes).
json Rack(Rng& rng) {
  const double h = rng.Uniform(1.8, 2.6);
  std::vector<json> parts;
  for (int i = 0; i < 4; ++i) {
    const double x = i < 2 ? -1.8 : 1.8, y = i % 2 ? 0.6 : -0.6;
    parts.push_back(Box(x - 0.12, y - 0.12, 0, x + 0.12, y + 0.12, h));
  }
  for (double y : {-0.6, 0.6}) parts.push_back(Box(-2.0, y - 0.1, h - 0.2, 2.0, y + 0.1, h));
  for (int i = 0; i < 3; ++i) {
    const double r = rng.Uniform(0.12, 0.22), y = -0.45 + 0.45 * i;
    parts.push_back(WithMaterial(Cyl(A(-2.4, y, h + r), A(2.4, y, h + r), r), RandomMaterial(rng, 0.7)));
  }
  return Union(std::move(parts));
}

// The plant: `objects` parts on an 8×8 grid of 6.5 m cells (a seeded choice of cells, types, azimuths).
json MakeBenchScene(std::uint64_t seed, int size, int objects) {
  Rng rng(seed);
  constexpr int kGrid = 8;
  constexpr double kCell = 6.5;
  std::vector<int> cells(kGrid * kGrid);
  for (int i = 0; i < kGrid * kGrid; ++i) cells[static_cast<size_t>(i)] = i;
  for (int i = kGrid * kGrid - 1; i > 0; --i)
    std::swap(cells[static_cast<size_t>(i)], cells[static_cast<size_t>(rng.UniformInt(0, i))]);
  json objs = json::array();
  const char* kinds[] = {"tank", "hall", "machine", "rack"};
  for (int k = 0; k < std::min(objects, kGrid * kGrid); ++k) {
    const int cell = cells[static_cast<size_t>(k)];
    const int kind = k % 4;
    json csg = kind == 0 ? Tank(rng) : kind == 1 ? Hall(rng) : kind == 2 ? Machine(rng) : Rack(rng);
    json model = {{"name", fmt::format("{}_{}", kinds[kind], k)}, {"material", RandomMaterial(rng, 0.4)}, {"csg", csg}};
    objs.push_back({{"model", model},
                    {"position", A((cell % kGrid) * kCell + rng.Uniform(-0.6, 0.6),
                                   (cell / kGrid) * kCell + rng.Uniform(-0.6, 0.6), 0)},
                    {"azimuth_deg", rng.Uniform(0, 360)}});
  }
  const double c = 0.5 * (kGrid - 1) * kCell;
  return {{"_comment", fmt::format("etalon_render_bench plant, seed {}", seed)},
          {"camera",
           {{"position", A(c - 34, c - 44, 30)},
            {"look_at", A(c, c + 2, 0)},
            {"up", A(0, 0, 1)},
            {"width", size},
            {"height", size},
            {"hfov_deg", 44}}},
          {"sun", {{"azimuth_deg", 135}, {"elevation_deg", 35}}},
          {"sky", {{"diffuse_ratio", 0.2}}},
          {"ground", {{"height", 0}, {"albedo", 0.35}}},
          {"render", {{"shadows", true}, {"samples_per_pixel", 1}}},
          {"objects", objs}};
}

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

// --- Float vs double ray–primitive kernels ----------------------------------------------------------------
// The same clip-by-planes + quadratic kernel as Primitive::Intersect, templated on the scalar type, run on
// the same rays against the same (converted) primitives.

template <class T>
struct KVec {
  T x, y, z;
};
template <class T>
inline T Dot(const KVec<T>& a, const KVec<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
struct KPrim {
  bool quadric = false;
  std::vector<KVec<T>> n;  // planes
  std::vector<T> d;
  T A[3][3];
  KVec<T> b, o;
  T c;
};

template <class T>
KVec<T> Conv(const Vec3& v) {
  return {static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)};
}

// The quadric in world axes about its origin (a Quadric with its own frame is expanded: Fᵀ A F, Fᵀ b).
template <class Q>
void WorldQuadric(const Q& q, Mat3& A, Vec3& b) {
  if constexpr (requires { q.frame; }) {
    A = glm::transpose(q.frame) * q.A * q.frame;
    b = glm::transpose(q.frame) * q.b;
  } else {
    A = q.A;
    b = q.b;
  }
}

template <class T>
KPrim<T> Convert(const Primitive& p) {
  KPrim<T> k;
  Mat3 A;
  Vec3 b;
  WorldQuadric(p.quadric, A, b);
  k.quadric = p.kind == PrimitiveKind::kQuadric;
  for (const Plane& pl : p.planes) {
    k.n.push_back(Conv<T>(pl.n));
    k.d.push_back(static_cast<T>(pl.d));
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k.A[i][j] = static_cast<T>(A[j][i]);  // row i, column j
  k.b = Conv<T>(b);
  k.o = Conv<T>(p.quadric.origin);
  k.c = static_cast<T>(p.quadric.c);
  return k;
}

// Returns true with the entry parameter when the ray enters the primitive within [0, tMax].
template <class T>
inline bool KernelIntersect(const KPrim<T>& p, const KVec<T>& o, const KVec<T>& dir, T tMax, T& tHit) {
  T lo = 0, hi = tMax;
  const size_t np = p.n.size();
  for (size_t k = 0; k < np; ++k) {
    const T denom = Dot(p.n[k], dir);
    const T num = Dot(p.n[k], o) + p.d[k];
    if (denom == T(0)) {
      if (num <= T(0)) return false;
      continue;
    }
    const T t = -num / denom;
    if (denom > T(0))
      lo = t > lo ? t : lo;
    else
      hi = t < hi ? t : hi;
    if (!(lo < hi)) return false;
  }
  if (!p.quadric) {
    tHit = lo;
    return true;
  }
  const KVec<T> x0{o.x - p.o.x, o.y - p.o.y, o.z - p.o.z};
  const KVec<T> Ad{Dot(KVec<T>{p.A[0][0], p.A[0][1], p.A[0][2]}, dir),
                   Dot(KVec<T>{p.A[1][0], p.A[1][1], p.A[1][2]}, dir),
                   Dot(KVec<T>{p.A[2][0], p.A[2][1], p.A[2][2]}, dir)};
  const KVec<T> Ax{Dot(KVec<T>{p.A[0][0], p.A[0][1], p.A[0][2]}, x0) + p.b.x,
                   Dot(KVec<T>{p.A[1][0], p.A[1][1], p.A[1][2]}, x0) + p.b.y,
                   Dot(KVec<T>{p.A[2][0], p.A[2][1], p.A[2][2]}, x0) + p.b.z};
  const T a = Dot(dir, Ad), bb = Dot(dir, Ax), c = Dot(x0, Ax) + Dot(p.b, x0) + p.c;
  const T disc = bb * bb - a * c;
  if (!(disc > T(0))) return false;
  const T q = -(bb + std::copysign(std::sqrt(disc), bb));
  T r0 = q / a, r1 = c / q;
  if (r0 > r1) std::swap(r0, r1);
  if (a < T(0)) {  // inside between the roots
    lo = r0 > lo ? r0 : lo;
    hi = r1 < hi ? r1 : hi;
    if (!(lo < hi)) return false;
    tHit = lo;
    return true;
  }
  // Inside outside the roots: the first inside part of [lo, hi].
  if (lo < r0) {
    tHit = lo;
    return true;
  }
  if (r1 < hi) {
    tHit = std::max(lo, r1);
    return true;
  }
  return false;
}

struct KernelResult {
  double nsPerTest = 0;
  std::int64_t tests = 0, hits = 0;
  double checksum = 0;
};

template <class T>
KernelResult RunKernel(const std::vector<KPrim<T>>& prims, const std::vector<KVec<T>>& origins,
                       const std::vector<KVec<T>>& dirs, std::vector<T>* tOut, int repeat) {
  KernelResult r;
  const auto a = Clock::now();
  for (int rep = 0; rep < repeat; ++rep)
    for (size_t i = 0; i < dirs.size(); ++i)
      for (size_t k = 0; k < prims.size(); ++k) {
        T t = 0;
        ++r.tests;
        if (KernelIntersect(prims[k], origins[i], dirs[i], T(1e30), t)) {
          ++r.hits;
          r.checksum += static_cast<double>(t);
          if (tOut && rep == 0) (*tOut)[i * prims.size() + k] = t;
        } else if (tOut && rep == 0) {
          (*tOut)[i * prims.size() + k] = T(-1);
        }
      }
  r.nsPerTest = Ms(a, Clock::now()) * 1e6 / static_cast<double>(r.tests);
  return r;
}

json KernelBenchmark(const Scene& scene, int raysPerSide, bool verbose) {
  json out = json::object();
  for (const bool quadrics : {false, true}) {
    for (const double offset : {0.0, 1e4}) {
      // The same scene moved by `offset` in x and y: its primitives and the camera rays.
      const Affine shift{Mat3(1.0), Vec3(offset, offset, 0)};
      std::vector<Primitive> prims;
      for (const Primitive& p : scene.primitives()) {
        if ((p.kind == PrimitiveKind::kQuadric) != quadrics || p.kind == PrimitiveKind::kPolygon) continue;
        Primitive q = p;
        q.Transform(shift);
        prims.push_back(q);
      }
      std::vector<KPrim<float>> pf;
      std::vector<KPrim<double>> pd;
      for (const Primitive& p : prims) {
        pf.push_back(Convert<float>(p));
        pd.push_back(Convert<double>(p));
      }
      std::vector<KVec<float>> of, df;
      std::vector<KVec<double>> od, dd;
      const Camera& cam = scene.camera;
      for (int i = 0; i < raysPerSide; ++i)
        for (int j = 0; j < raysPerSide; ++j) {
          const Ray r = cam.PrimaryRay((j + 0.5) * cam.width() / raysPerSide, (i + 0.5) * cam.height() / raysPerSide);
          const Vec3 o = r.o + shift.t;
          of.push_back(Conv<float>(o));
          df.push_back(Conv<float>(r.d));
          od.push_back(Conv<double>(o));
          dd.push_back(Conv<double>(r.d));
        }
      std::vector<float> tf(of.size() * pf.size());
      std::vector<double> td(od.size() * pd.size());
      RunKernel(pf, of, df, &tf, 1);  // warm-up and results
      RunKernel(pd, od, dd, &td, 1);
      const KernelResult rf = RunKernel<float>(pf, of, df, nullptr, 3);
      const KernelResult rd = RunKernel<double>(pd, od, dd, nullptr, 3);
      // Accuracy of the float kernel: hit/miss disagreements and the hit-distance error (metres).
      std::int64_t disagree = 0, both = 0;
      double maxErr = 0, sumErr = 0;
      for (size_t i = 0; i < td.size(); ++i) {
        const bool hf = tf[i] >= 0, hd = td[i] >= 0;
        if (hf != hd) ++disagree;
        if (hf && hd) {
          const double e = std::fabs(static_cast<double>(tf[i]) - td[i]);
          maxErr = std::max(maxErr, e);
          sumErr += e;
          ++both;
        }
      }
      const std::string key = fmt::format("{}_offset_{:g}", quadrics ? "quadric" : "polyhedron", offset);
      out[key] = {{"primitives", prims.size()},
                  {"rays", of.size()},
                  {"float_ns_per_test", rf.nsPerTest},
                  {"double_ns_per_test", rd.nsPerTest},
                  {"double_over_float", rd.nsPerTest / rf.nsPerTest},
                  {"float_hit_miss_disagreements", disagree},
                  {"float_mean_abs_t_error_m", both ? sumErr / static_cast<double>(both) : 0.0},
                  {"float_max_abs_t_error_m", maxErr},
                  {"checksum", rf.checksum + rd.checksum}};
      if (verbose)
        std::cout << fmt::format(
            "  kernels {:<10} offset {:>6g} m: float {:6.2f} ns/test, double {:6.2f} ns/test (double/float {:.3f}); "
            "float vs double: {} hit/miss flips of {}, t error mean {:.2e} m, max {:.2e} m\n",
            quadrics ? "quadric" : "polyhedron", offset, rf.nsPerTest, rd.nsPerTest, rd.nsPerTest / rf.nsPerTest,
            disagree, td.size(), both ? sumErr / static_cast<double>(both) : 0.0, maxErr);
    }
  }
  return out;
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

  // etalon, all cores then one.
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

  // POV-Ray: POV's native box/sphere/cylinder/cone (its fastest objects) and the exact plane/quadric export.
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
          return 1;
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
