#pragma once

#include <string>

namespace faceanim::anim {

/// How long each sound lasts when there is no audio to follow (docs/anim.md, "Timing model").
/// The defaults give about 12 letters per second in running Turkish text, inside the
/// 11–13 phonemes per second of natural conversational speech: with about 40 % vowels,
/// 0.4·95 ms + 0.6·65 ms = 77 ms per letter, plus a 30 ms word gap every 6–7 letters
/// (the closure letters b m p f v, ~9 % of Turkish text, add ~3 ms to that mean).
/// Durations of sounds, gaps and pauses are divided by `rate`; the lead-in, tail and
/// expression ramp are physical times and are not.
struct TimingModel {
  double vowelSec = 0.095;      ///< a e ı i o ö u ü
  double consonantSec = 0.065;  ///< every other letter but ğ and the closure letters
  /// A closure letter (closureLetters: b m p f v with the default letter database) lasts
  /// closureSec: its occlusion (closureHoldSec) and the release into the next sound.
  /// Real bilabial stops close the lips for ~50-90 ms; f and v touch the teeth as long.
  double closureSec = 0.100;
  /// A closure letter holds its shape from its keyframe for
  /// min(closureHoldSec, half the letter's duration): a second keyframe of the same shape
  /// (Keyframe::hold) marks the release. 50 ms is longer than one frame at 24 fps
  /// (41.7 ms), so at 24 fps and up at least one frame always lands on the closed lips.
  /// A physical time like pauseReleaseSec: faster speech shortens it only through the
  /// half-duration cap.
  double closureHoldSec = 0.050;
  /// The letters (Turkish lower case) whose shapes hold the lips closed or on the teeth.
  /// The timeline does not know the letter database: LetterDatabase::timing() fills
  /// this from the shapes marked closure. Empty: no holds.
  std::u32string closureLetters;
  double softGSec = 0.080;      ///< ğ has no shape of its own; it lengthens the vowel before it
  double wordGapSec = 0.030;    ///< added after the last letter of a word: a short transition
  double shortPauseSec = 0.200; ///< , ; : ( ) – and symbols
  double longPauseSec = 0.450;  ///< . ? ! …
  double leadInSec = 0.200;     ///< the rest face before the first sound
  double tailSec = 0.400;       ///< the rest face held after the last transition
  /// A pause holds its shape and then moves into the next sound over its last
  /// pauseReleaseSec (at most half the pause): a second keyframe of the same shape
  /// marks the end of the hold. The release is part of the pause's duration.
  double pauseReleaseSec = 0.100;
  double expressionRampSec = 0.300;  ///< an expression change takes this long
  double rate = 1.0;            ///< speaking-rate multiplier: 2 speaks twice as fast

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
