// A set on disk as `etalon synth` writes it (docs/datasets.md): the reading that `etalon evaluate --set` and
// `etalon bench --photo-set` share.
#pragma once

#include <string>
#include <vector>

#include "etalon/recognition/evaluation.h"

namespace etalon {

struct SetIndexCase {
  std::string id;
  // The case's files, relative to the set's directory unless absolute in index.json.
  std::string photo, conditions, truth;
};

struct SetIndex {
  std::string file;                 // <dir>/index.json
  std::vector<std::string> models;  // the bank's model files, as index.json lists them (empty when it lists none)
  std::vector<SetIndexCase> cases;  // in index order
};

// Reads <dir>/index.json ("models": [file, ...], "cases": [{"id", "photo", "conditions", "truth", ...}]).
// Throws InputError naming `dir` when it is not a directory, the index file when it is missing or malformed.
SetIndex ReadSetIndex(const std::string& dir);

// A case's truth file (ParseTruth).
Truth ReadTruthFile(const std::string& file);

// Loads each model file, in order.
std::vector<LoadedModel> LoadModelFiles(const std::vector<std::string>& files);

}  // namespace etalon
