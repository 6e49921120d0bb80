#include "anim/speech_track.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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


/// One channel of every keyframe's shape: its value, and whether the shape needs it
/// exactly (then it never gives way).
struct ChannelTrack {
  std::vector<float> value;
  std::vector<bool> needed;
};

/// Moves each non-needed value towards its neighbours until no two consecutive keys
/// differ by more than ratePerSec · (their time apart): forward and backward passes,
/// repeated until nothing changes (a few passes; needed keys are fixed points). Where two
/// needed keys lie too far apart for the rate, they stay as they are.
void limitChannel(const std::vector<Keyframe>& keys, float ratePerSec, ChannelTrack& c) {
  if (ratePerSec <= 0.0f || keys.size() < 2) return;
  auto pull = [&](size_t k, size_t from) {
    if (c.needed[k]) return false;
    const float reach = ratePerSec * static_cast<float>(std::abs(keys[k].timeSec - keys[from].timeSec));
    const float v = std::clamp(c.value[k], c.value[from] - reach, c.value[from] + reach);
    if (v == c.value[k]) return false;
    c.value[k] = v;
    return true;
  };
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (size_t k = 1; k < keys.size(); ++k) changed |= pull(k, k - 1);
    for (size_t k = keys.size() - 1; k-- > 0;) changed |= pull(k, k + 1);
    if (!changed) break;
  }
}

/// The articulators' speed limits (LetterDatabase::speed) on the keyframe shapes: the
/// jaw, the tongue's tip and back, the lip seal and every muscle. A channel is needed by
/// the letters that make their sound with it: the jaw by the closures (b m p f v: lips
/// or teeth must meet), the seal by shapes that seal (b m p), the tongue's tip or back
/// by shapes that put it at 0.5 or more (t d n l r; k g), a muscle by the shapes that
/// hold it (the press of b m p, the tuck of f v, the rounding of o ö u ü, ş ç c j).
void limitSpeed(const Timeline& timeline, const LetterDatabase& letters, const std::vector<int>& ids,
                std::vector<MouthShape>& shapes) {
  const ArticulatorSpeed& speed = letters.speed();
  const auto& keys = timeline.keyframes();
  struct Channel {
    float MouthShape::*field;
    float rate;
  };
  for (const Channel ch : {Channel{&MouthShape::jawDeg, speed.jawDegPerSec}, Channel{&MouthShape::tongueTip, speed.tonguePerSec},
                           Channel{&MouthShape::tongueBack, speed.tonguePerSec},
                           Channel{&MouthShape::lipSeal, speed.lipSealPerSec}}) {
    if (ch.rate <= 0.0f) continue;
    ChannelTrack c;
    for (size_t k = 0; k < keys.size(); ++k) {
      const MouthShape& own = letters.shape(ids[k]);
      const bool letter = keys[k].kind == KeyKind::kLetter;
      bool needed = false;
      if (ch.field == &MouthShape::jawDeg) needed = letter && own.closure;
      if (ch.field == &MouthShape::lipSeal) needed = letter && own.lipSeal > 0.0f;
      if (ch.field == &MouthShape::tongueTip || ch.field == &MouthShape::tongueBack)
        needed = letter && own.*ch.field >= 0.5f;
      c.value.push_back(shapes[k].*ch.field);
      c.needed.push_back(needed);
    }
    limitChannel(keys, ch.rate, c);
    for (size_t k = 0; k < keys.size(); ++k) shapes[k].*ch.field = c.value[k];
  }
  if (speed.musclePerSec <= 0.0f) return;
  const size_t muscles = shapes.empty() ? 0 : shapes.front().contractions.size();
  for (size_t m = 0; m < muscles; ++m) {
    ChannelTrack c;
    for (size_t k = 0; k < keys.size(); ++k) {
      const MouthShape& own = letters.shape(ids[k]);
      c.value.push_back(shapes[k].contractions[m]);
      c.needed.push_back(keys[k].kind == KeyKind::kLetter && m < own.held.size() && own.held[m]);
    }
    limitChannel(keys, speed.musclePerSec, c);
    for (size_t k = 0; k < keys.size(); ++k) shapes[k].contractions[m] = c.value[k];
  }
}

}  // namespace

std::vector<MouthShape> keyframeShapes(const Timeline& timeline, const LetterDatabase& letters,
                                       const std::vector<float>& expressionJawDeg) {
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
  // The expressions' jaw at each key (speech.h's rule), so that the speed limit sees
  // the jaw the face really shows there (a pause under SURPRISE drops the jaw).
  for (size_t k = 0; k < shapes.size() && k < expressionJawDeg.size(); ++k) {
    MouthShape& shape = shapes[k];
    if (std::find(shape.held.begin(), shape.held.end(), true) != shape.held.end()) continue;
    shape.jawDeg = std::max(shape.jawDeg, shape.expressionJawShare * expressionJawDeg[k]);
    shape.expressionJawShare = 0.0f;
  }
  limitSpeed(timeline, letters, ids, shapes);
  return shapes;
}

SpeechFrames::SpeechFrames(const text::Script& script, const LetterDatabase& letters,
                           const ExpressionDatabase& expressions, const RigLimits& rig, double fps,
                           double rate, const std::vector<SoundSpan>& alignment,
                           const LifeOptions& life, Interpolation interpolation)
    : expressions_(expressions), rig_(rig), fps_(fps), interpolation_(interpolation) {
  TimingModel timing = letters.timing();
  timing.rate = rate;
  timeline_ = buildTimeline(script, timing, alignment);
  std::vector<float> expressionJaw;
  expressionJaw.reserve(timeline_.keyframes().size());
  for (const Keyframe& k : timeline_.keyframes()) {
    std::vector<std::pair<std::string, double>> degrees;
    for (const ExpressionDegree& e : timeline_.expressionsAt(k.timeSec))
      degrees.emplace_back(e.name, e.degree);
    expressionJaw.push_back(sumExpressions(expressions, degrees, rig).jawDeg);
  }
  shapes_ = keyframeShapes(timeline_, letters, expressionJaw);
  count_ = frameCount(timeline_, fps);
  if (life.enabled) {
    // addLife's plan: drawn once from the timeline and the seed.
    const UpperLidAt upperLid = [&](double t) {
      std::vector<std::pair<std::string, double>> degrees;
      for (const ExpressionDegree& e : timeline_.expressionsAt(t))
        degrees.emplace_back(e.name, e.degree);
      return sumExpressions(expressions, degrees, rig).upperLid;
    };
    life_ = planLife(timeline_, life.seed, upperLid);
  }
}

SpeechFrame SpeechFrames::frame(int index) const {
  if (index < 0 || index >= count_)
    throw core::InternalError(fmt::format("frame {} of a text with {} frames", index, count_));
  const FrameSample s = sampleFrame(timeline_, index, fps_, interpolation_);
  const auto& keys = timeline_.keyframes();
  SpeechFrame f;
  f.timeSec = s.timeSec;
  for (const ExpressionDegree& e : s.expressions) f.expressions.emplace_back(e.name, e.degree);
  const ExpressionSum sum = sumExpressions(expressions_, f.expressions, rig_);
  if (interpolation_ == Interpolation::kCosine) {
    const MouthShape& from = shapes_[static_cast<size_t>(s.fromKey)];
    const MouthShape& to = shapes_[static_cast<size_t>(s.toKey)];
    f.state = composeFrame(from, to, static_cast<float>(s.s), sum, rig_);
  } else {
    // The frame's interval and one key on each side: all the monotone spline reads.
    const size_t first = static_cast<size_t>(std::max(s.fromKey - 1, 0));
    const size_t last = std::min(static_cast<size_t>(s.toKey) + 1, keys.size() - 1);
    std::vector<const MouthShape*> window;
    std::vector<double> windowSec;
    for (size_t k = first; k <= last; ++k) {
      window.push_back(&shapes_[k]);
      windowSec.push_back(keys[k].timeSec);
    }
    f.state =
        smoothFrame(window, windowSec, static_cast<size_t>(s.fromKey) - first, s.u, sum, rig_);
  }
  const Keyframe& owner = keys[static_cast<size_t>(s.ownerKey)];
  f.letter = owner.label;
  f.kind = kindName(owner);
  f.shape = shapes_[static_cast<size_t>(s.ownerKey)].name;  // coarticulation keeps the name
  f.source =
      owner.loc.line > 0 ? fmt::format("{}:{}", owner.loc.line, owner.loc.column) : std::string();
  f.keyframe = s.isKeyframe;
  f.fraction = s.s;
  if (life_) {
    const LifeSample l = sampleLife(*life_, f.timeSec);
    applyLife(l, f.state);
    f.blink = l.blink;
  }
  return f;
}

SpeechTrack buildSpeechTrack(const text::Script& script, const LetterDatabase& letters,
                             const ExpressionDatabase& expressions, const RigLimits& rig,
                             double fps, double rate, const std::vector<SoundSpan>& alignment,
                             const LifeOptions& life, Interpolation interpolation) {
  const SpeechFrames frames(script, letters, expressions, rig, fps, rate, alignment, life,
                            interpolation);
  SpeechTrack track;
  track.fps = fps;
  track.durationSec = frames.durationSec();
  track.interpolation = interpolation;
  track.frames.reserve(static_cast<size_t>(frames.count()));
  for (int i = 0; i < frames.count(); ++i) track.frames.push_back(frames.frame(i));
  return track;
}

}  // namespace faceanim::anim
