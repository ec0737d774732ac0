// Error policy of the library (style: one policy per layer).
//
//  - InputError: the user's input is wrong (a file, a JSON value, an image, a number). Carries the file,
//    the JSON path and the problem; the command line prints it as one line and exits with code 2.
//  - Invariant violations inside kernels are programming errors: ETALON_CHECK aborts with the values.
//  - Expected misses on hot paths (a ray that hits nothing) are never errors: they are std::optional/flags.
#pragma once

#include <stdexcept>
#include <string>

namespace etalon {

class InputError : public std::runtime_error {
 public:
  // file: the file the bad value came from ("" when none, e.g. a command-line flag);
  // jsonPath: e.g. "objects[2].model.csg.union[1].cylinder.radius" ("" when not JSON);
  // problem: what is wrong, phrased for the user.
  InputError(std::string file, std::string jsonPath, std::string problem)
      : std::runtime_error(Format(file, jsonPath, problem)),
        file_(std::move(file)),
        jsonPath_(std::move(jsonPath)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  const std::string& jsonPath() const { return jsonPath_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string Format(const std::string& file, const std::string& path, const std::string& problem) {
    std::string s;
    if (!file.empty()) s += file + ": ";
    if (!path.empty()) s += path + ": ";
    return s + problem;
  }
  std::string file_, jsonPath_, problem_;
};

[[noreturn]] void CheckFailed(const char* expr, const char* file, int line, const std::string& detail);

}  // namespace etalon

// Invariant check that stays on in Release builds: a violated invariant is a bug, never user input.
#define ETALON_CHECK(cond, detail)                                         \
  do {                                                                     \
    if (!(cond)) ::etalon::CheckFailed(#cond, __FILE__, __LINE__, detail); \
  } while (0)
