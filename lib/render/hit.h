#pragma once

#include <glm/vec3.hpp>

#include "face/face.h"

namespace faceanim::render {

/// What a ray hit, in world space.
struct Hit {
  float distance = 0.0f;
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};  ///< interpolated shading normal, unit, facing the ray
  glm::vec3 geometricNormal{0.0f};  ///< the triangle's normal, unit, facing the ray
  face::Material material = face::Material::kSkin;
  bool backFacing = false;  ///< the ray sees the side the vertex normals point away from
  float oil = 0.0f;    ///< skin: how much of the T-zone's oily gloss applies, 0..1
  float flush = 0.0f;  ///< skin: how much of the flush colour applies, 0..1
  float ao = 1.0f;     ///< ambient occlusion (scene.ambient.occlusionMm), 1 = open
};

}  // namespace faceanim::render
