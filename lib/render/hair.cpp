#include "render/hair.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace faceanim::render {

namespace {

/// Scheuermann (2004), "Hair Rendering and Shading", StrandSpecular: the Kajiya–Kay
/// lobe about the shifted tangent t.
float strandSpecular(glm::vec3 t, glm::vec3 h, float exponent) {
  const float tDotH = glm::dot(t, h);
  const float sin2 = std::max(0.0f, 1.0f - tDotH * tDotH);
  const float x = std::clamp(tDotH + 1.0f, 0.0f, 1.0f);
  const float dirAtten = x * x * (3.0f - 2.0f * x);  // smoothstep(−1, 0, T·H)
  return dirAtten * std::pow(sin2, 0.5f * exponent);
}

}  // namespace

glm::vec3 shadeFibre(const FibreLook& look, glm::vec3 tangent, glm::vec3 normal, glm::vec3 toLight,
                     glm::vec3 toEye, glm::vec3 irradiance) {
  const float tDotL = glm::dot(tangent, toLight);
  const float sinTL = std::sqrt(std::max(0.0f, 1.0f - tDotL * tDotL));
  glm::vec3 result = look.colour * sinTL;
  if (look.specular > 0.0f) {
    const glm::vec3 hv = toLight + toEye;
    const float hl = glm::length(hv);
    if (hl > 1e-6f) {
      const glm::vec3 h = hv / hl;
      const float s = std::tan(look.shiftDeg * (3.14159265f / 180.0f));
      const glm::vec3 t1 = glm::normalize(tangent - s * normal);
      const glm::vec3 t2 = glm::normalize(tangent + 1.5f * s * normal);
      const float primary = strandSpecular(t1, h, kFibrePrimaryExponent);
      const float secondary = strandSpecular(t2, h, kFibreSecondaryExponent);
      const float cmax = std::max({look.colour.x, look.colour.y, look.colour.z, 1e-4f});
      result +=
          look.specular * sinTL * (glm::vec3(primary) + (0.5f * secondary / cmax) * look.colour);
    }
  }
  return result * irradiance;
}

}  // namespace faceanim::render
