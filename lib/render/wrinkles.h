#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "face/face.h"

namespace faceanim::render {

/// How much of the ambient light a groove's floor loses at full depth.
inline constexpr float kWrinkleCreaseOcclusion = 0.35f;

/// What the wrinkles (face::Wrinkle) do to one shading point.
struct WrinkleShade {
  glm::vec3 normal;    ///< the shading normal tilted by the grooves (unit length)
  float crease = 0.0f; ///< 0..1: how deep in a groove the point lies (for occlusion)
};

/// The face's fine wrinkles as a wrinkle map: a height field of grooves over the rest
/// pose whose strength the pose gives per frame (deform::Pose::wrinkles). Each wrinkle
/// is a family of parallel (or, radial, fanning) grooves
///
///     h(p) = −s · f(p) · g(φ(p)),   g(φ) = ((1 + cos φ) / 2)^4,
///
/// s the wrinkle's strength, f = (1 − e)² with e the point's squared ellipsoid distance
/// from the wrinkle's centre (0 outside), φ = 2π·(distance across the lines)/spacing
/// (vertical lines shifted by half a spacing, so that none runs down the midline and a
/// pair flanks it). The normal tilts against the height field's slope, scaled so that
/// the steepest slope of a groove at full strength is the wrinkle's `depth`:
///
///     n' = normalize(n − T(∇h)),   T the part tangent to the surface.
///
/// Narrow grooves between wide flats read as folds of skin, not as a ripple.
/// Deterministic and thread-safe (const).
class WrinkleField {
 public:
  explicit WrinkleField(const face::Face& face);

  bool empty() const { return wrinkles_.empty(); }

  /// The tilted normal and crease at a point whose rest-pose position is `rest` and
  /// whose shading normal is `n`, with the pose's strengths (one per face wrinkle;
  /// missing ones count as 0).
  WrinkleShade shade(const glm::vec3& rest, const glm::vec3& n, std::span<const float> strengths) const;

 private:
  struct Entry {
    face::Wrinkle w;
    float radialStepRad = 0.0f;  ///< radial: the angle between two lines
    glm::vec3 radialAxis{};      ///< radial: unit direction from the origin to the centre
  };
  std::vector<Entry> wrinkles_;
};

}  // namespace faceanim::render
