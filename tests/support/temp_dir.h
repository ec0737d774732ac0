// Test support: a fresh temporary directory of a test's own, removed with everything in it afterwards, and
// writing and reading the files in it.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace etalon::test {

// Writes `text` to p, creating its parent directories.
inline void WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// The bytes of the file at p ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// /tmp/etalon-<tag>-XXXXXX, made by mkdtemp (unique across the concurrent processes of `ctest -j`) and
// removed with its contents when the TempDir goes; a test failure when it cannot be made.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "test") {
    std::string tmpl = "/tmp/etalon-" + tag + "-XXXXXX";
    if (::mkdtemp(tmpl.data()))
      path_ = tmpl;
    else
      ADD_FAILURE() << "mkdtemp " << tmpl << ": " << std::strerror(errno);
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // The path of `name` inside the directory, as a string (for APIs that take one).
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const { WriteFile(path_ / name, text); }

 private:
  std::filesystem::path path_;
};

// A test in a fresh temporary directory of its own (dir_), removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void Write(const std::string& name, const std::string& text) { tmp_.Write(name, text); }

  TempDir tmp_{"test"};
  std::filesystem::path dir_ = tmp_.path();
};

}  // namespace etalon::test
