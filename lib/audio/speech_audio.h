#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anim/timeline.h"
#include "text/script.h"

// lib/audio: the voice. espeak-ng says a script's letters; its phoneme events time the
// mouth (anim::SoundSpan per letter), so the frames and speech.wav stay in sync.
// docs/audio.md.

namespace faceanim::audio {

/// What espeak-ng is asked to say for a script: its letters (as the script reads them:
/// Turkish lower case, digits already spelled out) as words separated by spaces, and
/// its pauses as ", " and ". ". Expression tags say nothing.
struct SpokenText {
  struct Word {
    std::size_t firstLetter = 0;  ///< index among the script's letters
    std::size_t letterCount = 0;
    std::size_t charStart = 0;    ///< 0-based code-point offset of the word in `utf8`
  };
  std::string utf8;
  std::vector<Word> words;
  std::u32string letters;  ///< every letter of the script, in order
};
SpokenText spokenText(const text::Script& script);

/// One event of the synthesiser, on the audio's clock.
struct VoiceEvent {
  enum class Kind { kWord, kPhoneme, kSilence };
  Kind kind = Kind::kPhoneme;
  double timeSec = 0.0;
  std::size_t textPosition = 0;  ///< kWord: 1-based code point where the word starts
};

/// Times every letter of `text` from the synthesiser's events (pure: the tested core of
/// synthesize()). A word's phonemes follow its word event; a phoneme lasts until the
/// next event. When a word has exactly one phoneme per letter (Turkish spelling is
/// phonemic, so most do), each letter gets its phoneme's span; otherwise its letters
/// share the word's span in proportion to their durations in `timing`
/// (TimingModel::letterSec, a closure letter counted as a consonant). A word the voice
/// skipped gets an empty span where the previous word ended.
std::vector<anim::SoundSpan> alignLetters(const SpokenText& text, const std::vector<VoiceEvent>& events,
                                          double durationSec, const anim::TimingModel& timing);

/// Options of the voice (`say --audio --voice NAME`).
struct VoiceOptions {
  std::string voice = "tr";  ///< an espeak-ng voice: "tr", or a variant such as "tr+f3"
  double rate = 1.0;         ///< speaking-rate multiplier of espeak-ng's 175 words a minute
};

/// Speech audio with the time of every letter.
struct Speech {
  int sampleRate = 0;
  std::vector<std::int16_t> samples;     ///< mono, 16-bit
  std::vector<anim::SoundSpan> letters;  ///< one per letter of the script, in order
  std::string voice;
  std::string engine;                    ///< "espeak-ng 1.51", for the sidecar
  double durationSec() const { return sampleRate > 0 ? static_cast<double>(samples.size()) / sampleRate : 0.0; }
};

/// Says `script` with espeak-ng and times its letters (alignLetters with `timing`, the
/// letter database's: LetterDatabase::timing()). core::InputError for an unknown voice
/// (naming the Turkish ones), core::IoError when espeak-ng cannot start (its data missing).
/// The same text gives the same samples in every run of a program (one espeak-ng
/// version), but not in a second call within one process: espeak-ng's wave generator
/// carries state from call to call, so `say` calls this once. Calls are serialised
/// (espeak-ng is global).
Speech synthesize(const text::Script& script, const anim::TimingModel& timing,
                  const VoiceOptions& options = {});

}  // namespace faceanim::audio
