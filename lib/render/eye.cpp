#include "render/eye.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <vector>

#include "render/sampling.h"

namespace faceanim::render {

namespace {

constexpr float kTwoPi = 6.28318531f;

/// A hashed value in [0, 1) at lattice point (i, j) of layer `seed`.
float lattice(std::int32_t i, std::int32_t j, std::uint32_t seed) {
  return static_cast<float>(hash32(static_cast<std::uint32_t>(i) * 0x9e3779b1U ^
                                   hash32(static_cast<std::uint32_t>(j) ^ hash32(seed))) >>
                            8) *
         (1.0f / 16777216.0f);
}

/// Value noise in [0, 1) at (x, y), smoothly interpolated between lattice values, periodic
/// in x with period `periodX` (the iris's angle wraps round).
float valueNoise(float x, float y, std::int32_t periodX, std::uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  const float sx = tx * tx * (3.0f - 2.0f * tx), sy = ty * ty * (3.0f - 2.0f * ty);
  auto wrap = [periodX](std::int32_t i) { return ((i % periodX) + periodX) % periodX; };
  const auto i0 = static_cast<std::int32_t>(fx), j0 = static_cast<std::int32_t>(fy);
  const std::int32_t a = wrap(i0), b = wrap(i0 + 1);
  const float v00 = lattice(a, j0, seed), v10 = lattice(b, j0, seed);
  const float v01 = lattice(a, j0 + 1, seed), v11 = lattice(b, j0 + 1, seed);
  return (v00 + sx * (v10 - v00)) + sy * ((v01 + sx * (v11 - v01)) - (v00 + sx * (v10 - v00)));
}

/// The sclera's albedo multiplier at eye-frame point p: greyer and a little darker in the
/// translucent limbus just outside the iris (so the iris has no hard edge), pinker towards
/// the corners (the conjunctiva's vessels).
glm::vec3 scleraPattern(const EyeShape& s, glm::vec3 p) {
  const float r = std::sqrt(p.x * p.x + p.y * p.y);
  const float limbus = 1.0f - smoothstep(s.irisRadiusMm, s.irisRadiusMm + 0.9f, r);
  glm::vec3 scale = glm::mix(glm::vec3(1.0f), glm::vec3(0.55f, 0.58f, 0.62f), limbus);
  const float polar = std::atan2(r, p.z);  // 0 on the axis
  const float corner = smoothstep(0.75f, 1.25f, polar);
  const float vessels =
      0.6f + 0.8f * valueNoise(std::atan2(p.y, p.x) * (40.0f / kTwoPi), polar * 6.0f, 40, 0x5c1eU);
  return scale * glm::mix(glm::vec3(1.0f), glm::vec3(0.97f, 0.8f, 0.76f), corner * vessels);
}

}  // namespace

EyeShape measureEye(const face::TriMesh& eyeball, float radiusMm) {
  EyeShape s;
  s.radiusMm = radiusMm;
  float iris = 0.0f, pupil = 0.0f, irisZ = 0.0f, rimZ = 0.0f;
  std::size_t irisCount = 0;
  for (std::size_t t = 0; t < eyeball.triangles.size() && t < eyeball.materials.size(); ++t) {
    const face::Material m = eyeball.materials[t];
    if (m != face::Material::kIris && m != face::Material::kPupil) continue;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = eyeball.positions[eyeball.triangles[t][k]];
      if (p.z <= 0.0f) continue;
      const float r = std::sqrt(p.x * p.x + p.y * p.y);
      if (m == face::Material::kPupil) {
        pupil = std::max(pupil, r);
      } else {
        if (r > iris) rimZ = p.z;
        iris = std::max(iris, r);
        irisZ += p.z;
        ++irisCount;
      }
    }
  }
  if (irisCount == 0 || iris <= pupil || iris >= radiusMm || iris >= s.corneaRadiusMm) return s;
  s.irisRadiusMm = iris;
  s.pupilRadiusMm = pupil;
  s.irisZMm = irisZ / static_cast<float>(irisCount);
  s.limbusZMm = std::sqrt(radiusMm * radiusMm - iris * iris);
  // The cornea's sphere passes through the limbus circle: r² + (z_l − c)² = R_c².
  s.corneaCentreZMm =
      std::max(rimZ, s.limbusZMm) - std::sqrt(s.corneaRadiusMm * s.corneaRadiusMm - iris * iris);
  s.limbusZMm = std::max(rimZ, s.limbusZMm);
  s.valid = true;
  return s;
}

glm::vec3 irisPattern(const EyeShape& s, float r, float theta) {
  // u: 0 at the pupil's edge, 1 at the limbus.
  const float u =
      std::clamp((r - s.pupilRadiusMm) / (s.irisRadiusMm - s.pupilRadiusMm), 0.0f, 1.0f);
  const float a = theta * (1.0f / kTwoPi);  // 0..1 round the iris
  // Radial fibres (the stroma's trabeculae): noise stretched along the radius, two octaves.
  const float fibres = 0.65f * valueNoise(a * 96.0f, u * 2.5f, 96, 0x1e15U) +
                       0.35f * valueNoise(a * 192.0f, u * 5.0f, 192, 0x1e16U);
  float lum = 0.62f + 0.76f * fibres;
  // Crypts (Fuchs'): dark pits in the middle of the iris, where a coarse noise peaks.
  const float crypt = valueNoise(a * 28.0f, u * 5.0f, 28, 0xc297U);
  const float band = smoothstep(0.12f, 0.25f, u) * (1.0f - smoothstep(0.55f, 0.75f, u));
  lum *= 1.0f - 0.55f * band * smoothstep(0.62f, 0.8f, crypt);
  // The collarette: a wavy, lighter ridge about a third of the way out, and inside it a
  // warmer (amber) pupillary zone.
  const float collarU = 0.3f + 0.08f * (valueNoise(a * 12.0f, 0.5f, 12, 0xc011U) - 0.5f);
  lum *= 1.0f + 0.35f * (1.0f - smoothstep(0.0f, 0.06f, std::abs(u - collarU)));
  const float inner = 1.0f - smoothstep(collarU - 0.05f, collarU + 0.08f, u);
  glm::vec3 tint = glm::mix(glm::vec3(1.0f), glm::vec3(1.9f, 1.15f, 0.55f), 0.5f * inner);
  // The pupillary ruff (a dark rim at the pupil) and the limbal ring (the iris's dark rim).
  lum *= 0.45f + 0.55f * smoothstep(0.0f, 0.07f, u);
  lum *= 1.0f - 0.72f * smoothstep(0.8f, 1.0f, u);
  return tint * lum;
}

EyeLook eyeLook(const EyeShape& s, glm::vec3 o, glm::vec3 d, glm::vec3 hit, glm::vec3 meshNormal) {
  EyeLook look;
  look.normal = meshNormal;
  if (!s.valid) return look;
  // The ray's entry into the cornea's sphere: |o + t·d − C|² = R_c².
  const glm::vec3 c(0.0f, 0.0f, s.corneaCentreZMm);
  const glm::vec3 oc = o - c;
  const float b = glm::dot(oc, d);
  const float disc = b * b - (glm::dot(oc, oc) - s.corneaRadiusMm * s.corneaRadiusMm);
  if (disc > 0.0f) {
    const float t = -b - std::sqrt(disc);
    const glm::vec3 p = o + t * d;
    if (t > 0.0f && p.z > s.limbusZMm) {
      const glm::vec3 n = (p - c) * (1.0f / s.corneaRadiusMm);
      look.cornea = true;
      look.corneaNormal = n;
      const float eta = 1.0f / kCorneaIor;
      const float cosI = -glm::dot(n, d);
      const float k = 1.0f - eta * eta * (1.0f - cosI * cosI);  // > 0: entering a denser medium
      const glm::vec3 tr = eta * d + (eta * cosI - std::sqrt(std::max(k, 0.0f))) * n;
      if (tr.z < 0.0f) {
        const glm::vec3 q = p + ((s.irisZMm - p.z) / tr.z) * tr;
        const float r = std::sqrt(q.x * q.x + q.y * q.y);
        if (r < s.irisRadiusMm) {
          look.normal = {0.0f, 0.0f, 1.0f};
          if (r < s.pupilRadiusMm) {
            look.material = face::Material::kPupil;
          } else {
            look.material = face::Material::kIris;
            look.albedoScale = irisPattern(s, r, std::atan2(q.y, q.x));
          }
          return look;
        }
        // Past the limbus: the sclera seen through the cornea's rim.
        look.material = face::Material::kSclera;
        look.albedoScale = scleraPattern(s, glm::normalize(q) * s.radiusMm);
        return look;
      }
    }
  }
  // Off the cornea: the sclera where the ray hit (an iris or pupil triangle seen past the
  // cornea's rim keeps the iris's look at its own point).
  const float r = std::sqrt(hit.x * hit.x + hit.y * hit.y);
  if (hit.z > 0.0f && r < s.irisRadiusMm) {
    look.normal = {0.0f, 0.0f, 1.0f};
    look.material = r < s.pupilRadiusMm ? face::Material::kPupil : face::Material::kIris;
    if (look.material == face::Material::kIris)
      look.albedoScale = irisPattern(s, r, std::atan2(hit.y, hit.x));
    return look;
  }
  look.material = face::Material::kSclera;
  look.albedoScale = scleraPattern(s, hit);
  return look;
}

namespace {

/// VertexAttribute::kLashLine round `eye` (addEyeZones).
void addLashLine(const face::Face& face, const face::Eye& eye, VertexAttributes& a) {
  const std::vector<glm::vec3>& pos = face.skin.positions;
  const float side = eye.centre.x < 0.0f ? -1.0f : 1.0f;
  const float touch = eye.radiusMm + 0.5f;
  // The margin: the skin's vertices on the eyeball in front of its centre; its corners
  // the nearest to and the farthest from the midline.
  std::vector<glm::vec3> margin;
  glm::vec3 inner{0.0f}, outer{0.0f};
  for (const glm::vec3& p : pos) {
    if (glm::length(p - eye.centre) > touch || p.z < eye.centre.z) continue;
    if (margin.empty() || side * p.x < side * inner.x) inner = p;
    if (margin.empty() || side * p.x > side * outer.x) outer = p;
    margin.push_back(p);
  }
  if (margin.size() < 3 || std::abs(outer.x - inner.x) < 1.0f) return;
  // How far above the line between the corners a point lies.
  const auto aboveCorners = [&](const glm::vec3& p) {
    const float t = (p.x - inner.x) / (outer.x - inner.x);
    return p.y - (inner.y + t * (outer.y - inner.y));
  };
  std::vector<glm::vec3> upper;
  for (const glm::vec3& p : margin)
    if (aboveCorners(p) > 0.3f) upper.push_back(p);
  const float reach = kLashLineMm + kLashLineFadeMm;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    const glm::vec3& p = pos[v];
    if (p.z < eye.centre.z || glm::length(p - eye.centre) > eye.radiusMm + reach + 3.0f) continue;
    float nearest = 1e9f;
    for (const glm::vec3& q : upper) nearest = std::min(nearest, glm::length(p - q));
    if (nearest >= reach) continue;
    // Full over the lid, none at the corners (the margin there is neither lid's), and
    // no lashes over the inner 3 mm of the fissure (the lacrimal part of the lid).
    const float lid =
        smoothstep(0.0f, 1.0f, aboveCorners(p)) * smoothstep(2.0f, 4.5f, side * (p.x - inner.x));
    const float line = (1.0f - smoothstep(kLashLineMm, reach, nearest)) * lid;
    if (line > 0.0f) a.set(v, VertexAttribute::kLashLine, line);
  }
}

}  // namespace

void addEyeZones(const face::Face& face, VertexAttributes& a) {
  const std::vector<glm::vec3>& pos = face.skin.positions;
  if (a.empty() || pos.empty()) return;
  for (const face::Eye& eye : face.eyes) {
    // The inner corner: of the skin's vertices touching the eyeball, the one nearest the
    // midline (x = 0) on the eye's side.
    const float side = eye.centre.x < 0.0f ? -1.0f : 1.0f;
    const float touch = eye.radiusMm + 0.5f, off = eye.radiusMm + 1.1f;
    glm::vec3 inner = eye.centre;
    float innerX = 1e9f;
    for (const glm::vec3& p : pos) {
      if (glm::length(p - eye.centre) > touch || p.z < eye.centre.z) continue;
      if (side * p.x < innerX) innerX = side * p.x, inner = p;
    }
    for (std::size_t v = 0; v < pos.size(); ++v) {
      const glm::vec3& p = pos[v];
      const float d = glm::length(p - eye.centre);
      if (d > off + 4.0f || side * (p.x - eye.centre.x) < -off - 4.0f) continue;
      const float onEye = 1.0f - smoothstep(touch, off, d);
      const float below = 1.0f - smoothstep(-2.5f, -0.5f, p.y - eye.centre.y);
      if (onEye * below > 0.0f) a.set(v, VertexAttribute::kTear, onEye * below);
      const float margin = (1.0f - smoothstep(eye.radiusMm + 1.9f, eye.radiusMm + 2.6f, d)) * below;
      if (margin > 0.0f) a.set(v, VertexAttribute::kLidMargin, margin);
      const float caruncle = (1.0f - smoothstep(1.0f, 3.5f, glm::length(p - inner))) *
                             (1.0f - smoothstep(off, off + 1.0f, d));
      if (caruncle > 0.0f) a.set(v, VertexAttribute::kCaruncle, caruncle);
    }
    addLashLine(face, eye, a);
  }
}

SurfaceLook eyeZoneLook(SurfaceLook look, float margin, float caruncle) {
  look.gloss += kCaruncleGloss * caruncle;
  look.albedo *= glm::vec3(1.0f) + margin * (kWetMarginTint - glm::vec3(1.0f));
  look.albedo += caruncle * (kCaruncleColour - look.albedo);
  return look;
}

glm::vec3 corneaReflection(const MaterialParams& m, const ShadeConstants& k, glm::vec3 n,
                           glm::vec3 l, glm::vec3 v, glm::vec3 irradiance) {
  const float nDotL = glm::dot(n, l);
  if (nDotL <= 0.0f || m.gloss <= 0.0f) return glm::vec3(0.0f);
  const glm::vec3 hv = l + v;
  const float len = std::sqrt(glm::dot(hv, hv));
  if (len <= 0.0f) return glm::vec3(0.0f);
  const glm::vec3 h = hv * (1.0f / len);
  const float nDotH = std::max(0.0f, glm::dot(n, h));
  const float c = 1.0f - std::clamp(glm::dot(v, h), 0.0f, 1.0f);
  const float fresnel = m.gloss + (1.0f - m.gloss) * (c * c) * (c * c) * c;  // Schlick
  const float lobe = k.glossNorm * std::pow(nDotH, k.glossExponent);
  return glm::vec3(fresnel * lobe * nDotL) * irradiance;
}

}  // namespace faceanim::render
