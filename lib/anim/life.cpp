#include "anim/life.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>
#include <string_view>
#include <utility>

#include "anim/expressions.h"
#include "anim/speech.h"
#include "anim/speech_track.h"

namespace faceanim::anim {
namespace {

// The figures (docs/anim.md, "Life while speaking"; shared reference: Bentivoglio et al.
// 1997 for the blinks, the saccades' main sequence after Baloh et al. 1975, Kendon 1967
// for the look-away at the start of an utterance and back at its end).

// Independent streams of the seed, so that a change in one part leaves the others.
constexpr std::uint64_t kGazeStream = 0x6761'7a65'0000'0001ull;
constexpr std::uint64_t kBlinkStream = 0x626c'696e'6b00'0002ull;
constexpr std::uint64_t kHeadStream = 0x6865'6164'0000'0003ull;
constexpr std::uint64_t kDriftStream = 0x6472'6966'7400'0004ull;

// Gaze.
constexpr double kMinFixationSec = 0.5;
constexpr double kMaxFixationSec = 3.0;
constexpr double kLookAwayLeadSec = 0.10;  ///< the look-away starts this long before the voice
constexpr double kLookBackLeadSec = 0.25;  ///< the look back, this long before the utterance ends
constexpr double kListenerYawDeg = 1.5;    ///< fixations on the listener: within ± this
constexpr double kListenerPitchDeg = 1.0;
constexpr double kAwayMinYawDeg = 4.0, kAwayMaxYawDeg = 8.0;
constexpr double kAwayMinPitchDeg = -4.0, kAwayMaxPitchDeg = 1.5;
constexpr double kAwayLimitYawDeg = 10.0, kAwayLimitPitchDeg = 6.0;
constexpr double kGlanceBackChance =
    0.3;  ///< a fixation inside a look-away goes back to the listener
constexpr double kMaxSaccadeSec = 0.060;
/// The head takes this share of a gaze shift, over kHeadFollowSec after kHeadLagSec.
constexpr double kHeadGazeShare = 0.2;
constexpr double kHeadFollowSec = 0.5;
constexpr double kHeadLagSec = 0.05;

// Blinks.
constexpr double kFirstBlinkSec = 0.1;  ///< frame 0 shows the eyes open
constexpr double kBlinkRefractorySec =
    0.35;  ///< from one blink's end to the next's start, at least
constexpr double kBlinkIntervalMinSec = 1.0;  ///< background intervals: min + span·(u1 + u2)/2
constexpr double kBlinkIntervalSpanSec = 3.2;
/// How much earlier than its background time a blink comes at an inviting moment (a
/// phrase end, a gaze shift): they move blinks rather than add them.
constexpr double kBlinkPullSec = 1.5;
constexpr double kBlinkAtLongPause = 0.7;    ///< chance of a blink at an utterance's end
constexpr double kBlinkAtShortPause = 0.35;  ///< … at a phrase end inside an utterance
constexpr double kBlinkWithGazeShift = 0.6;  ///< … with a gaze shift of kBlinkGazeShiftDeg or more
constexpr double kBlinkGazeShiftDeg = 4.0;
constexpr double kBlinkMinSec = 0.14, kBlinkSpanSec = 0.18;  ///< duration: min + span·(u1 + u2)/2
constexpr double kBlinkCloseShare = 0.30, kBlinkShutShare = 0.12;  ///< the rest reopens
constexpr double kLidProbeSec =
    0.01;  ///< how finely a blink's span is checked against the expressions

// Head.
constexpr double kStressNodWidthSec = 0.45;
constexpr double kStressNodMinDeg = 1.0, kStressNodMaxDeg = 2.2;
constexpr double kStressSideDeg = 0.5;        ///< yaw and roll that come with a nod, up to ± this
constexpr double kPreverbalNodChance = 0.75;  ///< the phrase's last-but-one word (sentence stress)
constexpr double kOtherNodChance = 0.3;       ///< any other word but the phrase's last
constexpr double kAccentGapSec = 0.05;
struct DriftOctave {
  double amplitudeDeg;
  double knotSec;
};
/// Per axis (yaw, pitch, roll), two octaves of smooth value noise.
constexpr DriftOctave kDrift[3][2] = {
    {{1.0, 2.2}, {0.35, 0.8}}, {{0.7, 1.9}, {0.25, 0.7}}, {{0.5, 2.6}, {0.15, 0.9}}};

/// The minimum-jerk profile (Flash & Hogan 1985): 10x³ − 15x⁴ + 6x⁵ on [0, 1], 0 before,
/// 1 after; zero speed and acceleration at both ends.
double minimumJerk(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

/// 16x²(1 − x)² on [0, 1], 0 outside: a bump from rest to 1 and back, zero speed at both ends.
double bump(double x) {
  if (x <= 0.0 || x >= 1.0) return 0.0;
  const double y = x * (1.0 - x);
  return 16.0 * y * y;
}

/// A saccade's duration for an amplitude (the main sequence, ~21 ms + 2.2 ms per degree),
/// within 30–60 ms.
double saccadeSec(double amplitudeDeg) {
  return std::clamp(0.021 + 0.0022 * amplitudeDeg, 0.030, kMaxSaccadeSec);
}

/// Uniform in [0, 1) from a hashed key.
double unitOf(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

/// Smooth value noise in −1.25..1.25: Catmull–Rom through random knot values in −1..1
/// every knotSec, a pure function of (seed, stream, time).
double valueNoise(std::uint64_t seed, std::uint64_t stream, double timeSec, double knotSec) {
  const double x = timeSec / knotSec;
  const double fl = std::floor(x);
  const double f = x - fl;
  const auto i = static_cast<std::int64_t>(fl);
  const std::uint64_t base = mixBits(seed ^ stream);
  auto v = [&](std::int64_t k) {
    return 2.0 * unitOf(mixBits(base + static_cast<std::uint64_t>(k))) - 1.0;
  };
  const double p0 = v(i - 1), p1 = v(i), p2 = v(i + 1), p3 = v(i + 2);
  return 0.5 * (2.0 * p1 + f * ((p2 - p0) + f * ((2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) +
                                                 f * (3.0 * (p1 - p2) + p3 - p0))));
}

// --- The timeline's structure -------------------------------------------------------

struct Word {
  double stressSec = 0.0;  ///< the keyframe of its last vowel (Turkish final stress)
};

/// A run of letters between two pauses (or the rest face).
struct Phrase {
  double startSec = 0.0;        ///< its first letter's keyframe
  double endSec = 0.0;          ///< the pause or rest keyframe after its last letter
  bool utteranceStart = false;  ///< after the rest face or a long pause
  bool utteranceEnd = false;    ///< before a long pause or the rest face
  bool question = false;        ///< the pause is a "?"
  std::vector<Word> words;
};

bool isVowel(char32_t c) {
  return std::u32string_view(U"aeıioöuü").find(c) != std::u32string_view::npos;
}

std::vector<Phrase> phrasesOf(const Timeline& timeline) {
  std::vector<Phrase> phrases;
  bool inPhrase = false;
  bool afterLong = true;  // the rest face at the start
  bool inWord = false;
  double lastVowel = -1.0, lastLetter = 0.0;
  Phrase cur;
  auto closeWord = [&] {
    if (!inWord) return;
    cur.words.push_back({lastVowel >= 0.0 ? lastVowel : lastLetter});
    inWord = false;
    lastVowel = -1.0;
  };
  for (const Keyframe& k : timeline.keyframes()) {
    if (k.kind == KeyKind::kLetter) {
      if (!inPhrase) {
        cur = Phrase{};
        cur.startSec = k.timeSec;
        cur.utteranceStart = afterLong;
        inPhrase = true;
      }
      if (!k.hold) {
        inWord = true;
        lastLetter = k.timeSec;
        if (isVowel(k.letter)) lastVowel = k.timeSec;
      }
      if (k.wordEnd) closeWord();
      continue;
    }
    const bool longBreak = k.kind == KeyKind::kRest || k.pause == text::PauseKind::kLong;
    if (inPhrase) {
      closeWord();
      cur.endSec = k.timeSec;
      cur.utteranceEnd = longBreak;
      cur.question = k.sourceText.find('?') != std::string::npos;
      phrases.push_back(std::move(cur));
      inPhrase = false;
    }
    if (!k.hold) afterLong = longBreak;
  }
  return phrases;
}

// --- Gaze -----------------------------------------------------------------------------

struct Segment {
  double startSec, endSec;
  bool away;
};

/// The value at `t` of a chain of smooth steps: from the first target, each element j ≥ 1
/// moves the value by (target_j − target_{j−1}) along minimumJerk over durationSec(j)
/// from startSec(j) + lagSec. Overlapping steps add up, so it is smooth whatever the spacing.
template <class Start, class Duration>
glm::dvec2 steps(const std::vector<Fixation>& f, double t, double lagSec, double maxDurationSec,
                 Start start, Duration duration) {
  if (f.empty()) return {0.0, 0.0};
  auto it = std::upper_bound(f.begin(), f.end(), t - lagSec,
                             [](double x, const Fixation& a) { return x < a.startSec; });
  if (it == f.begin()) return glm::dvec2(f.front().targetDeg);
  size_t k = static_cast<size_t>(it - f.begin()) - 1;
  glm::dvec2 v(f[k].targetDeg);
  for (size_t j = k; j >= 1; --j) {
    const double s = start(f[j]) + lagSec;
    if (s + maxDurationSec <= t) break;
    const double x = (t - s) / duration(f[j]);
    v += (glm::dvec2(f[j].targetDeg) - glm::dvec2(f[j - 1].targetDeg)) * (minimumJerk(x) - 1.0);
  }
  return v;
}

/// Fixations over the whole text: on the listener, and from just before each utterance
/// until just before its end a look-away (fixations to one side, now and then a glance back).
std::vector<Fixation> planGaze(const std::vector<Phrase>& phrases, double durationSec,
                               std::uint64_t seed) {
  LifeRandom rng(mixBits(seed ^ kGazeStream));
  // The look-away segments: one per utterance long enough for a fixation away.
  std::vector<Segment> segments;
  double cursor = 0.0;
  for (size_t i = 0; i < phrases.size(); ++i) {
    if (!phrases[i].utteranceStart) continue;
    size_t j = i;
    while (j + 1 < phrases.size() && !phrases[j].utteranceEnd) ++j;
    const double a = std::max(cursor, phrases[i].startSec - kLookAwayLeadSec);
    const double b = phrases[j].endSec - kLookBackLeadSec;
    if (b - a < kMinFixationSec) continue;  // "Evet.": too short to look away
    if (a > cursor) segments.push_back({cursor, a, false});
    segments.push_back({a, b, true});
    cursor = b;
  }
  if (durationSec > cursor) segments.push_back({cursor, durationSec, false});

  auto listener = [&] {
    const double yaw = rng.uniform(-kListenerYawDeg, kListenerYawDeg);
    const double pitch = rng.uniform(-kListenerPitchDeg, kListenerPitchDeg);
    return glm::dvec2(yaw, pitch);
  };
  auto lookAway = [&](double side) {
    const double yaw = side * rng.uniform(kAwayMinYawDeg, kAwayMaxYawDeg);
    const double pitch = rng.uniform(kAwayMinPitchDeg, kAwayMaxPitchDeg);
    return glm::dvec2(yaw, pitch);
  };
  // A small saccade within the look-away: 1.5–3.5° in a random direction.
  auto shift = [&](glm::dvec2 from) {
    glm::dvec2 d;
    double len = 0.0;
    do {
      d = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
      len = std::sqrt(d.x * d.x + d.y * d.y);
    } while (len < 0.2 || len > 1.0);
    glm::dvec2 to = from + d * (rng.uniform(1.5, 3.5) / len);
    to.x = std::clamp(to.x, -kAwayLimitYawDeg, kAwayLimitYawDeg);
    to.y = std::clamp(to.y, -kAwayLimitPitchDeg, kAwayLimitPitchDeg);
    return to;
  };
  auto fixationSec = [&] {
    const double u = rng.uniform();
    return kMinFixationSec + (kMaxFixationSec - kMinFixationSec) * u * u;
  };

  std::vector<Fixation> out;
  out.push_back({0.0, 0.0, {0.0f, 0.0f}, false});
  glm::dvec2 at(0.0, 0.0);
  auto fixate = [&](double t, glm::dvec2 target, bool away) {
    const double amplitude = glm::length(target - at);
    if (t <= 0.0) {
      out.front().targetDeg = glm::vec2(target);
    } else {
      out.push_back({t, saccadeSec(amplitude), glm::vec2(target), away});
    }
    at = glm::dvec2(glm::vec2(target));
  };
  for (const Segment& s : segments) {
    const double side = rng.sign();
    glm::dvec2 awayAt = lookAway(side);
    fixate(s.startSec, s.away ? awayAt : listener(), s.away);
    double t = s.startSec;
    for (;;) {
      const double rest = s.endSec - t;
      double d = fixationSec();
      if (d > rest - kMinFixationSec) {
        if (rest <= kMaxFixationSec) break;  // this fixation lasts to the segment's end
        d = 0.5 * rest;
      }
      t += d;
      if (!s.away) {
        fixate(t, listener(), false);
      } else if (rng.chance(kGlanceBackChance)) {
        fixate(t, listener(), false);
      } else {
        awayAt = shift(awayAt);
        fixate(t, awayAt, true);
      }
    }
  }
  return out;
}

glm::dvec2 worldGazeAt(const std::vector<Fixation>& f, double t) {
  return steps(
      f, t, 0.0, kMaxSaccadeSec, [](const Fixation& x) { return x.startSec; },
      [](const Fixation& x) { return x.saccadeSec; });
}

glm::dvec2 headFollowAt(const std::vector<Fixation>& f, double t) {
  return kHeadGazeShare * steps(
                              f, t, kHeadLagSec, kHeadFollowSec,
                              [](const Fixation& x) { return x.startSec; },
                              [](const Fixation&) { return kHeadFollowSec; });
}

// --- Blinks ---------------------------------------------------------------------------

/// The first time in [a, b] at which the expressions hold the eyes shut, or a negative
/// number when they never do.
double firstShut(const UpperLidAt& upperLid, double a, double b) {
  if (!upperLid) return -1.0;
  const int n = static_cast<int>(std::ceil((b - a) / kLidProbeSec));
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(b, a + i * kLidProbeSec);
    if (upperLid(t) <= kHeldShutUpperLid) return t;
  }
  return -1.0;
}

std::vector<Blink> planBlinks(const std::vector<Phrase>& phrases, const std::vector<Fixation>& gaze,
                              double durationSec, std::uint64_t seed, const UpperLidAt& upperLid) {
  LifeRandom rng(mixBits(seed ^ kBlinkStream));
  // Blinks the speech invites: at phrase ends (more at an utterance's) and with the
  // larger gaze shifts (a blink starts with the saccade).
  std::vector<double> events;
  for (const Phrase& p : phrases) {
    const double chance = p.utteranceEnd ? kBlinkAtLongPause : kBlinkAtShortPause;
    const double t = p.endSec + rng.uniform(0.0, 0.15);
    if (rng.chance(chance)) events.push_back(t);
  }
  for (size_t j = 1; j < gaze.size(); ++j) {
    const double amplitude =
        glm::length(glm::dvec2(gaze[j].targetDeg) - glm::dvec2(gaze[j - 1].targetDeg));
    if (amplitude >= kBlinkGazeShiftDeg && rng.chance(kBlinkWithGazeShift))
      events.push_back(gaze[j].startSec);
  }
  std::sort(events.begin(), events.end());

  auto interval = [&] {
    const double u = 0.5 * (rng.uniform() + rng.uniform());
    return kBlinkIntervalMinSec + kBlinkIntervalSpanSec * u;
  };
  std::vector<Blink> blinks;
  double earliest = kFirstBlinkSec;  // the next blink may start here at the soonest
  double background = kFirstBlinkSec + rng.uniform() * interval();
  size_t e = 0;
  for (;;) {
    // A blink due at `background` comes at an inviting moment up to kBlinkPullSec earlier.
    const double from = std::max(earliest, background - kBlinkPullSec);
    while (e < events.size() && events[e] < from) ++e;
    double start = std::max(background, earliest);
    if (e < events.size() && events[e] <= start) start = events[e++];
    Blink b;
    const double total = kBlinkMinSec + kBlinkSpanSec * 0.5 * (rng.uniform() + rng.uniform());
    b.closeSec = kBlinkCloseShare * total;
    b.shutSec = kBlinkShutShare * total;
    b.openSec = total - b.closeSec - b.shutSec;
    // Never while an expression holds the eyes shut: after it opens them again.
    for (double shut = firstShut(upperLid, start, start + total); shut >= 0.0;
         shut = firstShut(upperLid, start, start + total)) {
      double t = shut;
      while (t < durationSec && upperLid(t) <= kHeldShutUpperLid) t += kLidProbeSec;
      start = t + kBlinkRefractorySec;
      if (start >= durationSec) break;
    }
    b.startSec = start;
    if (b.endSec() > durationSec - kBlinkRefractorySec) break;
    blinks.push_back(b);
    earliest = b.endSec() + kBlinkRefractorySec;
    background = b.startSec + interval();
  }
  return blinks;
}

double blinkAt(const std::vector<Blink>& blinks, double t) {
  auto it = std::upper_bound(blinks.begin(), blinks.end(), t,
                             [](double x, const Blink& b) { return x < b.startSec; });
  if (it == blinks.begin()) return 0.0;
  const Blink& b = *(it - 1);
  const double x = t - b.startSec;
  if (x < b.closeSec) return minimumJerk(x / b.closeSec);
  if (x < b.closeSec + b.shutSec) return 1.0;
  if (x < b.durationSec()) return 1.0 - minimumJerk((x - b.closeSec - b.shutSec) / b.openSec);
  return 0.0;
}

// --- Head -----------------------------------------------------------------------------

std::vector<HeadAccent> planAccents(const std::vector<Phrase>& phrases, std::uint64_t seed) {
  LifeRandom rng(mixBits(seed ^ kHeadStream));
  // Phrase ends first: a raise for a question and for a continuation (a comma), a nod
  // for the fall at a statement's end.
  std::vector<HeadAccent> ends;
  std::vector<HeadAccent> stresses;
  for (const Phrase& p : phrases) {
    HeadAccent a;
    a.phraseEnd = true;
    if (p.question) {
      a.widthSec = 0.8;
      a.startSec = p.endSec - 0.2;
      a.amplitudeDeg.y = static_cast<float>(rng.uniform(1.2, 2.2));
    } else if (p.utteranceEnd) {
      a.widthSec = 0.7;
      a.startSec = p.endSec - 0.25;
      a.amplitudeDeg.y = static_cast<float>(-rng.uniform(0.8, 1.8));
    } else {
      a.widthSec = 0.6;
      a.startSec = p.endSec - 0.2;
      a.amplitudeDeg.y = static_cast<float>(rng.uniform(0.4, 1.0));
    }
    a.amplitudeDeg.z = static_cast<float>(rng.uniform(-kStressSideDeg, kStressSideDeg));
    ends.push_back(a);
    // Nods on stressed syllables: the sentence stress on the last-but-one word (the
    // preverbal position of a verb-final Turkish clause) and now and then another word;
    // the phrase's last word has the phrase end's accent.
    const size_t n = p.words.size();
    for (size_t w = 0; w + 1 < n; ++w) {
      const double chance = w + 2 == n ? kPreverbalNodChance : kOtherNodChance;
      const double amp = rng.uniform(kStressNodMinDeg, kStressNodMaxDeg);
      const double yaw = rng.uniform(-kStressSideDeg, kStressSideDeg);
      const double roll = rng.uniform(-kStressSideDeg, kStressSideDeg);
      if (!rng.chance(chance)) continue;
      HeadAccent s;
      s.widthSec = kStressNodWidthSec;
      s.startSec = p.words[w].stressSec - 0.5 * kStressNodWidthSec;
      s.amplitudeDeg = {static_cast<float>(yaw), static_cast<float>(-amp),
                        static_cast<float>(roll)};
      stresses.push_back(s);
    }
  }
  // Never two at once: phrase ends first, then the stresses that fit between them (both
  // lists are in time order).
  auto overlap = [](const HeadAccent& a, const HeadAccent& b) {
    return a.startSec < b.startSec + b.widthSec + kAccentGapSec &&
           b.startSec < a.startSec + a.widthSec + kAccentGapSec;
  };
  std::vector<HeadAccent> out;
  out.reserve(ends.size() + stresses.size());  // lastStress points into it
  for (const HeadAccent& a : ends)
    if (a.startSec >= 0.0 && (out.empty() || !overlap(out.back(), a))) out.push_back(a);
  const size_t endCount = out.size();
  const HeadAccent* lastStress = nullptr;
  for (const HeadAccent& a : stresses) {
    if (a.startSec < 0.0 || (lastStress && overlap(*lastStress, a))) continue;
    // The phrase ends just before and just after it.
    auto next =
        std::lower_bound(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(endCount),
                         a.startSec, [](const HeadAccent& b, double t) { return b.startSec < t; });
    if (next != out.begin() + static_cast<std::ptrdiff_t>(endCount) && overlap(*next, a)) continue;
    if (next != out.begin() && overlap(*(next - 1), a)) continue;
    out.push_back(a);
    lastStress = &out.back();
  }
  std::sort(out.begin(), out.end(),
            [](const HeadAccent& a, const HeadAccent& b) { return a.startSec < b.startSec; });
  return out;
}

glm::dvec3 accentAt(const std::vector<HeadAccent>& accents, double t) {
  auto it = std::upper_bound(accents.begin(), accents.end(), t,
                             [](double x, const HeadAccent& a) { return x < a.startSec; });
  if (it == accents.begin()) return {0.0, 0.0, 0.0};
  const HeadAccent& a = *(it - 1);
  return glm::dvec3(a.amplitudeDeg) * bump((t - a.startSec) / a.widthSec);
}

glm::dvec3 driftAt(std::uint64_t seed, double t) {
  glm::dvec3 v(0.0);
  for (int axis = 0; axis < 3; ++axis)
    for (int o = 0; o < 2; ++o) {
      const DriftOctave& d = kDrift[axis][o];
      v[axis] +=
          d.amplitudeDeg *
          valueNoise(seed, kDriftStream + static_cast<std::uint64_t>(2 * axis + o), t, d.knotSec);
    }
  return v;
}

}  // namespace

std::uint64_t mixBits(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t LifeRandom::next() {
  state_ += 0x9e3779b97f4a7c15ull;
  return mixBits(state_);
}

double LifeRandom::uniform() {
  return unitOf(next());
}

LifePlan planLife(const Timeline& timeline, std::uint64_t seed, const UpperLidAt& upperLid) {
  LifePlan plan;
  plan.seed = seed;
  plan.durationSec = timeline.durationSec();
  const std::vector<Phrase> phrases = phrasesOf(timeline);
  plan.fixations = planGaze(phrases, plan.durationSec, seed);
  plan.blinks = planBlinks(phrases, plan.fixations, plan.durationSec, seed, upperLid);
  plan.accents = planAccents(phrases, seed);
  return plan;
}

LifeSample sampleLife(const LifePlan& plan, double timeSec) {
  const glm::dvec2 follow = headFollowAt(plan.fixations, timeSec);
  const glm::dvec3 head = driftAt(plan.seed, timeSec) + accentAt(plan.accents, timeSec) +
                          glm::dvec3(follow.x, follow.y, 0.0);
  // The eyes hold their target while the head moves (the vestibulo-ocular reflex).
  const glm::dvec2 eyes = worldGazeAt(plan.fixations, timeSec) - glm::dvec2(head.x, head.y);
  LifeSample s;
  s.blink = static_cast<float>(blinkAt(plan.blinks, timeSec));
  s.gazeDeg = glm::vec2(eyes);
  s.headDeg = glm::vec3(head);
  return s;
}

void applyLife(const LifeSample& sample, core::FaceState& state) {
  state.gazeDeg += sample.gazeDeg;
  state.headDeg += sample.headDeg;
  for (core::FaceState::Lids& l : state.lids) {
    l.upper += sample.blink * (-1.0f - l.upper);
    l.lower = std::min(1.0f, l.lower + kBlinkLowerLid * sample.blink);
  }
}

void addLife(SpeechTrack& track, const Timeline& timeline, const ExpressionDatabase& expressions,
             const RigLimits& rig, const LifeOptions& options) {
  if (!options.enabled) return;
  const UpperLidAt upperLid = [&](double t) {
    std::vector<std::pair<std::string, double>> degrees;
    for (const ExpressionDegree& e : timeline.expressionsAt(t))
      degrees.emplace_back(e.name, e.degree);
    return sumExpressions(expressions, degrees, rig).upperLid;
  };
  const LifePlan plan = planLife(timeline, options.seed, upperLid);
  for (SpeechFrame& f : track.frames) {
    const LifeSample s = sampleLife(plan, f.timeSec);
    applyLife(s, f.state);
    f.blink = s.blink;
  }
}

}  // namespace faceanim::anim
