// Running an external renderer (private to datasets_synth): a temporary working directory that removes itself,
// a shell command with its output sent to a log, and the line of that log worth quoting when it failed. Shared
// by the POV-Ray runner and the Blender (Cycles) runner.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace etalon::synth {

// A fresh directory /tmp/<prefix>-XXXXXX, removed with everything in it when the object goes. Throws
// InputError("", what, ...) naming `forWhat` when it cannot be made.
class TemporaryDirectory {
 public:
  TemporaryDirectory(const std::string& prefix, const std::string& what, const std::string& forWhat);
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// s in single quotes for /bin/sh.
std::string ShellQuote(const std::string& s);

struct CommandResult {
  int exitCode = -1;  // the command's exit status; -1 when it did not exit normally (a signal)
  double wallSeconds = 0;
};
// Runs `command` through /bin/sh and waits for it.
CommandResult RunShellCommand(const std::string& command);

// The whole text of a log file ("" when it cannot be read).
std::string ReadLog(const std::string& file);
// The last non-empty line of `log` for which `keep` is true (all lines when `keep` is empty); "" when none.
std::string LastLine(const std::string& log, const std::function<bool(const std::string&)>& keep = {});

// `program` is on PATH.
bool ProgramOnPath(const std::string& program);

}  // namespace etalon::synth
