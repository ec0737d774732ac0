// The synth tests' small generation options: six shipped parts, 8 part cases and 3 object-free ones of
// 160×120, seed 7; and a tiny scene set of them.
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

// A scene set of the small options at 96×72, one sample per pixel, the clean photos kept: the external
// renderers' scene smoke tests, one photo each.
inline SynthOptions TinyScenes() {
  SynthOptions o = Small();
  o.scenes = true;
  o.width = 96;
  o.height = 72;
  o.supersample = 1;
  o.keepClean = true;
  return o;
}

}  // namespace etalon::test
