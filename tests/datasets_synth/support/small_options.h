// The synth tests' small generation options: six shipped parts, 8 part cases and 3 object-free ones of
// 160×120, seed 7.
#pragma once

#include <string>
#include <vector>

#include "etalon/datasets_synth/synth.h"

namespace etalon::test {

inline std::vector<std::string> Bank() {
  std::vector<std::string> files;
  for (const char* n : {"bracket", "cone", "cube", "flange", "prism", "sphere"})
    files.push_back(std::string(ETALON_SOURCE_DIR) + "/models/parts/" + n + ".json");
  return files;
}

inline SynthOptions Small() {
  SynthOptions o;
  o.seed = 7;
  o.count = 8;
  o.objectFree = 3;
  o.width = 160;
  o.height = 120;
  o.modelFiles = Bank();
  return o;
}

}  // namespace etalon::test
