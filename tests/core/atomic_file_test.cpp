// Atomic file writing (core/src/atomic_file.cpp): the new file or the old one, never a partial one, and
// no temporary left behind.
#include "etalon/core/atomic_file.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "etalon/core/error.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public test::TempDirTest {
 protected:
  size_t Entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
};

using test::ReadFile;

TEST_F(AtomicFileTest, WritesAndReplaces) {
  const std::string p = (dir_ / "a.txt").string();
  WriteFileAtomically(p, "first");
  EXPECT_EQ(ReadFile(p), "first");
  WriteFileAtomically(p, std::string("sec\0nd", 6));
  EXPECT_EQ(ReadFile(p), std::string("sec\0nd", 6));
  EXPECT_EQ(Entries(), 1u);  // no temporary left
}

TEST_F(AtomicFileTest, AFailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const std::string p = (dir_ / "b.png").string();
  WriteFileAtomically(p, "old");
  std::string seenTemporary;
  try {
    WriteAtomically(p, [&](const std::string& tmp) {
      seenTemporary = tmp;
      std::ofstream(tmp) << "half";
      throw InputError(tmp, "", "cannot write: " + tmp + " is full");
    });
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p);  // the target is named, never the temporary
    EXPECT_EQ(e.problem(), "cannot write: " + p + " is full");
  }
  EXPECT_EQ(fs::path(seenTemporary).parent_path(), dir_);
  EXPECT_EQ(fs::path(seenTemporary).extension(), ".png");  // format-by-extension writers see the format
  EXPECT_EQ(ReadFile(p), "old");
  EXPECT_EQ(Entries(), 1u);
  // Any other exception also removes the temporary and passes through.
  EXPECT_THROW(WriteAtomically(p, [](const std::string&) { throw std::runtime_error("boom"); }), std::runtime_error);
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFileTest, BadTargetsAreNamed) {
  const std::string noDir = (dir_ / "missing" / "x.txt").string();
  EXPECT_THROW(
      {
        try {
          WriteFileAtomically(noDir, "x");
        } catch (const InputError& e) {
          EXPECT_EQ(e.problem(), "cannot write: the directory " + (dir_ / "missing").string() + " does not exist");
          throw;
        }
      },
      InputError);
  fs::create_directories(dir_ / "sub");
  try {
    WriteFileAtomically((dir_ / "sub").string(), "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "cannot write: this is a directory");
  }
}

TEST_F(AtomicFileTest, PrepareOutputDirectory) {
  const std::string d = (dir_ / "x" / "y").string();
  PrepareOutputDirectory(d);
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_TRUE(fs::is_empty(d));  // the probe is gone
  std::ofstream((dir_ / "file").string()) << "f";
  try {
    PrepareOutputDirectory((dir_ / "file").string(), "--dir");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.jsonPath(), "--dir");
  }
}

// Issue 20: a process killed (SIGKILL: no handler, no unwinding) while it writes a large file through the
// atomic writer leaves the old complete file or the new complete one under the name, never a truncated or
// mixed one. A child writes 2 MiB in 32 chunks through WriteAtomically, in lockstep with the parent (a byte
// on a pipe after each chunk has reached the temporary, then it waits for the parent's go), and the parent
// kills it at a seeded point: before the first chunk, in the middle, after the last (before the rename) —
// or lets it run free and kills it after a seeded delay, which also lands around the rename.
namespace kill_test {

constexpr size_t kChunk = 64 << 10;
constexpr int kChunks = 32;

std::string Content(char tag) {
  std::string s(kChunk * kChunks, tag);
  for (size_t i = 0; i < s.size(); i += 4096) s[i] = static_cast<char>('0' + (i / 4096) % 10);  // not one byte
  return s;
}

// The child: writes `bytes` to `path` chunk by chunk; when lockstep, reports each chunk on `report` and waits
// for a byte on `go` before the next (and before returning to the rename). Never returns.
[[noreturn]] void WriteSlowly(const std::string& path, const std::string& bytes, int report, int go, bool lockstep) {
  try {
    WriteAtomically(path, [&](const std::string& tmp) {
      const int fd = ::open(tmp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
      if (fd < 0) ::_exit(3);
      for (int k = 0; k < kChunks; ++k) {
        if (lockstep) {
          char c = 0;
          if (::write(report, &c, 1) != 1 || ::read(go, &c, 1) != 1) ::_exit(4);
        }
        if (::write(fd, bytes.data() + static_cast<size_t>(k) * kChunk, kChunk) != static_cast<ssize_t>(kChunk))
          ::_exit(5);
      }
      char c = 0;
      if (lockstep && (::write(report, &c, 1) != 1 || ::read(go, &c, 1) != 1)) ::_exit(4);
      ::close(fd);
    });
  } catch (...) {
    ::_exit(6);
  }
  ::_exit(0);
}

}  // namespace kill_test

TEST_F(AtomicFileTest, AProcessKilledMidWriteLeavesTheOldFileOrTheNewOneNeverAPartialOne) {
  using namespace kill_test;
  const std::string p = (dir_ / "big.bin").string();
  const std::string contents[2] = {Content('a'), Content('b')};
  WriteFileAtomically(p, contents[0]);
  std::mt19937 rng(20);  // seeded: the same kill points every run
  int sawOld = 0, sawNew = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::string& before = contents[trial % 2];
    const std::string& after = contents[1 - trial % 2];
    ASSERT_EQ(test::ReadFile(p), before);
    const bool lockstep = trial < 8;
    // Lockstep: killed after `at` reports (1 .. kChunks + 1: before chunk at - 1 is written; kChunks + 1:
    // every chunk written, before the rename). Free: killed `delayUs` after the start.
    const int at = trial == 0 ? 1 : trial == 1 ? kChunks + 1 : std::uniform_int_distribution<int>(1, kChunks)(rng);
    const int delayUs = std::uniform_int_distribution<int>(0, 10000)(rng);
    int report[2], go[2];
    ASSERT_EQ(::pipe(report), 0);
    ASSERT_EQ(::pipe(go), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) WriteSlowly(p, after, report[1], go[0], lockstep);
    ::close(report[1]);
    ::close(go[0]);
    if (lockstep) {
      char c = 0;
      for (int k = 1; k <= at; ++k) {
        ASSERT_EQ(::read(report[0], &c, 1), 1) << "the child stopped early";
        if (k < at) ASSERT_EQ(::write(go[1], &c, 1), 1);
      }
    } else {
      ::usleep(static_cast<useconds_t>(delayUs));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ::close(report[0]);
    ::close(go[1]);
    // Killed, or (free run) finished first: never an error of the writer's own.
    ASSERT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0)) << status;
    const std::string now = test::ReadFile(p);
    ASSERT_TRUE(now == before || now == after) << "trial " << trial << ": " << now.size() << " bytes";
    if (lockstep) EXPECT_EQ(now, before) << "trial " << trial << ": killed before the rename";
    (now == before ? sawOld : sawNew)++;
    if (now == before) WriteFileAtomically(p, after);  // the next trial starts from the other content
    // A killed writer cannot remove its temporary: what is left is a hidden file beside the target.
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path() != fs::path(p)) {
        EXPECT_EQ(e.path().filename().string().rfind(".big.tmp", 0), 0u) << e.path();
        fs::remove(e.path());
      }
  }
  EXPECT_GE(sawOld, 8);
  std::printf("killed writers: %d left the old file, %d the new one, none a partial one\n", sawOld, sawNew);
}

}  // namespace
}  // namespace etalon
