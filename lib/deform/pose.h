#pragma once

#include <array>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace faceanim::deform {

/// A deformed face: what the renderer draws for one frame. Produced by
/// deform::deform(rest face, face state); the rest face supplies the topology.
struct Pose {
  std::vector<glm::vec3> skinPositions;  ///< one per face.skin vertex
  std::vector<glm::vec3> skinNormals;    ///< unit length, one per face.skin vertex
  /// The head's rigid turn (deform::headTransform): what the skull, face.upperTeeth and
  /// every skin vertex of head weight 1 undergo.
  glm::mat4 head{1.0f};
  glm::mat4 lowerTeeth{1.0f};            ///< rigid transform of face.lowerTeeth (head · jaw)
  std::array<glm::mat4, 2> eyes{glm::mat4{1.0f}, glm::mat4{1.0f}};  ///< eyeball → world, per face.eyes (head · eye)
  /// Strength of each of face.wrinkles, 0..1 (clamp of its drivers' weighted
  /// contractions): how deep the renderer shades its grooves.
  std::vector<float> wrinkles;
};

}  // namespace faceanim::deform
