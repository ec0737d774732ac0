// Distractors of the scene sets (private to datasets_synth; docs/datasets.md "Scenes"): objects on the belt
// that are not in the bank — a washer, a bolt lying on its side, a dropped glove, or a part of a random bank
// (random_parts.h) whose seed no bank of the set uses. The recogniser must report none of them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "etalon/core/rng.h"
#include "etalon/datasets_synth/random_parts.h"
#include "etalon/renderer/scene.h"

namespace etalon::synth {

struct Distractor {
  std::string kind;  // "washer", "bolt", "glove" or "random_part"
  std::shared_ptr<const Model> model;
};

// The bank seed of the random-part distractors: drawn from the set's seed, then moved past every seed the
// set's bank uses — the generated bank's (`randomBank`) and any rnd_<seed>_… or rnd_thin_<seed>_… model of
// the bank — so that no distractor is a bank part.
std::uint64_t DistractorBankSeed(std::uint64_t setSeed, const std::vector<std::shared_ptr<const Model>>& bank,
                                 const std::optional<RandomBankOptions>& randomBank);

// One distractor: its kind (equally likely), its size, shape and material, from `rng`.
Distractor DrawDistractor(Rng& rng, std::uint64_t distractorBankSeed);

}  // namespace etalon::synth
