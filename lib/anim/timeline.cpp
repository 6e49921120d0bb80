#include "anim/timeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "anim/interpolation.h"
#include "core/error.h"
#include "core/utf8.h"

namespace faceanim::anim {
namespace {

constexpr double kKeyEpsilonSec = 1e-6;
constexpr double kActiveEpsilon = 1e-6;

struct PendingChange {
  std::string name;
  int degreeAfter = 0;
  core::SourceLoc loc;
};

}  // namespace

std::vector<std::string> Timeline::expressionNames() const {
  std::vector<std::string> names;
  for (const auto& [name, indices] : rampsByName_) names.push_back(name);
  return names;
}

double Timeline::expressionDegreeAt(std::string_view name, double timeSec) const {
  const auto byName = std::find_if(rampsByName_.begin(), rampsByName_.end(),
                                   [&](const auto& entry) { return entry.first == name; });
  if (byName == rampsByName_.end()) return 0.0;
  // The last ramp of this expression that has started decides; each ramp starts from
  // the degree the previous one had reached, so the curve is continuous.
  const std::vector<std::size_t>& indices = byName->second;
  const auto it = std::upper_bound(indices.begin(), indices.end(), timeSec,
                                   [&](double t, std::size_t i) { return t < ramps_[i].startSec; });
  if (it == indices.begin()) return 0.0;
  const ExpressionRamp& last = ramps_[*(it - 1)];
  if (timeSec >= last.endSec || last.endSec <= last.startSec) return last.toDegree;
  const double x = (timeSec - last.startSec) / (last.endSec - last.startSec);
  return last.fromDegree + (last.toDegree - last.fromDegree) * smoothRamp(x);
}

std::vector<ExpressionDegree> Timeline::expressionsAt(double timeSec) const {
  std::vector<ExpressionDegree> out;
  for (const auto& [name, indices] : rampsByName_) {
    const double d = expressionDegreeAt(name, timeSec);
    if (d > kActiveEpsilon) out.push_back({name, d});
  }
  return out;
}

int Timeline::segmentAt(double timeSec) const {
  if (keys_.empty()) return 0;
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), timeSec,
                                   [](double t, const Keyframe& k) { return t < k.timeSec; });
  return std::max(0, static_cast<int>(it - keys_.begin()) - 1);
}

namespace {

/// Pass 2 with an alignment: keyframes where the voice says the letters (timeline.h).
void placeAligned(std::vector<Keyframe>& keys, const TimingModel& timing,
                  const std::vector<SoundSpan>& alignment) {
  const double lead = timing.leadInSec;
  std::size_t letter = 0;  // letters placed so far
  double silenceStart = 0.0, silenceEnd = 0.0;  // of the latest pause
  for (std::size_t i = 0; i < keys.size(); ++i) {
    Keyframe& k = keys[i];
    const double prevEnd = lead + (letter > 0 ? alignment[letter - 1].endSec : 0.0);
    if (i == 0) {
      k.timeSec = 0.0;
    } else if (k.kind == KeyKind::kLetter && !k.hold) {
      const SoundSpan& span = alignment[letter++];
      k.timeSec = lead + span.startSec;
      if (i + 1 < keys.size() && keys[i + 1].kind == KeyKind::kLetter && keys[i + 1].hold) {
        // A stop's silent closure comes before the burst the voice marks: when the
        // phoneme is too short to hold closureHoldSec after its start, the lips close
        // earlier, by the rest of it, at most half the time since the key before.
        const double after = timing.closureHoldFor(span.endSec - span.startSec);
        const double before = std::min(timing.closureHoldSec - after, 0.5 * (k.timeSec - keys[i - 1].timeSec));
        k.timeSec -= std::max(before, 0.0);
      }
    } else if (k.kind == KeyKind::kLetter) {
      // A closure's release: min(closureHoldSec, half the phoneme's span) after its start.
      const SoundSpan& span = alignment[letter - 1];
      k.timeSec = lead + span.startSec + timing.closureHoldFor(span.endSec - span.startSec);
    } else if (k.kind == KeyKind::kPause && !k.hold) {
      // The silence between the letters around the pause; after the last letter the
      // voice has stopped, so the pause lasts as long as the model says.
      silenceStart = prevEnd;
      silenceEnd = letter < alignment.size()
                       ? lead + alignment[letter].startSec
                       : silenceStart + (k.pause == text::PauseKind::kLong ? timing.longPauseSec
                                                                           : timing.shortPauseSec) /
                                            timing.rate;
      k.timeSec = silenceStart;
    } else if (k.kind == KeyKind::kPause) {
      const double silence = std::max(silenceEnd - silenceStart, 0.0);
      k.timeSec = silenceEnd - std::min(timing.pauseReleaseSec, 0.5 * silence);
    } else {  // the final rest: where the voice stops, or after a closing pause
      k.timeSec = keys[i - 1].kind == KeyKind::kPause ? silenceEnd : prevEnd;
    }
    // Keys never run backwards, even where the voice gives two letters one instant.
    if (i > 0) k.timeSec = std::max(k.timeSec, keys[i - 1].timeSec);
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    keys[i].durationSec = i + 1 < keys.size() ? keys[i + 1].timeSec - keys[i].timeSec : timing.tailSec;
  }
}

}  // namespace

Timeline buildTimeline(const text::Script& script, const TimingModel& timing,
                       const std::vector<SoundSpan>& alignment) {
  timing.validate();
  Timeline tl;
  tl.fileName_ = script.fileName;
  tl.timing_ = timing;
  std::vector<Keyframe>& keys = tl.keys_;

  Keyframe rest;
  rest.kind = KeyKind::kRest;
  rest.label = "rest";
  rest.loc = {script.fileName, 0, 0};
  keys.push_back(rest);

  // Pass 1: keyframes in order, with the expression changes each one takes.
  std::map<int, std::vector<PendingChange>> changesAt;  // keyframe index → changes
  std::vector<PendingChange> pending;
  bool seenLetter = false;
  for (const text::Item& item : script.items) {
    switch (item.kind) {
      case text::ItemKind::kExpression:
        if (!seenLetter) {
          changesAt[0].push_back({item.expression.name, item.expression.degreeAfter, item.loc});
        } else {
          pending.push_back({item.expression.name, item.expression.degreeAfter, item.loc});
        }
        break;
      case text::ItemKind::kWordBreak:
        if (keys.back().kind == KeyKind::kLetter) keys.back().wordEnd = true;
        break;
      case text::ItemKind::kLetter: {
        Keyframe k;
        k.kind = KeyKind::kLetter;
        k.letter = item.letter;
        k.label = core::toUtf8(item.letter);
        k.sourceText = item.sourceText;
        k.loc = item.loc;
        const bool closure = timing.holdsClosure(item.letter);
        keys.push_back(k);
        seenLetter = true;
        if (!pending.empty()) {
          auto& at = changesAt[static_cast<int>(keys.size()) - 1];
          at.insert(at.end(), pending.begin(), pending.end());
          pending.clear();
        }
        if (closure) {  // the closure's release: the same shape, TimingModel::closureHoldSec on
          k.hold = true;
          keys.push_back(std::move(k));
        }
        break;
      }
      case text::ItemKind::kPause: {
        Keyframe k;
        k.kind = KeyKind::kPause;
        k.pause = item.pause;
        k.label = item.label();
        k.sourceText = item.sourceText;
        k.loc = item.loc;
        keys.push_back(k);
        k.hold = true;
        keys.push_back(std::move(k));
        break;
      }
    }
  }
  keys.push_back(rest);  // the final rest
  if (!pending.empty()) {
    auto& at = changesAt[static_cast<int>(keys.size()) - 1];
    at.insert(at.end(), pending.begin(), pending.end());
  }

  // Pass 2: times. A pause holds its shape, then releases into the next sound.
  const auto letterKeys = static_cast<std::size_t>(
      std::count_if(keys.begin(), keys.end(), [](const Keyframe& k) { return k.kind == KeyKind::kLetter && !k.hold; }));
  if (!alignment.empty() && alignment.size() != letterKeys) {
    throw core::InternalError(fmt::format("an alignment of {} sounds for {} letters", alignment.size(), letterKeys));
  }
  double t = 0.0;
  for (std::size_t i = 0; i < keys.size() && alignment.empty(); ++i) {
    Keyframe& k = keys[i];
    k.timeSec = t;
    const bool last = i + 1 == keys.size();
    switch (k.kind) {
      case KeyKind::kRest:
        k.durationSec = last ? timing.tailSec : timing.leadInSec;
        break;
      case KeyKind::kLetter: {
        // A closure letter: its closure key lasts the hold, its release key the rest of the
        // letter (and the word gap, which follows the letter's last key).
        const double letterSec = timing.letterSec(k.letter);
        const bool closure = timing.holdsClosure(k.letter);
        const double holdSec = closure ? timing.closureHoldFor(letterSec) : 0.0;
        k.durationSec = closure && !k.hold ? holdSec : letterSec - holdSec;
        if (k.wordEnd) k.durationSec += timing.wordGapSec / timing.rate;
        break;
      }
      case KeyKind::kPause: {
        const double pauseSec =
            (k.pause == text::PauseKind::kLong ? timing.longPauseSec : timing.shortPauseSec) /
            timing.rate;
        const double releaseSec = std::min(timing.pauseReleaseSec, 0.5 * pauseSec);
        k.durationSec = k.hold ? releaseSec : pauseSec - releaseSec;
        break;
      }
    }
    if (!last) t += k.durationSec;
  }
  if (!alignment.empty()) placeAligned(keys, timing, alignment);
  tl.durationSec_ = keys.back().timeSec + keys.back().durationSec;

  // Pass 3: expression targets per keyframe and the ramps between them.
  std::map<std::string, int> targets;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto found = changesAt.find(static_cast<int>(i));
    if (found != changesAt.end()) {
      // Net change per expression at this keyframe (several tags may name the same one).
      std::map<std::string, const PendingChange*> net;
      for (const PendingChange& c : found->second) net[c.name] = &c;
      for (const auto& [name, c] : net) {
        ExpressionRamp r;
        r.name = name;
        r.startSec = keys[i].timeSec;
        r.endSec = r.startSec + timing.expressionRampSec;
        r.fromDegree = tl.expressionDegreeAt(name, r.startSec);
        r.toDegree = c->degreeAfter;
        r.keyframe = static_cast<int>(i);
        r.loc = c->loc;
        tl.ramps_.push_back(std::move(r));
        auto byName = std::find_if(tl.rampsByName_.begin(), tl.rampsByName_.end(),
                                   [&](const auto& entry) { return entry.first == name; });
        if (byName == tl.rampsByName_.end()) {
          tl.rampsByName_.push_back({name, {}});
          byName = tl.rampsByName_.end() - 1;
        }
        byName->second.push_back(tl.ramps_.size() - 1);
        if (c->degreeAfter > 0) {
          targets[name] = c->degreeAfter;
        } else {
          targets.erase(name);
        }
      }
    }
    for (const auto& [name, degree] : targets) keys[i].expressions.push_back({name, static_cast<double>(degree)});
  }
  for (const ExpressionRamp& r : tl.ramps_) tl.durationSec_ = std::max(tl.durationSec_, r.endSec);
  std::sort(tl.rampsByName_.begin(), tl.rampsByName_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return tl;
}

int frameCount(const Timeline& timeline, double fps) {
  if (!(fps > 0.0)) throw core::InputError("the frame rate must be positive");
  return static_cast<int>(std::floor(timeline.durationSec() * fps + 1e-9)) + 1;
}

FrameSample sampleFrame(const Timeline& timeline, int frameIndex, double fps, Interpolation interpolation) {
  if (!(fps > 0.0)) throw core::InputError("the frame rate must be positive");
  FrameSample f;
  f.index = frameIndex;
  f.timeSec = static_cast<double>(frameIndex) / fps;
  const auto& keys = timeline.keyframes();
  if (keys.empty()) return f;
  int k = timeline.segmentAt(f.timeSec);
  // A frame a hair before the next keyframe (rounding) is that keyframe.
  if (k + 1 < static_cast<int>(keys.size()) &&
      keys[static_cast<std::size_t>(k + 1)].timeSec - f.timeSec < kKeyEpsilonSec) {
    ++k;
  }
  const Keyframe& from = keys[static_cast<std::size_t>(k)];
  f.fromKey = k;
  f.isKeyframe = std::abs(f.timeSec - from.timeSec) < kKeyEpsilonSec;
  if (k + 1 >= static_cast<int>(keys.size())) {
    f.toKey = k;
    f.ownerKey = k;
  } else {
    const Keyframe& to = keys[static_cast<std::size_t>(k + 1)];
    f.toKey = k + 1;
    const double dt = to.timeSec - from.timeSec;
    f.u = f.isKeyframe || dt <= 0.0 ? 0.0 : std::clamp((f.timeSec - from.timeSec) / dt, 0.0, 1.0);
    f.s = interpolation == Interpolation::kCosine ? cosineShapeFraction(f.u) : f.u;
    f.ownerKey = f.s < 0.5 ? f.fromKey : f.toKey;
  }
  f.expressions = timeline.expressionsAt(f.timeSec);
  return f;
}

std::vector<FrameSample> sampleFrames(const Timeline& timeline, double fps, Interpolation interpolation) {
  const int n = frameCount(timeline, fps);
  std::vector<FrameSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back(sampleFrame(timeline, i, fps, interpolation));
  return out;
}

}  // namespace faceanim::anim
