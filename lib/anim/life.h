#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "anim/timeline.h"
#include "core/face_state.h"

namespace faceanim::anim {

// The idle and conversational motion of a speaking face: blinks, gaze and head motion
// (docs/anim.md, "Life while speaking"). Everything is a pure function of the timeline
// (its keyframes, pauses, phrase boundaries and word ends), a seed and the frame time:
// planLife() draws the events once from the timeline and the seed, sampleLife() reads
// them at any time, so every `say --frames` shard computes the same motion bit for bit.

class ExpressionDatabase;
struct RigLimits;
struct SpeechTrack;

/// The seed `say` uses without --seed.
inline constexpr std::uint64_t kDefaultLifeSeed = 1;

/// A seeded generator that gives the same numbers on every platform: splitmix64
/// (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014;
/// the constants of Vigna's reference code). Integer arithmetic only; the mapping to
/// doubles is exact (the top 53 bits times 2^−53). No std:: distribution is used: their
/// algorithms are implementation-defined.
class LifeRandom {
 public:
  explicit LifeRandom(std::uint64_t seed) : state_(seed) {}
  /// The next 64 random bits.
  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// +1 or −1, evenly.
  double sign() { return chance(0.5) ? 1.0 : -1.0; }

 private:
  std::uint64_t state_;
};

/// splitmix64's output function (a bijective 64-bit mix): hashes a seed with a stream
/// or knot number into an independent generator state.
std::uint64_t mixBits(std::uint64_t x);

/// Whether and how `say` adds the motion (`say --seed N`, `say --still`).
struct LifeOptions {
  bool enabled = false;  ///< false: the text's motion only (`--still`)
  std::uint64_t seed = kDefaultLifeSeed;
};

/// One blink: the upper lids close, stay shut a moment and reopen (closing faster than
/// reopening). Times in seconds on the timeline's clock.
struct Blink {
  double startSec = 0.0;
  double closeSec = 0.0;  ///< open → shut
  double shutSec = 0.0;   ///< held shut
  double openSec = 0.0;   ///< shut → open
  double durationSec() const { return closeSec + shutSec + openSec; }
  double endSec() const { return startSec + durationSec(); }
};

/// One fixation: a saccade starting at startSec takes the eyes in saccadeSec to
/// targetDeg (yaw x, pitch y, degrees, in the world: 0, 0 looks at the listener, i.e.
/// the camera), where they stay until the next fixation.
struct Fixation {
  double startSec = 0.0;
  double saccadeSec = 0.0;
  glm::vec2 targetDeg{0.0f, 0.0f};
  bool away = false;  ///< part of a look-away (at the start of an utterance)
};

/// A nod or raise of the head: headDeg gains amplitudeDeg·bump((t − startSec)/widthSec),
/// bump(x) = 16x²(1 − x)², which peaks at 1 half-way and starts and ends at rest with
/// zero speed.
struct HeadAccent {
  double startSec = 0.0;
  double widthSec = 0.0;
  glm::vec3 amplitudeDeg{0.0f, 0.0f, 0.0f};  ///< yaw, pitch (negative: a nod down), roll
  bool phraseEnd = false;                    ///< at a phrase's end (else on a stressed syllable)
  double peakSec() const { return startSec + 0.5 * widthSec; }
};

/// The events of one text's motion.
struct LifePlan {
  std::uint64_t seed = kDefaultLifeSeed;
  double durationSec = 0.0;
  std::vector<Blink> blinks;        ///< in time order, never overlapping
  std::vector<Fixation> fixations;  ///< in time order; the first starts at 0 at (0, 0)
  std::vector<HeadAccent> accents;  ///< in time order, never overlapping
};

/// The motion at one time.
struct LifeSample {
  float blink = 0.0f;                   ///< 0 open … 1 the upper lids shut
  glm::vec2 gazeDeg{0.0f, 0.0f};        ///< the eyes in the head (core::FaceState::gazeDeg)
  glm::vec3 headDeg{0.0f, 0.0f, 0.0f};  ///< core::FaceState::headDeg
};

/// The upper lid an expression asks for at a time (−1 shut … 1 raised); a blink is
/// deferred past any time it is at or below kHeldShutUpperLid.
using UpperLidAt = std::function<float(double timeSec)>;

/// An expression's upper lid at or below this holds the eyes closed: no blink then.
inline constexpr float kHeldShutUpperLid = -0.7f;

/// Plans the motion of `timeline` with `seed` (docs/anim.md, "Life while speaking"):
/// fixations and look-aways, then blinks (a background rate plus blinks at phrase ends
/// and with large gaze shifts, none while `upperLid` holds the eyes shut), then nods and
/// raises on stressed syllables and at phrase ends. A pure function of its arguments.
LifePlan planLife(const Timeline& timeline, std::uint64_t seed, const UpperLidAt& upperLid = {});

/// The motion of `plan` at `timeSec`: the blink, the eyes' direction in the head (the
/// world gaze minus the head's yaw and pitch, so the eyes stay on what they fixate while
/// the head moves) and the head (drift + accents + a share of the gaze's look-aways).
LifeSample sampleLife(const LifePlan& plan, double timeSec);

/// Adds a sample to a frame's state: gaze and head add to the state's; the blink takes
/// both upper lids to −1 (upper ← upper + blink·(−1 − upper)) and raises the lower ones
/// by kBlinkLowerLid·blink.
void applyLife(const LifeSample& sample, core::FaceState& state);

/// How far a full blink raises the lower lids (rig units, core::FaceState::Lids).
inline constexpr float kBlinkLowerLid = 0.12f;

/// The motion of a whole track: with options.enabled, plans `timeline` with
/// options.seed (the expressions' upper lids, at their ramped degrees, defer blinks),
/// applies the sample at every frame's time and records its blink (SpeechFrame::blink).
/// Without, leaves the track as it is.
void addLife(SpeechTrack& track, const Timeline& timeline, const ExpressionDatabase& expressions,
             const RigLimits& rig, const LifeOptions& options);

}  // namespace faceanim::anim
