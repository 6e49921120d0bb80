#include "output/frame_dir.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>

#include "core/error.h"
#include "core/file_io.h"
#include "output/sidecar.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("faceanim_frame_dir_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void touch(const std::string& name, const std::string& text = "x") {
    fs::create_directories(dir_);
    std::ofstream(dir_ / name) << text;
  }
  std::string message(ExistingOutput policy, const nlohmann::json& settings, int count) {
    try {
      prepareOutputDir(dir_, policy, settings, count);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return {};
  }
  fs::path dir_;
};

TEST(FrameNames, OnlyOurPattern) {
  EXPECT_EQ(frameIndexOf("frame_00001.png"), 1);
  EXPECT_EQ(frameIndexOf("frame_123456.exr"), 123456);
  EXPECT_EQ(frameIndexOf("frame_0001.png"), -1);
  EXPECT_EQ(frameIndexOf("frame_00001.jpg"), -1);
  EXPECT_EQ(frameIndexOf("frame_0000a.png"), -1);
  EXPECT_EQ(frameIndexOf("myframe_00001.png"), -1);
  EXPECT_TRUE(isOurTempFileName(".frame_00001.png.1234.tmp"));
  EXPECT_TRUE(isOurTempFileName(".timing.json.99.tmp"));
  // What core::temporaryPathFor names them, the run record's with two dots.
  EXPECT_TRUE(isOurTempFileName(core::temporaryPathFor("d/frame_00001.png").filename().string()));
  EXPECT_TRUE(isOurTempFileName(core::temporaryPathFor("d/timing.json").filename().string()));
  EXPECT_TRUE(isOurTempFileName(
      core::temporaryPathFor(fs::path("d") / kRunRecordName).filename().string()));
  EXPECT_TRUE(isOurTempFileName(core::temporaryPathFor("d/speech.wav").filename().string()));
  EXPECT_TRUE(isOurTempFileName("..faceanim-run.json.99.tmp"));
  EXPECT_FALSE(isOurTempFileName(".faceanim-run.json.99.tmp"));
  EXPECT_FALSE(isOurTempFileName(".timing.jsonx.99.tmp"));
  EXPECT_TRUE(isOurTempFileName(".speech.wav.99.tmp"));
  EXPECT_FALSE(isOurTempFileName(".speech.mp3.99.tmp"));
  EXPECT_FALSE(isOurTempFileName(".notes.tmp"));
  EXPECT_TRUE(isOurTempFileName("frame_00001.png.tmp"));
  EXPECT_FALSE(isOurTempFileName("frame_1.png.tmp"));
  EXPECT_FALSE(isOurTempFileName("notes.png.tmp"));
}

TEST_F(TempDir, CreatesAMissingFolderAndRecordsTheRun) {
  const nlohmann::json settings = {{"fps", 25}};
  EXPECT_TRUE(prepareOutputDir(dir_ / "sub", ExistingOutput::kRefuse, settings, 10).empty());
  EXPECT_TRUE(fs::is_directory(dir_ / "sub"));
  auto rec = readJson(dir_ / "sub" / std::string(kRunRecordName));
  ASSERT_TRUE(rec);
  EXPECT_EQ((*rec)["settings"], settings);
}

TEST_F(TempDir, RefusesAnEarlierRunAndTouchesNothing) {
  touch("frame_00001.png");
  touch("frame_00002.png");
  touch("notes.txt");
  EXPECT_THAT(message(ExistingOutput::kRefuse, {}, 10),
              HasSubstr("holds 2 frames of an earlier run (frame_00001.png …); use --overwrite"));
  EXPECT_TRUE(fs::exists(dir_ / "frame_00001.png"));
  EXPECT_FALSE(fs::exists(dir_ / std::string(kRunRecordName)));
}

TEST_F(TempDir, ASpeechWavAloneIsNeverOverwrittenUnasked) {
  touch("speech.wav", "the user's own recording");
  EXPECT_THAT(message(ExistingOutput::kRefuse, {}, 10), HasSubstr("use --overwrite"));
  EXPECT_TRUE(fs::exists(dir_ / "speech.wav"));
}

TEST_F(TempDir, ForeignFilesAloneAreNotAnEarlierRun) {
  touch("notes.txt");
  touch("frame_1.png");
  EXPECT_EQ(message(ExistingOutput::kRefuse, {}, 10), "");
}

TEST_F(TempDir, OverwriteRemovesOnlyOurFiles) {
  touch("frame_00001.png");
  touch("frame_00007.exr");
  touch("timing.json", "{}");
  touch(".frame_00003.png.77.tmp");
  touch("speech.wav");
  touch("speech.mp3");
  touch("notes.txt");
  touch("frame_1.png");
  touch("frame_00001.jpg");
  fs::create_directories(dir_ /
                         "frame_00011.png");  // a folder is never ours (beyond this run's frames)
  EXPECT_EQ(message(ExistingOutput::kOverwrite, {{"a", 1}}, 10), "");
  EXPECT_FALSE(fs::exists(dir_ / "frame_00001.png"));
  EXPECT_FALSE(fs::exists(dir_ / "frame_00007.exr"));
  EXPECT_FALSE(fs::exists(dir_ / "timing.json"));
  EXPECT_FALSE(fs::exists(dir_ / ".frame_00003.png.77.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "speech.wav"));
  EXPECT_TRUE(fs::exists(dir_ / "speech.mp3"));
  EXPECT_TRUE(fs::exists(dir_ / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "frame_1.png"));
  EXPECT_TRUE(fs::exists(dir_ / "frame_00001.jpg"));
  EXPECT_TRUE(fs::is_directory(dir_ / "frame_00011.png"));
}

TEST_F(TempDir, OverwriteChecksEverythingBeforeDeletingAnything) {
  touch("frame_00001.png");
  touch("timing.json", "{}");
  fs::create_directories(dir_ / "frame_00002.png");  // rendering frame 2 would fail on it
  EXPECT_THAT(
      message(ExistingOutput::kOverwrite, {{"a", 1}}, 10),
      HasSubstr(
          "frame_00002.png is a folder, not faceanim's, in the way of a file this run writes"));
  EXPECT_TRUE(fs::exists(dir_ / "frame_00001.png"));
  EXPECT_TRUE(fs::exists(dir_ / "timing.json"));
  EXPECT_FALSE(fs::exists(dir_ / std::string(kRunRecordName)));
}

TEST_F(TempDir, ASymlinkIsNeverAFrame) {
  const nlohmann::json settings = {{"fps", 25}};
  prepareOutputDir(dir_, ExistingOutput::kRefuse, settings, 5);
  touch("frame_00001.png");
  const fs::path outside = dir_.string() + "_outside.png";
  std::ofstream(outside) << "the user's picture";
  fs::create_symlink(outside, dir_ / "frame_00002.png");
  fs::create_symlink(dir_ / "nowhere.png", dir_ / "frame_00003.png");  // dangling
  const std::string m = message(ExistingOutput::kResume, settings, 5);
  fs::remove(outside);
  EXPECT_THAT(m, HasSubstr("frame_00002.png is a symbolic link, not faceanim's"));
  fs::remove(dir_ / "frame_00002.png");
  EXPECT_THAT(message(ExistingOutput::kResume, settings, 5),
              HasSubstr("frame_00003.png is a symbolic link"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "frame_00003.png"));
  EXPECT_FALSE(fs::exists(dir_ / "nowhere.png"));
}

TEST_F(TempDir, ResumeRendersAgainTheFramesThatAreNotComplete) {
  const nlohmann::json settings = {{"fps", 25}};
  prepareOutputDir(dir_, ExistingOutput::kRefuse, settings, 5);
  touch("frame_00001.png", "complete");
  touch("frame_00002.png", "");
  touch("frame_00004.png", "cut short");
  const auto complete = [](const fs::path& p) {
    std::ifstream in(p);
    std::string text;
    std::getline(in, text);
    return text == "complete";
  };
  EXPECT_EQ(prepareOutputDir(dir_, ExistingOutput::kResume, settings, 5, complete),
            (std::set<int>{1}));
}

TEST_F(TempDir, OnlyStaleTemporariesAreRemoved) {
  const nlohmann::json settings = {{"fps", 25}};
  prepareOutputDir(dir_, ExistingOutput::kRefuse, settings, 5);
  touch(".frame_00001.png.1-dead.tmp");                  // a dead run's
  touch(std::string("..faceanim-run.json.1-dead.tmp"));  // the run record's, once never removed
  touch("frame_00002.png.tmp");                          // an earlier version's
  touch(".frame_00003.png.2-live.tmp");                  // a live run's: locked
  const int fd = ::open((dir_ / ".frame_00003.png.2-live.tmp").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  prepareOutputDir(dir_, ExistingOutput::kResume, settings, 5);
  EXPECT_FALSE(fs::exists(dir_ / ".frame_00001.png.1-dead.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "..faceanim-run.json.1-dead.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "frame_00002.png.tmp"));
  EXPECT_TRUE(fs::exists(dir_ / ".frame_00003.png.2-live.tmp"));
  removeOurTempFiles(dir_);
  EXPECT_TRUE(fs::exists(dir_ / ".frame_00003.png.2-live.tmp"));
  ::close(fd);
  removeOurTempFiles(dir_);
  EXPECT_FALSE(fs::exists(dir_ / ".frame_00003.png.2-live.tmp"));
}

TEST_F(TempDir, ResumeSkipsExistingFramesWhenTheSettingsMatch) {
  const nlohmann::json settings = {{"fps", 25}, {"size", "64x48"}};
  prepareOutputDir(dir_, ExistingOutput::kRefuse, settings, 5);
  touch("frame_00001.png");
  touch("frame_00003.png");
  touch(".frame_00004.png.5.tmp");
  EXPECT_EQ(prepareOutputDir(dir_, ExistingOutput::kResume, settings, 5), (std::set<int>{1, 3}));
  EXPECT_FALSE(fs::exists(dir_ / ".frame_00004.png.5.tmp"));
}

TEST_F(TempDir, ResumeRefusesOtherSettingsAndNamesThem) {
  prepareOutputDir(dir_, ExistingOutput::kRefuse, {{"fps", 25}, {"size", "64x48"}}, 5);
  touch("frame_00001.png");
  EXPECT_THAT(message(ExistingOutput::kResume, {{"fps", 30}, {"size", "64x48"}}, 5),
              HasSubstr("other settings; use --overwrite to start again, or repeat the earlier options:\n"
                        "  fps: was 25, now 30"));
}

TEST_F(TempDir, ResumeReadsACompleteRunsSidecar) {
  Sidecar s;
  s.settings = {{"fps", 25}};
  fs::create_directories(dir_);
  writeSidecar(dir_ / "timing.json", anim::SpeechTrack{}, s);
  touch("frame_00002.png");
  EXPECT_EQ(prepareOutputDir(dir_, ExistingOutput::kResume, {{"fps", 25}}, 2), (std::set<int>{2}));
  EXPECT_THAT(message(ExistingOutput::kResume, {{"fps", 25}}, 1), HasSubstr("frame_00002.png is not a frame of this run"));
}

TEST_F(TempDir, ResumeWithoutARecordRefuses) {
  touch("frame_00001.png");
  EXPECT_THAT(message(ExistingOutput::kResume, {}, 5), HasSubstr("cannot resume: the folder holds no readable record"));
}

TEST_F(TempDir, SidecarSchema) {
  anim::SpeechTrack track;
  track.fps = 25;
  track.durationSec = 0.08;
  anim::SpeechFrame f;
  f.timeSec = 0.04;
  f.letter = "m";
  f.kind = "letter";
  f.shape = "closed";
  f.source = "1:13";
  f.keyframe = true;
  f.fraction = 1.0;
  f.expressions = {{"SMILE", 3.0}};
  f.state.jawDeg = 1.6f;
  f.state.tongue = {0.25f, 0.5f};
  track.frames = {f, f};
  Sidecar s;
  s.format = ImageFormat::kPng;
  fs::create_directories(dir_);
  writeSidecar(dir_ / "timing.json", track, s);
  auto doc = readJson(dir_ / "timing.json");
  ASSERT_TRUE(doc);
  EXPECT_EQ((*doc)["version"], kSidecarVersion);
  EXPECT_EQ((*doc)["fps"], 25.0);
  EXPECT_EQ((*doc)["frame_count"], 2);
  EXPECT_DOUBLE_EQ((*doc)["duration_s"].get<double>(), 0.08);
  const auto& j = (*doc)["frames"][0];
  EXPECT_EQ(j["index"], 1);
  EXPECT_EQ(j["file"], "frame_00001.png");
  EXPECT_DOUBLE_EQ(j["time_s"].get<double>(), 0.04);
  EXPECT_EQ(j["letter"], "m");
  EXPECT_EQ(j["source"], "1:13");
  EXPECT_EQ(j["keyframe"], true);
  EXPECT_DOUBLE_EQ(j["expressions"]["SMILE"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["jaw_deg"].get<double>(), 1.6);
  EXPECT_DOUBLE_EQ(j["tongue"]["tip"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["tongue"]["back"].get<double>(), 0.5);
  // Written through a temporary file: nothing else is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(TempDir, SidecarHasTheBlinkGazeAndHead) {
  anim::SpeechTrack track;
  anim::SpeechFrame f;
  f.blink = 0.4567f;
  f.state.gazeDeg = {3.25f, -1.5f};
  f.state.headDeg = {1.0f, -2.0f, 0.5f};
  track.frames = {f};
  const nlohmann::json j = toJson(track, Sidecar{})["frames"][0];
  EXPECT_DOUBLE_EQ(j["blink"].get<double>(), 0.457);
  EXPECT_EQ(j["gaze"], (nlohmann::json{{"yaw_deg", 3.25}, {"pitch_deg", -1.5}}));
  EXPECT_EQ(j["head"], (nlohmann::json{{"yaw_deg", 1.0}, {"pitch_deg", -2.0}, {"roll_deg", 0.5}}));
}

}  // namespace
}  // namespace faceanim::output
