// The recorded voice measured (docs/audio.md, "Measured alignment"): espeak-ng renditions
// with another voice, rate and pitch than the reference stand in for recordings whose
// letter times are known; alignRecording must find them.

#include "audio/voice_file.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "core/error.h"
#include "text/script.h"

namespace faceanim::audio {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const anim::TimingModel& timing() {
  static const anim::TimingModel t =
      anim::LetterDatabase::load(anim::defaultLettersPath(), anim::standardRig()).timing();
  return t;
}

text::Script load(const fs::path& path) {
  core::Diagnostics diags;
  const anim::ExpressionDatabase db =
      anim::ExpressionDatabase::load(anim::ExpressionDatabase::defaultPath());
  text::Script s = text::loadScript(path, db.catalogue(), diags);
  EXPECT_FALSE(diags.hasErrors());
  return s;
}

text::Script parse(const std::string& s) {
  core::Diagnostics diags;
  text::Script script = text::parseScript("t.txt", s, text::ExpressionCatalogue{}, diags);
  EXPECT_FALSE(diags.hasErrors());
  return script;
}

std::vector<float> toFloat(const std::vector<std::int16_t>& s) {
  std::vector<float> f(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) f[i] = static_cast<float>(s[i]) / 32768.0f;
  return f;
}

struct Errors {
  double medianMs = 0.0;
  double p95Ms = 0.0;
  double maxMs = 0.0;
  std::optional<std::size_t> worst;
  double worstCost = 0.0;
  double meanDistance = 0.0;
};

/// The reference (voice tr, rate 1) aligned with a "recording" said with `voice`: every
/// letter onset's error against the recording's own letter times.
Errors measure(const text::Script& script, const VoiceOptions& voice) {
  const Speech reference = synthesize(script, timing());
  const Speech recording = synthesize(script, timing(), voice);
  const RecordingAlignment a =
      alignRecording(toFloat(reference.samples), reference.sampleRate, reference.letters,
                     spokenText(script).words, toFloat(recording.samples), recording.sampleRate);
  EXPECT_EQ(a.letters.size(), recording.letters.size());
  std::vector<double> ms;
  for (std::size_t i = 0; i < a.letters.size(); ++i)
    ms.push_back(1000.0 * std::abs(a.letters[i].startSec - recording.letters[i].startSec));
  std::sort(ms.begin(), ms.end());
  Errors e;
  e.medianMs = ms[ms.size() / 2];
  e.p95Ms =
      ms[std::min(ms.size() - 1,
                  static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(ms.size()))) - 1)];
  e.maxMs = ms.back();
  e.worst = worstWord(a);
  e.worstCost = *std::max_element(a.wordCost.begin(), a.wordCost.end());
  e.meanDistance = a.meanDistance;
  std::cout << fmt::format(
      "{} letters, {} at {:.0f} wpm, pitch {}: median {:.1f} ms, p95 {:.1f} ms, max {:.1f} ms; "
      "worst word {:.2f}, mean distance {:.2f}\n",
      ms.size(), voice.voice, 175.0 * voice.rate, voice.pitch, e.medianMs, e.p95Ms, e.maxMs,
      e.worstCost, e.meanDistance);
  return e;
}

// The release build measures the whole paragraph; the sanitizer build, slower, a part.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

text::Script paragraph() {
  if (kSanitized)
    return parse("Dün akşam kapının önünde küçük bir kedi buldum. Çok üşümüştü ve açtı.");
  return load("examples/paragraph.txt");
}

const VoiceOptions kFemaleSlow{"tr+f3", 140.0 / 175.0, 70};
const VoiceOptions kMaleFast{"tr+m3", 220.0 / 175.0, 30};

TEST(RecordedVoice, PaperExampleFemaleSlow) {
  const Errors e = measure(load("examples/paper.txt"), kFemaleSlow);
  EXPECT_LE(e.medianMs, 15.0);
  EXPECT_LE(e.p95Ms, 40.0);
  EXPECT_FALSE(e.worst.has_value()) << "word " << *e.worst;
}

TEST(RecordedVoice, PaperExampleMaleFast) {
  const Errors e = measure(load("examples/paper.txt"), kMaleFast);
  EXPECT_LE(e.medianMs, 15.0);
  EXPECT_LE(e.p95Ms, 40.0);
  EXPECT_FALSE(e.worst.has_value()) << "word " << *e.worst;
}

TEST(RecordedVoice, ParagraphFemaleSlow) {
  const Errors e = measure(paragraph(), kFemaleSlow);
  EXPECT_LE(e.medianMs, 15.0);
  EXPECT_LE(e.p95Ms, 40.0);
  EXPECT_FALSE(e.worst.has_value()) << "word " << *e.worst;
}

TEST(RecordedVoice, ParagraphMaleFast) {
  const Errors e = measure(paragraph(), kMaleFast);
  EXPECT_LE(e.medianMs, 15.0);
  EXPECT_LE(e.p95Ms, 40.0);
  EXPECT_FALSE(e.worst.has_value()) << "word " << *e.worst;
}

TEST(RecordedVoice, AnotherTextNamesTheWordThatDoesNotFit) {
  // The recording says another middle sentence than the text.
  const text::Script text =
      parse("Merhaba, nasılsın? Bugün hava çok güzel. Yarın denize gideceğiz.");
  const text::Script said =
      parse("Merhaba, nasılsın? Kitabımı okulda unuttum. Yarın denize gideceğiz.");
  const Speech reference = synthesize(text, timing());
  const Speech recording = synthesize(said, timing(), kFemaleSlow);
  const SpokenText spoken = spokenText(text);
  const RecordingAlignment a =
      alignRecording(toFloat(reference.samples), reference.sampleRate, reference.letters,
                     spoken.words, toFloat(recording.samples), recording.sampleRate);
  const std::optional<std::size_t> w = worstWord(a);
  ASSERT_TRUE(w.has_value());
  EXPECT_LT(a.meanDistance, kMismatchDistance);  // most of it fits
  EXPECT_GE(*w, 2u);                             // bugün hava çok güzel
  EXPECT_LE(*w, 5u);
}

fs::path tempDir(const std::string& test) {
  const fs::path d =
      fs::temp_directory_path() / fmt::format("faceanim_voice_file_{}_{}", ::getpid(), test);
  fs::create_directories(d);
  return d;
}

/// Writes `mono` as a `channels`-channel file at `rate` (each channel the same, the
/// second at half level).
void writeFile(const fs::path& p, const std::vector<std::int16_t>& mono, int rate, int channels) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  std::vector<std::int16_t> frames;
  for (std::int16_t s : mono)
    for (int c = 0; c < channels; ++c)
      frames.push_back(static_cast<std::int16_t>(c == 0 ? s : s / 2));
  sf_writef_short(f, frames.data(), static_cast<sf_count_t>(mono.size()));
  sf_close(f);
}

TEST(RecordedVoice, AStereoFileAt22kHzIsReadAndAligned) {
  const fs::path dir = tempDir("stereo");
  const text::Script script = parse("Merhaba, nasılsın? Bugün hava çok güzel.");
  const Speech said = synthesize(script, timing(), kMaleFast);
  ASSERT_EQ(said.sampleRate, 22050);
  writeFile(dir / "rec.wav", said.samples, said.sampleRate, 2);
  const Recording r = readRecording(dir / "rec.wav");
  EXPECT_EQ(r.channels, 2);
  EXPECT_EQ(r.sampleRate, 22050);
  EXPECT_EQ(r.frameCount(), said.samples.size());
  core::Diagnostics warnings;
  const Speech s = speechFromRecording(script, timing(), dir / "rec.wav", warnings);
  EXPECT_EQ(warnings.warningCount(), 0) << warnings.all().front().message;
  EXPECT_EQ(s.channels, 2);
  EXPECT_EQ(s.sampleRate, 22050);
  EXPECT_EQ(s.samples.size(), 2 * said.samples.size());
  EXPECT_NEAR(s.samples[2 * 1000], said.samples[1000], 1);
  ASSERT_EQ(s.letters.size(), said.letters.size());
  std::vector<double> ms;
  for (std::size_t i = 0; i < s.letters.size(); ++i)
    ms.push_back(1000.0 * std::abs(s.letters[i].startSec - said.letters[i].startSec));
  std::sort(ms.begin(), ms.end());
  EXPECT_LE(ms[ms.size() / 2], 15.0);
  fs::remove_all(dir);
}

TEST(RecordedVoice, AFileLibsndfileCannotReadIsAnIoErrorWithThePath) {
  const fs::path dir = tempDir("unreadable");
  { std::ofstream(dir / "notes.wav") << "not a sound file"; }
  try {
    readRecording(dir / "notes.wav");
    FAIL() << "no error";
  } catch (const core::IoError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("cannot read the recording " + (dir / "notes.wav").string() + ": "));
    EXPECT_EQ(e.path(), dir / "notes.wav");
    EXPECT_FALSE(e.reason().empty());
  }
  EXPECT_THROW(readRecording(dir / "missing.wav"), core::IoError);
  fs::remove_all(dir);
}

TEST(RecordedVoice, AWhollyDifferentTextWarnsNamingAWord) {
  const fs::path dir = tempDir("other_text");
  const text::Script text = parse("Merhaba, nasılsın? Yeni araban nasıl?");
  const Speech said =
      synthesize(parse("Dün akşam kapının önünde küçük bir kedi buldum."), timing(), kMaleFast);
  writeFile(dir / "other.wav", said.samples, said.sampleRate, 1);
  core::Diagnostics warnings;
  speechFromRecording(text, timing(), dir / "other.wav", warnings);
  ASSERT_EQ(warnings.warningCount(), 1);
  const core::Diagnostic& d = warnings.all().front();
  EXPECT_EQ(d.loc.file, "t.txt");
  EXPECT_EQ(d.loc.line, 1);
  EXPECT_GE(d.loc.column, 1);
  EXPECT_THAT(d.message, HasSubstr("does not seem to say this text"));
  EXPECT_THAT(d.message,
              testing::ContainsRegex("\"(merhaba|nasılsın|yeni|araban|nasıl)\" fits worst"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faceanim::audio
