#include "anim/life.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <string_view>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/speech_track.h"
#include "core/paths.h"

namespace faceanim::anim {
namespace {

namespace fs = std::filesystem;

const ExpressionDatabase& expressions() {
  static const ExpressionDatabase db = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  return db;
}

const TimingModel& timing() {
  static const TimingModel tm = LetterDatabase::load(defaultLettersPath(), standardRig()).timing();
  return tm;
}

Timeline timelineOf(const fs::path& path) {
  core::Diagnostics diags;
  const text::Script script = text::loadScript(path, expressions().catalogue(), diags);
  EXPECT_FALSE(diags.hasErrors()) << path;
  return buildTimeline(script, timing());
}

Timeline timelineOfText(const std::string& text) {
  core::Diagnostics diags;
  const text::Script script = text::parseScript("t.txt", text, expressions().catalogue(), diags);
  EXPECT_FALSE(diags.hasErrors());
  return buildTimeline(script, timing());
}

const Timeline& minute() {
  static const Timeline tl = timelineOf(core::sourceDir() / "tests/e2e/data/one_minute.txt");
  return tl;
}

/// Every text of examples/ and the one-minute text of the benchmarks.
std::vector<fs::path> examples() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(core::sourceDir() / "examples"))
    if (e.path().extension() == ".txt") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  out.push_back(core::sourceDir() / "tests/e2e/data/one_minute.txt");
  return out;
}

TEST(LifeRandom, IsSplitmix64WithAnExactMappingToDoubles) {
  // The reference sequence of splitmix64 seeded with 0.
  LifeRandom r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafull);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(r.next(), 0x06c45d188009454full);
  LifeRandom a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_EQ(u, static_cast<double>(b.next() >> 11) / 9007199254740992.0);
  }
}

TEST(Life, TheMinuteTextIsAboutAMinute) {
  EXPECT_GT(minute().durationSec(), 50.0);
  EXPECT_LT(minute().durationSec(), 75.0);
}

TEST(Life, BlinksAtConversationalRatesAndDurations) {
  double total = 0.0, lo = 1e9, hi = 0.0;
  const int seeds = 20;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const LifePlan plan = planLife(minute(), seed);
    const double perMinute =
        60.0 * static_cast<double>(plan.blinks.size()) / minute().durationSec();
    EXPECT_GE(perMinute, 15.0) << "seed " << seed;
    EXPECT_LE(perMinute, 35.0) << "seed " << seed;
    total += perMinute;
    lo = std::min(lo, perMinute);
    hi = std::max(hi, perMinute);
    for (size_t i = 0; i < plan.blinks.size(); ++i) {
      const Blink& b = plan.blinks[i];
      EXPECT_GE(b.durationSec(), 0.1);
      EXPECT_LE(b.durationSec(), 0.4);
      EXPECT_LT(b.closeSec, b.openSec) << "closes faster than it reopens";
      if (i > 0) {
        EXPECT_GT(b.startSec, plan.blinks[i - 1].endSec());
      }
    }
  }
  std::printf("blinks a minute on tests/e2e/data/one_minute.txt, seeds 1-%d: mean %.1f, %.1f to %.1f\n",
              seeds, total / seeds, lo, hi);
  // Bentivoglio et al.: 26 a minute in conversation.
  EXPECT_NEAR(total / seeds, 26.0, 4.0);
}

TEST(Life, BlinksClusterAtPhraseEnds) {
  // The share of blinks starting within 0.3 s after a pause keyframe against the share of
  // the time those windows cover.
  std::vector<double> pauses;
  for (const Keyframe& k : minute().keyframes())
    if (k.kind == KeyKind::kPause && !k.hold) pauses.push_back(k.timeSec);
  auto nearPause = [&](double t) {
    for (double p : pauses)
      if (t >= p && t < p + 0.3) return true;
    return false;
  };
  int near = 0, all = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const Blink& b : planLife(minute(), seed).blinks) {
      near += nearPause(b.startSec);
      ++all;
    }
  }
  const double timeShare = 0.3 * static_cast<double>(pauses.size()) / minute().durationSec();
  std::printf(
      "blinks starting within 0.3 s after a pause: %.0f %% (those windows: %.0f %% of the time)\n",
      100.0 * near / all, 100.0 * timeShare);
  EXPECT_GT(static_cast<double>(near) / all, 2.0 * timeShare);
}

TEST(Life, ABlinkShutsTheUpperLidsAndCloseFasterThanItOpens) {
  const LifePlan plan = planLife(minute(), 1);
  ASSERT_FALSE(plan.blinks.empty());
  const Blink& b = plan.blinks.front();
  EXPECT_EQ(sampleLife(plan, b.startSec + b.closeSec + 0.5 * b.shutSec).blink, 1.0f);
  EXPECT_EQ(sampleLife(plan, b.startSec - 1e-6).blink, 0.0f);
  EXPECT_EQ(sampleLife(plan, b.endSec() + 1e-6).blink, 0.0f);
  const float closing = sampleLife(plan, b.startSec + 0.5 * b.closeSec).blink;
  EXPECT_NEAR(closing, 0.5f, 1e-6f);

  core::FaceState s;
  s.lids = {core::FaceState::Lids{0.4f, 0.1f}, core::FaceState::Lids{0.4f, 0.1f}};
  LifeSample shut;
  shut.blink = 1.0f;
  applyLife(shut, s);
  for (const auto& l : s.lids) {
    EXPECT_FLOAT_EQ(l.upper, -1.0f);
    EXPECT_FLOAT_EQ(l.lower, 0.1f + kBlinkLowerLid);
  }
  core::FaceState open;
  open.lids[0] = {0.3f, -0.2f};
  applyLife(LifeSample{}, open);
  EXPECT_FLOAT_EQ(open.lids[0].upper, 0.3f);
  EXPECT_FLOAT_EQ(open.lids[0].lower, -0.2f);
}

TEST(Life, NoBlinkWhileAnExpressionHoldsTheEyesShut) {
  const UpperLidAt shutFrom10To30 = [](double t) { return t >= 10.0 && t < 30.0 ? -1.0f : 0.0f; };
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const LifePlan plan = planLife(minute(), seed, shutFrom10To30);
    int outside = 0;
    for (const Blink& b : plan.blinks) {
      EXPECT_TRUE(b.endSec() < 10.0 || b.startSec > 30.0) << b.startSec;
      outside++;
    }
    EXPECT_GT(outside, 10);
  }
}

TEST(Life, SameSeedSameMotionOtherSeedOtherBlinks) {
  const LifePlan a = planLife(minute(), 1);
  const LifePlan b = planLife(minute(), 1);
  const LifePlan c = planLife(minute(), 2);
  ASSERT_EQ(a.blinks.size(), b.blinks.size());
  for (size_t i = 0; i < a.blinks.size(); ++i)
    EXPECT_EQ(a.blinks[i].startSec, b.blinks[i].startSec);
  // Sampling is a pure function of the time: any order, the same numbers.
  for (double t : {37.3, 0.0, 12.04, 37.3}) {
    const LifeSample x = sampleLife(a, t), y = sampleLife(b, t);
    EXPECT_EQ(x.blink, y.blink);
    EXPECT_EQ(x.gazeDeg, y.gazeDeg);
    EXPECT_EQ(x.headDeg, y.headDeg);
  }
  bool differs = a.blinks.size() != c.blinks.size();
  for (size_t i = 0; !differs && i < a.blinks.size(); ++i)
    differs = a.blinks[i].startSec != c.blinks[i].startSec;
  EXPECT_TRUE(differs);
}

TEST(Life, GazeFixatesForHalfASecondToThreeAndSaccadesInThirtyToSixtyMs) {
  const LifePlan plan = planLife(minute(), 3);
  ASSERT_GT(plan.fixations.size(), 20u);
  int inRange = 0;
  for (size_t i = 1; i < plan.fixations.size(); ++i) {
    const Fixation& f = plan.fixations[i];
    EXPECT_GE(f.saccadeSec, 0.030);
    EXPECT_LE(f.saccadeSec, 0.060);
    const double next =
        i + 1 < plan.fixations.size() ? plan.fixations[i + 1].startSec : plan.durationSec;
    const double d = next - f.startSec;
    EXPECT_GT(d, 0.1);
    EXPECT_LE(d, 3.0 + 1e-9);
    inRange += d >= 0.5;
    // A few degrees: at most a look-away's ~10°.
    const glm::vec2 step = f.targetDeg - plan.fixations[i - 1].targetDeg;
    EXPECT_LE(std::sqrt(step.x * step.x + step.y * step.y), 13.0f);
  }
  EXPECT_GE(inRange, static_cast<int>(0.9 * static_cast<double>(plan.fixations.size() - 1)));
  std::printf("fixations: %zu in %.1f s (mean %.2f s), %d of them 0.5 s or longer\n",
              plan.fixations.size(), plan.durationSec,
              plan.durationSec / static_cast<double>(plan.fixations.size()), inRange);
}

TEST(Life, LooksAwayAtAnUtterancesStartAndBackAtItsEnd) {
  // Utterances: from the first letter after the rest face or a long pause to the next
  // long pause or the rest face.
  const Timeline& tl = minute();
  const auto& keys = tl.keyframes();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const LifePlan plan = planLife(tl, seed);
    auto world = [&](double t) {
      const LifeSample s = sampleLife(plan, t);
      return glm::vec2(s.gazeDeg.x + s.headDeg.x, s.gazeDeg.y + s.headDeg.y);
    };
    int utterances = 0;
    bool afterLong = true;
    double start = -1.0;
    for (const Keyframe& k : keys) {
      if (k.kind == KeyKind::kLetter) {
        if (afterLong && start < 0.0) start = k.timeSec;
        afterLong = false;
        continue;
      }
      const bool isLong = k.kind == KeyKind::kRest || k.pause == text::PauseKind::kLong;
      if (isLong && start >= 0.0 && !k.hold) {
        if (k.timeSec - start > 1.0) {
          ++utterances;
          // Away just after the voice starts, on the listener (within 1.5°) as it ends.
          const glm::vec2 away = world(start + 0.1);
          EXPECT_GE(std::abs(away.x), 3.0f) << "seed " << seed << " at " << start;
          const glm::vec2 back = world(k.timeSec);
          EXPECT_LE(std::abs(back.x), 1.6f) << "seed " << seed << " at " << k.timeSec;
          EXPECT_LE(std::abs(back.y), 1.1f) << "seed " << seed << " at " << k.timeSec;
        }
        start = -1.0;
      }
      if (!k.hold) afterLong = afterLong || isLong;
    }
    EXPECT_GE(utterances, 8);
  }
}

TEST(Life, HeadNodsOnTheLastVowelOfAWord) {
  // Turkish stress falls on a word's last syllable: every stress accent peaks on the
  // keyframe of a vowel that is the last of its word.
  const Timeline tl =
      timelineOfText("Bugün hava çok güzel, değil mi? Dün akşam kapının önünde bir kedi buldum.");
  std::vector<double> lastVowels;
  double lastVowel = -1.0;
  const auto& keys = tl.keyframes();
  for (size_t i = 0; i < keys.size(); ++i) {
    const Keyframe& k = keys[i];
    if (k.kind != KeyKind::kLetter) continue;
    if (!k.hold && std::u32string_view(U"aeıioöuü").find(k.letter) != std::u32string_view::npos)
      lastVowel = k.timeSec;
    const bool end = k.wordEnd || i + 1 == keys.size() || keys[i + 1].kind != KeyKind::kLetter;
    if (end && lastVowel >= 0.0) lastVowels.push_back(lastVowel), lastVowel = -1.0;
  }
  int stresses = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const HeadAccent& a : planLife(tl, seed).accents) {
      if (a.phraseEnd) continue;
      ++stresses;
      EXPECT_LT(a.amplitudeDeg.y, 0.0f) << "a nod goes down";
      const bool onLastVowel = std::any_of(lastVowels.begin(), lastVowels.end(), [&](double t) {
        return std::abs(t - a.peakSec()) < 1e-9;
      });
      EXPECT_TRUE(onLastVowel) << a.peakSec();
    }
  }
  EXPECT_GE(stresses, 5);
}

TEST(Life, HeadStaysWithinSixDegreesAndMovesSmoothlyOnEveryExample) {
  int checked = 0;
  glm::vec3 largest(0.0f);
  for (const fs::path& p : examples()) {
    const Timeline tl = timelineOf(p);
    for (std::uint64_t seed : {1ull, 2ull, 99ull}) {
      const LifePlan plan = planLife(tl, seed);
      glm::vec3 prev = sampleLife(plan, 0.0).headDeg;
      float moved = 0.0f;
      for (double t = 0.01; t <= tl.durationSec(); t += 0.01) {
        const LifeSample s = sampleLife(plan, t);
        for (int a = 0; a < 3; ++a) {
          ASSERT_LE(std::abs(s.headDeg[a]), 6.0f)
              << p << " seed " << seed << " t " << t << " axis " << a;
          ASSERT_LE(std::abs(s.headDeg[a] - prev[a]), 0.3f) << p << " seed " << seed << " t " << t;
        }
        ASSERT_LE(std::abs(s.gazeDeg.x), 20.0f);
        ASSERT_LE(std::abs(s.gazeDeg.y), 15.0f);
        ASSERT_GE(s.blink, 0.0f);
        ASSERT_LE(s.blink, 1.0f);
        moved = std::max(moved, std::abs(s.headDeg.y));
        largest = glm::max(largest, glm::abs(s.headDeg));
        prev = s.headDeg;
      }
      EXPECT_GT(moved, 0.5f) << p << ": the head moves";
    }
    ++checked;
  }
  std::printf(
      "largest head angles over the examples, seeds 1, 2, 99: yaw %.2f, pitch %.2f, roll %.2f "
      "deg\n",
      static_cast<double>(largest.x), static_cast<double>(largest.y),
      static_cast<double>(largest.z));
  EXPECT_GE(checked, 12);
}

TEST(Life, StillLeavesTheTrackAsItIsAndLifeMovesIt) {
  const RigLimits rig = standardRig();
  const LetterDatabase letters = LetterDatabase::load(defaultLettersPath(), rig);
  core::Diagnostics diags;
  const text::Script script =
      text::parseScript("t.txt", "Merhaba, nasılsın? Yeni araban nasıl? Çok güzel.",
                        expressions().catalogue(), diags);
  const SpeechTrack still = buildSpeechTrack(script, letters, expressions(), rig, 25.0);
  const SpeechTrack alive =
      buildSpeechTrack(script, letters, expressions(), rig, 25.0, 1.0, {}, {true, 1});
  ASSERT_EQ(still.frames.size(), alive.frames.size());
  bool gaze = false, head = false;
  for (size_t i = 0; i < still.frames.size(); ++i) {
    const core::FaceState& s = still.frames[i].state;
    const core::FaceState& a = alive.frames[i].state;
    EXPECT_EQ(still.frames[i].blink, 0.0f);
    EXPECT_EQ(s.gazeDeg, glm::vec2(0.0f));
    EXPECT_EQ(s.headDeg, glm::vec3(0.0f));
    EXPECT_EQ(s.contractions, a.contractions);
    EXPECT_EQ(s.jawDeg, a.jawDeg);
    gaze = gaze || a.gazeDeg != glm::vec2(0.0f);
    head = head || a.headDeg != glm::vec3(0.0f);
    if (alive.frames[i].blink == 0.0f) {
      EXPECT_EQ(s.lids[0].upper, a.lids[0].upper);
    }
  }
  EXPECT_TRUE(gaze);
  EXPECT_TRUE(head);
}

}  // namespace
}  // namespace faceanim::anim
