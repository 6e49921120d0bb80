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
  EXPECT_EQ(t.utf8, "Merhaba, nasılsın? On iki kişi!");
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
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1},    {Kind::kPhoneme, 0.0, 0},
                                   {Kind::kPhoneme, 0.1, 0}, {Kind::kPhoneme, 0.15, 0},
                                   {Kind::kSilence, 0.3, 0}, {Kind::kWord, 0.5, 6},
                                   {Kind::kPhoneme, 0.5, 0}, {Kind::kPhoneme, 0.55, 0}};
  const auto spans = alignLetters(t, ev, 0.7, timing()).spans;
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
  const auto spans = alignLetters(t, ev, 1.0, timing()).spans;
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
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.1, 1},
                                   {Kind::kPhoneme, 0.1, 0},
                                   {Kind::kPhoneme, 0.2, 0},
                                   {Kind::kSilence, 0.4, 0}};
  const auto spans = alignLetters(t, ev, 0.5, timing()).spans;
  ASSERT_EQ(spans.size(), 3u);
  const double total = 0.065 + 0.095 + 0.080;
  EXPECT_NEAR(spans[0].startSec, 0.1, 1e-12);
  EXPECT_NEAR(spans[0].endSec, 0.1 + 0.3 * 0.065 / total, 1e-12);
  EXPECT_NEAR(spans[1].endSec, 0.1 + 0.3 * (0.065 + 0.095) / total, 1e-12);
  EXPECT_NEAR(spans[2].endSec, 0.4, 1e-12);
}

TEST(AlignLetters, AWordTheVoiceSkipsWaitsWhereThePreviousEnded) {
  const SpokenText t = spokenText(parse("ab cd"));
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1},
                                   {Kind::kPhoneme, 0.0, 0},
                                   {Kind::kPhoneme, 0.1, 0},
                                   {Kind::kSilence, 0.2, 0}};
  const auto spans = alignLetters(t, ev, 0.3, timing()).spans;
  ASSERT_EQ(spans.size(), 4u);
  EXPECT_DOUBLE_EQ(spans[2].startSec, 0.2);
  EXPECT_DOUBLE_EQ(spans[3].endSec, 0.2);
}

TEST(SpokenText, KeepsTheInputsCaseAndPunctuationAndStartsSentencesWithACapital) {
  // espeak-ng 1.51 ends a sentence at "." only before a capital: "buldum. çok" would run
  // on without a pause.
  const SpokenText t = spokenText(parse("kedi buldum. çok üşümüştü: İstanbul'da hikâye; x ışık"));
  EXPECT_EQ(t.utf8, "Kedi buldum. Çok üşümüştü: İstanbulda hikâye; ks ışık");
  ASSERT_EQ(t.words.size(), 8u);
  EXPECT_EQ(t.words[2].charStart, 13u);
  EXPECT_EQ(t.words[2].loc.line, 1);
  EXPECT_EQ(t.words[2].loc.column, 14);  // where "çok" starts in the input
  EXPECT_EQ(t.letters.substr(0, 4), U"kedi");
  // Digits are said as the script spells them; other pause marks as "," or ".".
  EXPECT_EQ(spokenText(parse("12 kedi (beyaz) - gitti… ve")).utf8, "On iki kedi, beyaz, gitti. Ve");
}

TEST(MatchSounds, GAndTheVowelEspeakMergesAcrossItHaveNoSoundOfTheirOwn) {
  // espeak-ng 1.51, voice tr (`espeak-ng -v tr -X`).
  EXPECT_EQ(matchSounds(U"yatağımın", {"j", "a", "t", "a", "@", "m", "@", "n"}),
            (std::vector<int>{0, 1, 2, 3, -1, 4, 5, 6, 7}));
  EXPECT_EQ(matchSounds(U"ağaç", {"a", "tS"}), (std::vector<int>{0, -1, -1, 1}));
  EXPECT_EQ(matchSounds(U"düğün", {"d", "Y", "n"}), (std::vector<int>{0, 1, -1, -1, 2}));
  EXPECT_EQ(matchSounds(U"soğuk", {"s", "o", "U", "k"}), (std::vector<int>{0, 1, -1, 2, 3}));
  EXPECT_EQ(matchSounds(U"dağ", {"d", "a:"}), (std::vector<int>{0, 1, -1}));
  // Spelled out, or sounds of other letters: no match.
  EXPECT_TRUE(matchSounds(U"tbmm", {"t", "E", "b", "e", "m", "E", "m", "E"}).empty());
  EXPECT_TRUE(matchSounds(U"ağ", {"e"}).empty());
  EXPECT_TRUE(matchSounds(U"ab", {"a", "b", "a"}).empty());
}

TEST(AlignLetters, ASilentGSharesTheSpanOfTheLetterBeforeIt) {
  const SpokenText t = spokenText(parse("kağıt"));
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1},         {Kind::kPhoneme, 0.0, 0, "k"},
                                   {Kind::kPhoneme, 0.1, 0, "a"}, {Kind::kPhoneme, 0.3, 0, "@"},
                                   {Kind::kPhoneme, 0.4, 0, "t"}, {Kind::kSilence, 0.5, 0}};
  const LetterAlignment a = alignLetters(t, ev, 0.6, timing());
  EXPECT_TRUE(a.unmatched.empty());
  ASSERT_EQ(a.spans.size(), 5u);
  EXPECT_DOUBLE_EQ(a.spans[1].startSec, 0.1);           // a: its phoneme's onset
  const double aShare = 0.2 * 0.095 / (0.095 + 0.080);  // a 95 ms, ğ 80 ms
  EXPECT_NEAR(a.spans[1].endSec, 0.1 + aShare, 1e-12);
  EXPECT_NEAR(a.spans[2].startSec, 0.1 + aShare, 1e-12);  // ğ: the rest of the long a
  EXPECT_NEAR(a.spans[2].endSec, 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(a.spans[3].startSec, 0.3);  // ı
  EXPECT_DOUBLE_EQ(a.spans[4].startSec, 0.4);  // t
}

TEST(AlignLetters, AWordEventBetweenTwoWordsBelongsToTheNextOne) {
  // espeak-ng 1.51 on "buldum. çok" (a lowercase word after "."): the word event of "çok"
  // points at the space before it (position 8 of "ab. cd": the space is 4).
  const SpokenText t = spokenText(parse("ab cd"));
  const std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1},         {Kind::kPhoneme, 0.0, 0, "a"},
                                   {Kind::kPhoneme, 0.1, 0, "b"}, {Kind::kWord, 0.2, 3},
                                   {Kind::kPhoneme, 0.2, 0, "d"}, {Kind::kPhoneme, 0.3, 0, "d"}};
  const LetterAlignment a = alignLetters(t, ev, 0.4, timing());
  EXPECT_TRUE(a.unmatched.empty());
  EXPECT_DOUBLE_EQ(a.spans[1].endSec, 0.2);
  EXPECT_DOUBLE_EQ(a.spans[2].startSec, 0.2);  // c, not a second sound of "ab"
  EXPECT_DOUBLE_EQ(a.spans[3].startSec, 0.3);
}

TEST(AlignLetters, ALetterEspeakGivesNoTimeTakesSomeFromTheOneBefore) {
  // espeak-ng 1.51 on "nasıl?": PHON @ 209 ms, PHON L 442 ms, PHON _: 442 ms.
  const SpokenText t = spokenText(parse("nasıl?"));
  std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1}};
  const std::vector<std::pair<double, std::string>> ph{
      {0.0, "n"}, {0.072, "a"}, {0.136, "s"}, {0.209, "@"}, {0.442, "L"}};
  for (const auto& [at, name] : ph) ev.push_back({Kind::kPhoneme, at, 0, name});
  ev.push_back({Kind::kSilence, 0.442, 0});
  const LetterAlignment a = alignLetters(t, ev, 0.6, timing());
  ASSERT_EQ(a.spans.size(), 5u);
  EXPECT_NEAR(a.spans[4].startSec, 0.442 - 0.015, 1e-12);
  EXPECT_NEAR(a.spans[4].endSec, 0.442, 1e-12);
  EXPECT_NEAR(a.spans[3].endSec, 0.442 - 0.015, 1e-12);
  EXPECT_DOUBLE_EQ(a.spans[3].startSec, 0.209);
}

TEST(AlignLetters, UnmatchedWordsAreListedAndWarnedAbout) {
  const SpokenText t = spokenText(parse("tbmm ab"));
  std::vector<VoiceEvent> ev{{Kind::kWord, 0.0, 1}};
  for (int i = 0; i < 8; ++i) ev.push_back({Kind::kPhoneme, 0.05 * i, 0, i % 2 ? "E" : "t"});
  ev.push_back({Kind::kSilence, 0.4, 0});
  const LetterAlignment a = alignLetters(t, ev, 0.5, timing());
  EXPECT_EQ(a.unmatched, (std::vector<std::size_t>{0, 1}));  // "ab" is not said at all
  EXPECT_EQ(a.sounds, (std::vector<std::size_t>{8, 0}));
  EXPECT_NEAR(a.spans[3].endSec, 0.4, 1e-12);  // "tbmm" shares 0–0.4
  for (int i = 0; i < 4; ++i) EXPECT_GT(a.spans[i].endSec - a.spans[i].startSec, 0.0) << i;

  Speech speech;
  speech.unmatched = {{"tbmm", {"t.txt", 1, 1}, 8}, {"ab", {"t.txt", 1, 6}, 0}};
  core::Diagnostics diags;
  warnUnmatched(speech, diags);
  ASSERT_EQ(diags.all().size(), 2u);
  EXPECT_EQ(core::format(diags.all()[0]),
            "t.txt:1:1: warning: espeak-ng says \"tbmm\" in 8 sounds that do not match its letters "
            "one by "
            "one; its letters share the word's time\n");
  EXPECT_EQ(diags.all()[1].loc.column, 6);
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
