#pragma once

#include <string>

namespace faceanim::anim {

/// The speaking rates (--rate) the timing accepts: 0.1 (ten times as slow) to 10.
inline constexpr double kMinRate = 0.1;
inline constexpr double kMaxRate = 10.0;

/// How long each sound lasts when there is no audio to follow (docs/anim.md, "Timing
/// model"). The durations are data: the [timing] table of the letter database
/// (data/letters.toml, in milliseconds there), read by LetterDatabase, which hands out
/// the model with LetterDatabase::timing(). A default-constructed model has every
/// duration 0 and does not validate. Durations of sounds, gaps and pauses are divided by
/// `rate`; the lead-in, tail, pause release, closure hold and expression ramp are
/// physical times and are not.
struct TimingModel {
  double vowelSec = 0.0;      ///< a e ı i o ö u ü
  double consonantSec = 0.0;  ///< every other letter but ğ and the closure letters
  /// A closure letter (one of closureLetters) lasts closureSec: its occlusion
  /// (closureHoldSec) and the release into the next sound.
  double closureSec = 0.0;
  /// A closure letter holds its shape from its keyframe for
  /// min(closureHoldSec, half the letter's duration): a second keyframe of the same shape
  /// (Keyframe::hold) marks the release. A physical time like pauseReleaseSec: faster
  /// speech shortens it only through the half-duration cap.
  double closureHoldSec = 0.0;
  /// The letters (Turkish lower case) whose shapes hold the lips closed or on the teeth.
  /// The timeline does not know the letter database: LetterDatabase::timing() fills
  /// this from the shapes marked closure. Empty: no holds.
  std::u32string closureLetters;
  double softGSec = 0.0;       ///< ğ has no shape of its own; it lengthens the vowel before it
  double wordGapSec = 0.0;     ///< added after the last letter of a word: a short transition
  double shortPauseSec = 0.0;  ///< , ; : ( ) – and symbols
  double longPauseSec = 0.0;   ///< . ? ! …
  double leadInSec = 0.0;      ///< the rest face before the first sound
  double tailSec = 0.0;        ///< the rest face held after the last transition
  /// A pause holds its shape and then moves into the next sound over its last
  /// pauseReleaseSec (at most half the pause): a second keyframe of the same shape
  /// marks the end of the hold. The release is part of the pause's duration.
  double pauseReleaseSec = 0.0;
  double expressionRampSec = 0.0;  ///< an expression change takes this long
  double rate = 1.0;  ///< speaking-rate multiplier, a run setting (--rate): 2 speaks twice as fast

  /// Duration of a letter (Turkish lower case) at this rate.
  double letterSec(char32_t letter) const;
  /// True when `letter` is one of closureLetters.
  bool holdsClosure(char32_t letter) const;
  /// The closure hold of a letter scheduled over `spanSec`: min(closureHoldSec, spanSec / 2).
  double closureHoldFor(double spanSec) const;
  /// Throws core::InputError when a value is out of range (rate outside 0.1..10, a
  /// negative or non-finite duration).
  void validate() const;
};

}  // namespace faceanim::anim
