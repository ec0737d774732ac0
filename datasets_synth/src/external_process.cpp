#include "external_process.h"

#include <fmt/format.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "etalon/core/error.h"

namespace etalon::synth {

TemporaryDirectory::TemporaryDirectory(const std::string& prefix, const std::string& what, const std::string& forWhat) {
  std::string pattern = "/tmp/" + prefix + "-XXXXXX";
  if (!::mkdtemp(pattern.data()))
    throw InputError("", what, fmt::format("cannot create a temporary directory for {}", forWhat));
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string ShellQuote(const std::string& s) {
  std::string r = "'";
  for (char c : s) {
    if (c == '\'')
      r += "'\\''";
    else
      r += c;
  }
  return r + "'";
}

CommandResult RunShellCommand(const std::string& command) {
  CommandResult r;
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exitCode = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string ReadLog(const std::string& file) {
  std::ifstream in(file);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::string LastLine(const std::string& log, const std::function<bool(const std::string&)>& keep) {
  std::istringstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!keep || keep(line)) last = line;
  }
  return last;
}

bool ProgramOnPath(const std::string& program) {
  return std::system(fmt::format("command -v {} > /dev/null 2>&1", ShellQuote(program)).c_str()) == 0;
}

}  // namespace etalon::synth
