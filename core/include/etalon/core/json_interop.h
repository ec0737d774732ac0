// For code that builds or writes JSON with nlohmann::json (the command line, datasets, tests): its values
// read through JsonReader, and the strict parser of json_reader.h returning the library's value.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "etalon/core/json_reader.h"

namespace etalon {

// A reader of `value`, which must outlive it; `file` and `path` name it in messages.
JsonReader ReadJson(const nlohmann::json& value, std::string file, std::string path = "");

// The value a reader reads.
const nlohmann::json& JsonValueOf(const JsonReader& reader);

// The strict parser of JsonDocument (json_reader.h), returning the library's value.
nlohmann::json LoadJsonFile(const std::string& file);
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);

}  // namespace etalon
