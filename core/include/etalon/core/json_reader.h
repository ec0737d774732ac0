// Typed, path-aware reading of JSON input (the edge of the system: all parsing happens here).
//
// Every accessor names the offending value by its JSON path, e.g.
//   scene.json: objects[2].model.csg.union[1].cylinder.radius: must be > 0, got -1
// and throws InputError, which the command line reports as one line with exit code 2.
//
// The JSON library (nlohmann::json) stays behind this interface; code that builds JSON with it reads it
// through etalon/core/json_interop.h.
#pragma once

#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "etalon/core/error.h"
#include "etalon/core/math.h"

namespace etalon {

class JsonReader {
 public:
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void Fail(const std::string& problem) const { throw InputError(file_, path_, problem); }

  bool Has(const std::string& key) const;
  bool IsNull() const;
  bool IsObject() const;
  bool IsArray() const;
  bool IsString() const;
  bool IsNumber() const;
  bool IsBool() const;
  JsonReader operator[](
      const std::string& key) const;      // the member (must exist: "<path>.key: required key is missing")
  JsonReader At(size_t i) const;          // the array element
  size_t Size() const;                    // array length (must be an array)
  std::vector<std::string> Keys() const;  // an object's member names, in the library's (sorted) order

  void ExpectObject() const;
  void ExpectArray() const;
  // Rejects members other than `allowed` (members starting with '_' are comments and always allowed).
  void CheckKeys(std::initializer_list<const char*> allowed) const;

  double Number() const;  // finite
  double NumberIn(double lo, double hi) const;
  double Positive() const;
  double NonNegative() const;
  int Int() const;
  int IntIn(int lo, int hi) const;
  bool Bool() const;
  std::string String() const;
  Vec3 Vec3Value() const;
  Rgb RgbValue() const;  // a grey number or [r, g, b]

  // The value for a message: a number or literal as written, a (shortened, quoted) string, "an array of N",
  // or "object".
  std::string Describe() const;
  // The value as compact JSON text.
  std::string Dump() const;

  // Member accessors with defaults.
  double Number(const std::string& key, double dflt) const { return Has(key) ? (*this)[key].Number() : dflt; }
  bool Bool(const std::string& key, bool dflt) const { return Has(key) ? (*this)[key].Bool() : dflt; }

 private:
  friend class JsonDocument;
  friend struct JsonReaderAccess;  // json_interop.cpp
  JsonReader(const void* value, std::string file, std::string path)
      : v_(value), file_(std::move(file)), path_(std::move(path)) {}
  JsonReader Child(const void* value, std::string path) const { return {value, file_, std::move(path)}; }
  std::string ChildPath(const std::string& key) const;
  const void* v_;  // the library's value (opaque here)
  std::string file_, path_;
};

// A parsed JSON document that owns its values. The strict parser: a missing file or a syntax error is an
// InputError naming the file, and the line and column of a syntax error; a number beyond the range of a
// double (1e999), a duplicate key in an object and nesting deeper than 256 levels are errors naming the
// JSON path of the value; files over 256 MiB are refused.
class JsonDocument {
 public:
  static JsonDocument Load(const std::string& file);
  static JsonDocument Parse(const std::string& text, const std::string& file);
  JsonDocument(JsonDocument&&) noexcept;
  JsonDocument& operator=(JsonDocument&&) noexcept;
  ~JsonDocument();

  JsonReader Root() const;  // valid while the document lives
  const std::string& file() const { return file_; }

 private:
  struct Impl;
  JsonDocument(std::unique_ptr<Impl> impl, std::string file);
  std::unique_ptr<Impl> impl_;
  std::string file_;
};

}  // namespace etalon
