#include "bench_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "etalon/core/rng.h"

namespace etalon::bench {
namespace {

using json = nlohmann::json;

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

}  // namespace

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

}  // namespace etalon::bench
