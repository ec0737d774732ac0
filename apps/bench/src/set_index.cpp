#include "etalon/bench/set_index.h"

#include <filesystem>
#include <memory>

#include "etalon/bench/run_case.h"
#include "etalon/core/error.h"
#include "etalon/core/json_interop.h"
#include "etalon/renderer/model_io.h"

namespace etalon {

SetIndex ReadSetIndex(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "not a directory (expected a set written by etalon synth)");
  SetIndex s;
  s.file = (fs::path(dir) / "index.json").string();
  if (!fs::exists(s.file, ec)) throw InputError(s.file, "", "no such file (expected a set written by etalon synth)");
  const nlohmann::json index = LoadJsonFile(s.file);
  const JsonReader idx = ReadJson(index, s.file, "");
  if (idx.Has("models"))
    for (size_t i = 0; i < idx["models"].Size(); ++i) s.models.push_back(idx["models"].At(i).String());
  const JsonReader cases = idx["cases"];
  auto inDir = [&](const JsonReader& r) { return (fs::path(dir) / r.String()).string(); };  // absolute: as is
  for (size_t i = 0; i < cases.Size(); ++i) {
    const JsonReader c = cases.At(i);
    s.cases.push_back({c["id"].String(), inDir(c["photo"]), inDir(c["conditions"]), inDir(c["truth"])});
  }
  return s;
}

Truth ReadTruthFile(const std::string& file) {
  const nlohmann::json j = LoadJsonFile(file);
  return ParseTruth(ReadJson(j, file, ""));
}

std::vector<LoadedModel> LoadModelFiles(const std::vector<std::string>& files) {
  std::vector<LoadedModel> bank;
  for (const std::string& f : files) bank.push_back({f, std::make_shared<Model>(LoadModel(f))});
  return bank;
}

}  // namespace etalon
