#include "anim/timeline.h"

#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>

#include "anim/expressions.h"
#include "anim/interpolation.h"
#include "anim/letters.h"
#include "core/error.h"
#include "core/paths.h"

namespace faceanim::anim {
namespace {

text::ExpressionCatalogue catalogue() {
  return {{"SMILE", 5}, {"EYEBROW", 5}, {"ANGER", 5}, {"SURPRISE", 5}};
}

text::Script parse(const std::string& s) {
  core::Diagnostics diags;
  text::Script script = text::parseScript("t.txt", s, catalogue(), diags);
  EXPECT_FALSE(diags.hasErrors());
  return script;
}

const char* kPaper =
    "\\b{SMILE 3} merhaba, nasılsın? \\e{SMILE 1}\n"
    "\\b{EYEBROW 4} yeni araban nasıl? \\e{SMILE -1}\n";

/// The bundled letter database's timing, with its closure letters (b f m p v).
TimingModel withClosures() {
  static const TimingModel tm = LetterDatabase::load(defaultLettersPath(), standardRig()).timing();
  return tm;
}

/// The same durations without closure letters: nothing holds.
TimingModel defaults() {
  TimingModel tm = withClosures();
  tm.closureLetters.clear();
  return tm;
}

std::vector<ExpressionDegree> degrees(std::initializer_list<std::pair<const char*, double>> l) {
  std::vector<ExpressionDegree> out;
  for (const auto& [n, d] : l) out.push_back({n, d});
  return out;
}

int findKey(const Timeline& tl, const std::string& label, int line, int column) {
  const auto& keys = tl.keyframes();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].label == label && keys[i].loc.line == line && keys[i].loc.column == column && !keys[i].hold) {
      return static_cast<int>(i);
    }
  }
  ADD_FAILURE() << "no keyframe " << label << " at " << line << ":" << column;
  return 0;
}

TEST(Timeline, PaperExampleExpressionDegrees) {
  const Timeline tl = buildTimeline(parse(kPaper), defaults());
  const auto& keys = tl.keyframes();
  // First sentence: SMILE 3.
  const int m = findKey(tl, "m", 1, 13);
  const int lastN = findKey(tl, "n", 1, 29);  // the final n of nasılsın
  for (int k = m; k <= lastN; ++k) EXPECT_EQ(keys[static_cast<std::size_t>(k)].expressions, degrees({{"SMILE", 3}})) << k;
  // Second sentence: SMILE 2 with EYEBROW 4.
  const int y = findKey(tl, "y", 2, 15);
  const int lastL = findKey(tl, "l", 2, 31);
  for (int k = y; k <= lastL; ++k) {
    EXPECT_EQ(keys[static_cast<std::size_t>(k)].expressions, degrees({{"EYEBROW", 4}, {"SMILE", 2}})) << k;
  }
  // The end: SMILE off, the eyebrows still raised.
  EXPECT_EQ(keys.back().kind, KeyKind::kRest);
  EXPECT_EQ(keys.back().expressions, degrees({{"EYEBROW", 4}}));

  // Over time, once each ramp has finished.
  const double ramp = tl.timing().expressionRampSec;
  const double tFirst = keys[static_cast<std::size_t>(m)].timeSec;
  EXPECT_NEAR(tFirst, 0.2, 1e-12);
  EXPECT_EQ(tl.expressionsAt(keys[static_cast<std::size_t>(lastN)].timeSec), degrees({{"SMILE", 3}}));
  const double tSecond = keys[static_cast<std::size_t>(y)].timeSec;
  EXPECT_EQ(tl.expressionsAt(tSecond - 1e-9), degrees({{"SMILE", 3}}));  // takes effect at "y"
  EXPECT_EQ(tl.expressionsAt(tSecond + ramp), degrees({{"EYEBROW", 4}, {"SMILE", 2}}));
  EXPECT_EQ(tl.expressionsAt(tl.durationSec()), degrees({{"EYEBROW", 4}}));
  // Half way through a ramp the degree is half way (smoothRamp(0.5) = 0.5).
  EXPECT_NEAR(tl.expressionDegreeAt("SMILE", tSecond + ramp / 2), 2.5, 1e-9);
  EXPECT_NEAR(tl.expressionDegreeAt("EYEBROW", tSecond + ramp / 2), 2.0, 1e-9);
  EXPECT_EQ(tl.expressionNames(), (std::vector<std::string>{"EYEBROW", "SMILE"}));
}

TEST(Timeline, OneKeyframePerLetterAndPausePlusRest) {
  const Timeline tl = buildTimeline(parse("ab, c."), defaults());
  std::string labels;
  for (const Keyframe& k : tl.keyframes()) labels += k.label + (k.hold ? "*" : "") + " ";
  EXPECT_EQ(labels, "rest a b pause_short pause_short* c pause_long pause_long* rest ");
  EXPECT_EQ(tl.keyframes()[1].loc.str(), "t.txt:1:1");
  EXPECT_EQ(tl.keyframes()[3].sourceText, ",");
}

TEST(Timeline, AnAlignmentPlacesLettersWhereTheVoiceSaysThem) {
  TimingModel tm = defaults();
  const double l = tm.leadInSec;
  const std::vector<SoundSpan> spans{{0.0, 0.1}, {0.1, 0.25}, {0.6, 0.7}};
  const Timeline tl = buildTimeline(parse("ab, c."), tm, spans);
  const auto& k = tl.keyframes();
  ASSERT_EQ(k.size(), 9u);  // rest a b , ,* c . .* rest
  EXPECT_NEAR(k[0].timeSec, 0.0, 1e-12);
  EXPECT_NEAR(k[1].timeSec, l + 0.0, 1e-12);
  EXPECT_NEAR(k[2].timeSec, l + 0.1, 1e-12);
  EXPECT_NEAR(k[3].timeSec, l + 0.25, 1e-12);         // the silence starts as b ends
  EXPECT_NEAR(k[4].timeSec, l + 0.6 - 0.1, 1e-12);    // and releases into c
  EXPECT_NEAR(k[5].timeSec, l + 0.6, 1e-12);
  EXPECT_NEAR(k[6].timeSec, l + 0.7, 1e-12);          // a closing pause: the model's length
  EXPECT_NEAR(k[7].timeSec, l + 0.7 + tm.longPauseSec - tm.pauseReleaseSec, 1e-12);
  EXPECT_NEAR(k[8].timeSec, l + 0.7 + tm.longPauseSec, 1e-12);
  EXPECT_NEAR(tl.durationSec(), k[8].timeSec + tm.tailSec, 1e-12);
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    EXPECT_NEAR(k[i].durationSec, k[i + 1].timeSec - k[i].timeSec, 1e-12) << i;
  }
  // A short silence releases over half of it; letters said at one instant keep their order.
  const Timeline tight = buildTimeline(parse("a, bc"), tm, {{0.0, 0.1}, {0.14, 0.2}, {0.15, 0.15}});
  const auto& t = tight.keyframes();
  EXPECT_NEAR(t[3].timeSec, l + 0.12, 1e-12);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) EXPECT_LE(t[i].timeSec, t[i + 1].timeSec) << i;
  EXPECT_NEAR(t.back().timeSec, t[t.size() - 2].timeSec, 1e-12);  // c ends where it starts
  EXPECT_THROW(buildTimeline(parse("ab"), tm, {{0.0, 0.1}}), core::InternalError);
}

TEST(Timeline, DurationsFollowTheTimingModel) {
  TimingModel tm = defaults();
  const Timeline tl = buildTimeline(parse("ak ğ, b."), tm);
  const auto& k = tl.keyframes();
  EXPECT_NEAR(k[0].durationSec, tm.leadInSec, 1e-12);
  EXPECT_NEAR(k[1].durationSec, tm.vowelSec, 1e-12);                    // a
  EXPECT_NEAR(k[2].durationSec, tm.consonantSec + tm.wordGapSec, 1e-12);  // k, end of word
  EXPECT_NEAR(k[3].durationSec, tm.softGSec, 1e-12);                    // ğ
  EXPECT_NEAR(k[4].durationSec + k[5].durationSec, tm.shortPauseSec, 1e-12);
  EXPECT_NEAR(k[5].durationSec, tm.pauseReleaseSec, 1e-12);
  EXPECT_GT(tm.vowelSec, tm.consonantSec);
  EXPECT_NEAR(k[7].durationSec + k[8].durationSec, tm.longPauseSec, 1e-12);
  for (std::size_t i = 1; i < k.size(); ++i) {
    EXPECT_NEAR(k[i].timeSec, k[i - 1].timeSec + k[i - 1].durationSec, 1e-12);
  }
  EXPECT_NEAR(tl.durationSec(), k.back().timeSec + tm.tailSec, 1e-12);
}

TEST(Timeline, RateScalesSpeechButNotLeadInOrTail) {
  TimingModel fast = defaults();
  fast.rate = 2.0;
  const Timeline a = buildTimeline(parse("merhaba dünya."), defaults());
  const Timeline b = buildTimeline(parse("merhaba dünya."), fast);
  const double speechA = a.keyframes().back().timeSec - a.timing().leadInSec;
  const double speechB = b.keyframes().back().timeSec - b.timing().leadInSec;
  EXPECT_NEAR(speechB, speechA / 2, 1e-9);
  EXPECT_NEAR(b.keyframes()[1].timeSec, a.timing().leadInSec, 1e-12);
  TimingModel bad = defaults();
  bad.rate = 0.0;
  EXPECT_THROW(buildTimeline(parse("a"), bad), core::InputError);
}

TEST(Timeline, DefaultsGiveANaturalTurkishSpeakingRate) {
  // Running text without punctuation: letters per second of speech, with the closure
  // letters' longer holds.
  const Timeline tl = buildTimeline(parse(
      "bugün hava çok güzel ve biz de arkadaşlarımızla birlikte deniz kenarında uzun bir "
      "yürüyüş yapmaya karar verdik sonra küçük bir lokantada balık yedik"), withClosures());
  int letters = 0;
  for (const Keyframe& k : tl.keyframes()) letters += k.kind == KeyKind::kLetter && !k.hold ? 1 : 0;
  const double speechSec = tl.keyframes().back().timeSec - tl.timing().leadInSec;
  const double rate = letters / speechSec;
  EXPECT_GE(rate, 11.0);
  EXPECT_LE(rate, 13.0);
}

TEST(Timeline, ClosureLettersHoldTheirShape) {
  const TimingModel tm = withClosures();
  const Timeline tl = buildTimeline(parse("ab \\b{ANGER 4}ma."), tm);
  const auto& k = tl.keyframes();
  std::string labels;
  for (const Keyframe& key : k) labels += key.label + (key.hold ? "*" : "") + " ";
  EXPECT_EQ(labels, "rest a b b* m m* a pause_long pause_long* rest ");
  // b: closed for min(closureHoldSec, half the letter), then the release and the word gap.
  EXPECT_NEAR(tm.letterSec(U'b'), tm.closureSec, 1e-12);
  EXPECT_NEAR(k[2].durationSec, tm.closureHoldSec, 1e-12);
  EXPECT_NEAR(k[3].durationSec, tm.closureSec - tm.closureHoldSec + tm.wordGapSec, 1e-12);
  EXPECT_FALSE(k[2].wordEnd);
  EXPECT_TRUE(k[3].wordEnd);
  EXPECT_EQ(k[3].loc.str(), k[2].loc.str());
  // The hold is longer than a frame at 24 fps, so a frame always lands on it.
  EXPECT_GT(tm.closureHoldSec, 1.0 / 24.0 + 1e-3);
  // A tag before m takes effect at the closure, not at its release.
  ASSERT_EQ(tl.ramps().size(), 1u);
  EXPECT_EQ(tl.ramps()[0].keyframe, 4);
  for (std::size_t i = 1; i < k.size(); ++i) {
    EXPECT_NEAR(k[i].timeSec, k[i - 1].timeSec + k[i - 1].durationSec, 1e-12);
  }
  // Twice as fast: the letter halves, the hold is capped at half of it.
  TimingModel fast = tm;
  fast.rate = 2.0;
  const Timeline f = buildTimeline(parse("aba"), fast);
  EXPECT_NEAR(f.keyframes()[2].durationSec, 0.5 * tm.closureSec / 2.0, 1e-12);
  EXPECT_TRUE(f.keyframes()[3].hold);
  // Without closure letters nothing holds.
  EXPECT_EQ(buildTimeline(parse("aba"), defaults()).keyframes().size(), 5u);
}

TEST(Timeline, EveryFrameRateFrom24SeesEveryClosure) {
  const TimingModel tm = withClosures();
  const Timeline tl = buildTimeline(parse(kPaper), tm);
  for (double fps : {24.0, 25.0, 30.0, 50.0, 60.0}) {
    const std::vector<FrameSample> frames = sampleFrames(tl, fps);
    const auto& k = tl.keyframes();
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
      if (k[i].kind != KeyKind::kLetter || !k[i + 1].hold) continue;
      // Some frame lies on the plateau [closure, release]: it shows exactly the shape.
      bool seen = false;
      for (const FrameSample& f : frames) {
        seen |= f.timeSec >= k[i].timeSec - 1e-9 && f.timeSec <= k[i + 1].timeSec + 1e-9;
      }
      EXPECT_TRUE(seen) << k[i].label << " at " << k[i].timeSec << " s, " << fps << " fps";
    }
  }
}

TEST(Timeline, AnAlignmentHoldsClosuresAroundTheirStart) {
  const TimingModel tm = withClosures();
  const double l = tm.leadInSec;
  // a, then a long m (the full hold after its start), then a short b (half its span
  // after its start, the rest of the hold before it), then a.
  const Timeline tl = buildTimeline(parse("amba"), tm, {{0.0, 0.1}, {0.1, 0.25}, {0.25, 0.31}, {0.31, 0.4}});
  const auto& k = tl.keyframes();
  ASSERT_EQ(k.size(), 8u);  // rest a m m* b b* a rest
  EXPECT_NEAR(k[2].timeSec, l + 0.1, 1e-12);
  EXPECT_TRUE(k[3].hold);
  EXPECT_NEAR(k[3].timeSec, l + 0.1 + tm.closureHoldSec, 1e-12);
  EXPECT_NEAR(k[4].timeSec, l + 0.25 - (tm.closureHoldSec - 0.03), 1e-12);
  EXPECT_NEAR(k[5].timeSec, l + 0.25 + 0.03, 1e-12);
  EXPECT_NEAR(k[6].timeSec, l + 0.31, 1e-12);
  EXPECT_NEAR(k[7].timeSec, l + 0.4, 1e-12);
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    EXPECT_NEAR(k[i].durationSec, k[i + 1].timeSec - k[i].timeSec, 1e-12) << i;
  }
  // espeak-ng's stops are short (the p of "şüphe" 20 ms, the b of "beş" 11 ms): the
  // lips still stay closed for the whole hold, so a frame at 24 fps and up lands on it.
  const Timeline stop = buildTimeline(parse("apa"), tm, {{0.0, 0.2}, {0.2, 0.21}, {0.21, 0.3}});
  const auto& p = stop.keyframes();
  ASSERT_EQ(p.size(), 6u);  // rest a p p* a rest
  EXPECT_NEAR(p[3].timeSec - p[2].timeSec, tm.closureHoldSec, 1e-12);
  EXPECT_NEAR(p[3].timeSec, l + 0.205, 1e-12);
  // Right after a short sound the lips close at most half-way back into it.
  const Timeline quick = buildTimeline(parse("apa"), tm, {{0.0, 0.02}, {0.02, 0.03}, {0.03, 0.1}});
  EXPECT_NEAR(quick.keyframes()[2].timeSec, l + 0.02 - 0.01, 1e-12);
  // One span per letter: the release keys are not letters of the alignment.
  EXPECT_THROW(buildTimeline(parse("amba"), tm, {{0.0, 0.1}, {0.1, 0.2}, {0.2, 0.3}, {0.3, 0.4}, {0.4, 0.5}}),
               core::InternalError);
}

TEST(Timeline, ExpressionsTakeEffectAtTheNextLetterAndRampSmoothly) {
  const Timeline tl = buildTimeline(parse("ab \\b{ANGER 4} cd"), defaults());
  const auto& k = tl.keyframes();
  ASSERT_EQ(tl.ramps().size(), 1u);
  const ExpressionRamp& r = tl.ramps()[0];
  EXPECT_EQ(k[static_cast<std::size_t>(r.keyframe)].label, "c");
  EXPECT_EQ(r.startSec, k[static_cast<std::size_t>(r.keyframe)].timeSec);
  EXPECT_NEAR(r.endSec - r.startSec, tl.timing().expressionRampSec, 1e-12);
  EXPECT_EQ(r.loc.str(), "t.txt:1:4");
  EXPECT_EQ(tl.expressionDegreeAt("ANGER", r.startSec), 0.0);
  EXPECT_EQ(tl.expressionDegreeAt("ANGER", r.endSec), 4.0);
  EXPECT_TRUE(k[1].expressions.empty());
  EXPECT_EQ(k[3].expressions, degrees({{"ANGER", 4}}));
  // Smooth: no jump between frames at 100 fps larger than the ramp's peak slope allows.
  double prev = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double d = tl.expressionDegreeAt("ANGER", i / 100.0);
    EXPECT_LE(std::abs(d - prev), 4.0 * 3.1416 / 2 / (tl.timing().expressionRampSec * 100) + 1e-9);
    prev = d;
  }
}

TEST(Timeline, OverlappingRampsStayContinuous) {
  // SMILE up, then down again before the first ramp has finished.
  const Timeline tl = buildTimeline(parse("\\b{SMILE 4}a\\e{SMILE 2}b"), defaults());
  ASSERT_EQ(tl.ramps().size(), 2u);
  const ExpressionRamp& second = tl.ramps()[1];
  EXPECT_LT(second.startSec, tl.ramps()[0].endSec);
  EXPECT_NEAR(second.fromDegree, tl.expressionDegreeAt("SMILE", second.startSec - 1e-12), 1e-6);
  EXPECT_NEAR(tl.expressionDegreeAt("SMILE", tl.durationSec()), 2.0, 1e-12);
}

TEST(Timeline, TagsAfterTheLastLetterActAtTheFinalRest) {
  const Timeline tl = buildTimeline(parse("\\b{SURPRISE 2}ah! \\e{SURPRISE -1}"), defaults());
  ASSERT_EQ(tl.ramps().size(), 2u);
  EXPECT_EQ(tl.ramps()[0].keyframe, 0);
  EXPECT_EQ(tl.ramps()[0].startSec, 0.0);
  EXPECT_EQ(tl.ramps()[1].keyframe, static_cast<int>(tl.keyframes().size()) - 1);
  EXPECT_TRUE(tl.expressionsAt(tl.durationSec()).empty());
  EXPECT_EQ(tl.keyframes()[0].expressions, degrees({{"SURPRISE", 2}}));
}

TEST(Sampling, FramesAtAFixedRate) {
  const Timeline tl = buildTimeline(parse(kPaper), defaults());
  const double fps = 25.0;
  const int n = frameCount(tl, fps);
  EXPECT_EQ(n, static_cast<int>(std::floor(tl.durationSec() * fps)) + 1);
  const auto frames = sampleFrames(tl, fps, Interpolation::kCosine);
  ASSERT_EQ(static_cast<int>(frames.size()), n);
  const auto& keys = tl.keyframes();
  for (const FrameSample& f : frames) {
    EXPECT_NEAR(f.timeSec, f.index / fps, 1e-12);
    const Keyframe& from = keys[static_cast<std::size_t>(f.fromKey)];
    EXPECT_LE(from.timeSec, f.timeSec + 1e-9);
    if (f.toKey != f.fromKey) {
      EXPECT_EQ(f.toKey, f.fromKey + 1);
      const Keyframe& to = keys[static_cast<std::size_t>(f.toKey)];
      EXPECT_LT(f.timeSec, to.timeSec);
      const double u = f.isKeyframe ? 0.0 : (f.timeSec - from.timeSec) / (to.timeSec - from.timeSec);
      EXPECT_NEAR(f.u, u, 1e-9);
      EXPECT_NEAR(f.s, (2.0 / 3.141592653589793) * std::acos(1.0 - u), 1e-9);
      EXPECT_EQ(f.ownerKey, f.s < 0.5 ? f.fromKey : f.toKey);
    }
    // Pure: the same frame again gives the same answer.
    const FrameSample again = sampleFrame(tl, f.index, fps, Interpolation::kCosine);
    EXPECT_EQ(again.fromKey, f.fromKey);
    EXPECT_EQ(again.s, f.s);
    EXPECT_EQ(again.expressions, f.expressions);
  }
  EXPECT_TRUE(frames[0].isKeyframe);
  EXPECT_EQ(frames[0].fromKey, 0);
  EXPECT_EQ(frames[5].isKeyframe, true);  // 0.2 s: the first letter, exactly on frame 5
  EXPECT_EQ(keys[static_cast<std::size_t>(frames[5].fromKey)].label, "m");
  // The last frame lies after the final rest keyframe: it shows the rest face.
  EXPECT_EQ(frames.back().fromKey, static_cast<int>(keys.size()) - 1);
  EXPECT_EQ(frames.back().toKey, frames.back().fromKey);
  EXPECT_EQ(frames.back().expressions, degrees({{"EYEBROW", 4}}));
}

TEST(Sampling, TheSmoothSchemeReportsTheNormalisedTime) {
  // Each channel follows its own curve there: s is u, the owner the nearer key in time.
  const Timeline tl = buildTimeline(parse(kPaper), defaults());
  const auto cosine = sampleFrames(tl, 25.0, Interpolation::kCosine);
  const auto smooth = sampleFrames(tl, 25.0);
  ASSERT_EQ(smooth.size(), cosine.size());
  for (std::size_t i = 0; i < smooth.size(); ++i) {
    EXPECT_EQ(smooth[i].fromKey, cosine[i].fromKey);
    EXPECT_EQ(smooth[i].toKey, cosine[i].toKey);
    EXPECT_EQ(smooth[i].u, cosine[i].u);
    EXPECT_EQ(smooth[i].isKeyframe, cosine[i].isKeyframe);
    EXPECT_EQ(smooth[i].s, smooth[i].u);
    EXPECT_EQ(smooth[i].ownerKey, smooth[i].u < 0.5 ? smooth[i].fromKey : smooth[i].toKey);
  }
}

TEST(Sampling, OtherFrameRates) {
  const Timeline tl = buildTimeline(parse("merhaba"), defaults());
  EXPECT_EQ(frameCount(tl, 50.0), static_cast<int>(std::floor(tl.durationSec() * 50.0 + 1e-9)) + 1);
  EXPECT_THROW(frameCount(tl, 0.0), core::InputError);
  const FrameSample f = sampleFrame(tl, 7, 30.0);
  EXPECT_NEAR(f.timeSec, 7.0 / 30.0, 1e-12);
}

}  // namespace
}  // namespace faceanim::anim

namespace faceanim::anim {
namespace {

TEST(Examples, EveryExampleParsesAndSchedules) {
  const ExpressionDatabase db = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(core::sourceDir() / "examples")) {
    if (entry.path().extension() != ".txt") continue;
    core::Diagnostics diags;
    const text::Script script = text::loadScript(entry.path(), db.catalogue(), diags);
    EXPECT_FALSE(diags.hasErrors()) << entry.path() << "\n"
                                    << (diags.all().empty() ? "" : core::format(diags.all()[0]));
    const Timeline tl = buildTimeline(script, defaults());
    EXPECT_GT(tl.durationSec(), 1.0) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 11);
}

}  // namespace
}  // namespace faceanim::anim
