// The JSON reader (core/src/json_reader.cpp): JSON paths in errors, the strict parser's extra checks, and
// the document/reader pair that keeps the JSON library out of the public interface.
#include "etalon/core/json_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "etalon/core/json_interop.h"
#include "etalon/core/limits.h"
#include "support/input_error.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

using test::ErrorOf;

TEST(JsonReader, PathsOfErrors) {
  const nlohmann::json j = ParseJsonText(R"({"a": {"b": [1, "x", [1, 2]]}})", "f.json");
  const JsonReader r = ReadJson(j, "f.json", "");
  EXPECT_EQ(r["a"]["b"].At(0).Number(), 1);
  InputError e = ErrorOf([&] { r["a"]["b"].At(1).Number(); });
  EXPECT_EQ(e.file(), "f.json");
  EXPECT_EQ(e.jsonPath(), "a.b[1]");
  EXPECT_EQ(e.problem(), "must be a number, got string \"x\"");
  e = ErrorOf([&] { r["a"]["c"]; });
  EXPECT_EQ(e.jsonPath(), "a.c");
  EXPECT_EQ(e.problem(), "required key is missing");
  e = ErrorOf([&] { r["a"]["b"].At(2).Vec3Value(); });
  EXPECT_EQ(e.jsonPath(), "a.b[2]");
  EXPECT_EQ(e.problem(), "must be an array of 3 numbers [x, y, z], got an array of 2");
  e = ErrorOf([&] { r["a"].CheckKeys({"c"}); });
  EXPECT_EQ(e.jsonPath(), "a.b");
  EXPECT_EQ(std::string(e.what()), "f.json: a.b: unknown key (expected one of: c)");
}

TEST(JsonReader, NumberBeyondDoubleRange) {
  const InputError e = ErrorOf([] { ParseJsonText("{\"a\": [1,\n -1e999]}", "f.json"); });
  EXPECT_EQ(e.jsonPath(), "a[1]");
  EXPECT_EQ(e.problem(), "must be a finite number, got -1e999, beyond the range of a double (line 2, column 2)");
  // Underflow is not an error: it is 0.
  EXPECT_EQ(ParseJsonText("[1e-999]", "f.json")[0].get<double>(), 0.0);
}

TEST(JsonReader, SyntaxErrorLineAndColumnCountCharacters) {
  // "é" is two bytes but one column.
  const InputError e = ErrorOf([] { ParseJsonText("{\"é\": 1,\n \"b\" 2}", "f.json"); });
  EXPECT_EQ(e.jsonPath(), "");
  EXPECT_EQ(e.problem().rfind("invalid JSON at line 2, column 6: syntax error", 0), 0u) << e.problem();
}

TEST(JsonReader, DuplicateKey) {
  const InputError e = ErrorOf([] { ParseJsonText(R"({"a": {"b": 1, "b": 2}})", "f.json"); });
  EXPECT_EQ(e.jsonPath(), "a.b");
  EXPECT_EQ(e.problem(), "duplicate key (each key may appear once in an object)");
}

TEST(JsonReader, IntegersAndTheirLimits) {
  const nlohmann::json j = ParseJsonText(R"([3, 3.0, 3.5, 1e12, 18446744073709551615, -5])", "f.json");
  const JsonReader r = ReadJson(j, "f.json", "v");
  EXPECT_EQ(r.At(0).Int(), 3);
  EXPECT_EQ(r.At(1).Int(), 3);
  EXPECT_EQ(ErrorOf([&] { r.At(2).Int(); }).problem(), "must be an integer, got 3.5");
  EXPECT_EQ(ErrorOf([&] { r.At(3).Int(); }).problem(), "must be an integer, got 1000000000000.0");
  EXPECT_EQ(ErrorOf([&] { r.At(4).Int(); }).problem(), "integer out of range, got 18446744073709551615");
  EXPECT_EQ(ErrorOf([&] { r.At(5).IntIn(1, 10); }).problem(), "must be an integer in [1, 10], got -5");
}

TEST(JsonDocument, OwnsItsValuesAndNamesItsFile) {
  const JsonDocument doc = JsonDocument::Parse(R"({"b": [1, 2, 3], "a": {"x": true}, "_c": null})", "doc.json");
  const JsonReader r = doc.Root();
  EXPECT_TRUE(r.IsObject());
  EXPECT_EQ(r.Keys(), (std::vector<std::string>{"_c", "a", "b"}));
  EXPECT_TRUE(r["b"].IsArray());
  EXPECT_EQ(r["b"].Size(), 3u);
  EXPECT_TRUE(r["a"]["x"].IsBool());
  EXPECT_TRUE(r["_c"].IsNull());
  EXPECT_EQ(r["a"].Dump(), R"({"x":true})");
  const InputError e = ErrorOf([&] { r["b"].At(5); });
  EXPECT_EQ(std::string(e.what()), "doc.json: b: needs at least 6 elements, has 3");
}

TEST(JsonDocument, LoadReportsTheFile) {
  const std::string dir = ::testing::TempDir();
  const std::string empty = dir + "/etalon_json_empty.json";
  std::ofstream(empty) << "  \n";
  EXPECT_EQ(std::string(ErrorOf([&] { JsonDocument::Load(empty); }).what()), empty + ": file is empty");
  const std::string missing = dir + "/etalon_json_missing.json";
  EXPECT_EQ(ErrorOf([&] { JsonDocument::Load(missing); }).file(), missing);
  EXPECT_EQ(ErrorOf([&] { JsonDocument::Load(dir); }).problem(), "cannot read: this is a directory, not a file");
  std::filesystem::remove(empty);
}

// Issue 20: a JSON file over kMaxJsonBytes is refused from its size, before a byte is read (a sparse file:
// the test writes nothing).
TEST(JsonReader, AFileOverTheSizeLimitIsRefusedBeforeReading) {
  const test::TempDir tmp("json-size");
  const std::string big = tmp.File("big.json");
  tmp.Write("big.json", "{}");
  std::filesystem::resize_file(big, kMaxJsonBytes + 1);
  const InputError e = ErrorOf([&] { JsonDocument::Load(big); });
  EXPECT_EQ(e.file(), big);
  EXPECT_EQ(e.problem(), "file too large for a JSON scene or model (over 256 MiB)");
  std::filesystem::resize_file(big, 2);  // "{}" again
  EXPECT_NO_THROW(JsonDocument::Load(big));
}

TEST(JsonReader, NestingOverTheDepthLimitIsAnError) {
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(ParseJsonText(ok, "f.json"));
  const std::string deep = std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']');
  const InputError e = ErrorOf([&] { ParseJsonText(deep, "f.json"); });
  EXPECT_EQ(e.file(), "f.json");
  EXPECT_EQ(e.problem(), "nested more than 256 levels deep");
}

}  // namespace
}  // namespace etalon
