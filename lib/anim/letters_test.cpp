#include "anim/letters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/utf8.h"
#include "text/turkish.h"

namespace faceanim::anim {
namespace {

using ::testing::HasSubstr;

/// The bundled file, against the paper's 34-muscle rig.
const LetterDatabase& bundled() {
  static const LetterDatabase db = LetterDatabase::load(defaultLettersPath(), standardRig());
  return db;
}

/// The first error message of parsing `text`, or "" when it parses.
std::string firstError(const std::string& text, const RigLimits& rig = standardRig()) {
  try {
    LetterDatabase::parse(text, "letters.toml", rig);
  } catch (const core::InputError& e) {
    if (!e.diagnostics().all().empty()) {
      const core::Diagnostic& d = e.diagnostics().all().front();
      return d.loc.str() + ": " + d.message;
    }
    return e.what();
  }
  return {};
}

/// A [timing] table with every key.
const char* kTiming =
    "[timing]\nvowel_ms = 95\nconsonant_ms = 65\nclosure_ms = 100\nclosure_hold_ms = 50\n"
    "soft_g_ms = 80\nword_gap_ms = 30\nshort_pause_ms = 200\nlong_pause_ms = 450\n"
    "pause_release_ms = 100\nlead_in_ms = 200\ntail_ms = 400\nexpression_ramp_ms = 300\n";

/// A minimal valid file with the letters all mapped to one shape, plus `extra`.
std::string minimal(const std::string& shapeBody = "jaw_deg = 1.0", const std::string& extra = "",
                    const std::string& timing = kTiming) {
  std::string s = "[shapes.x]\n" + shapeBody + "\n[pauses]\nrest = \"x\"\nshort = \"x\"\nlong = \"x\"\n";
  s += timing;
  s += "[letters]\n";
  for (char32_t c : text::kTurkishLetters) {
    const std::string u8 = core::toUtf8(c);
    s += "\"" + u8 + "\" = \"x\"\n";
  }
  return s + extra;
}

TEST(Letters, EveryTurkishLetterHasAShapeOrKeepsThePrevious) {
  const LetterDatabase& db = bundled();
  EXPECT_EQ(text::kTurkishLetters.size(), 29u);
  for (char32_t c : text::kTurkishLetters) {
    const LetterEntry* e = db.letter(c);
    ASSERT_NE(e, nullptr) << static_cast<unsigned>(c);
    if (c == U'ğ') {
      EXPECT_EQ(e->shape, -1) << "ğ lengthens the previous vowel";
    } else {
      EXPECT_GE(e->shape, 0) << static_cast<unsigned>(c);
    }
  }
  EXPECT_GE(db.restShape(), 0);
  EXPECT_GE(db.shortPauseShape(), 0);
  EXPECT_GE(db.longPauseShape(), 0);
}

TEST(Letters, ExpressionJawShareIsReadAndChecked) {
  const RigLimits rig = standardRig();
  const LetterDatabase db = LetterDatabase::parse(minimal("jaw_deg = 1.0\nexpression_jaw = 0.25"), "t", rig);
  EXPECT_FLOAT_EQ(db.shape(0).expressionJawShare, 0.25f);
  EXPECT_FLOAT_EQ(LetterDatabase::parse(minimal(), "t", rig).shape(0).expressionJawShare, 1.0f);
  EXPECT_THAT(firstError(minimal("jaw_deg = 1.0\nexpression_jaw = 1.5")), HasSubstr("expression_jaw = 1.5 is out of range"));
}

TEST(Letters, TongueAndLipSealAreReadAndChecked) {
  const RigLimits rig = standardRig();
  const LetterDatabase db =
      LetterDatabase::parse(minimal("jaw_deg = 1.0\ntongue_tip = 0.75\ntongue_back = 0.25\nlip_seal = 1"), "t", rig);
  EXPECT_FLOAT_EQ(db.shape(0).tongueTip, 0.75f);
  EXPECT_FLOAT_EQ(db.shape(0).tongueBack, 0.25f);
  EXPECT_FLOAT_EQ(db.shape(0).lipSeal, 1.0f);
  const LetterDatabase plain = LetterDatabase::parse(minimal(), "t", rig);
  EXPECT_FLOAT_EQ(plain.shape(0).tongueTip, 0.0f);
  EXPECT_FLOAT_EQ(plain.shape(0).lipSeal, 0.0f);
  EXPECT_THAT(firstError(minimal("jaw_deg = 1.0\ntongue_tip = 1.5")), HasSubstr("tongue_tip = 1.5 is out of range (0 to 1)"));
  EXPECT_THAT(firstError(minimal("jaw_deg = 1.0\nlip_seal = -1")), HasSubstr("lip_seal = -1 is out of range (0 to 1)"));
}

TEST(Letters, TheBundledTongueAndSeal) {
  // t d n l r put the tip on the ridge, k g the back on the palate, a lies low, b m p seal.
  const LetterDatabase db = LetterDatabase::load(defaultLettersPath(), standardRig());
  for (char32_t c : {U't', U'd', U'n', U'l', U'r'}) EXPECT_FLOAT_EQ(db.shape(db.letter(c)->shape).tongueTip, 1.0f);
  for (char32_t c : {U'k', U'g'}) EXPECT_FLOAT_EQ(db.shape(db.letter(c)->shape).tongueBack, 1.0f);
  for (char32_t c : {U's', U'z', U'ş', U'ç', U'c', U'j'}) {
    const float tip = db.shape(db.letter(c)->shape).tongueTip;
    EXPECT_GT(tip, 0.3f);
    EXPECT_LT(tip, 1.0f);
  }
  EXPECT_FLOAT_EQ(db.shape(db.letter(U'a')->shape).tongueTip, 0.0f);
  EXPECT_FLOAT_EQ(db.shape(db.letter(U'a')->shape).tongueBack, 0.0f);
  for (char32_t c : {U'b', U'm', U'p'}) EXPECT_FLOAT_EQ(db.shape(db.letter(c)->shape).lipSeal, 1.0f);
}

TEST(Letters, AboutTwentySoundDefinitions) {
  EXPECT_GE(bundled().shapes().size(), 16u);
  EXPECT_LE(bundled().shapes().size(), 24u);
}

TEST(Letters, TableTwoLowVowelsOpenTheJawMoreThanHighOnes) {
  const LetterDatabase& db = bundled();
  auto jaw = [&](char32_t c) { return db.shape(db.letter(c)->shape).jawDeg; };
  for (char32_t low : {U'a', U'e', U'o', U'ö'})
    for (char32_t high : {U'ı', U'i', U'u', U'ü'}) EXPECT_GT(jaw(low), jaw(high));
  // About 0.6 degrees per mm at the incisors (~97 mm from the condyles on the default
  // face): a opens 10-15 mm, high vowels 3-5 mm.
  EXPECT_GT(jaw(U'a'), 5.9f);
  EXPECT_LT(jaw(U'a'), 9.0f);
  EXPECT_LT(jaw(U'i'), 3.0f);
}

TEST(Letters, BmpShareTheClosedShapeAndHoldTheLips) {
  const LetterDatabase& db = bundled();
  const int closed = db.letter(U'b')->shape;
  EXPECT_EQ(db.letter(U'm')->shape, closed);
  EXPECT_EQ(db.letter(U'p')->shape, closed);
  const MouthShape& s = db.shape(closed);
  const RigLimits rig = standardRig();
  EXPECT_TRUE(s.held[static_cast<size_t>(rig.find("orbicularis_oris_upper"))]);
  EXPECT_TRUE(s.held[static_cast<size_t>(rig.find("orbicularis_oris_lower"))]);
  EXPECT_GT(s.contractions[static_cast<size_t>(rig.find("orbicularis_oris_upper"))], 0.3f);
  EXPECT_EQ(db.letter(U'f')->shape, db.letter(U'v')->shape);
}

TEST(Letters, RoundVowelsUseTheHorizontalOrbicularis) {
  const LetterDatabase& db = bundled();
  const RigLimits rig = standardRig();
  const auto orb = static_cast<size_t>(rig.find("orbicularis_oris_l"));
  for (char32_t round : {U'o', U'ö', U'u', U'ü'})
    for (char32_t flat : {U'a', U'e', U'ı', U'i'})
      EXPECT_GT(db.shape(db.letter(round)->shape).contractions[orb],
                db.shape(db.letter(flat)->shape).contractions[orb] + 0.3f);
}

TEST(Letters, MinimalFileParses) {
  EXPECT_EQ(firstError(minimal()), "");
  const LetterDatabase db = LetterDatabase::parse(minimal("jaw_deg = 2\nmuscles = { risorius_l = 0.5 }\nhold = [\"mentalis_r\"]"),
                                                  "t", standardRig());
  const RigLimits rig = standardRig();
  EXPECT_FLOAT_EQ(db.shape(0).jawDeg, 2.0f);
  EXPECT_FLOAT_EQ(db.shape(0).contractions[static_cast<size_t>(rig.find("risorius_l"))], 0.5f);
  EXPECT_TRUE(db.shape(0).held[static_cast<size_t>(rig.find("mentalis_r"))]);
  EXPECT_FALSE(db.shape(0).held[static_cast<size_t>(rig.find("mentalis_l"))]);
}

TEST(Letters, ErrorsNameTheirPlace) {
  EXPECT_EQ(firstError(minimal("jaw_deg = 1\njaw_degs = 2")),
            "letters.toml:3:1: unknown key \"jaw_degs\" in [shapes.x] (did you mean \"jaw_deg\"?)");
  EXPECT_EQ(firstError(minimal("jaw_deg = 1\nopen = 2")),
            "letters.toml:3:1: unknown key \"open\" in [shapes.x]; "
            "expected one of: jaw_deg, muscles, hold, coarticulation, expression_jaw, closure, upper_lid, lower_lid, "
            "tongue_tip, tongue_back, lip_seal, note");
  EXPECT_EQ(firstError(minimal("jaw_deg = 1\nmuscles = { risorious_l = 0.2 }")),
            "letters.toml:3:13: unknown muscle \"risorious_l\" in [shapes.x.muscles] (did you mean \"risorius_l\"?)");
  EXPECT_EQ(firstError(minimal("jaw_deg = \"wide\"")),
            "letters.toml:2:11: [shapes.x] jaw_deg must be a number, not a string");
  EXPECT_EQ(firstError(minimal("jaw_deg = 1\ncoarticulation = 1.5")),
            "letters.toml:3:18: [shapes.x] coarticulation = 1.5 is out of range (0 to 1)");
  EXPECT_EQ(firstError(minimal("jaw_deg = 45")),
            "letters.toml:2:11: [shapes.x] jaw_deg = 45 is out of range (0 to 30)");
  EXPECT_EQ(firstError(minimal("jaw_deg = 1\nmuscles = { mentalis_l = 1.5 }")),
            "letters.toml:3:26: [shapes.x.muscles] mentalis_l = 1.5 is out of range (0 to 1)");
  EXPECT_EQ(firstError(minimal("jaw_deg = 1\nhold = [\"lips\"]")),
            "letters.toml:3:9: unknown muscle \"lips\" in [shapes.x] hold");
  EXPECT_EQ(firstError(minimal("note = \"no jaw\"")),
            "letters.toml:1:9: missing key \"jaw_deg\" in [shapes.x]");
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "[extra]\n")), HasSubstr("unknown key \"extra\"; expected one of: shapes, letters, pauses"));
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "[shapes.y]\njaw_deg = [1]\n")),
              HasSubstr("[shapes.y] jaw_deg must be a number, not an array"));
  EXPECT_THAT(firstError("[shapes.x\njaw_deg = 1\n"), HasSubstr("letters.toml:1:"));
}

TEST(Letters, SpeedIsOptionalReadAndChecked) {
  const RigLimits rig = standardRig();
  EXPECT_EQ(LetterDatabase::parse(minimal(), "t", rig).speed(), ArticulatorSpeed{});
  const LetterDatabase db = LetterDatabase::parse(
      minimal("jaw_deg = 1", "[speed]\njaw_deg_per_s = 40\ntongue_per_s = 5\nlip_seal_per_s = 8\nmuscle_per_s = 4\n"), "t",
      rig);
  EXPECT_EQ(db.speed(), (ArticulatorSpeed{40.0f, 5.0f, 8.0f, 4.0f}));
  EXPECT_EQ(firstError(minimal("jaw_deg = 1", "[speed]\njaw_deg_per_s = -1\n")),
            "letters.toml:51:17: [speed] jaw_deg_per_s = -1 is out of range (0 to 10000)");
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "[speed]\njaw_per_s = 1\n")), HasSubstr("unknown key \"jaw_per_s\" in [speed]"));
  EXPECT_GT(bundled().speed().jawDegPerSec, 0.0f);
  EXPECT_GT(bundled().speed().musclePerSec, 0.0f);
}

TEST(Letters, LetterErrors) {
  std::string text = minimal();
  // An unknown shape, a key that is not a Turkish letter, and a missing letter.
  std::string bad = text;
  bad.replace(bad.find("\"a\" = \"x\""), 9, "\"a\" = \"xx\"");
  EXPECT_THAT(firstError(bad), HasSubstr("unknown shape \"xx\" in [letters] (did you mean \"x\"?)"));
  bad = text + "\"q\" = \"x\"\n";
  EXPECT_THAT(firstError(bad), HasSubstr("\"q\" is not a lower-case letter of the Turkish alphabet"));
  bad = text;
  bad.erase(bad.find("\"z\" = \"x\"\n"), 10);
  EXPECT_THAT(firstError(bad), HasSubstr("missing key \"z\" in [letters]"));
}

TEST(Letters, MuscleLimitsComeFromTheRig) {
  RigLimits rig = standardRig();
  rig.muscles[static_cast<size_t>(rig.find("mentalis_l"))].maxValue = 0.4f;
  EXPECT_THAT(firstError(minimal("jaw_deg = 1\nmuscles = { mentalis_l = 0.5 }"), rig),
              HasSubstr("mentalis_l = 0.5 is out of range (0 to 0.4)"));
  rig.maxJawDeg = 1.0f;
  EXPECT_THAT(firstError(minimal("jaw_deg = 2"), rig), HasSubstr("jaw_deg = 2 is out of range (0 to 1)"));
}

TEST(Letters, TimingIsReadInMilliseconds) {
  const TimingModel& t = bundled().timing();
  EXPECT_EQ(t.vowelSec, 0.095);
  EXPECT_EQ(t.consonantSec, 0.065);
  EXPECT_EQ(t.closureSec, 0.100);
  EXPECT_EQ(t.closureHoldSec, 0.050);
  EXPECT_EQ(t.softGSec, 0.080);
  EXPECT_EQ(t.wordGapSec, 0.030);
  EXPECT_EQ(t.shortPauseSec, 0.200);
  EXPECT_EQ(t.longPauseSec, 0.450);
  EXPECT_EQ(t.pauseReleaseSec, 0.100);
  EXPECT_EQ(t.leadInSec, 0.200);
  EXPECT_EQ(t.tailSec, 0.400);
  EXPECT_EQ(t.expressionRampSec, 0.300);
  EXPECT_EQ(t.rate, 1.0);
  EXPECT_EQ(t.closureLetters, U"bfmpv");
  EXPECT_NO_THROW(t.validate());
  EXPECT_THROW(TimingModel{}.validate(), core::InputError);  // nothing but the file says how long
  const LetterDatabase db = LetterDatabase::parse(minimal("jaw_deg = 1.0\nclosure = true"), "t", standardRig());
  EXPECT_EQ(db.timing().closureLetters.size(), 29u);  // every letter shows the closure shape
}

TEST(Letters, TimingErrors) {
  std::string timing = kTiming;
  timing.replace(timing.find("vowel_ms = 95"), 13, "vowel_ms = 0");
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "", timing)),
              HasSubstr("[timing] vowel_ms = 0 is out of range (more than 0, at most 60000)"));
  timing = kTiming;
  timing.erase(timing.find("tail_ms = 400\n"), 14);
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "", timing)), HasSubstr("missing key \"tail_ms\" in [timing]"));
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "", std::string(kTiming) + "vowel_sec = 1\n")),
              HasSubstr("unknown key \"vowel_sec\" in [timing] (did you mean \"vowel_ms\"?)"));
  EXPECT_THAT(firstError(minimal("jaw_deg = 1", "", "")), HasSubstr("missing key \"timing\""));
}

TEST(Letters, MissingFileIsAnIoError) {
  EXPECT_THROW(LetterDatabase::load("/nonexistent/letters.toml", standardRig()), core::IoError);
}

TEST(Letters, ADeviceIsRefusedAndAHugeFileIsALocatedError) {
  EXPECT_THROW(LetterDatabase::load("/dev/zero", standardRig()), core::IoError);  // was std::bad_alloc
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("faceanim_letters_test_" + std::to_string(::getpid()) + "_big.toml");
  std::ofstream(p, std::ios::binary) << std::string(kMaxLettersBytes + 1, '#');
  try {
    LetterDatabase::load(p, standardRig());
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":1:1: error: file is too large: ", 0), 0u) << e.what();
  }
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace faceanim::anim
