#include "audio/speech_audio.h"

#include <gtest/gtest.h>

#include "anim/letters.h"
#include "core/error.h"
#include "text/test_catalogue.h"

namespace faceanim::audio {
namespace {

using Kind = VoiceEvent::Kind;

/// The bundled letter database's timing (a vowel 95 ms, a consonant 65, ğ 80).
const anim::TimingModel& timing() {
  static const anim::TimingModel t =
      anim::LetterDatabase::load(anim::defaultLettersPath(), anim::standardRig()).timing();
  return t;
}

text::Script parse(const std::string& s) {
  core::Diagnostics diags;
  text::Script script = text::parseScript("t.txt", s, text::testing::testCatalogue(), diags);
  EXPECT_FALSE(diags.hasErrors());
  return script;
}

TEST(SpokenText, LettersAsWordsPausesAsPunctuation) {
  const SpokenText t = spokenText(parse("\\b{SMILE 1}Merhaba, nasılsın? 12 kişi!"));
  EXPECT_EQ(t.utf8, "merhaba, nasılsın? on iki kişi! ");
  ASSERT_EQ(t.words.size(), 5u);
  EXPECT_EQ(t.words[1].charStart, 9u);  // code points, not bytes: "nasılsın" has a ı
  EXPECT_EQ(t.words[1].firstLetter, 7u);
  EXPECT_EQ(t.words[1].letterCount, 8u);
  EXPECT_EQ(t.words[2].charStart, 19u);
  EXPECT_EQ(t.letters.size(), 7u + 8u + 2u + 3u + 4u);
}

TEST(AlignLetters, OnePhonemePerLetterGivesEachLetterItsPhoneme) {
  const SpokenText t = spokenText(parse("ama, bu"));
  // "ama" at 0.0–0.3, a silence, "bu" from 0.5; espeak's text positions are 1-based.
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1},     {Kind::kPhoneme, 0.0, 0},
                                   {Kind::kPhoneme, 0.1, 0},  {Kind::kPhoneme, 0.15, 0},
                                   {Kind::kSilence, 0.3, 0},  {Kind::kWord, 0.5, 6},
                                   {Kind::kPhoneme, 0.5, 0},  {Kind::kPhoneme, 0.55, 0}};
  const auto spans = alignLetters(t, ev, 0.7, timing());
  ASSERT_EQ(spans.size(), 5u);
  EXPECT_DOUBLE_EQ(spans[0].startSec, 0.0);
  EXPECT_DOUBLE_EQ(spans[0].endSec, 0.1);
  EXPECT_DOUBLE_EQ(spans[1].startSec, 0.1);
  EXPECT_DOUBLE_EQ(spans[2].startSec, 0.15);
  EXPECT_DOUBLE_EQ(spans[2].endSec, 0.3);  // until the silence
  EXPECT_DOUBLE_EQ(spans[3].startSec, 0.5);
  EXPECT_DOUBLE_EQ(spans[4].startSec, 0.55);
  EXPECT_DOUBLE_EQ(spans[4].endSec, 0.7);  // until the end of the audio
}

TEST(AlignLetters, TheNextWordsEventDoesNotEndALastPhoneme) {
  // espeak-ng 1.51 on "kalem öğretmen": PHON m 320 ms, WORD 320 ms, PHON ö 378 ms.
  const SpokenText t = spokenText(parse("kalem öğretmen"));
  std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1}};
  for (double at : {0.0, 0.07, 0.14, 0.25, 0.32}) ev.push_back({Kind::kPhoneme, at, 0});
  ev.push_back({Kind::kWord, 0.32, 7});
  for (double at : {0.378, 0.45, 0.5, 0.6, 0.65, 0.72, 0.8}) ev.push_back({Kind::kPhoneme, at, 0});
  ev.push_back({Kind::kSilence, 0.9, 0});
  const auto spans = alignLetters(t, ev, 1.0, timing());
  ASSERT_EQ(spans.size(), 13u);
  EXPECT_DOUBLE_EQ(spans[4].startSec, 0.32);  // m
  EXPECT_DOUBLE_EQ(spans[4].endSec, 0.378);
  // "öğretmen": 7 phonemes for 8 letters, shared from its first phoneme on.
  EXPECT_DOUBLE_EQ(spans[5].startSec, 0.378);
  EXPECT_NEAR(spans[12].endSec, 0.9, 1e-12);
}

TEST(AlignLetters, OtherWordsShareTheirSpanByLetterDurations) {
  const SpokenText t = spokenText(parse("dağ"));
  // Two phonemes for three letters (ğ lengthens the vowel): 0.1–0.4 shared 65:95:80.
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.1, 1}, {Kind::kPhoneme, 0.1, 0}, {Kind::kPhoneme, 0.2, 0},
                                   {Kind::kSilence, 0.4, 0}};
  const auto spans = alignLetters(t, ev, 0.5, timing());
  ASSERT_EQ(spans.size(), 3u);
  const double total = 0.065 + 0.095 + 0.080;
  EXPECT_NEAR(spans[0].startSec, 0.1, 1e-12);
  EXPECT_NEAR(spans[0].endSec, 0.1 + 0.3 * 0.065 / total, 1e-12);
  EXPECT_NEAR(spans[1].endSec, 0.1 + 0.3 * (0.065 + 0.095) / total, 1e-12);
  EXPECT_NEAR(spans[2].endSec, 0.4, 1e-12);
}

TEST(AlignLetters, AWordTheVoiceSkipsWaitsWhereThePreviousEnded) {
  const SpokenText t = spokenText(parse("ab cd"));
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1}, {Kind::kPhoneme, 0.0, 0}, {Kind::kPhoneme, 0.1, 0},
                                   {Kind::kSilence, 0.2, 0}};
  const auto spans = alignLetters(t, ev, 0.3, timing());
  ASSERT_EQ(spans.size(), 4u);
  EXPECT_DOUBLE_EQ(spans[2].startSec, 0.2);
  EXPECT_DOUBLE_EQ(spans[3].endSec, 0.2);
}

TEST(Synthesize, SaysTurkishAndTimesEveryLetterInOrder) {
  const text::Script script = parse("merhaba, nasılsın?");
  const Speech s = synthesize(script, timing());
  EXPECT_GT(s.sampleRate, 8000);
  EXPECT_GT(s.durationSec(), 0.8);
  EXPECT_LT(s.durationSec(), 4.0);
  ASSERT_EQ(s.letters.size(), 15u);
  for (std::size_t i = 0; i < s.letters.size(); ++i) {
    EXPECT_LE(s.letters[i].startSec, s.letters[i].endSec) << i;
    EXPECT_LE(s.letters[i].endSec, s.durationSec() + 1e-9) << i;
    if (i > 0) {
      EXPECT_LE(s.letters[i - 1].startSec, s.letters[i].startSec) << i;
    }
  }
  // The comma is a silence: "nasılsın" starts clearly after "merhaba" ends.
  EXPECT_GT(s.letters[7].startSec - s.letters[6].endSec, 0.05);
  // Not silent: some samples are loud.
  int loud = 0;
  for (std::int16_t v : s.samples) loud += (v > 3000 || v < -3000) ? 1 : 0;
  EXPECT_GT(loud, 1000);
  EXPECT_EQ(s.engine.rfind("espeak-ng ", 0), 0u);
  // (Runs give the same bytes: tests/e2e checks speech.wav of two `say` runs. Within
  // one process espeak-ng's wave generator carries state from call to call.)
}

TEST(Synthesize, AnUnknownVoiceIsAnInputError) {
  try {
    synthesize(parse("a"), timing(), {"no-such-voice"});
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"no-such-voice\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace faceanim::audio
