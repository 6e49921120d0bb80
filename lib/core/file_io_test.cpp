#include "core/file_io.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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
  EXPECT_THROW(writeFileAtomically(p,
                                   [&](const fs::path& t) {
                                     EXPECT_EQ(t.parent_path(), dir_);
                                     std::ofstream(t) << "half";
                                     throw std::runtime_error("disk full");
                                   }),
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

TEST_F(FileIo, TemporaryNamesAreHiddenAndUniquePerCall) {
  const fs::path a = temporaryPathFor(dir_ / "frame_00001.png");
  const fs::path b = temporaryPathFor(dir_ / "frame_00001.png");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.parent_path(), dir_);
  const std::string prefix = ".frame_00001.png." + std::to_string(::getpid()) + "-";
  EXPECT_EQ(a.filename().string().substr(0, prefix.size()), prefix);
  EXPECT_EQ(a.extension(), ".tmp");
}

TEST_F(FileIo, AFullDiskIsAnErrorAndKeepsTheOldFile) {
  const fs::path p = dir_ / "a.txt";
  writeFileAtomically(p, "old");
  for (const std::size_t free : {std::size_t{0}, std::size_t{5}}) {
    simulateFreeSpaceForTesting(free);
    try {
      writeFileAtomically(p, std::string(100, 'x'));
      ADD_FAILURE() << "written with " << free << " bytes free";
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot write " + p.string() + ": No space left on device");
    }
    simulateFreeSpaceForTesting(std::nullopt);
    EXPECT_EQ(readFile(p), "old");
    EXPECT_EQ(names(), std::vector<std::string>{"a.txt"});
  }
}

TEST_F(FileIo, ALockedTemporaryIsNotStale) {
  const fs::path live = dir_ / ".a.txt.1-live.tmp";
  const fs::path dead = dir_ / ".a.txt.1-dead.tmp";
  std::ofstream(live) << "being written";
  std::ofstream(dead) << "left by a run that died";
  const int fd = ::open(live.c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  EXPECT_FALSE(removeStaleTemporary(live));
  EXPECT_TRUE(removeStaleTemporary(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_FALSE(fs::exists(dead));
  ::close(fd);
  EXPECT_TRUE(removeStaleTemporary(live));
  EXPECT_FALSE(removeStaleTemporary(dir_ / "missing.tmp"));
}

TEST_F(FileIo, ASymlinkIsNeverAStaleTemporaryNorFollowed) {
  const fs::path target = dir_ / "target.txt";
  std::ofstream(target) << "kept";
  fs::create_symlink(target, dir_ / ".a.txt.1-x.tmp");
  EXPECT_FALSE(removeStaleTemporary(dir_ / ".a.txt.1-x.tmp"));
  EXPECT_TRUE(fs::is_symlink(dir_ / ".a.txt.1-x.tmp"));
  EXPECT_EQ(readFile(target), "kept");
}

TEST_F(FileIo, TheTemporaryIsLockedWhileItIsWritten) {
  const fs::path p = dir_ / "b.wav";
  bool sawLock = false;
  writeFileAtomically(p, [&](const fs::path& tmp) {
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(tmp)));
    EXPECT_EQ(fs::file_size(tmp), 0u);
    sawLock = !removeStaleTemporary(tmp) && fs::exists(tmp);  // another run leaves it alone
    std::ofstream(tmp) << "written by a library";
  });
  EXPECT_TRUE(sawLock);
  EXPECT_EQ(readFile(p), "written by a library");
  EXPECT_EQ(names(), std::vector<std::string>{"b.wav"});
}

}  // namespace
}  // namespace faceanim::core
