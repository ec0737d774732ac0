#include "etalon/core/json_reader.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "etalon/core/json_interop.h"
#include "etalon/core/limits.h"

namespace etalon {
namespace {

const nlohmann::json& Value(const void* v) { return *static_cast<const nlohmann::json*>(v); }

}  // namespace

struct JsonReaderAccess {
  static JsonReader Make(const nlohmann::json& v, std::string file, std::string path) {
    return JsonReader(&v, std::move(file), std::move(path));
  }
  static const nlohmann::json& Of(const JsonReader& r) { return Value(r.v_); }
};

JsonReader ReadJson(const nlohmann::json& value, std::string file, std::string path) {
  return JsonReaderAccess::Make(value, std::move(file), std::move(path));
}

const nlohmann::json& JsonValueOf(const JsonReader& reader) { return JsonReaderAccess::Of(reader); }

bool JsonReader::Has(const std::string& key) const { return Value(v_).is_object() && Value(v_).contains(key); }
bool JsonReader::IsNull() const { return Value(v_).is_null(); }
bool JsonReader::IsObject() const { return Value(v_).is_object(); }
bool JsonReader::IsArray() const { return Value(v_).is_array(); }
bool JsonReader::IsString() const { return Value(v_).is_string(); }
bool JsonReader::IsNumber() const { return Value(v_).is_number(); }
bool JsonReader::IsBool() const { return Value(v_).is_boolean(); }
std::string JsonReader::Dump() const { return Value(v_).dump(); }

std::vector<std::string> JsonReader::Keys() const {
  ExpectObject();
  std::vector<std::string> keys;
  for (auto it = Value(v_).begin(); it != Value(v_).end(); ++it) keys.push_back(it.key());
  return keys;
}

std::string JsonReader::ChildPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

JsonReader JsonReader::operator[](const std::string& key) const {
  const nlohmann::json& J = Value(v_);
  ExpectObject();
  auto it = J.find(key);
  if (it == J.end()) throw InputError(file_, ChildPath(key), "required key is missing");
  return Child(&*it, ChildPath(key));
}

JsonReader JsonReader::At(size_t i) const {
  const nlohmann::json& J = Value(v_);
  ExpectArray();
  if (i >= J.size()) Fail(fmt::format("needs at least {} elements, has {}", i + 1, J.size()));
  return Child(&J[i], fmt::format("{}[{}]", path_, i));
}

size_t JsonReader::Size() const {
  const nlohmann::json& J = Value(v_);
  ExpectArray();
  return J.size();
}

void JsonReader::ExpectObject() const {
  if (!IsObject()) Fail(fmt::format("must be an object, got {}", Describe()));
}

void JsonReader::ExpectArray() const {
  if (!IsArray()) Fail(fmt::format("must be an array, got {}", Describe()));
}

void JsonReader::CheckKeys(std::initializer_list<const char*> allowed) const {
  const nlohmann::json& J = Value(v_);
  ExpectObject();
  for (auto it = J.begin(); it != J.end(); ++it) {
    const std::string& k = it.key();
    if (!k.empty() && k[0] == '_') continue;
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(file_, ChildPath(k), fmt::format("unknown key (expected one of: {})", list));
    }
  }
}

std::string JsonReader::Describe() const {
  const nlohmann::json& J = Value(v_);
  if (J.is_number() || J.is_boolean() || J.is_null()) return J.dump();
  if (J.is_string()) {
    std::string s = J.dump();  // quoted and escaped: never spans lines
    if (s.size() > 40) s = s.substr(0, 36) + "...\"";
    return "string " + s;
  }
  if (J.is_array()) return fmt::format("an array of {}", J.size());
  return J.type_name();
}

double JsonReader::Number() const {
  const nlohmann::json& J = Value(v_);
  if (!J.is_number()) Fail(fmt::format("must be a number, got {}", Describe()));
  const double v = J.get<double>();
  if (!std::isfinite(v)) Fail("must be a finite number");
  return v;
}

double JsonReader::NumberIn(double lo, double hi) const {
  const double v = Number();
  if (v < lo || v > hi) Fail(fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return v;
}

double JsonReader::Positive() const {
  const double v = Number();
  if (!(v > 0)) Fail(fmt::format("must be > 0, got {}", v));
  return v;
}

double JsonReader::NonNegative() const {
  const double v = Number();
  if (v < 0) Fail(fmt::format("must be >= 0, got {}", v));
  return v;
}

int JsonReader::Int() const {
  const nlohmann::json& J = Value(v_);
  if (!J.is_number_integer()) {
    if (J.is_number()) {
      const double v = J.get<double>();
      if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 2e9) return static_cast<int>(v);
    }
    Fail(fmt::format("must be an integer, got {}", Describe()));
  }
  if (J.is_number_unsigned()) {
    if (J.get<unsigned long long>() > 2000000000ULL) Fail(fmt::format("integer out of range, got {}", J.dump()));
    return static_cast<int>(J.get<unsigned long long>());
  }
  const auto v = J.get<long long>();
  if (v < -2000000000LL || v > 2000000000LL) Fail(fmt::format("integer out of range, got {}", v));
  return static_cast<int>(v);
}

int JsonReader::IntIn(int lo, int hi) const {
  const int v = Int();
  if (v < lo || v > hi) Fail(fmt::format("must be an integer in [{}, {}], got {}", lo, hi, v));
  return v;
}

bool JsonReader::Bool() const {
  const nlohmann::json& J = Value(v_);
  if (!J.is_boolean()) Fail(fmt::format("must be true or false, got {}", Describe()));
  return J.get<bool>();
}

std::string JsonReader::String() const {
  const nlohmann::json& J = Value(v_);
  if (!J.is_string()) Fail(fmt::format("must be a string, got {}", Describe()));
  return J.get<std::string>();
}

Vec3 JsonReader::Vec3Value() const {
  const nlohmann::json& J = Value(v_);
  if (!J.is_array() || J.size() != 3) Fail(fmt::format("must be an array of 3 numbers [x, y, z], got {}", Describe()));
  return {At(0).Number(), At(1).Number(), At(2).Number()};
}

Rgb JsonReader::RgbValue() const {
  const nlohmann::json& J = Value(v_);
  if (J.is_number()) return Rgb(Number());
  if (!J.is_array() || J.size() != 3)
    Fail(fmt::format("must be a number or an array of 3 numbers [r, g, b], got {}", Describe()));
  return {At(0).Number(), At(1).Number(), At(2).Number()};
}

namespace {

// Builds the DOM like nlohmann's own parser, but keeps the JSON path of the value being read, so that
// errors found while parsing (a number too large for a double, a duplicate key, nesting too deep) name it.
class PathTrackingBuilder final : public nlohmann::json_sax<nlohmann::json> {
 public:
  nlohmann::json root;
  // Set when parsing stopped.
  bool syntaxError = false;
  bool positioned = false;   // the parser reported the error (with a position)
  size_t errorPosition = 0;  // characters read, including the offending one
  std::string errorPath, errorProblem, errorToken;

  bool null() override { return Add(nullptr); }
  bool boolean(bool v) override { return Add(v); }
  bool number_integer(number_integer_t v) override { return Add(v); }
  bool number_unsigned(number_unsigned_t v) override { return Add(v); }
  bool number_float(number_float_t v, const string_t&) override { return Add(v); }
  bool string(string_t& v) override { return Add(std::move(v)); }
  bool binary(binary_t& v) override { return Add(nlohmann::json::binary(std::move(v))); }

  bool start_object(std::size_t) override { return Open(nlohmann::json::object()); }
  bool start_array(std::size_t) override { return Open(nlohmann::json::array()); }
  bool end_object() override { return Close(); }
  bool end_array() override { return Close(); }

  bool key(string_t& k) override {
    Frame& f = stack_.back();
    if (f.value->contains(k)) {
      errorPath = f.path.empty() ? k : f.path + "." + k;
      errorProblem = "duplicate key (each key may appear once in an object)";
      return false;
    }
    f.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& lastToken, const nlohmann::detail::exception& ex) override {
    positioned = true;
    errorPosition = position;
    errorToken = lastToken;
    errorPath = NextPath();
    if (ex.id == 406) {  // out_of_range: a number literal beyond the range of a double
      errorProblem = fmt::format("must be a finite number, got {}, beyond the range of a double", lastToken);
    } else {
      syntaxError = true;
      std::string what = ex.what();
      // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error while ..." → the reason.
      const auto pos = what.find("syntax error");
      if (pos != std::string::npos) {
        what = what.substr(pos);
      } else if (const auto colon = what.find(": "); colon != std::string::npos) {
        what = what.substr(colon + 2);
      }
      errorProblem = what;
    }
    return false;
  }

 private:
  struct Frame {
    nlohmann::json* value;
    std::string path;
    std::string key;  // objects: the key whose value comes next
  };

  std::string NextPath() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (f.value->is_array()) return fmt::format("{}[{}]", f.path, f.value->size());
    if (f.key.empty()) return f.path;
    return f.path.empty() ? f.key : f.path + "." + f.key;
  }

  // Adds a value where the parser is and returns it.
  nlohmann::json* Put(nlohmann::json&& v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    Frame& f = stack_.back();
    if (f.value->is_array()) {
      f.value->push_back(std::move(v));
      return &f.value->back();
    }
    nlohmann::json& slot = (*f.value)[f.key];
    slot = std::move(v);
    f.key.clear();
    return &slot;
  }

  bool Add(nlohmann::json&& v) {
    Put(std::move(v));
    return true;
  }

  bool Open(nlohmann::json&& container) {
    const std::string path = NextPath();
    if (stack_.size() >= kMaxJsonDepth) {
      errorPath = path;
      errorProblem = fmt::format("nested more than {} levels deep", kMaxJsonDepth);
      return false;
    }
    nlohmann::json* v = Put(std::move(container));
    stack_.push_back({v, path, {}});
    return true;
  }

  bool Close() {
    stack_.pop_back();
    return true;
  }

  std::vector<Frame> stack_;
};

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& file) {
  PathTrackingBuilder b;
  bool ok = false;
  try {
    ok = nlohmann::json::sax_parse(text, &b, nlohmann::json::input_format_t::json, /*strict=*/true);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", fmt::format("invalid JSON: {}", e.what()));
  }
  if (ok) return std::move(b.root);
  if (!b.positioned) throw InputError(file, b.errorPath, b.errorProblem);  // found by the builder
  // Turn the character count into a line and a column (counted in characters, not UTF-8 bytes).
  size_t line = 1, col = 1;
  const size_t end = std::min(b.errorPosition > 0 ? b.errorPosition - 1 : 0, text.size());
  for (size_t i = 0; i < end; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      col = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++col;
    }
  }
  // Syntax errors point where the parser stopped (as nlohmann::json's own messages do).
  if (b.syntaxError)
    throw InputError(file, "", fmt::format("invalid JSON at line {}, column {}: {}", line, col, b.errorProblem));
  // A number out of range: the parser stopped at its end; point at its first character (the lexer's
  // token is exactly the number).
  const size_t n = b.errorToken.size();
  col = col > n ? col + 1 - n : 1;
  throw InputError(file, b.errorPath, fmt::format("{} (line {}, column {})", b.errorProblem, line, col));
}

namespace {

// The text of a JSON file, with the file named in every error.
std::string ReadJsonText(const std::string& file) {
  const std::string tooLarge =
      fmt::format("file too large for a JSON scene or model (over {} MiB)", kMaxJsonBytes >> 20);
  if (file.empty()) throw InputError("", "", "cannot open a JSON file with an empty name");
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (std::filesystem::is_directory(status)) throw InputError(file, "", "cannot read: this is a directory, not a file");
  // A regular file is measured before a byte is read; a pipe or device is stopped at the limit.
  if (std::filesystem::is_regular_file(status) && std::filesystem::file_size(file, ec) > kMaxJsonBytes && !ec)
    throw InputError(file, "", tooLarge);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", fmt::format("cannot open file: {}", std::strerror(errno)));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxJsonBytes) throw InputError(file, "", tooLarge);
  }
  if (in.bad()) throw InputError(file, "", "cannot read file");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(file, "", "file is empty");
  return text;
}

}  // namespace

nlohmann::json LoadJsonFile(const std::string& file) { return ParseJsonText(ReadJsonText(file), file); }

struct JsonDocument::Impl {
  nlohmann::json root;
};

JsonDocument::JsonDocument(std::unique_ptr<Impl> impl, std::string file)
    : impl_(std::move(impl)), file_(std::move(file)) {}
JsonDocument::JsonDocument(JsonDocument&&) noexcept = default;
JsonDocument& JsonDocument::operator=(JsonDocument&&) noexcept = default;
JsonDocument::~JsonDocument() = default;

JsonDocument JsonDocument::Load(const std::string& file) {
  return JsonDocument(std::make_unique<Impl>(Impl{LoadJsonFile(file)}), file);
}

JsonDocument JsonDocument::Parse(const std::string& text, const std::string& file) {
  return JsonDocument(std::make_unique<Impl>(Impl{ParseJsonText(text, file)}), file);
}

JsonReader JsonDocument::Root() const { return JsonReader(&impl_->root, file_, ""); }

}  // namespace etalon
