// End-to-end tests of `faceanim say`'s output folder (issue 13): a full disk leaves only
// complete frames and --resume finishes them; shards started together into one folder
// both succeed and equal a single run; planted symlinks are never followed; a folder in
// the way is refused before anything is deleted; an empty --frames is refused.

#include <fcntl.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "output/image_writer.h"
#include "run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using e2e::kSource;
using e2e::readBytes;
using RunResult = e2e::Run;
const std::string kPaper = (kSource / "examples/paper.txt").string();
constexpr int kWidth = 64;
constexpr int kHeight = 48;
// These tests are about the folder (temporaries, shards, resume, full disks), not the
// look: --preview leaves out the occlusion, subdivision and fibres, which are most of a
// 64×48 frame's cost. Say.FrameRangeGivesTheSameBytesAsTheFullRun checks shards at full
// quality.
const std::string kSmall = " --size 64x48 --spp 1 --threads 1 --quiet --preview";

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() /
         ("faceanim_outdir_" + std::to_string(::getpid()) + "_" +
          ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name);
}

/// Runs faceanim with `args` (a shell-quoted string); `tag` keeps the captures of
/// concurrent runs apart.
RunResult faceanim(const std::string& args, const std::string& tag = "run") {
  return e2e::faceanim(args, e2e::testDir("faceanim_outdir_run"), tag);
}

/// Every entry of a folder, name → bytes ("<folder>" for a folder, "-> target" for a link).
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_symlink()) {
      out[name] = "-> " + fs::read_symlink(e.path()).string();
    } else if (e.is_directory()) {
      out[name] = "<folder>";
    } else {
      out[name] = readBytes(e.path());
    }
  }
  return out;
}

/// The names whose bytes differ between two folders' contents, or that only one holds:
/// empty when they are equal (a readable failure instead of two dumps of PNG bytes).
std::vector<std::string> differences(const std::map<std::string, std::string>& got,
                                     const std::map<std::string, std::string>& want) {
  std::vector<std::string> out;
  for (const auto& [name, bytes] : got) {
    const auto w = want.find(name);
    if (w == want.end()) {
      out.push_back(name + " (unexpected)");
    } else if (w->second != bytes) {
      out.push_back(fmt::format("{} ({} bytes, not {})", name, bytes.size(), w->second.size()));
    }
  }
  for (const auto& [name, bytes] : want) {
    if (!got.count(name)) out.push_back(name + " (missing)");
  }
  return out;
}

/// One whole run of the paper's example, the reference the other runs must equal.
const std::map<std::string, std::string>& reference() {
  static const std::map<std::string, std::string> ref = [] {
    const fs::path d = fs::temp_directory_path() /
                       ("faceanim_outdir_" + std::to_string(::getpid()) + "_reference");
    fs::remove_all(d);
    const RunResult r = faceanim("say " + kPaper + " -o " + d.string() + kSmall);
    EXPECT_EQ(r.code, 0) << r.err;
    auto c = contents(d);
    fs::remove_all(d);
    return c;
  }();
  return ref;
}

int frameCount() {
  return static_cast<int>(std::count_if(reference().begin(), reference().end(), [](const auto& kv) {
    return kv.first.rfind("frame_", 0) == 0;
  }));
}

class OutputDir : public ::testing::Test {
 protected:
  void TearDown() override {
    if (mounted_) ::umount2(mount_.c_str(), MNT_DETACH);
    for (const fs::path& p : cleanup_) fs::remove_all(p);
  }
  fs::path folder(const std::string& name) {
    const fs::path p = tmp(name);
    fs::remove_all(p);
    cleanup_.push_back(p);
    return p;
  }
  std::vector<fs::path> cleanup_;
  fs::path mount_;
  bool mounted_ = false;
};

TEST_F(OutputDir, AFullDiskLeavesOnlyCompleteFramesAndResumeFinishesThem) {
  const auto& ref = reference();
  std::size_t total = 0;
  for (const auto& [name, bytes] : ref) total += bytes.size();
  mount_ = folder("tmpfs");
  fs::create_directories(mount_);
  // Room for about a third of the run (tmpfs counts whole 4 KiB pages per file).
  const std::size_t third = std::max<std::size_t>(total / 3, 16 * 4096);
  if (::mount("tmpfs", mount_.c_str(), "tmpfs", 0, ("size=" + std::to_string(third)).c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno)
                 << "); the full disk is tested with a simulated one in lib/output";
  }
  mounted_ = true;
  const fs::path out = mount_ / "r";
  const RunResult full = faceanim("say " + kPaper + " -o " + out.string() + kSmall);
  EXPECT_EQ(full.code, 2) << full.err;
  EXPECT_THAT(full.err, HasSubstr("No space left on device"));
  int frames = 0;
  for (const auto& [name, bytes] : contents(out)) {
    if (name.rfind("frame_", 0) == 0) {
      ++frames;
      EXPECT_TRUE(bytes == ref.at(name))
          << name << ": " << bytes.size() << " of " << ref.at(name).size() << " bytes";
      EXPECT_TRUE(faceanim::output::isCompleteFrame(out / name, {kWidth, kHeight, 3})) << name;
    } else {
      EXPECT_EQ(name, ".faceanim-run.json") << "left behind on a full disk";
    }
  }
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, frameCount());

  // A frame cut short and an empty one, as an older version left them on a full disk.
  const fs::path cut = out / "frame_00001.png";
  std::ofstream(cut, std::ios::binary | std::ios::trunc)
      << ref.at("frame_00001.png").substr(0, 100);
  std::ofstream(out / "frame_00002.png", std::ios::trunc).close();

  ASSERT_EQ(::mount("tmpfs", mount_.c_str(), "tmpfs", MS_REMOUNT,
                    ("size=" + std::to_string(4 * total + (1 << 20))).c_str()),
            0)
      << std::strerror(errno);
  const RunResult resumed =
      faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --resume");
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(differences(contents(out), ref), ::testing::IsEmpty());
}

TEST_F(OutputDir, ShardsStartedTogetherBothSucceedAndEqualASingleRun) {
  const auto& ref = reference();
  const int n = frameCount();
  ASSERT_GE(n, 4);
  const int half = n / 2;
  const fs::path out = folder("farm");
  // A third, live run's frame in flight, as the writer holds it (locked): neither shard
  // may take it for a dead run's and delete it. (Earlier, every run deleted all of them.)
  fs::create_directories(out);
  const fs::path inFlight =
      out / (".frame_00001.png." + std::to_string(::getpid()) + "-1a2b3c4d5e6f7a8b.tmp");
  std::ofstream(inFlight) << "half a frame";
  const int fd = ::open(inFlight.c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  RunResult first, second;
  std::thread a([&] {
    first = faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --resume --frames 1-" +
                         std::to_string(half),
                     "a");
  });
  std::thread b([&] {
    second = faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --resume --frames " +
                          std::to_string(half + 1) + "-" + std::to_string(n),
                      "b");
  });
  a.join();
  b.join();
  EXPECT_TRUE(fs::exists(inFlight));
  ::close(fd);
  fs::remove(inFlight);
  EXPECT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(second.code, 0) << second.err;
  // Frames and timing.json; no run record, no temporary.
  EXPECT_THAT(differences(contents(out), ref), ::testing::IsEmpty());
}

TEST_F(OutputDir, PlantedSymlinksAreNeverFollowed) {
  const fs::path out = folder("links");
  const fs::path outside = folder("outside");
  fs::create_directories(out);
  fs::create_directories(outside);
  std::ofstream(outside / "precious.png") << "the user's file";
  // The temporaries' names of earlier versions: a run followed them.
  fs::create_symlink(outside / "precious.png", out / "frame_00002.png.tmp");
  fs::create_symlink(outside / "created.png", out / "frame_00003.png.tmp");
  const RunResult r = faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --frames 1-3");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readBytes(outside / "precious.png"), "the user's file");
  EXPECT_FALSE(fs::exists(fs::symlink_status(outside / "created.png")));
  for (const char* name : {"frame_00001.png", "frame_00002.png", "frame_00003.png"}) {
    EXPECT_TRUE(readBytes(out / name) == reference().at(name)) << name;
  }

  // A link under a frame's name is not a finished frame; --resume refuses it, touching nothing.
  fs::remove(out / "frame_00002.png");
  fs::create_symlink(outside / "precious.png", out / "frame_00002.png");
  const auto before = contents(out);
  const RunResult resumed =
      faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --resume");
  EXPECT_EQ(resumed.code, 1) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("frame_00002.png is a symbolic link, not faceanim's"));
  EXPECT_THAT(differences(contents(out), before), ::testing::IsEmpty());
  EXPECT_EQ(readBytes(outside / "precious.png"), "the user's file");
  fs::remove(out / "frame_00002.png");
  fs::create_symlink(outside / "dangling.png", out / "frame_00002.png");
  EXPECT_EQ(faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --resume").code, 1);
  EXPECT_FALSE(fs::exists(fs::symlink_status(outside / "dangling.png")));
}

TEST_F(OutputDir, OverwriteRefusesAFolderInTheWayBeforeDeletingAnything) {
  const fs::path out = folder("overwrite");
  ASSERT_EQ(faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --frames 1-3").code, 0);
  fs::create_directories(out / "frame_00004.png");
  const auto before = contents(out);
  const RunResult r = faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --overwrite");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("frame_00004.png is a folder, not faceanim's, in the way"));
  EXPECT_THAT(differences(contents(out), before), ::testing::IsEmpty());
}

TEST_F(OutputDir, AnEmptyFrameRangeIsRefused) {
  const fs::path out = folder("empty_range");
  const RunResult r = faceanim("say " + kPaper + " -o " + out.string() + kSmall + " --frames ''");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--frames \"\": expected A-B"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
