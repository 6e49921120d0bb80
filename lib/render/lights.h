#pragma once

// The scene's lights as the integrator samples them: a directional light as a disc of
// directions (its angular radius), a point light as a sphere (its radius).

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/scene.h"

namespace faceanim::render {

/// A light with what every sample needs precomputed.
struct PreparedLight {
  const Light* light = nullptr;
  glm::vec3 irradiance{0.0f};  ///< colour · intensity
  glm::vec3 tangent{0.0f};     ///< directional: the source's disc axes,
  glm::vec3 bitangent{0.0f};   ///< scaled by tan(angle)
  bool soft = false;           ///< has an extent and casts shadows: sampled per sample
};

/// One PreparedLight per light of `lights` (which must outlive them).
std::vector<PreparedLight> prepareLights(const std::vector<Light>& lights);

/// Where a shading point sees a light, and what arrives from there.
struct LightSample {
  glm::vec3 toLight{0.0f};  ///< unit
  float distanceMm = 0.0f;  ///< infinite for a directional light
  glm::vec3 irradiance{0.0f};
};

/// The light seen from `origin`: at its centre, or, when `soft`, at the point `disc`
/// (on the unit disc) of its extent. A point light's irradiance falls off as
/// (1000 mm / distance to its centre)². False when `origin` is at the light's centre.
bool sampleLight(const PreparedLight& light, bool soft, glm::vec2 disc, glm::vec3 origin,
                 LightSample& out);

}  // namespace faceanim::render
