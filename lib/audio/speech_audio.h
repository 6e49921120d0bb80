#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "anim/timeline.h"
#include "core/diagnostics.h"
#include "core/source_loc.h"
#include "text/script.h"

// lib/audio: the voice. espeak-ng says a script's letters; its phoneme events time the
// mouth (anim::SoundSpan per letter), so the frames and speech.wav stay in sync.
// docs/audio.md.

namespace faceanim::audio {

/// What espeak-ng is asked to say for a script: its words with their sentence structure
/// (docs/audio.md, "What the voice is asked to say"). A letter read from one Turkish
/// letter of the input keeps its case (and a circumflex: "hikâye"); letters read from
/// anything else (digits, foreign letters) are the script's, in lower case. A word after
/// a full stop starts with a capital, since espeak-ng ends a sentence at "." only before
/// one. Pauses are the input's , ; : . ? ! (a question rises), other pause marks "," or
/// "."; expression tags say nothing.
struct SpokenText {
  struct Word {
    std::size_t firstLetter = 0;  ///< index among the script's letters
    std::size_t letterCount = 0;
    std::size_t charStart = 0;  ///< 0-based code-point offset of the word in `utf8`
    core::SourceLoc loc;        ///< of its first letter, for warnings
  };
  std::string utf8;
  std::vector<Word> words;
  std::u32string letters;  ///< every letter of the script, in order (Turkish lower case)
};
SpokenText spokenText(const text::Script& script);

/// One event of the synthesiser, on the audio's clock.
struct VoiceEvent {
  enum class Kind { kWord, kPhoneme, kSilence };
  VoiceEvent() = default;
  VoiceEvent(Kind k, double t, std::size_t position, std::string name = {})
      : kind(k), timeSec(t), textPosition(position), phoneme(std::move(name)) {}
  Kind kind = Kind::kPhoneme;
  double timeSec = 0.0;
  std::size_t textPosition = 0;  ///< kWord: 1-based code point where the word starts
  std::string phoneme;           ///< kPhoneme: espeak-ng's mnemonic ("a", "tS", "@"); may be empty
};

/// Letter spans and the words that could not be matched sound by sound.
struct LetterAlignment {
  std::vector<anim::SoundSpan> spans;  ///< one per letter of the text, in order
  std::vector<std::size_t> unmatched;  ///< indices into SpokenText::words, ascending
  std::vector<std::size_t> sounds;     ///< per word, how many phonemes espeak-ng said for it
};

/// Times every letter of `text` from the synthesiser's events (pure: the tested core of
/// synthesize()). A word event belongs to the word that holds its text position, or to
/// the next word when it points between two. A word's phonemes follow its word event; a
/// phoneme lasts until the next sound or silence.
/// - A word with one phoneme per letter (Turkish spelling is phonemic, so most) gives
///   each letter its phoneme's span.
/// - Otherwise its letters are matched to the phonemes by name (matchSounds): a ğ, and
///   a vowel after a ğ that espeak-ng merges with the vowel before it ("ağa" is one long
///   a), have no sound of their own and share the span of the letter before them, in
///   proportion to their durations in `timing`.
/// - A word that cannot be matched so shares its whole span between its letters in
///   proportion to their durations (TimingModel::letterSec, a closure letter counted as a
///   consonant) and is listed in `unmatched`, as is a word the voice skipped (its letters
///   get an empty span where the previous word ended).
LetterAlignment alignLetters(const SpokenText& text, const std::vector<VoiceEvent>& events,
                             double durationSec, const anim::TimingModel& timing);

/// The letter-by-letter match of a word with espeak-ng's phonemes for it: for each letter
/// the index of its phoneme, or -1 for a letter without a sound of its own (ğ, a vowel
/// merged across a ğ). Empty when the phonemes do not match the letters: a letter
/// paired with a phoneme espeak-ng's Turkish voice never gives it ("e" with "a"), or
/// phonemes left over.
std::vector<int> matchSounds(std::u32string_view letters, const std::vector<std::string>& phonemes);

/// Options of the voice (`say --audio --voice NAME`).
struct VoiceOptions {
  std::string voice = "tr";  ///< an espeak-ng voice: "tr", or a variant such as "tr+f3"
  double rate = 1.0;         ///< speaking-rate multiplier of espeak-ng's 175 words a minute
  int pitch = 50;            ///< espeak-ng's base pitch, 0–100 (50 is the voice's own)
};

/// Speech audio with the time of every letter.
struct Speech {
  int sampleRate = 0;
  int channels = 1;                      ///< 1 from espeak-ng; a recording's own count
  std::vector<std::int16_t> samples;     ///< 16-bit, interleaved when channels > 1
  std::vector<anim::SoundSpan> letters;  ///< one per letter of the script, in order
  /// Words whose letters share the word's span (alignLetters): espeak-ng said them in
  /// sounds that do not match their letters one by one, or not at all.
  struct UnmatchedWord {
    std::string text;     ///< the word's letters (UTF-8)
    core::SourceLoc loc;  ///< of its first letter
    std::size_t sounds = 0;
  };
  std::vector<UnmatchedWord> unmatched;
  std::string voice;
  std::string engine;  ///< "espeak-ng 1.51", for the sidecar
  double durationSec() const {
    return sampleRate > 0 && channels > 0
               ? static_cast<double>(samples.size()) / channels / sampleRate
               : 0.0;
  }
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

/// One warning per unmatched word of `speech` ("file:line:column: warning: espeak-ng
/// says "yatağımın" in 6 sounds for its 9 letters; …"), for `plan --audio` and `say --audio`.
void warnUnmatched(const Speech& speech, core::Diagnostics& diags);

}  // namespace faceanim::audio
