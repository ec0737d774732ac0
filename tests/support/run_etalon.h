// The etalon program (ETALON_BINARY) run as a subprocess, for the CLI tests of tests/apps.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace etalon::test {

struct RunResult {
  int code = -1;  // the exit code; 128 + signal when the program was killed (a crash)
  std::string out, err;
};

// Runs the etalon binary with `args` in directory `cwd`, capturing stdout and stderr separately.
RunResult RunEtalon(const std::vector<std::string>& args, const std::filesystem::path& cwd);

}  // namespace etalon::test
