// The statistics and error bounds of the primitive stress tests (docs/numerics.md derives the bounds).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace etalon::stress {

struct Stats {
  std::vector<double> errT;      // every matched, non-clipped span end
  std::vector<double> errTwc;    // well-conditioned: |cos θ| ≥ 0.01 (and ≥ 0.01·s from a cone apex)
  std::vector<double> errTcond;  // errT·|cos θ| / (ε (1 + |T|/s)): the condition-normalised error
  std::vector<double> errN;      // normal angle error (rad), every matched end
  std::vector<double> errNwc;    // well-conditioned (|cos θ| ≥ 0.01, curvature κ ≤ 10/s), / (1 + (|T| + |t d|)/s)
  std::vector<double> errNcond;  // errN / (ε (1 + κ (s + |T| + |t d|)/|cos θ|)): condition-normalised
  std::int64_t rays = 0, hits = 0, ends = 0;
  std::int64_t disagreeCount = 0, disagreeSurf = 0, disagreeRandom = 0;  // random: ray types 0, 1, 4
  double maxDelta = 0;                  // the largest δ_min/(s + |T|) of a disagreement
  std::int64_t unexplained = 0;         // disagreements with no reference ray within δ giving etalon's answer
  std::int64_t outOfBounds = 0;         // reference surface points outside prim.bounds
  std::int64_t nonFinite = 0;           // NaN/inf in t or normals
  std::vector<std::string> failures;    // the first few, with seed / primitive / ray
  std::int64_t sensitivityChecked = 0;  // ends beyond the 1/|cos θ| model, checked against the reference's sensitivity
  std::int64_t nearEventEnds = 0;       // of which within 4ε·(s + |T|) of an event (t not well defined)
  double maxSensRatio = 0;              // their largest error / sensitivity
  double worstTcond = 0, worstNcond = 0;  // and where they occurred
  std::string worstTcondAt, worstNcondAt;
  void Merge(const Stats& o);  // appends o's samples and adds its counts
};

// The q-quantile of v (0 when empty); the largest element (0 when empty).
double Quantile(std::vector<double> v, double q);
double Max(const std::vector<double>& v);

// The error bounds the stress tests assert (docs/numerics.md derives them).
struct Bounds {
  double errTwc = 1e-12;     // relative t error of a well-conditioned hit (|cos θ| ≥ 0.01), / (1 + |T|/s)
  double errTcond = 16;      // errT·|cos θ| in units of ε (1 + |T|/s): backward-stable
  double sensitivity = 4;    // beyond that: |Δt|·|d| ≤ 4 × the reference's change under a 4ε move of the ray
  double errNwc = 5e-13;     // normal angle (rad) of a well-conditioned hit, / (1 + (|T| + |t d|)/s)
  double errNcond = 16;      // errN in units of ε (1 + κ (s + |T| + |t d|)/|cos θ|), κ = |H|/|∇g| the curvature
  double delta = 1e-14;      // a disagreeing ray passes within δ·(s + |T|) of an edge / tangent point
  double randomRate = 1e-6;  // disagreements among the purely random rays (types 0, 1, 4), per ray
};

}  // namespace etalon::stress
