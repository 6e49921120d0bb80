#include "anim/speech_track.h"

#include <fmt/format.h>

#include "anim/speech.h"
#include "anim/timeline.h"
#include "core/error.h"
#include "core/utf8.h"

namespace faceanim::anim {
namespace {

const char* kindName(const Keyframe& k) {
  switch (k.kind) {
    case KeyKind::kRest: return "rest";
    case KeyKind::kLetter: return "letter";
    case KeyKind::kPause: return k.pause == text::PauseKind::kShort ? "short_pause" : "long_pause";
  }
  return "rest";
}

/// The letter database shape of every keyframe; ğ ("previous") takes the shape before.
std::vector<int> keyShapes(const Timeline& timeline, const LetterDatabase& letters) {
  std::vector<int> shapes;
  shapes.reserve(timeline.keyframes().size());
  for (const Keyframe& k : timeline.keyframes()) {
    int shape = letters.restShape();
    switch (k.kind) {
      case KeyKind::kRest: shape = letters.restShape(); break;
      case KeyKind::kPause:
        shape = k.pause == text::PauseKind::kShort ? letters.shortPauseShape() : letters.longPauseShape();
        break;
      case KeyKind::kLetter: {
        const LetterEntry* e = letters.letter(k.letter);
        if (!e) {
          throw core::InternalError(
              fmt::format("the letter database has no entry for \"{}\"", core::toUtf8(k.letter)));
        }
        shape = e->shape >= 0 ? e->shape : (shapes.empty() ? letters.restShape() : shapes.back());
        break;
      }
    }
    shapes.push_back(shape);
  }
  return shapes;
}

}  // namespace

std::vector<float> expressionSum(const ExpressionDatabase& expressions,
                                 const std::vector<std::pair<std::string, double>>& degrees,
                                 const RigLimits& rig) {
  std::vector<float> sum(rig.muscles.size(), 0.0f);
  for (const auto& [name, degree] : degrees) {
    for (const auto& [muscle, value] : expressions.musclesAt(name, degree)) {
      const int m = rig.find(muscle);
      if (m >= 0) sum[static_cast<size_t>(m)] += value;
    }
  }
  return sum;
}

SpeechTrack buildSpeechTrack(const text::Script& script, const LetterDatabase& letters,
                             const ExpressionDatabase& expressions, const RigLimits& rig, double fps) {
  const Timeline timeline = buildTimeline(script);
  const std::vector<int> shapes = keyShapes(timeline, letters);
  SpeechTrack track;
  track.fps = fps;
  track.durationSec = timeline.durationSec();
  const std::vector<FrameSample> samples = sampleFrames(timeline, fps);
  track.frames.reserve(samples.size());
  for (const FrameSample& s : samples) {
    SpeechFrame f;
    f.timeSec = s.timeSec;
    for (const ExpressionDegree& e : s.expressions) f.expressions.emplace_back(e.name, e.degree);
    const std::vector<float> sum = expressionSum(expressions, f.expressions, rig);
    const MouthShape& from = letters.shape(shapes[static_cast<size_t>(s.fromKey)]);
    const MouthShape& to = letters.shape(shapes[static_cast<size_t>(s.toKey)]);
    f.state = composeFrame(from, to, static_cast<float>(s.s), sum, rig);
    const Keyframe& owner = timeline.keyframes()[static_cast<size_t>(s.ownerKey)];
    f.letter = owner.label;
    f.kind = kindName(owner);
    f.shape = letters.shape(shapes[static_cast<size_t>(s.ownerKey)]).name;
    f.source = owner.loc.line > 0 ? fmt::format("{}:{}", owner.loc.line, owner.loc.column) : std::string();
    f.keyframe = s.isKeyframe;
    f.fraction = s.s;
    track.frames.push_back(std::move(f));
  }
  return track;
}

}  // namespace faceanim::anim
