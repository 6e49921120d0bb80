#include "core/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/error.h"

namespace faceanim::core {
namespace {

namespace fs = std::filesystem;

class FileIo : public testing::Test {
 protected:
  void SetUp() override {
    // One folder per test and process: ctest runs the tests of this fixture at once.
    dir_ = fs::temp_directory_path() /
           ("faceanim_file_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The names in the folder, sorted.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

  fs::path dir_;
};

TEST_F(FileIo, WritesAtomicallyAndReadsBack) {
  const fs::path p = dir_ / "a.txt";
  writeFileAtomically(p, "first");
  writeFileAtomically(p, std::string("second\0line", 11));
  EXPECT_EQ(readFile(p), std::string("second\0line", 11));
  EXPECT_EQ(names(), std::vector<std::string>{"a.txt"});  // no temporary left
}

TEST_F(FileIo, ReadWithALimitStopsOneBytePastIt) {
  const fs::path p = dir_ / "big.txt";
  writeFileAtomically(p, std::string(100, 'x'));
  EXPECT_EQ(readFile(p, 10).size(), 11u);
  EXPECT_EQ(readFile(p, 100).size(), 100u);
}

TEST_F(FileIo, ReadErrorsNameThePathAndTheReason) {
  try {
    readFile(dir_ / "missing.txt");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.what(), "cannot read " + (dir_ / "missing.txt").string() + ": no such file");
    EXPECT_EQ(e.path(), dir_ / "missing.txt");
    EXPECT_EQ(e.reason(), "no such file");
  }
  try {
    readFile(dir_);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.reason(), "it is a directory");
  }
}

TEST_F(FileIo, UnwritableFolderIsAnIoErrorAndLeavesNothing) {
  EXPECT_THROW(writeFileAtomically(dir_ / "no" / "such" / "folder.txt", "x"), IoError);
  // A folder in the way of the rename.
  fs::create_directories(dir_ / "taken" / "inside");
  EXPECT_THROW(writeFileAtomically(dir_ / "taken", "x"), IoError);
  EXPECT_EQ(names(), std::vector<std::string>{"taken"});
}

TEST_F(FileIo, AWriterThatFailsLeavesTheOldFileAndNoTemporary) {
  const fs::path p = dir_ / "frame.png";
  writeFileAtomically(p, "old");
  const fs::path tmp = dir_ / "frame.png.tmp";
  EXPECT_THROW(writeFileAtomically(
                   p,
                   [&](const fs::path& t) {
                     EXPECT_EQ(t, tmp);
                     writeFileAtomically(t, "half");
                     throw std::runtime_error("disk full");
                   },
                   tmp),
               std::runtime_error);
  EXPECT_EQ(readFile(p), "old");
  EXPECT_EQ(names(), std::vector<std::string>{"frame.png"});
  EXPECT_EQ(temporaryPathFor(p).parent_path(), dir_);
  EXPECT_EQ(temporaryPathFor(p).filename().string().rfind(".frame.png.", 0), 0u);
}

/// A folder of its own for each test (ctest runs the cases in parallel).
class DataFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("faceanim_data_file_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }

  fs::path dir_;
};

TEST_F(DataFile, ReadsARegularFileUpToItsLimit) {
  const fs::path p = write("a.toml", std::string("x = 1\0\n", 7));
  EXPECT_EQ(readDataFile(p, 7, "a test file"), std::string("x = 1\0\n", 7));
}

TEST_F(DataFile, AFileOverTheLimitIsALocatedErrorBeforeItIsRead) {
  const fs::path p = write("big.toml", std::string(11, 'x'));
  try {
    readDataFile(p, 10, "a test file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), p.string() + ":1:1: error: file is too large: 11 bytes; faceanim reads at most 10 bytes "
                                     "(10 bytes) of a test file");
  }
}

TEST_F(DataFile, ADeviceIsRefusedNotRead) {
  // /dev/zero never ends: read, it would take all memory (std::bad_alloc before).
  try {
    readDataFile("/dev/zero", 1 << 20, "a test file");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.what(), std::string("cannot read /dev/zero: it is a character device (a data file must be a "
                                    "regular file)"));
    EXPECT_EQ(e.path(), "/dev/zero");
  }
}

TEST_F(DataFile, AFifoIsRefusedWithoutWaitingForAWriter) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    readDataFile(fifo, 1 << 20, "a test file");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.reason(), "it is a FIFO (named pipe) (a data file must be a regular file)");
  }
}

TEST_F(DataFile, AFolderAndAMissingFileAreIoErrors) {
  try {
    readDataFile(dir_, 100, "a test file");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.what(), "cannot read " + dir_.string() + ": it is a directory");
  }
  try {
    readDataFile(dir_ / "missing.toml", 100, "a test file");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.reason(), "no such file");
  }
}

TEST(SizeText, NamesWholeMebibytesAndKibibytes) {
  EXPECT_EQ(sizeText(std::size_t{1} << 20), "1 MiB");
  EXPECT_EQ(sizeText(std::size_t{256} << 20), "256 MiB");
  EXPECT_EQ(sizeText(512 * 1024), "512 KiB");
  EXPECT_EQ(sizeText(1000), "1000 bytes");
}

}  // namespace
}  // namespace faceanim::core
