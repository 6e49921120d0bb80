#pragma once

// The shading model of the fibres (hair, brows, lashes): Kajiya and Kay's (1989)
// anisotropic model with two specular lobes shifted along the fibre, as Scheuermann
// (2004) applies it to hair after Marschner et al. (2003): the primary lobe (R, the
// reflection off the cuticle) shifted towards the tip, the secondary (TRT, light that
// enters the fibre and leaves after an internal reflection) shifted towards the root and
// tinted by the fibre's colour.

#include <glm/vec3.hpp>

#include "face/fibres.h"

namespace faceanim::render {

/// The look of one kind of fibre (scene [fibres]).
struct FibreLook {
  glm::vec3 colour{0.1f};  ///< diffuse albedo, linear RGB
  float specular = 0.1f;   ///< the primary lobe's strength; the secondary's is half of it
  float shiftDeg = 5.0f;   ///< how far the lobes are tilted: the cuticle scales' angle
};

/// The lashes' least root radius in pixels (render::FaceGeometry::setLashFootprint):
/// 0.15 mm across at the root, a lash is a quarter of a pixel wide at 640×480 in the
/// default portrait, and 4 samples a pixel catch the lashes as a dotted fringe where a
/// person sees their bases merge into a dark line. Drawn at least 0.65 of a pixel across
/// there (tapering as before), they overlap into that line near the root; in a close-up,
/// where a pixel is a tenth of a millimetre, they keep their own width.
inline constexpr float kLashMinPixelRadius = 0.33f;

/// The per-frame constants of the fibre model: the lobes' exponents.
inline constexpr float kFibrePrimaryExponent = 80.0f;
inline constexpr float kFibreSecondaryExponent = 20.0f;

/// One light's contribution to a fibre point, without visibility. `tangent` is the
/// fibre's unit direction (root to tip), `normal` the unit normal of the ribbon facing
/// the viewer, `toLight` and `toEye` unit; `irradiance` the light's colour · intensity.
///
/// Diffuse (Kajiya–Kay 1989, eq. 11): colour · sin(T, L).
/// Specular (Kajiya–Kay eq. 14 with Scheuermann's shifted tangents):
///   T′ = normalize(T + s·N) for the shift s = ±tan(shiftDeg), H = normalize(L + V),
///   lobe = smoothstep(−1, 0, T′·H) · (1 − (T′·H)²)^(p/2)
/// — sin(T′, H)^p, Kajiya–Kay's (T·L T·V + sin(T,L) sin(T,V))^p written with the half
/// vector — primary s = −tan(shift) (towards the tip, exponent kFibrePrimaryExponent,
/// white), secondary s = +1.5·tan(shift) (towards the root, kFibreSecondaryExponent,
/// tinted by colour's hue at half the strength). Both are scaled by sin(T, L) so that light along
/// the fibre gives none.
glm::vec3 shadeFibre(const FibreLook& look, glm::vec3 tangent, glm::vec3 normal, glm::vec3 toLight,
                     glm::vec3 toEye, glm::vec3 irradiance);

}  // namespace faceanim::render
