#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "anim/interpolation.h"
#include "anim/timing.h"
#include "core/source_loc.h"
#include "text/script.h"

namespace faceanim::anim {

/// What a keyframe shows. The speech stage maps kLetter to the letter database's shape
/// of `letter`, kPause to its short or long pause shape and kRest to the rest face.
enum class KeyKind { kRest, kLetter, kPause };

/// One expression at a (possibly fractional) degree.
struct ExpressionDegree {
  std::string name;
  double degree = 0.0;
  bool operator==(const ExpressionDegree&) const = default;
};

/// A keyframe: one per letter and two per pause and per closure letter (the shape and
/// its hold) of the script, plus the rest face at the start and the end. Between two
/// keyframes the face moves by an anim::Interpolation (anim/interpolation.h).
struct Keyframe {
  KeyKind kind = KeyKind::kRest;
  char32_t letter = 0;                         ///< kLetter: Turkish lower case
  text::PauseKind pause = text::PauseKind::kShort;  ///< kPause
  /// The second keyframe of a pause or of a closure letter (TimingModel::closureLetters:
  /// b m p f v): the same shape, marking the end of the hold and the start of the move
  /// into the next sound (TimingModel::pauseReleaseSec, TimingModel::closureHoldSec).
  bool hold = false;
  bool wordEnd = false;       ///< the last letter of a word: a word gap follows
  std::string label;          ///< "m", "ş", "pause_short", "pause_long" or "rest"
  std::string sourceText;     ///< what the input has there ("x", "12", ",", "")
  core::SourceLoc loc;        ///< the letter or punctuation; file-level for rest
  double timeSec = 0.0;       ///< when the face shows exactly this shape
  double durationSec = 0.0;   ///< time to the next keyframe (the tail for the last)
  /// The expression degrees the tags ask for from this keyframe on (sorted by name;
  /// only active ones). The face reaches them over TimingModel::expressionRampSec.
  std::vector<ExpressionDegree> expressions;
};

/// One expression change: from `fromDegree` at startSec to `toDegree` at endSec along
/// anim::smoothRamp. Changes take effect at the keyframe of the next letter after the
/// tag; tags before the first letter at time 0 (the face has them as speech starts,
/// as in the paper's Figure 6); tags after the last letter at the final rest.
struct ExpressionRamp {
  std::string name;
  double startSec = 0.0;
  double endSec = 0.0;
  double fromDegree = 0.0;
  double toDegree = 0.0;
  int keyframe = 0;     ///< the keyframe at which it takes effect
  core::SourceLoc loc;  ///< the (last) tag that asked for it
};

/// When a voice says one letter of the script, on the audio's clock: from startSec until
/// endSec (the next sound, or the silence of a pause, begins). lib/audio makes these
/// from espeak-ng's phoneme events; any aligner (a recorded voice) could.
struct SoundSpan {
  double startSec = 0.0;
  double endSec = 0.0;
};

/// The schedule of a script: keyframes in time order and expression ramps.
class Timeline {
 public:
  const std::string& fileName() const { return fileName_; }
  const std::vector<Keyframe>& keyframes() const { return keys_; }
  const std::vector<ExpressionRamp>& ramps() const { return ramps_; }
  const TimingModel& timing() const { return timing_; }
  /// From time 0 to the end of the tail after the final rest keyframe.
  double durationSec() const { return durationSec_; }

  /// Every expression the script uses, sorted.
  std::vector<std::string> expressionNames() const;
  /// The degree of one expression at a time, following its ramps (0 when off).
  double expressionDegreeAt(std::string_view name, double timeSec) const;
  /// The expressions active at a time (degree > 1e-6), sorted by name.
  std::vector<ExpressionDegree> expressionsAt(double timeSec) const;
  /// The keyframe k with t_k ≤ t < t_{k+1} (0 before the start, the last one after it).
  int segmentAt(double timeSec) const;

 private:
  friend Timeline buildTimeline(const text::Script& script, const TimingModel& timing,
                                const std::vector<SoundSpan>& alignment);
  std::string fileName_;
  std::vector<Keyframe> keys_;
  std::vector<ExpressionRamp> ramps_;
  /// Per expression name, the indices into ramps_ in start order (for fast lookup).
  std::vector<std::pair<std::string, std::vector<std::size_t>>> rampsByName_;
  TimingModel timing_;
  double durationSec_ = 0.0;
};

/// Schedules a script (docs/anim.md, "Timeline") with `timing` (a letter database's,
/// LetterDatabase::timing(), at the run's rate). Throws core::InputError when the timing
/// model is invalid.
///
/// With an `alignment` (one span per letter of the script, in order) the letters are not
/// timed by the model but placed where the voice says them: letter i's keyframe at
/// leadInSec + alignment[i].startSec (the audio starts after the lead-in), a pause's
/// keyframe where the letter before it ends and its hold pauseReleaseSec (at most half
/// the silence) before the letter after it, the final rest where the last letter ends.
/// A closure letter's release key lies min(closureHoldSec, half its span) after its start.
/// The expression ramps and the tail stay physical times. An alignment of the wrong
/// length is a core::InternalError.
Timeline buildTimeline(const text::Script& script, const TimingModel& timing,
                       const std::vector<SoundSpan>& alignment = {});

/// One frame at a fixed rate: where it lies between two keyframes and what it shows.
struct FrameSample {
  int index = 0;         ///< 0-based; frame files are numbered index + 1
  double timeSec = 0.0;  ///< index / fps
  int fromKey = 0;       ///< the keyframe before (or at) the frame
  int toKey = 0;         ///< the keyframe after it (== fromKey after the last keyframe)
  double u = 0.0;        ///< normalised time between the two, 0..1
  /// How far the frame lies from fromKey towards toKey, by the interpolation it was
  /// sampled with. kCosine: the shape fraction s = (2/π)·arccos(1 − u) (the paper's
  /// cosine scheme at a fixed frame rate), the face is (1 − s)·shape(fromKey) +
  /// s·shape(toKey). kSmooth: s = u; every channel follows its own monotone spline through
  /// the keys (anim::smoothFrame), so no one fraction describes the face.
  double s = 0.0;
  int ownerKey = 0;       ///< the keyframe whose shape dominates: fromKey if s < 0.5
  bool isKeyframe = false;  ///< the frame falls on fromKey's time (within 1 µs)
  std::vector<ExpressionDegree> expressions;  ///< active degrees at timeSec
};

/// Frames of a timeline at `fps`: floor(duration · fps) + 1 (frame 0 at time 0).
int frameCount(const Timeline& timeline, double fps);
/// A pure function of the timeline, the frame index, the rate and the interpolation
/// (which decides only FrameSample::s and ownerKey).
FrameSample sampleFrame(const Timeline& timeline, int frameIndex, double fps,
                        Interpolation interpolation = Interpolation::kSmooth);
/// All frames, in order.
std::vector<FrameSample> sampleFrames(const Timeline& timeline, double fps,
                                      Interpolation interpolation = Interpolation::kSmooth);

}  // namespace faceanim::anim
