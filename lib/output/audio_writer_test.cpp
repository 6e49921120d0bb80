#include "output/audio_writer.h"

#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <filesystem>

#include "core/error.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

TEST(AudioWriter, WritesMonoPcmWithTheLeadInFirst) {
  const fs::path dir = fs::temp_directory_path() / ("faceanim_wav_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::int16_t> samples{100, -200, 300, 32767, -32768};
  writeWav(dir / "speech.wav", samples, 8000, 0.5);
  SF_INFO info{};
  SNDFILE* f = sf_open((dir / "speech.wav").c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(info.samplerate, 8000);
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.format, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  ASSERT_EQ(info.frames, 4000 + 5);
  std::vector<std::int16_t> back(static_cast<std::size_t>(info.frames));
  EXPECT_EQ(sf_read_short(f, back.data(), info.frames), info.frames);
  sf_close(f);
  EXPECT_EQ(back[0], 0);
  EXPECT_EQ(back[3999], 0);
  EXPECT_EQ(std::vector<std::int16_t>(back.begin() + 4000, back.end()), samples);
  // Only the file itself is left: the temporary was renamed.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

/// The samples of a WAV file (libsndfile's frames), or -1 when it cannot be read.
sf_count_t wavFrames(const fs::path& path) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr) return -1;
  sf_close(f);
  return info.frames;
}

TEST(AudioWriter, ALengthPadsWithSilenceOrLeavesTheRestOut) {
  const fs::path dir = fs::temp_directory_path() / ("faceanim_wav_len_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::int16_t> samples(1000, 7);
  writeWav(dir / "long.wav", samples, 8000, 0.5, 6000);  // 4000 + 1000, padded to 6000
  EXPECT_EQ(wavFrames(dir / "long.wav"), 6000);
  writeWav(dir / "short.wav", samples, 8000, 0.5, 4500);  // the last 500 samples left out
  EXPECT_EQ(wavFrames(dir / "short.wav"), 4500);
  fs::remove_all(dir);
}

TEST(AudioWriter, FramesGiveTheirDurationInSamples) {
  EXPECT_EQ(samplesForFrames(489, 25.0, 22050), 431298u);    // 19.56 s
  EXPECT_EQ(samplesForFrames(100, 30.0, 22050), 73500u);     // 3.333… s
  EXPECT_EQ(samplesForFrames(1, 24.0, 22050), 919u);         // 918.75 rounds up
  EXPECT_EQ(samplesForFrames(7, 29.97, 48000), 11211u);      // 11211.2
}

TEST(AudioWriter, AnUnwritableFolderIsAnIoError) {
  EXPECT_THROW(writeWav("/nonexistent-folder/speech.wav", {1, 2}, 8000), core::IoError);
}

}  // namespace
}  // namespace faceanim::output
