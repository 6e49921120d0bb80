#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "anim/timeline.h"
#include "anim/timing.h"
#include "audio/features.h"
#include "audio/speech_audio.h"
#include "core/diagnostics.h"
#include "text/script.h"

// A recorded voice (`say --voice-file REC.wav`): the mouth timed by aligning a recording
// of the text with espeak-ng's rendition of it, whose letter times are known
// (docs/audio.md, "A recorded voice").

namespace faceanim::audio {

/// A sound file as libsndfile reads it: any rate, any number of channels.
struct Recording {
  int sampleRate = 0;
  int channels = 0;
  std::vector<float> samples;  ///< interleaved, full scale ±1
  std::size_t frameCount() const {
    return channels > 0 ? samples.size() / static_cast<std::size_t>(channels) : 0;
  }
  double durationSec() const {
    return sampleRate > 0 ? static_cast<double>(frameCount()) / sampleRate : 0.0;
  }
};

/// Reads every sample of `path` with libsndfile (WAV, FLAC, Ogg, AIFF, … whatever it
/// reads). core::IoError "cannot read the recording REC: REASON" (libsndfile's
/// reason) when it cannot open or decode it, or when it holds no samples.
Recording readRecording(const std::filesystem::path& path);

/// The letter times of a recording, carried across the warp path from a reference
/// rendition, and how well each word of the text matched.
struct RecordingAlignment {
  std::vector<anim::SoundSpan> letters;  ///< one per letter, on the recording's clock
  /// Per word: the mean local distance of the path's steps within the word divided by the
  /// median distance of all steps within words. About 1 when the recording says the
  /// word; much more when it says something else there.
  std::vector<double> wordCost;
  std::vector<double> wordDistance;  ///< per word, the mean local distance itself
  double meanDistance = 0.0;         ///< of all the path's steps
  double warp = 1.0;                 ///< the recording's filterbank warp chosen (VTLN)
};

/// Aligns `recording` (mono, at `recordingRate`) with `reference` (mono, at
/// `referenceRate`, whose letters are `referenceLetters`, grouped into `words`): MFCC
/// features of both (mfcc; the filterbank capped below the lower Nyquist frequency so both
/// see the same band), dtw, and every letter's start and end mapped through the path
/// (WarpMap), so the letters keep their order and pauses take the recording's length.
/// Speakers differ in vocal tract length (formants): the recording's filterbank is warped
/// by factors 0.8–1.4 (vocal tract length normalisation) and the warp whose path has the
/// least mean distance kept.
RecordingAlignment alignRecording(const std::vector<float>& reference, double referenceRate,
                                  const std::vector<anim::SoundSpan>& referenceLetters,
                                  const std::vector<SpokenText::Word>& words,
                                  const std::vector<float>& recording, double recordingRate);

/// When alignRecording's result is warned about (docs/audio.md, "When the recording does
/// not match"): a word whose cost is this many times the median …
inline constexpr double kMismatchCost = 1.6;
/// … or a whole path this far from the reference on average (features normalised per
/// utterance: readings of the text by other voices measure 1.6–3.3, other texts 4.9–5.0).
inline constexpr double kMismatchDistance = 4.3;

/// The index of the worst-matched word: with a mean distance of kMismatchDistance or more
/// the word of the greatest wordDistance, else the word of the greatest wordCost when it
/// reaches kMismatchCost; std::nullopt when the recording fits.
std::optional<std::size_t> worstWord(const RecordingAlignment& alignment);

/// The script's letters timed by the recording at `path` (readRecording, then
/// alignRecording against synthesize(script, timing) with the default voice): a Speech
/// whose samples are the recording's, 16-bit with its rate and channels, whose letters
/// are on its clock. Warnings go to `warnings`: the reference's unmatched words
/// (warnUnmatched) and, when worstWord finds one, "FILE:LINE:COLUMN: warning: the
/// recording REC does not seem to say "WORD" here …".
Speech speechFromRecording(const text::Script& script, const anim::TimingModel& timing,
                           const std::filesystem::path& path, core::Diagnostics& warnings);

}  // namespace faceanim::audio
