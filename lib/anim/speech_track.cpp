#include "anim/speech_track.h"

#include <fmt/format.h>

#include <algorithm>

#include "anim/life.h"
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

std::vector<MouthShape> keyframeShapes(const Timeline& timeline, const LetterDatabase& letters) {
  const std::vector<int> ids = keyShapes(timeline, letters);
  const auto& keys = timeline.keyframes();
  std::vector<MouthShape> shapes;
  shapes.reserve(ids.size());
  for (int id : ids) shapes.push_back(letters.shape(id));
  auto isAnchor = [&](size_t k) {
    return keys[k].kind == KeyKind::kLetter && letters.shape(ids[k]).coarticulation <= 0.0f;
  };
  for (size_t k = 0; k < ids.size(); ++k) {
    const MouthShape& own = letters.shape(ids[k]);
    const float c = own.coarticulation;
    if (c <= 0.0f || keys[k].kind != KeyKind::kLetter) continue;
    // The nearest anchor sound (a vowel, a labial) on each side, not across a pause.
    std::vector<size_t> neighbours;
    for (size_t j = k; j-- > 0;) {
      if (keys[j].kind != KeyKind::kLetter) break;
      if (isAnchor(j)) {
        neighbours.push_back(j);
        break;
      }
    }
    for (size_t j = k + 1; j < ids.size(); ++j) {
      if (keys[j].kind != KeyKind::kLetter) break;
      if (isAnchor(j)) {
        neighbours.push_back(j);
        break;
      }
    }
    if (neighbours.empty()) continue;
    MouthShape& out = shapes[k];
    const float w = c / static_cast<float>(neighbours.size());
    for (size_t m = 0; m < out.contractions.size(); ++m) {
      float v = (1.0f - c) * own.contractions[m];
      for (size_t n : neighbours) v += w * letters.shape(ids[n]).contractions[m];
      out.contractions[m] = v;
    }
    float jaw = (1.0f - c) * own.jawDeg;
    for (size_t n : neighbours) jaw += w * letters.shape(ids[n]).jawDeg;
    out.jawDeg = jaw;
  }
  return shapes;
}

SpeechTrack buildSpeechTrack(const text::Script& script, const LetterDatabase& letters,
                             const ExpressionDatabase& expressions, const RigLimits& rig, double fps,
                             double rate, const std::vector<SoundSpan>& alignment, const LifeOptions& life,
                             Interpolation interpolation) {
  TimingModel timing = letters.timing();
  timing.rate = rate;
  const Timeline timeline = buildTimeline(script, timing, alignment);
  const std::vector<MouthShape> shapes = keyframeShapes(timeline, letters);
  SpeechTrack track;
  track.fps = fps;
  track.durationSec = timeline.durationSec();
  track.interpolation = interpolation;
  const std::vector<FrameSample> samples = sampleFrames(timeline, fps, interpolation);
  const auto& keys = timeline.keyframes();
  track.frames.reserve(samples.size());
  std::vector<const MouthShape*> window;
  std::vector<double> windowSec;
  for (const FrameSample& s : samples) {
    SpeechFrame f;
    f.timeSec = s.timeSec;
    for (const ExpressionDegree& e : s.expressions) f.expressions.emplace_back(e.name, e.degree);
    const ExpressionSum sum = sumExpressions(expressions, f.expressions, rig);
    if (interpolation == Interpolation::kCosine) {
      const MouthShape& from = shapes[static_cast<size_t>(s.fromKey)];
      const MouthShape& to = shapes[static_cast<size_t>(s.toKey)];
      f.state = composeFrame(from, to, static_cast<float>(s.s), sum, rig);
    } else {
      // The frame's interval and one key on each side: all the monotone spline reads.
      const size_t first = static_cast<size_t>(std::max(s.fromKey - 1, 0));
      const size_t last = std::min(static_cast<size_t>(s.toKey) + 1, keys.size() - 1);
      window.clear();
      windowSec.clear();
      for (size_t k = first; k <= last; ++k) {
        window.push_back(&shapes[k]);
        windowSec.push_back(keys[k].timeSec);
      }
      f.state = smoothFrame(window, windowSec, static_cast<size_t>(s.fromKey) - first, s.u, sum, rig);
    }
    const Keyframe& owner = timeline.keyframes()[static_cast<size_t>(s.ownerKey)];
    f.letter = owner.label;
    f.kind = kindName(owner);
    f.shape = shapes[static_cast<size_t>(s.ownerKey)].name;  // coarticulation keeps the name
    f.source = owner.loc.line > 0 ? fmt::format("{}:{}", owner.loc.line, owner.loc.column) : std::string();
    f.keyframe = s.isKeyframe;
    f.fraction = s.s;
    track.frames.push_back(std::move(f));
  }
  addLife(track, timeline, expressions, rig, life);
  return track;
}

}  // namespace faceanim::anim
