// Seeded random parts (docs/datasets.md "Random parts"): model files of the same kind as models/parts/*.json
// in shapes the recogniser was not tuned on — T, L, U, H, frames, rods, plates with holes, crosses, stars,
// forks, hexagons, triangles and discs — to test the search on a bank it has never seen.
//
// Every part stands on the ground plane z = 0 with its origin at the centre of its footprint's bounding box
// (for 3- and 5-fold shapes, at their centre of symmetry), measures 50-120 mm along the longer side of that
// box and 6-40 mm in height, and carries one material. Its `symmetry_deg` is exact: a symmetric shape says its
// period (180, 90, 120, 72, 60, or 0 for a body of revolution), and a near-symmetric one, a symmetric shape
// broken by one small hole, boss or notch, says 360.
//
// Determinism: part k of a bank is a function of (seed, k, thin) alone (its random streams are seeded by
// StreamSeed), drawn with etalon::Rng and written with exactly rounded arithmetic only, so its file is the
// same text on every platform and whatever the bank's size.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace etalon {

struct RandomBankOptions {
  std::uint64_t seed = 1;
  int count = 8;
  // The thin-part stress bank: only parts made of bars and arms (T, L, U, H, frame, rod, cross, star, fork),
  // every one of width 1/10 to 1/5 of its length.
  bool thinParts = false;
};

struct RandomPart {
  int index = 0;
  std::string name;    // rnd_<seed>_<index>_<family>, or rnd_thin_<seed>_<index>_<family>
  std::string family;  // one of RandomPartFamilies()
  double symmetry_deg = 360;
  bool nearSymmetric = false;    // a symmetric shape broken by one small feature
  bool symmetryCentred = false;  // its origin is the centre of a 3- or 5-fold symmetry, not of its box
  bool thin = false;
  double widthRatioMin = 0, widthRatioMax = 0;  // its bars' width over length (0: it has no bars)
  nlohmann::json model;                         // the model file's object
};

// The families a bank draws from, equally likely.
const std::vector<std::string>& RandomPartFamilies(bool thinParts);

// Throws InputError("", "random_bank" / "bank_seed", problem) for a count outside [1, 10000].
void ValidateRandomBankOptions(const RandomBankOptions& options);

// Part `index` (≥ 0) of the bank, validated (RandomPartProblem is empty).
RandomPart GenerateRandomPart(const RandomBankOptions& options, int index);
// Parts 0 … count − 1.
std::vector<RandomPart> GenerateRandomBank(const RandomBankOptions& options);

// What is wrong with a part, "" when nothing: its model must parse (ParseModel), be a bounded non-empty solid
// that rays from above meet, stand on z = 0, fit the size and height limits, be centred, carry a name, a
// description, a material in range and a listed symmetry, and — in a thin bank — bars of width 1/10-1/5.
std::string RandomPartProblem(const RandomPart& part);

// Writes each part as dir/<name>.json (atomically; dir is created when missing) and returns the files'
// absolute paths in index order.
std::vector<std::string> WriteRandomBank(const RandomBankOptions& options, const std::string& dir);

}  // namespace etalon
