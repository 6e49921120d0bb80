#include "render/lights.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "render/sampling.h"

namespace faceanim::render {

std::vector<PreparedLight> prepareLights(const std::vector<Light>& lights) {
  std::vector<PreparedLight> prepared;
  prepared.reserve(lights.size());
  for (const Light& l : lights) {
    PreparedLight pl;
    pl.light = &l;
    pl.irradiance = l.colour * l.intensity;
    pl.soft = l.shadows && (l.kind == LightKind::kDirectional ? l.angleDeg > 0.0f : l.radiusMm > 0.0f);
    if (l.kind == LightKind::kDirectional) {
      orthonormalBasis(l.direction, pl.tangent, pl.bitangent);
      const float r = std::tan(glm::radians(l.angleDeg));
      pl.tangent *= r;
      pl.bitangent *= r;
    }
    prepared.push_back(pl);
  }
  return prepared;
}

bool sampleLight(const PreparedLight& pl, bool soft, glm::vec2 disc, glm::vec3 origin,
                 LightSample& out) {
  const Light& light = *pl.light;
  out.irradiance = pl.irradiance;
  out.distanceMm = std::numeric_limits<float>::infinity();
  if (light.kind == LightKind::kDirectional) {
    out.toLight = soft ? glm::normalize(light.direction + disc.x * pl.tangent + disc.y * pl.bitangent)
                       : light.direction;
    return true;
  }
  glm::vec3 target = light.position;
  const glm::vec3 d0 = light.position - origin;
  const float centreDist = glm::length(d0);
  if (centreDist <= 0.0f) return false;
  if (soft) {
    glm::vec3 t, b;
    orthonormalBasis(d0 / centreDist, t, b);
    target += light.radiusMm * (disc.x * t + disc.y * b);
  }
  const glm::vec3 d = target - origin;
  out.distanceMm = glm::length(d);
  if (out.distanceMm <= 0.0f) return false;
  out.toLight = d / out.distanceMm;
  const float scale = 1000.0f / centreDist;
  out.irradiance *= scale * scale;
  return true;
}

}  // namespace faceanim::render
