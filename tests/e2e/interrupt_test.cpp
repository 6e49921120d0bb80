// Ctrl-C during a heavy frame, end to end: `say` stops between tiles instead of finishing
// the frame in flight, a second signal ends it at once, and no file is ever left under a
// final name (cli/interrupt.h, render::Renderer::render's cancel check).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kBin = FACEANIM_BIN;
const fs::path kSource = FACEANIM_SOURCE_ROOT;

// One frame at 2048×2048 and 256 samples per pixel: about 45 s of tracing on the 2-core
// machine of docs/performance.md, while a 16×16 tile takes milliseconds. A run that waits
// for the frame in flight cannot exit within kExitWithin.
const std::string kHeavy = " --frames 1-1 --size 2048x2048 --spp 256 --threads 2";
constexpr std::chrono::seconds kExitWithin{4};

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    base_ = fs::temp_directory_path() /
            ("faceanim_interrupt_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(base_);
    fs::create_directories(base_);
    out_ = base_ / "out";
    err_ = base_ / "stderr.txt";
  }
  void TearDown() override {
    if (pid_ > 0) {  // still running after a failed assertion
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    fs::remove_all(base_);
  }

  /// Starts `say` on the paper's example into out_ (not --quiet: its stage lines go to
  /// err_) and waits until it says it is rendering, i.e. the signal handlers are set.
  void startAndWaitForRendering() {
    const std::string cmd = "exec " + kBin + " say " + (kSource / "examples/paper.txt").string() +
                            " -o " + out_.string() + kHeavy + " 2>" + err_.string();
    pid_ = ::fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const auto deadline = Clock::now() + std::chrono::seconds(120);
    while (readText(err_).find("rendering 1 of") == std::string::npos) {
      int status = 0;
      ASSERT_EQ(::waitpid(pid_, &status, WNOHANG), 0) << "say ended early: " << readText(err_);
      ASSERT_LT(Clock::now(), deadline) << "say never started rendering";
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // Into the frame: past the scene's build, tracing tiles.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }

  /// The exit status once the run has ended, or nullopt when it is still running after
  /// `within` (then it is killed).
  std::optional<int> waitForExit(std::chrono::seconds within) {
    const auto deadline = Clock::now() + within;
    for (;;) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return status;
      }
      if (Clock::now() > deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  /// Nothing under a final name: no frame, no timing.json, no speech.wav. Temporaries
  /// (hidden or ending in .tmp) and the run record may remain for --resume.
  void expectNoFinalFiles() {
    if (!fs::exists(out_)) return;
    for (const auto& e : fs::directory_iterator(out_)) {
      const std::string n = e.path().filename().string();
      const bool temporary = n.ends_with(".tmp") || n.starts_with(".");
      EXPECT_TRUE(temporary) << n << " left under a final name";
    }
  }

  fs::path base_, out_, err_;
  pid_t pid_ = -1;
};

TEST_F(Interrupt, CtrlCStopsBetweenTilesNotAfterTheFrame) {
  startAndWaitForRendering();
  ASSERT_EQ(::kill(pid_, SIGINT), 0);
  const std::optional<int> status = waitForExit(kExitWithin);
  ASSERT_TRUE(status) << "still rendering " << kExitWithin.count() << " s after Ctrl-C";
  ASSERT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 130);
  EXPECT_NE(readText(err_).find("interrupted"), std::string::npos) << readText(err_);
  expectNoFinalFiles();
  // The clean path removes its temporaries.
  for (const auto& e : fs::directory_iterator(out_))
    EXPECT_FALSE(e.path().filename().string().ends_with(".tmp")) << e.path();
}

TEST_F(Interrupt, SecondCtrlCExitsAtOnce) {
  startAndWaitForRendering();
  ASSERT_EQ(::kill(pid_, SIGINT), 0);
  // Two SIGINTs pending together merge into one; SIGTERM is a second signal of its own
  // kind. Then a second SIGINT as well, for a run still cleaning up.
  ASSERT_EQ(::kill(pid_, SIGTERM), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid_, SIGINT);
  const std::optional<int> status = waitForExit(kExitWithin);
  ASSERT_TRUE(status) << "still running " << kExitWithin.count() << " s after the second signal";
  // Exited with 130 (the handler's _exit, or the clean path if it won the race), or
  // killed by the second SIGINT once the handlers were restored: a shell reports 130.
  const int code = WIFEXITED(*status) ? WEXITSTATUS(*status) : 128 + WTERMSIG(*status);
  EXPECT_EQ(code, 130);
  expectNoFinalFiles();
}

}  // namespace
