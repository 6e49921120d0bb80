#pragma once

// The shading model of every material: Green's wrap diffuse and two normalised
// Blinn-Phong lobes (a broad sheen and a sharper gloss) sharing Schlick's Fresnel.

#include <glm/vec3.hpp>

#include "render/scene.h"

namespace faceanim::render {

/// A material's per-call constants, computed once per frame.
struct ShadeConstants {
  float exponent = 1.0f;       ///< Blinn-Phong n = 2/r² − 2
  float specNorm = 1.0f;       ///< (n + 8) / 8
  float glossExponent = 1.0f;  ///< the same for the gloss lobe
  float glossNorm = 1.0f;
  float invWrap = 1.0f;        ///< 1 / (1 + w)
};

ShadeConstants shadeConstants(const MaterialParams& m);

/// What varies over one material's surface: the albedo (the skin's flush) and the gloss
/// lobe's reflectance (the skin's oily T-zone).
struct SurfaceLook {
  glm::vec3 albedo{0.0f};
  float gloss = 0.0f;
};

/// The look of `m` where the skin is `oil` oily and `flush` flushed (each 0..1): the
/// albedo colour · (1 + flush · (flushColour − 1)), the gloss gloss → oilyGloss by oil.
SurfaceLook lookAt(const MaterialParams& m, float oil, float flush);

/// Linear-light shading of one surface point by one light, without visibility: the
/// diffuse part with Green's wrap lighting (GPU Gems 1, ch. 16: (N·L + w) / (1 + w),
/// the extra over Lambert tinted by wrapColour) on `look`'s albedo, and two normalised
/// Blinn-Phong lobes ((n + 8) / 8 · (N·H)^n · N·L, n = 2/r² − 2 for roughness r): the
/// broad sheen (specular, roughness) and the sharper gloss (look.gloss, glossRoughness),
/// sharing Schlick's Fresnel of their summed F0. `irradiance` is the light's colour ·
/// intensity; `toLight` and `toEye` are unit.
glm::vec3 shade(const MaterialParams& m, const ShadeConstants& k, const SurfaceLook& look,
                glm::vec3 normal, glm::vec3 toLight, glm::vec3 toEye, glm::vec3 irradiance);

/// shade() with the constants and look computed here, for tests and tools: `oil` and
/// `flush` in 0..1 (see lookAt).
glm::vec3 shadeLight(const MaterialParams& m, glm::vec3 normal, glm::vec3 toLight, glm::vec3 toEye,
                     glm::vec3 irradiance, float oil = 0.0f, float flush = 0.0f);

}  // namespace faceanim::render
