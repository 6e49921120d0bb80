#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "face/face.h"
#include "render/vertex_attributes.h"

namespace faceanim::render {

/// What a ray hit, in world space.
struct Hit {
  float distance = 0.0f;
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};  ///< interpolated shading normal, unit, facing the ray
  glm::vec3 geometricNormal{0.0f};  ///< the triangle's normal, unit, facing the ray
  face::Material material = face::Material::kSkin;
  bool backFacing = false;  ///< the ray sees the side the vertex normals point away from
  SurfaceAttributes attributes;  ///< the mesh's per-vertex attributes here (0: none)
  float ao = 1.0f;  ///< ambient occlusion (scene.ambient.occlusionMm), 1 = open
  glm::vec3 albedoScale{1.0f};   ///< multiplies the material's colour (the iris's pattern)
  bool cornea = false;           ///< seen through the eye's cornea (render/eye.h)
  glm::vec3 corneaNormal{0.0f};  ///< then the cornea's normal there, unit, world space
  /// A fibre (hair, brow, lash) rather than a surface: `normal` and `geometricNormal`
  /// then face the ray across the fibre, `tangent` runs along it from root to tip.
  bool fibre = false;
  face::FibreKind fibreKind = face::FibreKind::kHair;
  glm::vec3 tangent{0.0f};  ///< unit, fibres only
  /// On the skin mesh: the hit's point on the rest (subdivided) skin, where the skin's
  /// detail noise is evaluated so that it sticks to the skin (skin.h), and the matrix
  /// that carries a gradient there to world space here (the inverse transpose of the
  /// triangle's rest → pose map).
  bool hasRest = false;
  glm::vec3 restPosition{0.0f};
  glm::mat3 restGradientToWorld{1.0f};
};

}  // namespace faceanim::render
