// End-to-end tests of `plan --voice-file` and `say --voice-file` (docs/audio.md, "A
// recorded voice"): a "recording" made by `say --audio` with another voice times the
// mouth as that voice's own timing does; speech.wav keeps the recording's rate and
// channels; a file libsndfile cannot read and a recording of another text are reported.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using e2e::faceanim;
using e2e::kSource;
using CliRun = e2e::Run;
const auto& slurp = e2e::readBytes;

/// A folder of this test's own (pid and test name).
fs::path tempDir() {
  return e2e::testDir("faceanim_voice_e2e");
}

/// `say --audio --voice VOICE` of `input`: its speech.wav, a recording whose letter times
/// plan --audio --voice VOICE knows.
fs::path recordingOf(const std::string& input, const std::string& voice, const fs::path& dir) {
  const CliRun r =
      faceanim("say " + input + " -o '" + (dir / "rec").string() + "' --audio --voice " + voice +
                   " --frames 1-1 --size 16x12 --spp 1 --quiet",
               dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return dir / "rec" / "speech.wav";
}

/// The letter keyframes' times of `plan ARGS --json`.
std::vector<double> letterTimes(const CliRun& r) {
  std::vector<double> t;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& k : j["keyframes"])
    if (k["kind"] == "letter" && !k.value("hold", false)) t.push_back(k["time_s"].get<double>());
  return t;
}

TEST(VoiceFileE2e, PlanTimesTheLettersAsTheRecordedVoiceSaysThem) {
  const fs::path dir = tempDir();
  const fs::path rec = recordingOf("examples/paper.txt", "tr+f3", dir);
  const CliRun truth = faceanim("plan examples/paper.txt --json --audio --voice tr+f3", dir);
  const CliRun aligned =
      faceanim("plan examples/paper.txt --json --voice-file '" + rec.string() + "'", dir);
  ASSERT_EQ(aligned.code, 0) << aligned.err;
  EXPECT_THAT(aligned.err, ::testing::Not(HasSubstr("does not seem to say")));
  const std::vector<double> a = letterTimes(aligned), b = letterTimes(truth);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 20u);
  // speech.wav starts with the 0.2 s lead-in, which the plan's timeline adds again.
  std::vector<double> ms;
  for (std::size_t i = 0; i < a.size(); ++i) ms.push_back(1000.0 * std::abs(a[i] - (b[i] + 0.2)));
  std::sort(ms.begin(), ms.end());
  EXPECT_LE(ms[ms.size() / 2], 15.0);
  EXPECT_LE(ms[ms.size() * 95 / 100], 40.0);
  fs::remove_all(dir);
}

TEST(VoiceFileE2e, SayCopiesAStereo22kHzRecordingPaddedToTheFrames) {
  const fs::path dir = tempDir();
  const fs::path mono = recordingOf("examples/paper.txt", "tr+m3", dir);
  // The mono file as two channels (the second at half level).
  SF_INFO in{};
  SNDFILE* f = sf_open(mono.c_str(), SFM_READ, &in);
  ASSERT_NE(f, nullptr);
  std::vector<short> s(static_cast<std::size_t>(in.frames));
  sf_readf_short(f, s.data(), in.frames);
  sf_close(f);
  ASSERT_EQ(in.samplerate, 22050);
  std::vector<short> st;
  for (short v : s) {
    st.push_back(v);
    st.push_back(static_cast<short>(v / 2));
  }
  SF_INFO out{};
  out.samplerate = 22050;
  out.channels = 2;
  out.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  const fs::path stereo = dir / "stereo.wav";
  f = sf_open(stereo.c_str(), SFM_WRITE, &out);
  ASSERT_NE(f, nullptr);
  sf_writef_short(f, st.data(), in.frames);
  sf_close(f);

  const fs::path outDir = dir / "out";
  const CliRun r = faceanim("say examples/paper.txt -o '" + outDir.string() + "' --voice-file '" +
                                stereo.string() + "' --frames 1-2 --size 16x12 --spp 1 --quiet",
                            dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json timing = nlohmann::json::parse(slurp(outDir / "timing.json"));
  const int frames = timing["settings"]["frame_count"];
  EXPECT_EQ(timing["audio"]["channels"], 2);
  EXPECT_EQ(timing["audio"]["sample_rate"], 22050);
  SF_INFO got{};
  f = sf_open((outDir / "speech.wav").c_str(), SFM_READ, &got);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(got.channels, 2);
  EXPECT_EQ(got.samplerate, 22050);
  EXPECT_EQ(got.frames, std::llround(frames / 25.0 * 22050));
  // The recording follows the 0.2 s lead-in, both channels as given.
  std::vector<short> back(static_cast<std::size_t>(got.frames) * 2);
  sf_readf_short(f, back.data(), got.frames);
  sf_close(f);
  const std::size_t lead = static_cast<std::size_t>(std::lround(0.2 * 22050));
  for (std::size_t i = 5000; i < 5100; ++i) {
    EXPECT_EQ(back[2 * (lead + i)], s[i]);
    EXPECT_EQ(back[2 * (lead + i) + 1], static_cast<short>(s[i] / 2));
  }
  fs::remove_all(dir);
}

TEST(VoiceFileE2e, AFileLibsndfileCannotReadExits2WithThePath) {
  const fs::path dir = tempDir();
  std::ofstream(dir / "notes.wav") << "not a sound file\n";
  const CliRun r =
      faceanim("plan examples/paper.txt --voice-file '" + (dir / "notes.wav").string() + "'", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot read the recording " + (dir / "notes.wav").string() + ": "));
  const CliRun say = faceanim("say examples/paper.txt -o '" + (dir / "out").string() +
                                  "' --voice-file '" + (dir / "missing.wav").string() + "' --quiet",
                              dir);
  EXPECT_EQ(say.code, 2);
  EXPECT_THAT(say.err, HasSubstr("missing.wav"));
  EXPECT_FALSE(fs::exists(dir / "out" / "timing.json"));
  fs::remove_all(dir);
}

TEST(VoiceFileE2e, VoiceFileAndAudioExcludeEachOther) {
  const fs::path dir = tempDir();
  const CliRun r = faceanim("plan examples/paper.txt --audio --voice-file x.wav", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("--voice-file and --audio exclude each other"));
  const CliRun say = faceanim(
      "say examples/paper.txt -o '" + (dir / "out").string() + "' --audio --voice-file x.wav", dir);
  EXPECT_EQ(say.code, 1);
  EXPECT_THAT(say.err, HasSubstr("--voice-file and --audio exclude each other"));
  fs::remove_all(dir);
}

TEST(VoiceFileE2e, ARecordingOfAnotherTextWarnsAtAWord) {
  const fs::path dir = tempDir();
  const fs::path rec = recordingOf("examples/paper.txt", "tr", dir);
  std::ofstream(dir / "other.txt") << "Dün akşam kapının önünde\nküçük bir kedi buldum.\n";
  const CliRun r = faceanim(
      "plan '" + (dir / "other.txt").string() + "' --voice-file '" + rec.string() + "'", dir);
  EXPECT_EQ(r.code, 0) << r.err;  // a warning, not an error
  EXPECT_THAT(r.err, testing::ContainsRegex(
                         "other.txt:[12]:[0-9]+: warning: the recording .* does not seem to say"));
  EXPECT_THAT(r.err,
              testing::ContainsRegex("\"(dün|akşam|kapının|önünde|küçük|bir|kedi|buldum)\""));
  fs::remove_all(dir);
}

}  // namespace
