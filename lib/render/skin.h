#pragma once

// The skin's own shading: light that scatters under it (pre-integrated skin shading,
// Penner 2011, from d'Eon & Luebke's sum-of-Gaussians diffusion profile), its fine
// detail (pores, micro-normals, blotches, a beard shadow, the vermilion border) as
// deterministic 3D noise at the rest position, zoned specular, and the lips' fine
// vertical lines and moist sheen. docs/render.md, "Skin".

#include <array>
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "face/face.h"
#include "render/brdf.h"
#include "render/vertex_attributes.h"

namespace faceanim::render {

/// One Gaussian of a diffusion profile: its variance v (mm²) and its RGB weight.
struct ProfileGaussian {
  float varianceMm2;
  glm::vec3 weight;
};

/// d'Eon & Luebke, "Advanced Techniques for Realistic Real-Time Skin Rendering", GPU
/// Gems 3 ch. 14, Table 14-1: skin's three-layer dipole profile fitted by six Gaussians.
inline constexpr std::array<ProfileGaussian, 6> kSkinProfile{{
    {0.0064f, {0.233f, 0.455f, 0.649f}},
    {0.0484f, {0.100f, 0.336f, 0.344f}},
    {0.187f, {0.118f, 0.198f, 0.0f}},
    {0.567f, {0.113f, 0.007f, 0.007f}},
    {1.99f, {0.358f, 0.004f, 0.0f}},
    {7.41f, {0.078f, 0.0f, 0.0f}},
}};

/// The profile R(r) at distance r (mm): Σᵢ wᵢ·G(vᵢ, r), G(v, r) = e^(−r²/2v) / (2πv)
/// (GPU Gems 3 ch. 14, eqs. 14-2 and 14-3), distances multiplied by `scale`.
glm::vec3 diffusionProfile(float rMm, float scale = 1.0f);

/// Penner's pre-integrated diffuse falloff ("Pre-Integrated Skin Shading", GPU Pro 2,
/// 2011, eq. 1): light arriving at angle θ (cos θ = N·L) on a ring of radius r = 1/κ,
/// scattered around it by the profile:
///
///     D(θ, r) = ∫₋π^π max(0, cos(θ + x)) · R(2r·sin(x/2)) dx  /  ∫₋π^π R(2r·sin(x/2)) dx
///
/// integrated numerically here (the table's reference). κ = 0 is a flat surface:
/// max(0, N·L).
glm::vec3 integrateScattering(float nDotL, float curvaturePerMm, float scale = 1.0f);

/// The shadow edge on skin: the fraction `lit` (0..1) of a penumbra's shadow rays that
/// reach the light becomes per channel 1 − (1 − lit)^(1 + 2σ̄/w), σ̄ the profile's
/// weighted mean standard deviation in that channel and w = kSkinPenumbraMm: light
/// scattered into the shadow side, red the farthest (a red-shifted falloff in place of
/// Penner's penumbra table; 0 and 1 stay 0 and 1, so the penumbra's ends do not show).
glm::vec3 scatteredShadow(float lit, float scale = 1.0f);

/// The width of shadow edge scatteredShadow assumes, mm.
inline constexpr float kSkinPenumbraMm = 2.0f;

/// Penner's lookup table: D(θ, κ) tabulated once over N·L ∈ [−1, 1] and κ ∈ [0,
/// kMaxCurvaturePerMm] for d'Eon & Luebke's profile (built on first use, shared by all
/// threads), read bilinearly; a scene's scatter scale s multiplies κ (D depends on r/s
/// only).
class ScatteringTable {
 public:
  static constexpr int kCosSteps = 65;  ///< odd: N·L = 0, the flat kink, on the grid
  static constexpr int kCurvatureSteps = 64;
  static constexpr float kMaxCurvaturePerMm = 2.0f;  ///< 1/r for r = 0.5 mm

  /// The process's table (thread-safe; built on the first call).
  static const ScatteringTable& get();

  /// D(N·L, κ), κ clamped to the table; `nDotL` in [−1, 1].
  glm::vec3 lookup(float nDotL, float curvaturePerMm) const;

 private:
  ScatteringTable();
  std::vector<glm::vec3> table_;  ///< kCurvatureSteps rows of kCosSteps
};

/// The curvature 1/r (mm⁻¹) of each vertex of `mesh` at rest, from its vertex normals:
/// the mean over its edges of |(nᵢ − nⱼ)·(pᵢ − pⱼ)| / |pᵢ − pⱼ|² (the normal curvature
/// along each edge; 1/R on a sphere of radius R).
std::vector<float> vertexCurvature(const face::TriMesh& mesh);

/// Adds the skin's shading attributes to `a` (sized for `face`'s skin): kCurvature, the
/// beard zone (kBeard: the jaw, chin and upper lip, in eye separations as the skin
/// zones are), the vermilion border (kLipBorder: 1 on the skin vertices touching the
/// mouth's lip triangles, fading out over 2 mm), the mouth (kMouth: the lips
/// material also lines the lids' margins, which get no lip lines) and the way to the
/// mouth's corners (kLipCorner: smoothstep(0.55, 1, |x| / the half-width), the
/// half-width being the farthest of the mouth's lip vertices from the midline between
/// the eyes, so that another face's mouth darkens at its own corners).
void addSkinAttributes(const face::Face& face, VertexAttributes& a);

/// Deterministic 3D value noise in [−1, 1] with its gradient (quintic fade, Quilez's
/// analytic derivative); `seed` picks an independent field. Pure: the same bits on any
/// thread.
float valueNoise(glm::vec3 p, std::uint32_t seed, glm::vec3* gradient = nullptr);

/// What the skin's fine detail does at one point.
struct SkinDetail {
  glm::vec3 normal{0.0f};       ///< the shading normal tilted by pores and lines (unit)
  glm::vec3 albedoScale{1.0f};  ///< multiplies the albedo
  float roughnessScale = 1.0f;  ///< multiplies the sheen's roughness (the zones)
  float glossScale = 1.0f;      ///< multiplies the gloss lobe
  /// The slope variance of the detail too fine for the pixel: added to the sheen's
  /// roughness² (Toksvig's idea), so a far face's pores still dull its highlight.
  float lostSlope2 = 0.0f;
};

/// The detail at rest point `rest` (mm) for `material` (skin, brow, scalp or lips), the
/// surface's `normal` and `toEye` (unit, world space) and `restGradientToWorld`, which
/// carries a rest-space gradient to world space (Hit::restGradientToWorld: the inverse
/// transpose of the hit triangle's rest → pose map, so pores turn with the head and
/// stretch with the skin).
/// `footprintMm` is the pixel's size on the surface: noise finer than two pixels fades
/// out (its lost slopes widen the highlight instead), so no octave aliases.
SkinDetail skinDetail(const SkinLook& look, face::Material material, glm::vec3 rest,
                      glm::vec3 normal, glm::vec3 toEye, const glm::mat3& restGradientToWorld,
                      const SurfaceAttributes& a, float footprintMm);

/// Whether `m` is shaded as skin here (the skin, the lips, and the skin under the brows
/// and the hair).
inline bool isSkinMaterial(face::Material m) {
  return m == face::Material::kSkin || m == face::Material::kLips || m == face::Material::kBrow ||
         m == face::Material::kHair;
}

/// One light on skin: the specular lobes as shade() has them, and the diffuse from the
/// pre-integrated table at N·L and `curvature` (κ, mm⁻¹, times the scale) instead of
/// the wrap: per channel at N·L of the normal blended towards `smoothNormal` (red the
/// most: its light travels farthest under the skin and does not see the pores).
/// `detail` widens the sheen (roughnessScale, lostSlope2) and scales the gloss; with
/// `scattering` false the diffuse is shade()'s wrap.
glm::vec3 shadeSkin(const MaterialParams& m, const ShadeConstants& k, const SurfaceLook& look,
                    const SkinDetail& detail, bool scattering, glm::vec3 smoothNormal,
                    float curvature, glm::vec3 toLight, glm::vec3 toEye, glm::vec3 irradiance);

}  // namespace faceanim::render
