#pragma once

// Direct lighting of the camera's samples: the ambient light, each light's shading, and
// the shadow rays that decide whether it arrives, with the shadow-terminator handling
// for smooth normals on coarse facets.

#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "render/brdf.h"
#include "render/geometry.h"
#include "render/lights.h"
#include "render/sampling.h"
#include "render/scene.h"
#include "render/skin.h"

namespace faceanim::render {

/// A shadow ray that starts into its own surface (see Integrator::queueShadow) may
/// leave it again within this distance and still count as lit.
constexpr float kMaxTerminatorExitMm = 12.0f;

/// Shadow rays from a fibre start this far towards the light, clear of the fibre's own
/// ribbon (the thickest fibre's radius is 0.09 mm).
constexpr float kFibreShadowOffsetMm = 0.2f;

/// One thread's buffers for one tile: its camera samples, their colours, and the shadow
/// rays queued while shading them.
struct TileScratch {
  std::vector<RTCRayHit> rays;     ///< camera rays, spp per pixel, pixel by pixel
  std::vector<std::uint32_t> pixelSeeds;      ///< per pixel of the tile: pixelSeed
  std::vector<std::uint32_t> pixelRotations;  ///< and SamplePatterns::pixelRotation
  std::vector<glm::vec3> colour;   ///< per camera sample, linear RGB
  std::vector<RTCRay> shadowRays;
  std::vector<glm::vec3> pending;  ///< contribution of each shadow ray if unoccluded
  std::vector<std::uint32_t> pendingSample;
  /// Per shadow ray, for the penumbra refinement: the light (-1: a ray continued past
  /// the terminator, never refined), the normal it was raised above (aboveHorizon) and
  /// the facet's normal it must leave (zero: no test).
  std::vector<std::int32_t> pendingLight;
  std::vector<glm::vec3> pendingNormal;
  std::vector<glm::vec3> pendingFacet;
  std::vector<std::uint8_t> pendingScatter;  ///< per shadow ray: skin's scattered penumbra (skin.h)
  std::vector<std::uint8_t> refined;  ///< per shadow ray: replaced by penumbra rays
  std::vector<RTCRay> penumbraRays;   ///< the refinement's rays, their contribution each
  std::vector<glm::vec3> penumbraPending;
  std::vector<std::uint32_t> penumbraSample;
  std::vector<std::uint32_t> penumbraOwner;               ///< the shadow ray each refines
  std::vector<std::uint16_t> penumbraLit, penumbraTotal;  ///< per shadow ray, scattered ones
  /// The shadow rays again, for the fibres' pass (traceShadows): those the solid
  /// geometry let through or that the refinement replaced; and per shadow ray, whether
  /// the fibres let it through.
  std::vector<RTCRay> fibreRays;
  std::vector<std::uint32_t> fibreOwner;
  std::vector<std::uint8_t> fibreLit;
  std::vector<std::uint8_t> lightSeen;    ///< per pixel and light: shadow rays lit (1), dark (2)
  std::vector<std::uint8_t> lightRefine;  ///< per pixel and light: refine its penumbra
  int tileWidth = 0;                      ///< pixels per row of the tile
  /// Per pixel, its cell in the tile's grid of tileWidth × tileHeight when the pixels
  /// are some of the tile's only (adaptive.h); empty: pixel p is cell p.
  std::vector<std::uint32_t> pixelCell;
  int tileHeight = 0;               ///< rows of the tile's grid, when pixelCell is given
  std::vector<RTCRayHit> exitRays;  ///< shadow rays that start into their surface
  std::vector<glm::vec3> exitPending;
  std::vector<std::uint32_t> exitSample;
  std::vector<float> exitDist;  ///< distance to the light sample (infinite: directional)
  std::vector<Hit> hits;           ///< one pixel's surfaces
  std::vector<glm::vec3> origins;  ///< one pixel's shadow-ray origins
  std::vector<std::pair<std::uint32_t, glm::vec3>> lit;  ///< shadowed lights to test

  /// `count` camera samples, black, and no shadow rays.
  void reset(std::size_t count);
};

/// Shades camera samples by direct light. Made per frame: it holds the scene's lights
/// and material constants prepared, and refers to `scene`, `geometry` and `patterns`
/// (prepared for scene.spp), which must outlive it.
class Integrator {
 public:
  /// `centreShaded`: with one sample per pixel, a coherent sample is shaded as a
  /// pixel's samples are (each light at its centre, the shadow ray to its light
  /// sample) instead of at its light sample: adaptive sampling's smooth pixels.
  Integrator(const Scene& scene, const FaceGeometry& geometry, const SamplePatterns& patterns,
             bool centreShaded = false);

  /// Traces the camera rays of `s` to their closest hits.
  void intersectCamera(TileScratch& s) const;

  /// Shades the spp samples of one pixel, which start at sample `first` of the tile:
  /// its colour without the shadowed lights, whose shadow rays it queues. `seed` and
  /// `rot0` are the pixel's seed and dither rotation (pixelSeed, pixelRotation).
  void shadePixel(TileScratch& s, std::size_t first, std::uint32_t seed, std::uint32_t rot0) const;

  /// Traces the queued shadow rays and adds the light of those that reach it: first
  /// against the solid geometry, whose disagreements alone decide the penumbra
  /// refinement, then the rays that got through against the fibres.
  void traceShadows(TileScratch& s) const;

 private:
  /// Where and how a group of samples is shaded: one sample's surface, or the mean of a
  /// pixel's samples that hit the same surface.
  struct ShadingPoint {
    face::Material material = face::Material::kSkin;
    glm::vec3 normal{0.0f};  ///< unit
    glm::vec3 toEye{0.0f};   ///< unit
    glm::vec3 origin{0.0f};  ///< where the light is seen from
    SurfaceLook look;
    float ao = 1.0f;
    bool cornea = false;            ///< seen through an eye's cornea, whose normal is
    glm::vec3 corneaNormal{0.0f};   ///< this (unit): it reflects the lights (eye.h)
    float tear = 0.0f;              ///< the tear meniscus here (VertexAttribute::kTear), 0..1
    std::uint32_t lightSample = 0;  ///< which of the pixel's light samples shades it,
    bool sampled = false;           ///< or (false) each light's centre
    bool fibre = false;             ///< a fibre: shaded by shadeFibre along `tangent`
    face::FibreKind fibreKind = face::FibreKind::kHair;
    glm::vec3 tangent{0.0f};
    /// Skin (isSkinMaterial): shaded by shadeSkin with its detail, its normal before the
    /// detail and its curvature (times the scatter scale).
    bool skin = false;
    glm::vec3 smoothNormal{0.0f};
    float curvature = 0.0f;
    SkinDetail detail;
  };

  /// Adds the skin's detail at rest point `rest` to `sp` (a skin material's), seen
  /// through `restGradientToWorld` at `distanceMm` from the camera.
  void addSkinDetail(ShadingPoint& sp, glm::vec3 rest, const glm::mat3& restGradientToWorld,
                     float distanceMm, const SurfaceAttributes& a) const;

  SurfaceLook lookOf(face::Material material, const SurfaceAttributes& a) const;
  ShadingPoint samplePoint(const TileScratch& s, std::size_t first, std::uint32_t k) const;
  ShadingPoint meanPoint(const TileScratch& s, std::size_t first) const;
  void shadeSamples(TileScratch& s, std::size_t first, std::uint32_t k0, std::uint32_t count,
                    const ShadingPoint& sp, std::uint32_t seed, std::uint32_t rot0) const;
  void shadeFibreSample(TileScratch& s, std::size_t first, std::uint32_t k, const ShadingPoint& sp,
                        std::uint32_t seed, std::uint32_t rot0) const;
  bool lightAt(std::uint32_t li, std::uint32_t k, bool sampled, std::uint32_t seed,
               std::uint32_t rot0, glm::vec3 origin, LightSample& out) const;
  void queueShadow(TileScratch& s, const Hit& h, glm::vec3 liftedOrigin, glm::vec3 toLight,
                   float dist, glm::vec3 contribution, std::size_t sample, std::int32_t light,
                   glm::vec3 normal, bool scatter) const;
  const ShadeConstants& tearConstants() const {
    return constants_[static_cast<std::size_t>(face::Material::kSclera)];
  }
  float eyeOpenness(glm::vec3 origin, glm::vec3 normal, std::uint32_t seed, std::uint32_t k) const;
  void queueShadowRay(TileScratch& s, glm::vec3 origin, glm::vec3 toLight, float dist,
                      glm::vec3 contribution, std::size_t sample, std::int32_t light = -1,
                      glm::vec3 normal = glm::vec3(0.0f), glm::vec3 facet = glm::vec3(0.0f),
                      bool scatter = false) const;
  void refinePenumbrae(TileScratch& s) const;

  const Scene& scene_;
  const FaceGeometry& geometry_;
  const SamplePatterns& patterns_;
  std::uint32_t spp_;
  bool centreShaded_ = false;
  float pixelAngle_ = 0.0f;  ///< a pixel's height over its distance (the camera's)
  std::vector<PreparedLight> lights_;
  std::array<ShadeConstants, static_cast<std::size_t>(face::Material::kCount)> constants_{};
};

}  // namespace faceanim::render
