#pragma once

// The eye's optics and its iris: an analytic cornea over the eyeball mesh that reflects
// the lights as a sharp catchlight and refracts the view ray onto the iris, a procedural
// iris (radial fibres, crypts, collarette, a dark limbal ring) and the sclera's soft
// limbus and pinker corners. The eyeball mesh (face::Face::eyeball) stays the surface
// that rays hit and shadow rays start from; this decides what that hit looks like.

#include <algorithm>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "face/face.h"
#include "render/brdf.h"
#include "render/scene.h"
#include "render/vertex_attributes.h"

namespace faceanim::render {

/// The cornea's index of refraction (the cornea and aqueous humour taken as one medium;
/// Gullstrand's schematic eye: cornea 1.376, aqueous 1.336).
inline constexpr float kCorneaIor = 1.376f;
/// The anterior cornea's radius of curvature (Gullstrand: 7.7 mm; adults 7.5–8.0).
inline constexpr float kCorneaRadiusMm = 7.8f;

/// The shape of one eyeball in its own frame (centred at the origin, looking down +z),
/// measured from its mesh: the iris's and pupil's radii, the iris's depth, and the cornea
/// sphere that meets the eyeball's sphere at the limbus (the iris's rim).
struct EyeShape {
  float radiusMm = 12.0f;      ///< the eyeball's sphere
  float irisRadiusMm = 5.85f;  ///< the limbus
  float pupilRadiusMm = 2.0f;
  float irisZMm = 10.4f;         ///< the iris plane (z)
  float limbusZMm = 10.5f;       ///< the limbus's z on the eyeball sphere
  float corneaCentreZMm = 5.3f;  ///< the cornea sphere's centre (0, 0, this)
  float corneaRadiusMm = kCorneaRadiusMm;
  bool valid = false;  ///< false: the mesh has no iris (plain shading)
};

/// The shape of `eyeball` (face::Face::eyeball) of radius `radiusMm`: the largest radius
/// off the axis of its iris-material vertices, of its pupil-material vertices, their
/// depth. Not valid when the mesh has no iris in front of its centre.
EyeShape measureEye(const face::TriMesh& eyeball, float radiusMm);

/// What the eye looks like where a camera ray hit it (in the eye's frame).
struct EyeLook {
  face::Material material = face::Material::kSclera;  ///< what the ray sees there
  glm::vec3 albedoScale{1.0f};                        ///< multiplies the material's colour
  glm::vec3 normal{0.0f, 0.0f, 1.0f};                 ///< the diffuse normal (eye frame, unit)
  bool cornea = false;                                ///< the ray passes through the cornea here
  glm::vec3 corneaNormal{0.0f, 0.0f, 1.0f};           ///< the cornea's outward normal (eye frame)
};

/// The look of the eye of shape `s` along the ray from `origin` in unit direction `dir`
/// (both in the eye's frame), which hit its mesh at `hit` with the mesh's normal
/// `meshNormal`:
///
/// - where the ray meets the cornea's cap (the sphere of EyeShape in front of the limbus
///   plane) it is refracted there by Snell's law in vector form,
///     t = η·d + (η·cos θᵢ − √(1 − η²(1 − cos²θᵢ)))·n,  cos θᵢ = −n·d,  η = 1 / kCorneaIor
///   (Heckbert's form; pbrt-v4 Refract, Pharr et al. 2023 §9.3), and followed to the iris
///   plane: the pupil, the iris at that point, or (past the limbus) the sclera;
/// - elsewhere the sclera at the hit.
EyeLook eyeLook(const EyeShape& s, glm::vec3 origin, glm::vec3 dir, glm::vec3 hit,
                glm::vec3 meshNormal);

/// The iris's albedo multiplier at polar position (r mm from the axis, θ rad): radial
/// fibres and crypts from hashed value noise (deterministic), a lighter warm collarette
/// near the pupil, a dark pupillary ruff and a dark limbal ring at the rim.
glm::vec3 irisPattern(const EyeShape& s, float r, float theta);

/// Sets the skin's eye zones in `a` (sized for face.skin): VertexAttribute::kTear on the
/// lower lids' margins, 1 where the skin touches the eyeball (within 0.5 mm of its sphere:
/// the margin's inner edge and the conjunctiva behind it) fading to 0 1.1 mm off it;
/// VertexAttribute::kLidMargin on the lower lids too, 1 within 1.9 mm of the sphere (the
/// margin from the eyeball to the lid's front edge and the lash line) fading to 0 at
/// 2.6 mm; VertexAttribute::kCaruncle, 1 within 1 mm of each eye's inner corner (the skin's
/// vertex on the eyeball nearest the midline), fading to 0 at 3.5 mm; and
/// VertexAttribute::kLashLine on the upper lids, 1 within kLashLineMm of the margin (the
/// skin's vertices touching the eyeball above the line between the corners) fading to 0
/// kLashLineFadeMm further up, tapering out towards both corners. Measured on the rest pose, so
/// the zones move with the lids.
void addEyeZones(const face::Face& face, VertexAttributes& a);

/// How the eye zones change a look: the tear meniscus reflects the lights with the
/// sclera's gloss lobe (corneaReflection); the caruncle takes kCaruncleColour and
/// kCaruncleGloss.
inline constexpr glm::vec3 kCaruncleColour{0.72f, 0.36f, 0.34f};
inline constexpr float kCaruncleGloss = 0.05f;
/// The lower lid's wet margin (VertexAttribute::kLidMargin at 1) multiplies the skin's
/// albedo by this: the moist margin is a little darker and pinker than the skin, not
/// oranger (the skin's (0.64, 0.38, 0.28) becomes about (0.40, 0.21, 0.18)), so that
/// the shelf of the lower lid, which faces up into the key light, reads as a thin wet
/// line rather than a bright peach band.
inline constexpr glm::vec3 kWetMarginTint{0.62f, 0.54f, 0.66f};
/// Share of the skin's scattering (its curvature in the pre-integrated lookup, skin.h)
/// that the wet margin keeps: the lid's edge is sharply curved, so the skin model would
/// redden it like a backlit ear, though the margin is a thin moist membrane over the
/// firm tarsal plate that glows no more than the skin round it.
inline constexpr float kWetMarginScattering = 0.2f;

/// The upper lid's lash line (VertexAttribute::kLashLine): up to kLashLineMm from the
/// margin it is full, then it fades out over kLashLineFadeMm; there the albedo is
/// multiplied by kLashLineTint. The lash roots stand two or three rows deep on the front
/// of the margin and their bases overlap into a dark band a millimetre or two high, which
/// the lashes' ribbons, 0.15 mm wide at the root (a quarter of a pixel at 640×480 in the
/// default portrait), cannot make on their own: at 4 samples a pixel they read as a
/// dotted fringe. With the band the lid ends in a solid dark line at any size, and in a
/// close-up the lashes stand out of it one by one.
inline constexpr float kLashLineMm = 1.8f;
inline constexpr float kLashLineFadeMm = 1.4f;
inline constexpr glm::vec3 kLashLineTint{0.2f, 0.18f, 0.17f};

/// Whether the lash line applies to `m`: the skin and the lash line's own strip on the
/// margin (the brow material); not the conjunctiva behind the margin.
inline bool isLashLineMaterial(face::Material m) {
  return m == face::Material::kSkin || m == face::Material::kBrow;
}

/// `look` darkened by the lash line `lashLine` (VertexAttribute::kLashLine, 0..1).
inline SurfaceLook lashLineLook(SurfaceLook look, float lashLine) {
  look.albedo *= glm::vec3(1.0f) + lashLine * (kLashLineTint - glm::vec3(1.0f));
  return look;
}

/// Whether the eye zones apply to `m`: the skin and the lips material, which also lines
/// the lids' inner margins (the conjunctiva).
inline bool isEyeZoneMaterial(face::Material m) {
  return m == face::Material::kSkin || m == face::Material::kLips;
}

/// `look` (of the skin or the conjunctiva) where the eye zones are `margin` and
/// `caruncle` (VertexAttribute::kLidMargin, kCaruncle).
SurfaceLook eyeZoneLook(SurfaceLook look, float margin, float caruncle);

/// The cornea's reflection of one light: the gloss lobe of `m` (gloss, gloss_roughness:
/// a normalised Blinn-Phong lobe, as shade()) about the cornea's normal `n`, with
/// Schlick's Fresnel from the gloss F0. Unit vectors, world space.
glm::vec3 corneaReflection(const MaterialParams& m, const ShadeConstants& k, glm::vec3 n,
                           glm::vec3 toLight, glm::vec3 toEye, glm::vec3 irradiance);

}  // namespace faceanim::render
