#include "deform/muscle.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace faceanim::deform {

namespace {
constexpr float kHalfPi = std::numbers::pi_v<float> / 2.0f;
}  // namespace

float radialFalloff(float distance, float fallStart, float fallFinish) {
  if (!(distance >= 0.0f) || !(distance < fallFinish)) return 0.0f;
  if (distance <= fallStart) {
    // r = cos((1 − D/Rs)·π/2): 0 at V1, 1 at Rs (paper section 4.2, first case).
    return std::cos((1.0f - distance / fallStart) * kHalfPi);
  }
  // r = cos(((D − Rs)/(Rf − Rs))·π/2): 1 at Rs, 0 at Rf (paper section 4.2, second case).
  const float r = std::cos(((distance - fallStart) / (fallFinish - fallStart)) * kHalfPi);
  return std::max(r, 0.0f);
}

float angularFalloff(float alphaRad, float zoneRad, AngularFalloff angular) {
  if (!(alphaRad >= 0.0f) || !(alphaRad <= zoneRad) || !(zoneRad > 0.0f)) return 0.0f;
  if (angular == AngularFalloff::kPrintedCosine) return std::cos(alphaRad);  // a = cos α
  // a = cos((α/θ)·π/2) (design.md): fades to exactly 0 at the zone's edge.
  return std::max(std::cos((alphaRad / zoneRad) * kHalfPi), 0.0f);
}

float clampContraction(const face::Muscle& m, float c) {
  if (!std::isfinite(c)) return 0.0f;
  return std::clamp(c, m.clampMin, m.clampMax);
}

glm::vec3 unitMuscleDisplacement(const face::Muscle& m, const glm::vec3& p,
                                 AngularFalloff angular) {
  const glm::vec3 toP = p - m.v1;      // V1→P
  const glm::vec3 axis = m.v2 - m.v1;  // V1→V2
  const float d = glm::length(toP);    // D = |P − V1|
  const float axisLen = glm::length(axis);
  if (!(d > 0.0f) || !(axisLen > 0.0f) || !(d < m.fallFinish)) return glm::vec3(0.0f);
  const float cosAlpha = std::clamp(glm::dot(toP, axis) / (d * axisLen), -1.0f, 1.0f);
  const float alpha = std::acos(cosAlpha);
  const float zone = m.zoneDeg * (std::numbers::pi_v<float> / 180.0f);
  const float a = angularFalloff(alpha, zone, angular);
  const float r = radialFalloff(d, m.fallStart, m.fallFinish);
  // P' − P = k·a·r·(P→V1)/|P→V1| (paper section 4.2; Waters 1987).
  return (m.springK * a * r / d) * (-toP);
}

}  // namespace faceanim::deform
