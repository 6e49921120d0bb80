#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "anim/expressions.h"
#include "anim/interpolation.h"
#include "anim/letters.h"
#include "anim/life.h"
#include "anim/timeline.h"
#include "core/face_state.h"
#include "text/script.h"

namespace faceanim::anim {

/// One frame of a spoken text: the face state to deform and what the timing sidecar
/// (output/sidecar.h) writes of it.
struct SpeechFrame {
  double timeSec = 0.0;
  core::FaceState state;
  std::string letter;   ///< the letter (UTF-8) or pause character it moves to; "" for rest
  std::string kind;     ///< "letter", "short_pause", "long_pause" or "rest"
  std::string shape;    ///< the letter database shape it moves to
  std::string source;   ///< "line:column" of that letter in the input; "" for rest
  bool keyframe = false;   ///< the frame lands on its keyframe
  /// How far from the keyframe before towards the next (FrameSample::s): the paper's
  /// cosine shape fraction (section 5.2) with Interpolation::kCosine, the normalised time
  /// with kSmooth.
  double fraction = 0.0;
  float blink = 0.0f;      ///< how far a blink has shut the eyes, 0..1 (anim/life.h)
  /// The active expressions at this frame, canonical name → (ramped) degree.
  std::vector<std::pair<std::string, double>> expressions;
};

/// A whole text as frames at a fixed rate, all of them in memory (SpeechFrames computes
/// them one at a time instead).
struct SpeechTrack {
  double fps = 25.0;
  double durationSec = 0.0;
  Interpolation interpolation = Interpolation::kSmooth;  ///< how the frames were blended
  std::vector<SpeechFrame> frames;
};

/// The shape every keyframe of a timeline moves to: its letter's (ğ: the one before; a
/// pause its pause shape; rest the rest shape), with coarticulation: a shape with
/// coarticulation c > 0 (t d n l r k g h y s z …) becomes (1 − c)·itself + c·(the mean of
/// the nearest "anchor" sounds on each side within the phrase: letters whose shapes have
/// c = 0, the vowels and the labials), contractions and jaw alike; held muscles, the
/// tongue and the lip seal stay the letter's own (a t keeps its tip on the ridge between
/// two a's). So "ana" keeps the jaw open through the n, as a speaker's does, instead
/// of snapping shut on every consonant. Each keeps its database name.
///
/// Then, with `expressionJawDeg` (the expressions' summed jaw_deg at each keyframe's time,
/// ExpressionSum::jawDeg), each shape that holds no muscle takes the expressions' jaw in
/// at its key (jaw = max(jaw_deg, expression_jaw · E_jaw), speech.h's rule) and lets no
/// more through between keys (expression_jaw 0), so the speed limits see the jaw the face
/// shows. Last, the articulators' speed limits (LetterDatabase::speed, docs/anim.md
/// "Articulator speed"): a channel that changes faster between two keys than its rate
/// allows is pulled towards its neighbour's value, except on the keys that need it (the
/// jaw of b m p f v, the seal of b m p, the tongue tip or back a shape puts at 0.5 or
/// more, the muscles a shape holds).
std::vector<MouthShape> keyframeShapes(const Timeline& timeline, const LetterDatabase& letters,
                                       const std::vector<float>& expressionJawDeg = {});

/// Schedules `script` on the timeline (lib/anim/timeline.h) with the letter database's
/// timing model (LetterDatabase::timing(): its durations and closure letters) at speaking
/// rate `rate`, samples it at `fps` and applies the frame rule (speech.h) with the letter
/// database to every frame, blending the keyframes by `interpolation` (smoothFrame, or
/// composeFrame for the paper's cosine scheme). A letter whose entry is "previous" (ğ)
/// shows the shape of the keyframe before it. With an `alignment` (one span per letter,
/// e.g. from lib/audio) the letters are timed by the voice instead of the timing model
/// (buildTimeline). With life.enabled the face also blinks, looks about and moves its
/// head (anim::addLife, after the frame rule); by default it shows the text's motion only
/// (`say --still`).
SpeechTrack buildSpeechTrack(const text::Script& script, const LetterDatabase& letters,
                             const ExpressionDatabase& expressions, const RigLimits& rig,
                             double fps, double rate = 1.0,
                             const std::vector<SoundSpan>& alignment = {},
                             const LifeOptions& life = {},
                             Interpolation interpolation = Interpolation::kSmooth);

/// The frames of buildSpeechTrack computed on demand: frame(i) is bit for bit
/// buildSpeechTrack(…).frames[i], but nothing per frame is stored. What it keeps grows
/// with the text (the timeline's keyframes and their shapes), not with the number of
/// frames, so a `say --frames` shard computes only the states it renders, and the
/// sidecar is written frame by frame (output/sidecar.h). `expressions` and `rig` must
/// outlive it.
class SpeechFrames {
 public:
  SpeechFrames(const text::Script& script, const LetterDatabase& letters,
               const ExpressionDatabase& expressions, const RigLimits& rig, double fps,
               double rate = 1.0, const std::vector<SoundSpan>& alignment = {},
               const LifeOptions& life = {}, Interpolation interpolation = Interpolation::kSmooth);

  double fps() const { return fps_; }
  double durationSec() const { return timeline_.durationSec(); }
  Interpolation interpolation() const { return interpolation_; }
  /// The number of frames: frameCount(timeline, fps).
  int count() const { return count_; }
  /// Frame `index` (0-based, < count()), computed from the keyframes around it.
  SpeechFrame frame(int index) const;
  /// The timeline the frames sample.
  const Timeline& timeline() const { return timeline_; }

 private:
  const ExpressionDatabase& expressions_;
  const RigLimits& rig_;
  double fps_;
  Interpolation interpolation_;
  Timeline timeline_;
  std::vector<MouthShape> shapes_;  ///< keyframeShapes: one per keyframe
  std::optional<LifePlan> life_;    ///< the blinks, gaze and head motion, when enabled
  int count_ = 0;
};

}  // namespace faceanim::anim
