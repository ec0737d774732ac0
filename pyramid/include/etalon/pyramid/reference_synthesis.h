// Coarse-to-fine reference synthesis with sample reuse (§6.2.3, fig. 6.2.4a; the adaptive rule of §1.6).
//
// A reference at pyramid level k is built from ray samples at the *nodes* of a lattice of spacing
// h = 2^k / 2 full-resolution pixels, anchored at the image's pixel corners: node (m, n) lies at
// (−½ + m·h, −½ + n·h). A level-k pixel covers the 2^k × 2^k block of receptors [x0, x0 + 2^k) and its
// value is the 3 × 3 node cubature over the block (corners, edge midpoints, centre; weights 1-2-1 ⊗ 1-2-1
// / 16, the composite trapezoid rule of the sensor-area integral). The level-(k−1) lattice halves the
// spacing, so every level-k node is a level-(k−1) node: a finer level *reuses* all the coarser level's
// samples (a quarter of its nodes), and traces only the new ones. Of those, the four-corner rule skips
// more: inside a coarse lattice cell whose four corner samples see the same surface (object id), the
// same sun visibility, and luminances within `tolerance` of each other, the new nodes (edge midpoints and
// centre) are interpolated bilinearly instead of traced.
//
// The node cubature has per-axis variance h²/2 = (1/8) level px² where the block average of the photo's
// pyramid has 1/12: the Gaussian that adapts the reference to the photo's PSF is reduced accordingly
// (NodeLevelSigma).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "etalon/pyramid/reference.h"

namespace etalon {

struct SynthesisOptions {
  bool reuse = true;     // false: every level traced from scratch (the baseline the savings are measured against)
  bool adaptive = true;  // the four-corner rule (only with reuse)
  double tolerance =
      0.02;  // four-corner agreement: (max − min) ≤ tolerance · max(mean, 1e-3·scale) of the corner luminances
};

// The Gaussian sigma (level-k pixels) that adapts a node-cubature reference of level k to the photo's level k.
double NodeLevelSigma(double psfSigma_px, int level);

class ReferenceSynthesizer {
 public:
  // req.level and req.samplesPerSide are ignored (each call of Level names its level; the node cubature
  // replaces supersampling). The conditions and the model must outlive the synthesizer.
  ReferenceSynthesizer(const ReferenceRequest& req, SynthesisOptions options = {});
  ~ReferenceSynthesizer();
  ReferenceSynthesizer(const ReferenceSynthesizer&) = delete;
  ReferenceSynthesizer& operator=(const ReferenceSynthesizer&) = delete;

  // The reference at `level`; levels are to be requested coarse to fine (a coarser level after a finer one
  // is rendered without reuse). Thread-compatible: one synthesizer per thread.
  Reference Level(int level);

  std::int64_t raysTraced() const { return raysTraced_; }  // primary + shadow rays traced so far
  std::int64_t nodesTraced() const { return nodesTraced_; }
  std::int64_t nodesReused() const { return nodesReused_; }              // taken from a coarser level
  std::int64_t nodesInterpolated() const { return nodesInterpolated_; }  // four-corner rule
  // Rays a from-scratch synthesis of the same levels would have traced beyond raysTraced() (estimated from
  // this synthesis's own rays per traced node).
  std::int64_t raysSaved() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::int64_t raysTraced_ = 0, nodesTraced_ = 0, nodesReused_ = 0, nodesInterpolated_ = 0;
};

}  // namespace etalon
