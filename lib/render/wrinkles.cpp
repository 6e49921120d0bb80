#include "render/wrinkles.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace faceanim::render {

namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

/// The groove profile g(φ) = ((1 + cos φ)/2)^4 and its derivative.
float groove(float phi) {
  const float c = 0.5f * (1.0f + std::cos(phi));
  return c * c * c * c;
}
float grooveSlope(float phi) {
  const float c = 0.5f * (1.0f + std::cos(phi));
  return -2.0f * std::sin(phi) * c * c * c;  // d/dφ of c⁴ = 4c³ · (−sin φ / 2)
}

/// The largest |g'(φ)|, so that `depth` is the steepest slope (found once, numerically).
float maxGrooveSlope() {
  float m = 0.0f;
  for (int i = 0; i <= 4096; ++i) m = std::max(m, std::abs(grooveSlope(std::numbers::pi_v<float> * static_cast<float>(i) / 4096.0f)));
  return m;
}

}  // namespace

WrinkleField::WrinkleField(const face::Face& face) {
  for (const face::Wrinkle& w : face.wrinkles) {
    Entry e;
    e.w = w;
    if (w.lines == face::Wrinkle::Lines::kRadial) {
      const glm::vec3 d{w.centre.x - w.origin.x, w.centre.y - w.origin.y, 0.0f};
      const float r = glm::length(d);
      e.radialAxis = r > 0.0f ? d / r : glm::vec3(1.0f, 0.0f, 0.0f);
      // Lines `spacing` apart at the centre's distance from the origin.
      e.radialStepRad = w.spacingMm / std::max(r, 1.0f);
    }
    wrinkles_.push_back(e);
  }
}

WrinkleShade WrinkleField::shade(const glm::vec3& rest, const glm::vec3& n,
                                 std::span<const float> strengths) const {
  static const float kMaxSlope = maxGrooveSlope();
  glm::vec3 grad{0.0f};  // ∇h
  float crease = 0.0f;
  for (size_t i = 0; i < wrinkles_.size() && i < strengths.size(); ++i) {
    const float s = strengths[i];
    if (!(s > 0.0f)) continue;
    const Entry& e = wrinkles_[i];
    const face::Wrinkle& w = e.w;
    const glm::vec3 d = rest - w.centre;
    const float rz = std::max(w.radiiMm.x, w.radiiMm.y);
    const float q = (d.x * d.x) / (w.radiiMm.x * w.radiiMm.x) + (d.y * d.y) / (w.radiiMm.y * w.radiiMm.y) +
                    (d.z * d.z) / (rz * rz);
    if (q >= 1.0f) continue;
    float f = (1.0f - q) * (1.0f - q);
    float phi = 0.0f;
    glm::vec3 across{0.0f};  // unit direction of ∇φ
    switch (w.lines) {
      case face::Wrinkle::Lines::kHorizontal:
        phi = d.y * kTwoPi / w.spacingMm;
        across = {0.0f, 1.0f, 0.0f};
        break;
      case face::Wrinkle::Lines::kVertical:
        phi = d.x * kTwoPi / w.spacingMm + std::numbers::pi_v<float>;
        across = {1.0f, 0.0f, 0.0f};
        break;
      case face::Wrinkle::Lines::kRadial: {
        const glm::vec3 o{rest.x - w.origin.x, rest.y - w.origin.y, 0.0f};
        const float r = glm::length(o);
        if (r < 1e-3f) continue;
        const glm::vec3 u = o / r;
        // Only on the centre's side of the origin (the fan opens away from the eye),
        // fading in over the first 2 mm.
        const float side = glm::dot(u, e.radialAxis);
        if (side <= 0.2f) continue;
        const float open = std::min((side - 0.2f) / 0.4f, 1.0f) * std::min(r / 2.0f, 1.0f);
        f *= open * open * (3.0f - 2.0f * open);
        const float theta = std::atan2(glm::dot(glm::vec3(-e.radialAxis.y, e.radialAxis.x, 0.0f), u), side);
        phi = theta / e.radialStepRad * kTwoPi;
        across = {-u.y, u.x, 0.0f};
        break;
      }
    }
    // h = −s·f·A·g(φ) with A·max|g'|·|∇φ| = depth: the slope across the lines is
    // −s·f·depth·g'(φ)/max|g'| (∇φ cancels).
    const float slope = -s * f * w.depth * grooveSlope(phi) / kMaxSlope;
    grad += slope * across;
    crease = std::max(crease, s * f * groove(phi));
  }
  if (crease == 0.0f && grad == glm::vec3(0.0f)) return {n, 0.0f};
  const glm::vec3 tangential = grad - glm::dot(grad, n) * n;
  const glm::vec3 tilted = n - tangential;
  const float len = glm::length(tilted);
  return {len > 0.0f ? tilted / len : n, std::min(crease, 1.0f)};
}

}  // namespace faceanim::render
