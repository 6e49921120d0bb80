#include "anim/speech.h"

#include <algorithm>
#include <cmath>

#include "anim/speech_track.h"
#include "anim/timeline.h"
#include "core/error.h"
#include "core/file_io.h"

#include <gtest/gtest.h>

namespace faceanim::anim {
namespace {

RigLimits smallRig() {
  RigLimits rig;
  rig.muscles = {{"lips", 0.0f, 1.0f}, {"smile", 0.0f, 1.0f}, {"brow", -0.5f, 0.5f}};
  return rig;
}

MouthShape shape(std::vector<float> c, std::vector<bool> held, float jawDeg) {
  MouthShape s;
  s.contractions = std::move(c);
  s.held = std::move(held);
  s.jawDeg = jawDeg;
  return s;
}

TEST(Speech, ExpressionsAddMuscleByMuscleAndClamp) {
  const RigLimits rig = smallRig();
  const MouthShape a = shape({0.2f, 0.1f, 0.0f}, {false, false, false}, 7.0f);
  const std::vector<float> e = {0.1f, 0.95f, 0.7f};
  const std::vector<float> c = combineShape(a, e, rig);
  EXPECT_FLOAT_EQ(c[0], 0.3f);
  EXPECT_FLOAT_EQ(c[1], 1.0f);  // 1.05 clamped to the muscle's maximum
  EXPECT_FLOAT_EQ(c[2], 0.5f);  // 0.7 clamped
}

TEST(Speech, HeldMusclesIgnoreTheExpressions) {
  const RigLimits rig = smallRig();
  const MouthShape closed = shape({0.6f, 0.0f, 0.0f}, {true, true, false}, 1.5f);
  const std::vector<float> smile = {0.4f, 0.8f, 0.2f};
  const std::vector<float> c = combineShape(closed, smile, rig);
  EXPECT_FLOAT_EQ(c[0], 0.6f);
  EXPECT_FLOAT_EQ(c[1], 0.0f);  // held at 0: the smile cannot pull it
  EXPECT_FLOAT_EQ(c[2], 0.2f);
}

TEST(Speech, FramesBlendTheCombinedKeyframesAndTheJaw) {
  const RigLimits rig = smallRig();
  const MouthShape a = shape({0.0f, 0.2f, 0.0f}, {false, false, false}, 8.0f);
  const MouthShape b = shape({0.6f, 0.0f, 0.0f}, {true, true, false}, 2.0f);
  const std::vector<float> smile = {0.0f, 0.5f, 0.0f};
  const core::FaceState at0 = composeFrame(a, b, 0.0f, {smile}, rig);
  EXPECT_FLOAT_EQ(at0.contractions[1], 0.7f);
  EXPECT_FLOAT_EQ(at0.jawDeg, 8.0f);
  const core::FaceState at1 = composeFrame(a, b, 1.0f, {smile}, rig);
  EXPECT_FLOAT_EQ(at1.contractions[0], 0.6f);
  EXPECT_FLOAT_EQ(at1.contractions[1], 0.0f);
  EXPECT_FLOAT_EQ(at1.jawDeg, 2.0f);
  const core::FaceState mid = composeFrame(a, b, 0.25f, {smile}, rig);
  EXPECT_FLOAT_EQ(mid.contractions[0], 0.15f);
  EXPECT_FLOAT_EQ(mid.contractions[1], 0.75f * 0.7f);
  EXPECT_FLOAT_EQ(mid.jawDeg, 6.5f);
  EXPECT_EQ(mid.gazeDeg.x, 0.0f);
}

TEST(Speech, TheTongueAndTheSealAreTheLettersAndBlend) {
  const RigLimits rig = smallRig();
  MouthShape t = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 3.0f);
  t.tongueTip = 1.0f;
  MouthShape b = shape({0.6f, 0.0f, 0.0f}, {true, true, false}, 2.2f);
  b.lipSeal = 1.0f;
  b.tongueBack = 0.5f;
  // A smile, however strong, moves neither.
  const ExpressionSum smile{{0.0f, 1.0f, 0.0f}, 5.0f, 0.0f, 0.0f};
  const core::FaceState kt = combineKey(t, smile, rig);
  EXPECT_FLOAT_EQ(kt.tongue.tip, 1.0f);
  EXPECT_FLOAT_EQ(kt.tongue.back, 0.0f);
  EXPECT_FLOAT_EQ(kt.lipSeal, 0.0f);
  const core::FaceState mid = composeFrame(t, b, 0.25f, smile, rig);
  EXPECT_FLOAT_EQ(mid.tongue.tip, 0.75f);
  EXPECT_FLOAT_EQ(mid.tongue.back, 0.125f);
  EXPECT_FLOAT_EQ(mid.lipSeal, 0.25f);
  EXPECT_FLOAT_EQ(composeFrame(t, b, 1.0f, smile, rig).lipSeal, 1.0f);
}

TEST(Speech, ExpressionMusclesNeverMoveTheJaw) {
  const RigLimits rig = smallRig();
  const MouthShape a = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 3.0f);
  EXPECT_FLOAT_EQ(composeFrame(a, a, 0.5f, {{1.0f, 1.0f, 1.0f}}, rig).jawDeg, 3.0f);
}

TEST(Speech, AnExpressionsJawOpensFreeShapesToTheLargerOfTheTwo) {
  RigLimits rig = smallRig();
  rig.maxJawDeg = 20.0f;
  const MouthShape rest = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 0.2f);
  const MouthShape a = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 8.0f);
  const std::vector<float> none(3, 0.0f);
  // The rest mouth drops to the surprise's jaw; "a" keeps the wider of the two.
  EXPECT_FLOAT_EQ(combineJaw(rest, 12.0f, rig), 12.0f);
  EXPECT_FLOAT_EQ(combineJaw(a, 5.0f, rig), 8.0f);
  EXPECT_FLOAT_EQ(combineJaw(a, 12.0f, rig), 12.0f);
  EXPECT_FLOAT_EQ(combineJaw(rest, 0.0f, rig), 0.2f);
  EXPECT_FLOAT_EQ(combineJaw(rest, 50.0f, rig), 20.0f);  // the jaw's range
  EXPECT_FLOAT_EQ(combineJaw(rest, std::nanf(""), rig), 0.2f);
  EXPECT_FLOAT_EQ(composeFrame(rest, a, 0.5f, {none, 12.0f}, rig).jawDeg, 12.0f);
  EXPECT_FLOAT_EQ(composeFrame(rest, a, 0.5f, {none, 6.0f}, rig).jawDeg, 7.0f);
  // A letter that lets half of it through.
  MouthShape e = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 5.0f);
  e.expressionJawShare = 0.5f;
  EXPECT_FLOAT_EQ(combineJaw(e, 8.0f, rig), 5.0f);
  EXPECT_FLOAT_EQ(combineJaw(e, 14.0f, rig), 7.0f);
}

TEST(Speech, ShapesThatHoldMusclesKeepTheirJawUnderAnExpression) {
  // b m p (lips held together) and f v (lower lip at the teeth) close the mouth even on
  // a surprised face.
  const RigLimits rig = smallRig();
  const MouthShape closed = shape({0.6f, 0.0f, 0.0f}, {true, false, false}, 0.15f);
  const MouthShape rest = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 0.2f);
  const std::vector<float> none(3, 0.0f);
  EXPECT_FLOAT_EQ(combineJaw(closed, 13.0f, rig), 0.15f);
  EXPECT_FLOAT_EQ(composeFrame(rest, closed, 1.0f, {none, 13.0f}, rig).jawDeg, 0.15f);
  EXPECT_FLOAT_EQ(composeFrame(rest, closed, 0.0f, {none, 13.0f}, rig).jawDeg, 13.0f);
}

TEST(Speech, AKeyIsTheFrameThatLandsOnIt) {
  RigLimits rig = smallRig();
  rig.maxJawDeg = 20.0f;
  const MouthShape a = shape({0.2f, 0.1f, -0.3f}, {false, true, false}, 7.0f);
  const ExpressionSum e{{0.1f, 0.95f, 0.7f}, 9.0f};
  const core::FaceState key = combineKey(a, e, rig);
  const core::FaceState frame = composeFrame(a, a, 1.0f, e, rig);
  EXPECT_EQ(key.contractions, frame.contractions);
  EXPECT_EQ(key.contractions, combineShape(a, e.contractions, rig));
  EXPECT_EQ(key.jawDeg, frame.jawDeg);
  EXPECT_EQ(key.jawDeg, combineJaw(a, e.jawDeg, rig));
}

TEST(Speech, EveryChannelIsBlendedOnce) {
  // forEachChannel lists every animated field of a face state; both schemes blend them.
  core::FaceState a, b;
  a.contractions = {0.1f, 0.2f};
  b.contractions = {0.3f, 0.6f};
  int n = 0;
  float next = 1.0f;
  forEachChannel(a.contractions.size(), [&](auto channel) {
    ++n;
    channel(b) = next;
    next += 1.0f;
  });
  EXPECT_EQ(n, 2 + 1 + 2 + 4 + 3 + 2 + 1);  // muscles, jaw, gaze, lids, head, tongue, lip seal
  EXPECT_EQ(b.contractions, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_EQ(b.jawDeg, 3.0f);
  EXPECT_EQ(b.gazeDeg.y, 5.0f);
  EXPECT_EQ(b.lids[1].lower, 9.0f);
  EXPECT_EQ(b.headDeg.z, 12.0f);
  EXPECT_EQ(b.tongue.back, 14.0f);
  EXPECT_EQ(b.lipSeal, 15.0f);
}

TEST(Speech, SmoothFramesAreTheKeysOnTheKeysAndStayBetweenThem) {
  RigLimits rig = smallRig();
  rig.maxJawDeg = 20.0f;
  const MouthShape rest = shape({0.0f, 0.0f, 0.0f}, {false, false, false}, 0.2f);
  const MouthShape a = shape({0.2f, 0.1f, -0.3f}, {false, false, false}, 8.0f);
  const MouthShape closed = shape({0.6f, 0.0f, 0.0f}, {true, true, false}, 0.15f);
  const ExpressionSum smile{{0.0f, 0.5f, 0.0f}, 0.0f, 0.3f};
  const std::vector<const MouthShape*> keys{&rest, &a, &closed, &closed, &a};
  const std::vector<double> t{0.0, 0.2, 0.3, 0.35, 0.4};
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const core::FaceState at = smoothFrame(keys, t, k, 0.0, smile, rig);
    const core::FaceState key = combineKey(*keys[k], smile, rig);
    EXPECT_EQ(at.contractions, key.contractions) << k;
    EXPECT_EQ(at.jawDeg, key.jawDeg) << k;
    EXPECT_EQ(at.lids[0].upper, key.lids[0].upper) << k;
    const core::FaceState next = combineKey(*keys[k + 1], smile, rig);
    EXPECT_EQ(smoothFrame(keys, t, k, 1.0, smile, rig).jawDeg, next.jawDeg) << k;
    for (double u : {0.25, 0.5, 0.75}) {
      const core::FaceState f = smoothFrame(keys, t, k, u, smile, rig);
      EXPECT_GE(f.jawDeg, std::min(key.jawDeg, next.jawDeg)) << k;
      EXPECT_LE(f.jawDeg, std::max(key.jawDeg, next.jawDeg)) << k;
    }
  }
  // The closure's hold is flat: lips and jaw stay shut between its two keys.
  const core::FaceState held = smoothFrame(keys, t, 2, 0.5, smile, rig);
  EXPECT_EQ(held.contractions, combineKey(closed, smile, rig).contractions);
  EXPECT_EQ(held.jawDeg, 0.15f);
  // A window of the keys around the frame gives what all of them give.
  const std::vector<const MouthShape*> window(keys.begin() + 1, keys.end());
  const std::vector<double> windowSec(t.begin() + 1, t.end());
  EXPECT_EQ(smoothFrame(window, windowSec, 1, 0.3, smile, rig).jawDeg, smoothFrame(keys, t, 2, 0.3, smile, rig).jawDeg);
  EXPECT_THROW(smoothFrame(keys, windowSec, 0, 0.3, smile, rig), core::InternalError);
}

TEST(Speech, TheNeutralShapeShowsTheExpressionsAlone) {
  RigLimits rig = smallRig();
  rig.maxJawDeg = 20.0f;
  const core::FaceState state = combineKey(neutralShape(rig), {{0.4f, 1.3f, -0.2f}, 12.0f}, rig);
  EXPECT_EQ(state.contractions, (std::vector<float>{0.4f, 1.0f, -0.2f}));  // clamped, nothing held
  EXPECT_FLOAT_EQ(state.jawDeg, 12.0f);
  EXPECT_FLOAT_EQ(combineKey(neutralShape(rig), {}, rig).jawDeg, 0.0f);
}

TEST(Speech, ExpressionsSumMuscleByMuscleAndJaw) {
  const RigLimits rig = standardRig();
  const ExpressionDatabase db = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  const Expression* smile = db.find("SMILE");
  const Expression* surprise = db.find("SURPRISE");
  ASSERT_NE(smile, nullptr);
  ASSERT_NE(surprise, nullptr);
  const ExpressionSum sum = sumExpressions(db, {{"SMILE", 2.0}, {"SURPRISE", 3.5}}, rig);
  ASSERT_EQ(sum.contractions.size(), rig.muscles.size());
  for (size_t m = 0; m < rig.muscles.size(); ++m) {
    const std::string& name = rig.muscles[m].name;
    EXPECT_FLOAT_EQ(sum.contractions[m], smile->contraction(name, 2.0) + surprise->contraction(name, 3.5)) << name;
  }
  EXPECT_FLOAT_EQ(sum.jawDeg, smile->jawDegAt(2.0) + surprise->jawDegAt(3.5));
  EXPECT_GT(sum.jawDeg, 0.0f);
}

TEST(Speech, BundledClosedShapeHoldsAgainstASmile) {
  const RigLimits rig = standardRig();
  const LetterDatabase db = LetterDatabase::load(defaultLettersPath(), rig);
  const MouthShape& closed = db.shape(db.letter(U'm')->shape);
  std::vector<float> smile(rig.muscles.size(), 0.0f);
  for (const char* m : {"zygomatic_major_l", "zygomatic_major_r", "levator_labii_superioris_l",
                        "levator_labii_superioris_r", "depressor_labii_inferioris_l",
                        "depressor_labii_inferioris_r", "orbicularis_oris_upper"})
    smile[static_cast<size_t>(rig.find(m))] = 0.5f;
  const std::vector<float> c = combineShape(closed, smile, rig);
  EXPECT_FLOAT_EQ(c[static_cast<size_t>(rig.find("levator_labii_superioris_l"))], 0.0f);
  EXPECT_FLOAT_EQ(c[static_cast<size_t>(rig.find("depressor_labii_inferioris_r"))], 0.0f);
  EXPECT_FLOAT_EQ(c[static_cast<size_t>(rig.find("orbicularis_oris_upper"))],
                  closed.contractions[static_cast<size_t>(rig.find("orbicularis_oris_upper"))]);
  EXPECT_FLOAT_EQ(c[static_cast<size_t>(rig.find("zygomatic_major_l"))], 0.5f);  // the smile stays
}

}  // namespace
}  // namespace faceanim::anim

namespace faceanim::anim {
namespace {

TEST(SpeechTrack, SoftGKeepsThePreviousVowelAndKeyframesShowTheirShapes) {
  const RigLimits rig = standardRig();
  const LetterDatabase letters = LetterDatabase::load(defaultLettersPath(), rig);
  const ExpressionDatabase expressions = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  core::Diagnostics diags;
  const text::Script script = text::parseScript("t.txt", "\\b{SMILE 2} dağ mı", expressions.catalogue(), diags);
  ASSERT_FALSE(diags.hasErrors());
  const SpeechTrack track = buildSpeechTrack(script, letters, expressions, rig, 100.0);
  ASSERT_GT(track.frames.size(), 10u);
  EXPECT_EQ(track.frames.size(), static_cast<size_t>(std::floor(track.durationSec * 100.0 + 1e-9)) + 1);
  bool sawSoftG = false;
  bool sawM = false;
  for (const SpeechFrame& f : track.frames) {
    if (f.letter == "ğ") {
      sawSoftG = true;
      EXPECT_EQ(f.shape, "a");
    }
    if (f.letter == "m" && f.keyframe) {
      sawM = true;
      EXPECT_EQ(f.shape, "closed");
      EXPECT_EQ(f.source, "1:17");
      EXPECT_FLOAT_EQ(f.state.jawDeg, letters.shape(letters.findShape("closed")).jawDeg);
      // The smile is on, but the closed shape holds the lip levators at 0.
      EXPECT_FLOAT_EQ(f.state.contractions[static_cast<size_t>(rig.find("levator_labii_superioris_l"))], 0.0f);
      ASSERT_EQ(f.expressions.size(), 1u);
      EXPECT_EQ(f.expressions[0].first, "SMILE");
      EXPECT_GT(f.state.contractions[static_cast<size_t>(rig.find("zygomatic_major_l"))], 0.1f);
    }
  }
  EXPECT_TRUE(sawSoftG);
  EXPECT_TRUE(sawM);
  EXPECT_EQ(track.frames.front().kind, "rest");
  EXPECT_EQ(track.frames.back().kind, "rest");
}

}  // namespace
}  // namespace faceanim::anim

namespace faceanim::anim {
namespace {

/// The bundled letter database without its [speed] table (no speed limits), for the
/// tests of what comes before them.
LetterDatabase lettersWithoutSpeedLimits(const RigLimits& rig) {
  std::string text = core::readFile(defaultLettersPath());
  const size_t at = text.find("\n[speed]");
  EXPECT_NE(at, std::string::npos);
  const size_t end = text.find("\n[", at + 1);
  text.erase(at, end == std::string::npos ? std::string::npos : end - at);
  LetterDatabase db = LetterDatabase::parse(text, "letters.toml", rig);
  EXPECT_EQ(db.speed(), ArticulatorSpeed{});
  return db;
}

TEST(SpeechTrack, ConsonantsTakeOnTheVowelsAroundThem) {
  const RigLimits rig = standardRig();
  const LetterDatabase letters = lettersWithoutSpeedLimits(rig);
  const ExpressionDatabase expressions = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  core::Diagnostics diags;
  const text::Script script = text::parseScript("t.txt", "ana, nu", expressions.catalogue(), diags);
  ASSERT_FALSE(diags.hasErrors());
  const Timeline timeline = buildTimeline(script, letters.timing());
  const std::vector<MouthShape> shapes = keyframeShapes(timeline, letters);
  const MouthShape& a = letters.shape(letters.findShape("a"));
  const MouthShape& u = letters.shape(letters.findShape("u"));
  const MouthShape& n = letters.shape(letters.findShape("alveolar"));
  const float c = n.coarticulation;
  ASSERT_GT(c, 0.0f);
  int seenN = 0;
  for (size_t k = 0; k < timeline.keyframes().size(); ++k) {
    const Keyframe& key = timeline.keyframes()[k];
    if (key.kind != KeyKind::kLetter || key.letter != U'n') continue;
    if (seenN++ == 0) {
      // "ana": between two a's.
      EXPECT_FLOAT_EQ(shapes[k].jawDeg, (1.0f - c) * n.jawDeg + c * a.jawDeg);
    } else {
      // ", nu": the pause cuts the phrase, so only the u counts.
      EXPECT_FLOAT_EQ(shapes[k].jawDeg, (1.0f - c) * n.jawDeg + c * u.jawDeg);
      const auto orb = static_cast<size_t>(rig.find("orbicularis_oris_l"));
      EXPECT_FLOAT_EQ(shapes[k].contractions[orb], c * u.contractions[orb]);
    }
  }
  EXPECT_EQ(seenN, 2);
  // The tongue and the seal stay the letter's own: the n keeps its tip on the ridge
  // between two a's.
  for (size_t k = 0; k < timeline.keyframes().size(); ++k) {
    if (timeline.keyframes()[k].letter != U'n') continue;
    EXPECT_FLOAT_EQ(shapes[k].tongueTip, n.tongueTip);
    EXPECT_FLOAT_EQ(shapes[k].tongueBack, n.tongueBack);
    EXPECT_FLOAT_EQ(shapes[k].lipSeal, n.lipSeal);
  }
  EXPECT_FLOAT_EQ(n.tongueTip, 1.0f);
  // Vowels and labials are anchors: they keep their own shapes.
  for (size_t k = 0; k < timeline.keyframes().size(); ++k) {
    if (timeline.keyframes()[k].letter == U'a') {
      EXPECT_FLOAT_EQ(shapes[k].jawDeg, a.jawDeg);
    }
  }
}

TEST(SpeechTrack, SpeedLimitsKeepNeededChannelsAndSlowTheRest) {
  const RigLimits rig = standardRig();
  const LetterDatabase limited = LetterDatabase::load(defaultLettersPath(), rig);
  const LetterDatabase free = lettersWithoutSpeedLimits(rig);
  const ArticulatorSpeed& speed = limited.speed();
  ASSERT_GT(speed.jawDegPerSec, 0.0f);
  ASSERT_GT(speed.musclePerSec, 0.0f);
  const ExpressionDatabase expressions = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  core::Diagnostics diags;
  const text::Script script = text::parseScript("t.txt", "merhaba, tatlı kuzu", expressions.catalogue(), diags);
  ASSERT_FALSE(diags.hasErrors());
  const Timeline timeline = buildTimeline(script, limited.timing());
  const std::vector<MouthShape> slow = keyframeShapes(timeline, limited);
  const std::vector<MouthShape> fast = keyframeShapes(timeline, free);
  const auto& keys = timeline.keyframes();
  ASSERT_EQ(slow.size(), keys.size());
  bool changed = false;
  for (size_t k = 0; k < keys.size(); ++k) {
    const MouthShape& own = limited.shape(limited.findShape(slow[k].name));
    // Needed channels are exactly what the letter asks for.
    if (keys[k].kind == KeyKind::kLetter && own.closure) {
      EXPECT_FLOAT_EQ(slow[k].jawDeg, fast[k].jawDeg) << k;
      EXPECT_FLOAT_EQ(slow[k].lipSeal, fast[k].lipSeal) << k;
    }
    if (keys[k].kind == KeyKind::kLetter && own.tongueTip >= 0.5f) {
      EXPECT_FLOAT_EQ(slow[k].tongueTip, own.tongueTip) << k;
    }
    for (size_t m = 0; m < own.held.size(); ++m) {
      if (keys[k].kind == KeyKind::kLetter && own.held[m]) {
        EXPECT_FLOAT_EQ(slow[k].contractions[m], fast[k].contractions[m]) << k << " muscle " << m;
      }
    }
    changed |= slow[k].jawDeg != fast[k].jawDeg;
    if (k == 0) continue;
    // Between two keys a channel changes no faster than its rate, unless both keys need
    // it (then they stay what they are).
    const double dt = keys[k].timeSec - keys[k - 1].timeSec;
    const MouthShape& before = limited.shape(limited.findShape(slow[k - 1].name));
    const bool bothClose = keys[k].kind == KeyKind::kLetter && keys[k - 1].kind == KeyKind::kLetter && own.closure &&
                           before.closure;
    if (!bothClose) {
      EXPECT_LE(std::abs(slow[k].jawDeg - slow[k - 1].jawDeg), static_cast<double>(speed.jawDegPerSec) * dt + 1e-4) << k;
    }
    const bool bothTip = keys[k].kind == KeyKind::kLetter && keys[k - 1].kind == KeyKind::kLetter &&
                         own.tongueTip >= 0.5f && before.tongueTip >= 0.5f;
    if (!bothTip) {
      EXPECT_LE(std::abs(slow[k].tongueTip - slow[k - 1].tongueTip), static_cast<double>(speed.tonguePerSec) * dt + 1e-4)
          << k;
    }
  }
  EXPECT_TRUE(changed);  // the a after the b of "merhaba" opens less than in slow speech
}

}  // namespace
}  // namespace faceanim::anim
