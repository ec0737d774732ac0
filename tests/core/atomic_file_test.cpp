// Atomic file writing (core/src/atomic_file.cpp): the new file or the old one, never a partial one, and
// no temporary left behind.
#include "etalon/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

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

}  // namespace
}  // namespace etalon
