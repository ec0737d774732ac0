#include "etalon/core/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "etalon/core/error.h"

namespace etalon {
namespace {

std::filesystem::path DirectoryOf(const std::filesystem::path& target) {
  std::filesystem::path dir = target.parent_path();
  return dir.empty() ? std::filesystem::path(".") : dir;
}

// `text` with every occurrence of `from` replaced by `to` (a temporary's name by the target's).
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t pos = 0; !from.empty() && (pos = text.find(from, pos)) != std::string::npos; pos += to.size())
    text.replace(pos, from.size(), to);
  return text;
}

}  // namespace

void CheckWritable(const std::string& path) {
  const std::filesystem::path target(path);
  const std::filesystem::path dir = DirectoryOf(target);
  std::error_code ec;
  const auto dirStatus = std::filesystem::status(dir, ec);
  if (!std::filesystem::exists(dirStatus))
    throw InputError(path, "", fmt::format("cannot write: the directory {} does not exist", dir.string()));
  if (!std::filesystem::is_directory(dirStatus))
    throw InputError(path, "", fmt::format("cannot write: {} is not a directory", dir.string()));
  if (std::filesystem::is_directory(target, ec)) throw InputError(path, "", "cannot write: this is a directory");
}

std::string CreateTemporaryBeside(const std::string& path) {
  const std::filesystem::path target(path);
  const std::filesystem::path dir = DirectoryOf(target);
  // Exclusive creation picks a free name: no counter shared between threads is needed.
  for (int n = 0;; ++n) {
    const std::filesystem::path tmp =
        dir / fmt::format(".{}.tmp{}-{}{}", target.stem().string(), ::getpid(), n, target.extension().string());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      return tmp.string();
    }
    if (errno != EEXIST || n >= 100000)
      throw InputError(path, "",
                       fmt::format("cannot write: cannot create a file in {}: {}", dir.string(), std::strerror(errno)));
  }
}

void WriteAtomically(const std::string& path, const std::function<void(const std::string& temporary)>& write) {
  CheckWritable(path);
  const std::string tmp = CreateTemporaryBeside(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (const InputError& e) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path, e.jsonPath(), ReplaceAll(e.problem(), tmp, path));
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    throw InputError(path, "", fmt::format("cannot write: {}", ec.message()));
  }
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  WriteAtomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(tmp, "", "cannot write the file");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw InputError(tmp, "", "cannot write the file (disk full?)");
  });
}

void PrepareOutputDirectory(const std::string& dir, const std::string& flag) {
  if (dir.empty()) throw InputError("", flag, "the output directory name is empty");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec))
    throw InputError("", flag,
                     fmt::format("cannot create the output directory {}: {}", dir,
                                 ec ? ec.message() : "a file of that name exists"));
  const std::string probe = (std::filesystem::path(dir) / ".etalon_write_test").string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0)
    throw InputError("", flag, fmt::format("the output directory {} is not writable: {}", dir, std::strerror(errno)));
  ::close(fd);
  std::filesystem::remove(probe, ec);
}

}  // namespace etalon
