#include "anim/speech.h"

#include <algorithm>
#include <cmath>

#include "anim/interpolation.h"
#include "core/error.h"

namespace faceanim::anim {

ExpressionSum sumExpressions(const ExpressionDatabase& expressions,
                             const std::vector<std::pair<std::string, double>>& degrees,
                             const RigLimits& rig) {
  ExpressionSum sum;
  sum.contractions.assign(rig.muscles.size(), 0.0f);
  for (const auto& [name, degree] : degrees) {
    const Expression* e = expressions.find(name);
    if (e == nullptr) continue;
    for (const auto& [muscle, value] : e->musclesAt(degree)) {
      const int m = rig.find(muscle);
      if (m >= 0) sum.contractions[static_cast<size_t>(m)] += value;
    }
    sum.jawDeg += e->jawDegAt(degree);
    sum.upperLid += e->upperLidAt(degree);
    sum.lowerLid += e->lowerLidAt(degree);
  }
  return sum;
}

std::vector<float> combineShape(const MouthShape& shape, std::span<const float> expressionSum,
                                const RigLimits& rig) {
  const size_t n = rig.muscles.size();
  if (shape.contractions.size() != n || shape.held.size() != n)
    throw core::InternalError("combineShape: the shape was loaded for another rig");
  std::vector<float> c(n, 0.0f);
  for (size_t m = 0; m < n; ++m) {
    const float e = m < expressionSum.size() ? expressionSum[m] : 0.0f;
    const float v = shape.held[m] ? shape.contractions[m] : shape.contractions[m] + e;
    c[m] = std::clamp(v, rig.muscles[m].minValue, rig.muscles[m].maxValue);
  }
  return c;
}

float combineJaw(const MouthShape& shape, float expressionJawDeg, const RigLimits& rig) {
  const bool holds = std::find(shape.held.begin(), shape.held.end(), true) != shape.held.end();
  const float e = std::isfinite(expressionJawDeg) ? expressionJawDeg : 0.0f;
  const float jaw = holds ? shape.jawDeg : std::max(shape.jawDeg, shape.expressionJawShare * e);
  return std::clamp(jaw, 0.0f, std::max(rig.maxJawDeg, 0.0f));
}

core::FaceState combineKey(const MouthShape& shape, const ExpressionSum& expressions,
                           const RigLimits& rig) {
  core::FaceState key;
  key.contractions = combineShape(shape, expressions.contractions, rig);
  key.jawDeg = combineJaw(shape, expressions.jawDeg, rig);
  // The lids add like an ordinary muscle, the same for both eyes.
  auto lid = [](float shapeValue, float e) { return std::clamp(shapeValue + (std::isfinite(e) ? e : 0.0f), -1.0f, 1.0f); };
  for (core::FaceState::Lids& l : key.lids) l = {lid(shape.upperLid, expressions.upperLid), lid(shape.lowerLid, expressions.lowerLid)};
  // The tongue and the lip seal are the letter's alone.
  key.tongue = {shape.tongueTip, shape.tongueBack};
  key.lipSeal = shape.lipSeal;
  return key;
}

core::FaceState composeFrame(const MouthShape& from, const MouthShape& to, float fraction,
                             const ExpressionSum& expressions, const RigLimits& rig) {
  const float s = std::clamp(fraction, 0.0f, 1.0f);
  const core::FaceState a = combineKey(from, expressions, rig);
  const core::FaceState b = combineKey(to, expressions, rig);
  core::FaceState state;
  state.contractions.resize(a.contractions.size());
  forEachChannel(state.contractions.size(),
                 [&](auto channel) { channel(state) = (1.0f - s) * channel(a) + s * channel(b); });
  return state;
}

core::FaceState smoothFrame(std::span<const MouthShape* const> shapes, std::span<const double> timesSec,
                            std::size_t interval, double u, const ExpressionSum& expressions,
                            const RigLimits& rig) {
  if (shapes.empty() || shapes.size() != timesSec.size() || interval >= shapes.size())
    throw core::InternalError("smoothFrame: keyframe shapes and times do not match");
  std::vector<core::FaceState> keys;
  keys.reserve(shapes.size());
  for (const MouthShape* shape : shapes) keys.push_back(combineKey(*shape, expressions, rig));
  core::FaceState state;
  state.contractions.resize(keys[interval].contractions.size());
  std::vector<double> values(keys.size());
  forEachChannel(state.contractions.size(), [&](auto channel) {
    for (std::size_t k = 0; k < keys.size(); ++k) values[k] = channel(keys[k]);
    channel(state) = static_cast<float>(monotoneSpline(timesSec, values, interval, u));
  });
  return state;
}

MouthShape neutralShape(const RigLimits& rig) {
  MouthShape shape;
  shape.name = "neutral";
  shape.contractions.assign(rig.muscles.size(), 0.0f);
  shape.held.assign(rig.muscles.size(), false);
  return shape;
}

}  // namespace faceanim::anim
