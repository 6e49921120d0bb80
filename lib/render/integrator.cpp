#include "render/integrator.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "render/camera.h"
#include "render/device.h"
#include "render/hair.h"
#include "render/terminator.h"

namespace faceanim::render {

namespace {

/// The direction a shadow ray tests: the light's, raised to at least ~3° above the
/// surface's tangent plane. Past the terminator, where only wrapped light arrives,
/// the ray then skims the surface instead of entering it: other geometry (the nose
/// over the lip) still shadows the wrapped light, the surface itself does not.
glm::vec3 aboveHorizon(glm::vec3 toLight, glm::vec3 n) {
  constexpr float kMinSin = 0.05f;
  const float d = glm::dot(toLight, n);
  if (d >= kMinSin) return toLight;
  return glm::normalize(toLight + (kMinSin - d) * n);
}

bool isBlack(glm::vec3 c) { return c.x <= 0.0f && c.y <= 0.0f && c.z <= 0.0f; }

}  // namespace

void TileScratch::reset(std::size_t count) {
  rays.resize(count);
  colour.assign(count, glm::vec3(0.0f));
  shadowRays.clear();
  pending.clear();
  pendingSample.clear();
  pendingLight.clear();
  pendingNormal.clear();
  pendingFacet.clear();
  pendingScatter.clear();
  penumbraRays.clear();
  penumbraPending.clear();
  penumbraSample.clear();
  penumbraOwner.clear();
  exitRays.clear();
  exitPending.clear();
  exitSample.clear();
  exitDist.clear();
  fibreRays.clear();
  fibreOwner.clear();
  fibreLit.clear();
  pixelCell.clear();
}

Integrator::Integrator(const Scene& scene, const FaceGeometry& geometry,
                       const SamplePatterns& patterns, bool centreShaded)
    : scene_(scene),
      geometry_(geometry),
      patterns_(patterns),
      spp_(patterns.spp()),
      centreShaded_(centreShaded),
      lights_(prepareLights(scene.lights)) {
  pixelAngle_ = pixelAngle(scene.camera, scene.height);
  if (scene.skin.look.scattering) ScatteringTable::get();  // built once, before the tiles
  for (std::size_t mi = 0; mi < constants_.size(); ++mi) constants_[mi] = shadeConstants(scene.materials[mi]);
}

void Integrator::intersectCamera(TileScratch& s) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(geometry_.scene(), &ctx, s.rays.data(), static_cast<unsigned>(s.rays.size()),
                 sizeof(RTCRayHit));
}

/// Light sample k of light li seen from `origin`: on the light's extent by the pixel's
/// pattern when `sampled`, else at its centre.
bool Integrator::lightAt(std::uint32_t li, std::uint32_t k, bool sampled, std::uint32_t seed,
                         std::uint32_t rot0, glm::vec3 origin, LightSample& out) const {
  const PreparedLight& pl = lights_[li];
  const bool soft = pl.soft && sampled;
  const glm::vec2 disc = soft ? patterns_.lightDisc(seed, rot0, li, k) : glm::vec2(0.0f);
  return sampleLight(pl, soft, disc, origin, out);
}

/// The look of `material` where the mesh's attributes are `a`: the skin's zones apply to
/// the skin material only (the lips, brows, hair and the rest of the skin mesh keep
/// their own look).
SurfaceLook Integrator::lookOf(face::Material material, const SurfaceAttributes& a) const {
  const bool zoned = material == face::Material::kSkin;
  SurfaceLook look = lookAt(scene_.material(material), zoned ? a[VertexAttribute::kOil] : 0.0f,
                            zoned ? a[VertexAttribute::kFlush] : 0.0f);
  // The eyes' wet margins and caruncles (eye.h), on the skin and the conjunctiva.
  if (isEyeZoneMaterial(material))
    look = eyeZoneLook(look, a[VertexAttribute::kLidMargin], a[VertexAttribute::kCaruncle]);
  if (isLashLineMaterial(material)) look = lashLineLook(look, a[VertexAttribute::kLashLine]);
  return look;
}

/// Sample k shaded on its own, at its own light sample.
Integrator::ShadingPoint Integrator::samplePoint(const TileScratch& s, std::size_t first,
                                                 std::uint32_t k) const {
  const Hit& h = s.hits[k];
  ShadingPoint sp;
  sp.material = h.material;
  sp.normal = h.normal;
  sp.toEye = -rayDirection(s.rays[first + k].ray);
  sp.origin = s.origins[k];
  sp.look = lookOf(h.material, h.attributes);
  sp.look.albedo *= h.albedoScale;
  sp.ao = h.ao;
  sp.cornea = h.cornea;
  sp.corneaNormal = h.corneaNormal;
  sp.tear = isEyeZoneMaterial(h.material) ? h.attributes[VertexAttribute::kTear] : 0.0f;
  sp.lightSample = k;
  sp.sampled = true;
  sp.fibre = h.fibre;
  sp.fibreKind = h.fibreKind;
  sp.tangent = h.tangent;
  sp.smoothNormal = sp.normal;
  if (h.hasRest && isSkinMaterial(h.material) && scene_.skin.look.active())
    addSkinDetail(sp, h.restPosition, h.restGradientToWorld, h.distance, h.attributes);
  return sp;
}

/// The pixel's samples shaded once, at their mean point, normal and look, lit by each
/// light's centre.
Integrator::ShadingPoint Integrator::meanPoint(const TileScratch& s, std::size_t first) const {
  glm::vec3 n(0.0f), origin(0.0f), eye(0.0f);
  for (std::uint32_t k = 0; k < spp_; ++k) {
    n += s.hits[k].normal;
    origin += s.origins[k];
    eye -= rayDirection(s.rays[first + k].ray);
  }
  SurfaceAttributes attributes;
  float ao = 0.0f;
  for (std::uint32_t k = 0; k < spp_; ++k) {
    for (std::size_t i = 0; i < kVertexAttributeCount; ++i) attributes.values[i] += s.hits[k].attributes.values[i];
    ao += s.hits[k].ao;
  }
  // The eye's pattern and cornea (eye.h): 1 and none on every other part.
  const face::Material m0 = s.hits[0].material;
  const bool onEye =
      m0 == face::Material::kSclera || m0 == face::Material::kIris || m0 == face::Material::kPupil;
  glm::vec3 albedoScale(static_cast<float>(spp_)), cornea(0.0f);
  if (onEye) {
    albedoScale = glm::vec3(0.0f);
    for (std::uint32_t k = 0; k < spp_; ++k) {
      albedoScale += s.hits[k].albedoScale;
      cornea += s.hits[k].corneaNormal;  // 0 off the cornea
    }
  }
  const float invSpp = 1.0f / static_cast<float>(spp_);
  for (float& a : attributes.values) a *= invSpp;
  ShadingPoint sp;
  sp.material = s.hits[0].material;
  sp.normal = glm::normalize(n);
  sp.toEye = glm::normalize(eye);
  sp.origin = origin / static_cast<float>(spp_);
  sp.look = lookOf(sp.material, attributes);
  sp.look.albedo *= albedoScale * invSpp;
  sp.ao = ao * invSpp;
  sp.tear = isEyeZoneMaterial(sp.material) ? attributes[VertexAttribute::kTear] : 0.0f;
  sp.cornea = glm::dot(cornea, cornea) > 0.0f;
  if (sp.cornea) sp.corneaNormal = glm::normalize(cornea);
  sp.lightSample = 0;
  sp.sampled = false;
  sp.smoothNormal = sp.normal;
  if (s.hits[0].hasRest && isSkinMaterial(sp.material) && scene_.skin.look.active()) {
    glm::vec3 rest(0.0f);
    for (std::uint32_t k = 0; k < spp_; ++k) rest += s.hits[k].restPosition;
    addSkinDetail(sp, rest * invSpp, s.hits[0].restGradientToWorld, s.hits[0].distance, attributes);
  }
  return sp;
}

/// The skin's detail (skin.h) at rest point `rest`: its tilted normal, albedo and sheen
/// go into `sp`; its curvature (the rest skin's, times the scene's scatter scale) too.
void Integrator::addSkinDetail(ShadingPoint& sp, glm::vec3 rest,
                               const glm::mat3& restGradientToWorld, float distanceMm,
                               const SurfaceAttributes& a) const {
  const SkinLook& look = scene_.skin.look;
  sp.skin = true;
  sp.curvature = a[VertexAttribute::kCurvature] * look.scatterScale *
                 (1.0f - (1.0f - kWetMarginScattering) * a[VertexAttribute::kLidMargin]);
  sp.detail = skinDetail(look, sp.material, rest, sp.normal, sp.toEye, restGradientToWorld, a,
                         distanceMm * pixelAngle_);
  sp.normal = sp.detail.normal;
  sp.look.albedo *= sp.detail.albedoScale;
}

void Integrator::shadePixel(TileScratch& s, std::size_t first, std::uint32_t seed,
                            std::uint32_t rot0) const {
  // When every sample hits the same part and material with nearly the same normal
  // (most pixels inside a surface), the lights are evaluated once at the samples' mean
  // point and only the shadow rays stay per sample (as MSAA does); otherwise each
  // sample is shaded on its own.
  s.hits.resize(spp_);
  s.origins.resize(spp_);
  bool coherent = true;
  int part0 = -1;
  for (std::uint32_t k = 0; k < spp_; ++k) {
    const RTCRayHit& rh = s.rays[first + k];
    if (rh.hit.geomID == kInvalidId) {
      coherent = false;
      continue;
    }
    s.hits[k] = geometry_.surface(rh, &s.origins[k]);
    const int part = geometry_.partIndex(rh);
    if (s.hits[k].fibre) coherent = false;  // fibres are thinner than a pixel
    // The eyeball's own occlusion, per sample: its vertices are too few for the lids'
    // shadow band on it (the skin's and teeth's are per vertex, occlusion.cpp).
    if (scene_.ambient.occlusionMm > 0.0f && part >= 0 &&
        geometry_.parts()[static_cast<std::size_t>(part)].eye.valid)
      s.hits[k].ao *= eyeOpenness(s.origins[k], s.hits[k].normal, seed, k);
    if (k == 0) {
      part0 = part;
    } else if (coherent && (part != part0 || s.hits[k].material != s.hits[0].material ||
                            glm::dot(s.hits[k].normal, s.hits[0].normal) < 0.995f)) {
      coherent = false;
    }
  }
  if (coherent && (spp_ > 1 || centreShaded_)) {
    shadeSamples(s, first, 0, spp_, meanPoint(s, first), seed, rot0);
    return;
  }
  for (std::uint32_t k = 0; k < spp_; ++k) {
    if (s.rays[first + k].hit.geomID == kInvalidId) continue;
    const ShadingPoint sp = samplePoint(s, first, k);
    if (sp.fibre) {
      shadeFibreSample(s, first, k, sp, seed, rot0);
    } else {
      shadeSamples(s, first, k, 1, sp, seed, rot0);
    }
  }
}

/// Sample k on a fibre: the ambient light, dimmed towards the root, and each light by
/// the fibre model (hair.h), the shadowed ones by a shadow ray from just off the fibre.
void Integrator::shadeFibreSample(TileScratch& s, std::size_t first, std::uint32_t k,
                                  const ShadingPoint& sp, std::uint32_t seed,
                                  std::uint32_t rot0) const {
  const FibreLook& look = scene_.fibres.look(sp.fibreKind);
  const Ambient& ambient = scene_.ambient;
  const float up = 0.5f + 0.5f * sp.normal.y;
  glm::vec3 c = sp.ao * look.colour * (ambient.ground + up * (ambient.sky - ambient.ground));
  for (std::uint32_t li = 0; li < lights_.size(); ++li) {
    LightSample ls;
    if (!lightAt(li, k, true, seed, rot0, sp.origin, ls)) continue;
    const glm::vec3 contribution =
        shadeFibre(look, sp.tangent, sp.normal, ls.toLight, sp.toEye, ls.irradiance);
    if (isBlack(contribution)) continue;
    if (!lights_[li].light->shadows) {
      c += sp.ao * contribution;
    } else {
      const float dist =
          std::isinf(ls.distanceMm) ? ls.distanceMm : ls.distanceMm - kFibreShadowOffsetMm;
      // Not refined as a penumbra (light -1): rays through hair disagree everywhere.
      queueShadowRay(s, sp.origin + kFibreShadowOffsetMm * ls.toLight, ls.toLight, dist,
                     contribution, first + k);
    }
  }
  s.colour[first + k] = c;
}

/// Samples k0 .. k0 + count − 1 of the pixel, shaded at `sp`: the ambient light and the
/// unshadowed lights go straight into their colour; each shadowed light's contribution
/// waits on a shadow ray per sample, from the sample's own surface towards its own
/// light sample.
void Integrator::shadeSamples(TileScratch& s, std::size_t first, std::uint32_t k0,
                              std::uint32_t count, const ShadingPoint& sp, std::uint32_t seed,
                              std::uint32_t rot0) const {
  const MaterialParams& m = scene_.material(sp.material);
  const ShadeConstants& mk = constants_[static_cast<std::size_t>(sp.material)];
  // Seen through the cornea, the gloss is the cornea's (corneaReflection, about its own
  // normal), not the iris's or the sclera's; their broad sheen stays.
  SurfaceLook look = sp.look;
  if (sp.cornea) look.gloss = 0.0f;
  const Ambient& ambient = scene_.ambient;
  const float up = 0.5f + 0.5f * sp.normal.y;
  glm::vec3 base = sp.ao * sp.look.albedo * (ambient.ground + up * (ambient.sky - ambient.ground));
  s.lit.clear();
  for (std::uint32_t li = 0; li < lights_.size(); ++li) {
    LightSample ls;
    if (!lightAt(li, sp.lightSample, sp.sampled, seed, rot0, sp.origin, ls)) continue;
    glm::vec3 contribution =
        sp.skin ? shadeSkin(m, mk, look, sp.detail, scene_.skin.look.scattering, sp.smoothNormal,
                            sp.curvature, ls.toLight, sp.toEye, ls.irradiance)
                : shade(m, mk, look, sp.normal, ls.toLight, sp.toEye, ls.irradiance);
    if (sp.cornea)
      contribution += corneaReflection(m, mk, sp.corneaNormal, ls.toLight, sp.toEye, ls.irradiance);
    // The tear meniscus on the lower lid: a film as smooth as the eye's, so a thin
    // sharp line of light (the sclera's gloss lobe).
    if (sp.tear > 0.0f)
      contribution +=
          sp.tear * corneaReflection(scene_.material(face::Material::kSclera), tearConstants(),
                                     sp.normal, ls.toLight, sp.toEye, ls.irradiance);
    if (isBlack(contribution)) continue;
    if (!lights_[li].light->shadows) {
      base += sp.ao * contribution;
    } else {
      s.lit.push_back({li, contribution});
    }
  }
  for (std::uint32_t k = k0; k < k0 + count; ++k) {
    s.colour[first + k] = base;
    for (const auto& [li, contribution] : s.lit) {
      LightSample ls;
      if (!lightAt(li, k, true, seed, rot0, s.origins[k], ls)) continue;
      queueShadow(s, s.hits[k], s.origins[k], aboveHorizon(ls.toLight, sp.smoothNormal),
                  ls.distanceMm, contribution, first + k,
                  lights_[li].soft ? static_cast<std::int32_t>(li) : -1, sp.smoothNormal,
                  sp.skin && scene_.skin.look.scattering);
    }
  }
}

/// Queues the shadow ray of one sample towards one light from the surface `h`.
///
/// The shadow terminator (smooth vertex normals on coarse facets): where the smooth
/// normal faces the light but the facet's own plane does not (N_g·L < 0), the ray dives
/// under the mesh and the neighbouring facets shadow a point that the smooth shading
/// calls lit, in stair steps along the facets. Hanika's offset (terminatorOrigin) only
/// helps the rays that leave the facet's plane, so those start there. A ray that enters
/// its surface instead starts just under the facet and is first traced to its closest
/// hit (traceShadows): if that hit is the mesh left again from inside (a back face, seen
/// by the vertex normals) within kMaxTerminatorExitMm, the shadow test goes on from
/// there; any other hit (a front face: the nose over the cheek) shadows it. On a convex
/// patch the smooth surface's shadow line is then reproduced (the ray re-emerges a few
/// millimetres on); concave creases keep their real shadows. This is the POV-Ray
/// knowledge base's "ignore shadow hits through the reverse face" rule (The Shadow Line
/// Artifact), made ordered and local so that nothing inside the head can shadow.
void Integrator::queueShadow(TileScratch& s, const Hit& h, glm::vec3 liftedOrigin,
                             glm::vec3 toLight, float dist, glm::vec3 contribution,
                             std::size_t sample, std::int32_t light, glm::vec3 normal,
                             bool scatter) const {
  if (!h.backFacing && glm::dot(h.geometricNormal, toLight) < 0.0f) {
    const glm::vec3 o = h.position - h.geometricNormal * kShadowOffsetMm;
    s.exitRays.push_back(makeRayHit(o, toLight, std::isinf(dist) ? dist : dist - kShadowOffsetMm,
                                    static_cast<unsigned>(sample)));
    s.exitPending.push_back(contribution);
    s.exitSample.push_back(static_cast<std::uint32_t>(sample));
    s.exitDist.push_back(dist);
    return;
  }
  queueShadowRay(s, liftedOrigin, toLight, dist, contribution, sample, light, normal,
                 h.backFacing ? glm::vec3(0.0f) : h.geometricNormal, scatter);
}

/// How open the space above an eyeball's sample is: the share of kEyeOcclusionRays
/// cosine-distributed rays within the ambient occlusion distance (at most 15 mm: the
/// lids and the brow over the eye, so that the upper lid shades the top of the eyeball)
/// that nothing blocks. The pattern is turned per pixel and sample, so it does not depend
/// on threads, and a pixel's samples together cast spp × kEyeOcclusionRays rays.
float Integrator::eyeOpenness(glm::vec3 origin, glm::vec3 normal, std::uint32_t seed,
                              std::uint32_t k) const {
  constexpr std::uint32_t kEyeOcclusionRays = 4;
  constexpr float kEyeOcclusionMaxMm = 15.0f;
  glm::vec3 t, b;
  orthonormalBasis(normal, t, b);
  const glm::vec2 rot = patterns_.rotation(hash32(seed ^ (0xe7e0U + k)));
  std::array<RTCRay, kEyeOcclusionRays> rays;
  for (std::uint32_t i = 0; i < kEyeOcclusionRays; ++i) {
    const glm::vec2 d =
        rotate(rot, concentricDisc(cmj(i, kEyeOcclusionRays, hash32(kSceneSeed ^ 0xe7eU))));
    const float z = std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d)));
    rays[i] = makeRay(origin + normal * (4.0f * kShadowOffsetMm), d.x * t + d.y * b + z * normal,
                      std::min(scene_.ambient.occlusionMm, kEyeOcclusionMaxMm), 0);
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1M(geometry_.scene(), &ctx, rays.data(), kEyeOcclusionRays, sizeof(RTCRay));
  std::uint32_t open = 0;
  for (const RTCRay& r : rays) open += r.tfar >= 0.0f ? 1U : 0U;
  return static_cast<float>(open) * (1.0f / static_cast<float>(kEyeOcclusionRays));
}

void Integrator::queueShadowRay(TileScratch& s, glm::vec3 origin, glm::vec3 toLight, float dist,
                                glm::vec3 contribution, std::size_t sample, std::int32_t light,
                                glm::vec3 normal, glm::vec3 facet, bool scatter) const {
  s.shadowRays.push_back(makeRay(origin, toLight, std::isinf(dist) ? dist : dist - kShadowOffsetMm,
                                 static_cast<unsigned>(sample)));
  s.pending.push_back(contribution);
  s.pendingSample.push_back(static_cast<std::uint32_t>(sample));
  s.pendingLight.push_back(light);
  s.pendingNormal.push_back(normal);
  s.pendingFacet.push_back(facet);
  s.pendingScatter.push_back(scatter ? 1 : 0);
}

/// Penumbrae: where a pixel's shadow rays towards a soft light disagree (some reach it,
/// some do not), the light's edge crosses the pixel and spp rays give only spp + 1
/// levels of grey, grainy at 4 spp. Each sample of such a pixel and of its neighbours in
/// the tile (a wide penumbra's pixels whose few rays happen to agree) then traces penumbraRays()
/// rays instead of its one (from its own origin, to points of one stratified set over
/// the pixel's samples, turned by the pixel's dither), and its light is weighted by the
/// fraction that arrives. A decision of the tile's own rays only: the same bits on any
/// number of threads. Rays of the refinement that would enter the facet they leave
/// (near the terminator) are not counted; a sample left with none keeps its own ray.
void Integrator::refinePenumbrae(TileScratch& s) const {
  const std::uint32_t per = patterns_.penumbraRays();
  s.refined.assign(s.shadowRays.size(), 0);
  if (per <= 1 || s.tileWidth <= 0) return;
  const std::size_t nl = lights_.size();
  const std::size_t pixels = s.pixelSeeds.size();
  // Each pixel's results per light: bit 0 some rays arrive, bit 1 some do not.
  s.lightSeen.assign(pixels * nl, 0);
  for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
    const std::int32_t li = s.pendingLight[r];
    if (li < 0) continue;
    s.lightSeen[s.pendingSample[r] / spp_ * nl + static_cast<std::size_t>(li)] |=
        static_cast<std::uint8_t>(s.shadowRays[r].tfar >= 0.0f ? 1U : 2U);
  }
  // A penumbra pixel and its neighbours within the tile (a wide penumbra leaves some
  // pixels whose few rays happen to agree): refined. The tile's cells, when its pixels
  // are some of the tile's only (pixelCell).
  const auto w = static_cast<std::size_t>(s.tileWidth);
  const bool mapped = !s.pixelCell.empty();
  const std::size_t cells = mapped ? w * static_cast<std::size_t>(s.tileHeight) : pixels;
  const std::size_t h = cells / w;
  auto cellOf = [&](std::size_t p) -> std::size_t { return mapped ? s.pixelCell[p] : p; };
  s.lightRefine.assign(cells * nl, 0);
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::size_t px = cellOf(p) % w;
    const std::size_t py = cellOf(p) / w;
    for (std::size_t l = 0; l < nl; ++l) {
      if (s.lightSeen[p * nl + l] != 3U) continue;
      for (std::size_t y = py > 0 ? py - 1 : 0; y <= std::min(py + 1, h - 1); ++y) {
        for (std::size_t x = px > 0 ? px - 1 : 0; x <= std::min(px + 1, w - 1); ++x) {
          s.lightRefine[(y * w + x) * nl + l] = 1;
        }
      }
    }
  }
  for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
    const std::int32_t li = s.pendingLight[r];
    if (li < 0) continue;
    const std::uint32_t pixel = s.pendingSample[r] / spp_;
    const auto l = static_cast<std::size_t>(li);
    if (!s.lightRefine[cellOf(pixel) * nl + l]) continue;
    const std::uint32_t seed = s.pixelSeeds[pixel];
    const std::uint32_t rot0 = s.pixelRotations[pixel];
    const RTCRay& ray = s.shadowRays[r];
    const glm::vec3 origin(ray.org_x, ray.org_y, ray.org_z);
    const std::uint32_t k = s.pendingSample[r] % spp_;
    const std::size_t start = s.penumbraRays.size();
    for (std::uint32_t j = 0; j < per; ++j) {
      LightSample ls;
      const glm::vec2 disc =
          patterns_.penumbraDisc(seed, rot0, static_cast<std::uint32_t>(li), k, j);
      if (!sampleLight(lights_[l], true, disc, origin, ls)) continue;
      const glm::vec3 dir = aboveHorizon(ls.toLight, s.pendingNormal[r]);
      if (glm::dot(s.pendingFacet[r], dir) < 0.0f) continue;
      s.penumbraRays.push_back(makeRay(
          origin, dir, std::isinf(ls.distanceMm) ? ls.distanceMm : ls.distanceMm - kShadowOffsetMm,
          s.pendingSample[r]));
      s.penumbraSample.push_back(s.pendingSample[r]);
      s.penumbraOwner.push_back(static_cast<std::uint32_t>(r));
    }
    const std::size_t count = s.penumbraRays.size() - start;
    if (count == 0) continue;
    s.penumbraPending.resize(s.penumbraRays.size(), s.pending[r] / static_cast<float>(count));
    s.refined[r] = 1;
  }
}

void Integrator::traceShadows(TileScratch& s) const {
  if (!s.exitRays.empty()) {
    RTCIntersectContext ectx;
    rtcInitIntersectContext(&ectx);
    rtcIntersect1M(geometry_.scene(), &ectx, s.exitRays.data(), static_cast<unsigned>(s.exitRays.size()),
                   sizeof(RTCRayHit));
    for (std::size_t r = 0; r < s.exitRays.size(); ++r) {
      const RTCRayHit& rh = s.exitRays[r];
      const bool hit = rh.hit.geomID != kInvalidId;
      const glm::vec3 dir = rayDirection(rh.ray);
      const glm::vec3 outward = hit ? geometry_.outwardFacetNormal(rh) : glm::vec3(0.0f);
      switch (classifyTerminatorHit(hit, rh.ray.tfar, outward, dir, kMaxTerminatorExitMm)) {
        case TerminatorHit::kLit:
          s.colour[s.exitSample[r]] += s.exitPending[r];
          break;
        case TerminatorHit::kExit: {
          const glm::vec3 o(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z);
          const float outLen = glm::length(outward);
          const glm::vec3 from = o + rh.ray.tfar * dir + (kShadowOffsetMm / outLen) * outward;
          // The rest of the way to a point light.
          const float rest = s.exitDist[r] - rh.ray.tfar;
          if (rest > kShadowOffsetMm) {
            queueShadowRay(s, from, dir, rest, s.exitPending[r], s.exitSample[r]);
          } else {
            s.colour[s.exitSample[r]] += s.exitPending[r];
          }
          break;
        }
        case TerminatorHit::kShadowed:
          break;
      }
    }
  }
  // With fibres, shadow rays are traced in two passes: the solid geometry first (the
  // occlusion scene), whose disagreements alone decide the penumbra refinement, then
  // the fibres, for the rays that got through or were refined. A single ray through
  // both gives the same answer; but traced together, the hair's shadow made nearly
  // every pixel under it a "penumbra" and refined it with rays through the hair.
  const RTCScene fibres = geometry_.fibreScene();
  const RTCScene solids = fibres != nullptr ? geometry_.occlusionScene() : geometry_.scene();
  auto fibreLit = [&](std::size_t r) { return fibres == nullptr || s.fibreLit[r] != 0; };
  if (!s.shadowRays.empty()) {
    if (fibres != nullptr) s.fibreRays.assign(s.shadowRays.begin(), s.shadowRays.end());
    // Not flagged coherent: Embree 3.13.5's coherent stream path never returned on
    // some tiles' mix of shadow rays (rays that each trace fine alone; seen on the
    // mouth close-up once terminator rays re-start where they leave the mesh).
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    rtcOccluded1M(solids, &sctx, s.shadowRays.data(), static_cast<unsigned>(s.shadowRays.size()),
                  sizeof(RTCRay));
    refinePenumbrae(s);
    if (fibres != nullptr) {
      std::size_t kept = 0;
      for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
        if (s.shadowRays[r].tfar < 0.0f && !s.refined[r]) continue;
        s.fibreRays[kept++] = s.fibreRays[r];
        s.fibreOwner.push_back(static_cast<std::uint32_t>(r));
      }
      s.fibreLit.assign(s.shadowRays.size(), 0);
      if (kept > 0) {
        RTCIntersectContext fctx;
        rtcInitIntersectContext(&fctx);
        rtcOccluded1M(fibres, &fctx, s.fibreRays.data(), static_cast<unsigned>(kept),
                      sizeof(RTCRay));
      }
      for (std::size_t i = 0; i < kept; ++i)
        s.fibreLit[s.fibreOwner[i]] = s.fibreRays[i].tfar >= 0.0f ? 1 : 0;
    }
    for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
      if (!s.refined[r] && s.shadowRays[r].tfar >= 0.0f && fibreLit(r))
        s.colour[s.pendingSample[r]] += s.pending[r];
    }
  }
  if (!s.penumbraRays.empty()) {
    RTCIntersectContext pctx;
    rtcInitIntersectContext(&pctx);
    rtcOccluded1M(solids, &pctx, s.penumbraRays.data(),
                  static_cast<unsigned>(s.penumbraRays.size()), sizeof(RTCRay));
    // On skin the fraction that arrives becomes the scattered shadow edge (skin.h).
    s.penumbraLit.assign(s.shadowRays.size(), 0);
    s.penumbraTotal.assign(s.shadowRays.size(), 0);
    for (std::size_t r = 0; r < s.penumbraRays.size(); ++r) {
      const std::uint32_t owner = s.penumbraOwner[r];
      // The solids' share of the light, through the fibres as the sample's own ray found them.
      const bool lit = s.penumbraRays[r].tfar >= 0.0f && fibreLit(owner);
      if (s.pendingScatter[owner]) {
        s.penumbraLit[owner] = static_cast<std::uint16_t>(s.penumbraLit[owner] + (lit ? 1 : 0));
        s.penumbraTotal[owner] = static_cast<std::uint16_t>(s.penumbraTotal[owner] + 1);
      } else if (lit) {
        s.colour[s.penumbraSample[r]] += s.penumbraPending[r];
      }
    }
    for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
      if (s.penumbraTotal[r] == 0 || s.penumbraLit[r] == 0) continue;
      const float lit =
          static_cast<float>(s.penumbraLit[r]) / static_cast<float>(s.penumbraTotal[r]);
      s.colour[s.pendingSample[r]] +=
          s.pending[r] * scatteredShadow(lit, scene_.skin.look.scatterScale);
    }
  }
}

}  // namespace faceanim::render
