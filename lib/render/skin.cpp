#include "render/skin.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "deform/normals.h"
#include "render/sampling.h"

namespace faceanim::render {

namespace {

constexpr float kPi = 3.14159265358979f;

/// d smoothstep(e0, e1, x) / dx.
float smoothstepSlope(float e0, float e1, float x) {
  const float t = (x - e0) / (e1 - e0);
  if (t <= 0.0f || t >= 1.0f) return 0.0f;
  return 6.0f * t * (1.0f - t) / (e1 - e0);
}

/// G(v, r) = e^(−r²/2v) / (2πv): GPU Gems 3 ch. 14, eq. 14-3.
float gaussian(float v, float r) {
  return std::exp(-r * r / (2.0f * v)) / (2.0f * kPi * v);
}

std::uint32_t hash3(int x, int y, int z, std::uint32_t seed) {
  return hash32(seed ^ (static_cast<std::uint32_t>(x) * 0x8da6b343U) ^
                (static_cast<std::uint32_t>(y) * 0xd8163841U) ^
                (static_cast<std::uint32_t>(z) * 0xcb1ab31fU));
}

float lattice(int x, int y, int z, std::uint32_t seed) {
  return static_cast<float>(hash3(x, y, z, seed) >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

/// Fades an octave of `frequency` (cycles per mm) out as it nears the pixel's Nyquist
/// limit: 1 while a cycle spans 5 pixels or more, 0 from 2 pixels.
float octaveFade(float frequency, float footprintMm) {
  return 1.0f - smoothstep(0.2f, 0.5f, frequency * footprintMm);
}

/// The skin's micro-relief: (frequency per mm, slope) of each octave of value noise.
struct Octave {
  float frequency;
  float slope;
  std::uint32_t seed;
};
constexpr std::array<Octave, 3> kSkinOctaves{{
    {0.45f, 0.035f, 0x51a1U},  // a faint undulation, 2 mm across
    {1.1f, 0.05f, 0x51a2U},    // the fine texture between the pores
    {4.5f, 0.035f, 0x51a3U},   // micro-roughness
}};
/// Pores: dimples where a noise of this frequency peaks.
constexpr float kPoreFrequency = 2.2f;
constexpr float kPoreSlope = 0.16f;
/// The lips' lines: across the lip about every 1/kLipLineFrequency mm.
constexpr float kLipLineFrequency = 1.5f;
constexpr float kLipLineSlope = 0.3f;

}  // namespace

glm::vec3 diffusionProfile(float rMm, float scale) {
  glm::vec3 r(0.0f);
  const float s2 = scale * scale;
  for (const ProfileGaussian& g : kSkinProfile) r += g.weight * gaussian(g.varianceMm2 * s2, rMm);
  return r;
}

glm::vec3 integrateScattering(float nDotL, float curvaturePerMm, float scale) {
  const float theta = std::acos(std::clamp(nDotL, -1.0f, 1.0f));
  if (curvaturePerMm <= 0.0f) return glm::vec3(std::max(0.0f, nDotL));
  const float radius = 1.0f / curvaturePerMm;
  // Each Gaussian integrated over its own extent (6σ along the ring, at most the whole
  // ring), so the narrow ones are sampled as finely as the wide ones.
  constexpr int kSteps = 256;
  glm::vec3 num(0.0f), den(0.0f);
  for (const ProfileGaussian& g : kSkinProfile) {
    const float v = g.varianceMm2 * scale * scale;
    const float extent = std::min(kPi, 6.0f * std::sqrt(v) / radius);
    const float dx = 2.0f * extent / kSteps;
    double n = 0.0, d = 0.0;
    for (int i = 0; i < kSteps; ++i) {
      const float x = -extent + (static_cast<float>(i) + 0.5f) * dx;
      const float r = gaussian(v, 2.0f * radius * std::sin(0.5f * std::abs(x)));
      n += static_cast<double>(std::max(0.0f, std::cos(theta + x)) * r);
      d += static_cast<double>(r);
    }
    num += g.weight * static_cast<float>(n) * dx;
    den += g.weight * static_cast<float>(d) * dx;
  }
  return num / den;
}

glm::vec3 scatteredShadow(float lit, float scale) {
  glm::vec3 out;
  for (int c = 0; c < 3; ++c) {
    float sigma = 0.0f, weight = 0.0f;
    for (const ProfileGaussian& g : kSkinProfile) {
      sigma += g.weight[c] * std::sqrt(g.varianceMm2);
      weight += g.weight[c];
    }
    const float exponent = 1.0f + 2.0f * scale * (sigma / weight) / kSkinPenumbraMm;
    out[c] = 1.0f - std::pow(std::clamp(1.0f - lit, 0.0f, 1.0f), exponent);
  }
  return out;
}

const ScatteringTable& ScatteringTable::get() {
  static const ScatteringTable table;
  return table;
}

ScatteringTable::ScatteringTable() {
  table_.resize(static_cast<std::size_t>(kCosSteps) * kCurvatureSteps);
  for (int j = 0; j < kCurvatureSteps; ++j) {
    const float k = kMaxCurvaturePerMm * static_cast<float>(j) / (kCurvatureSteps - 1);
    for (int i = 0; i < kCosSteps; ++i) {
      const float c = -1.0f + 2.0f * static_cast<float>(i) / (kCosSteps - 1);
      table_[static_cast<std::size_t>(j * kCosSteps + i)] = integrateScattering(c, k);
    }
  }
}

glm::vec3 ScatteringTable::lookup(float nDotL, float curvaturePerMm) const {
  const float x = std::clamp((nDotL + 1.0f) * 0.5f, 0.0f, 1.0f) * (kCosSteps - 1);
  const float y =
      std::clamp(curvaturePerMm / kMaxCurvaturePerMm, 0.0f, 1.0f) * (kCurvatureSteps - 1);
  const int i = std::min(static_cast<int>(x), kCosSteps - 2);
  const int j = std::min(static_cast<int>(y), kCurvatureSteps - 2);
  const float fx = x - static_cast<float>(i);
  const float fy = y - static_cast<float>(j);
  const glm::vec3* row = &table_[static_cast<std::size_t>(j * kCosSteps + i)];
  const glm::vec3 a = row[0] + fx * (row[1] - row[0]);
  const glm::vec3 b = row[kCosSteps] + fx * (row[kCosSteps + 1] - row[kCosSteps]);
  return a + fy * (b - a);
}

std::vector<float> vertexCurvature(const face::TriMesh& mesh) {
  std::vector<glm::vec3> normals;
  deform::computeVertexNormals(mesh.positions, mesh.triangles, normals);
  const std::size_t n = mesh.positions.size();
  std::vector<float> sum(n, 0.0f);
  std::vector<float> count(n, 0.0f);
  // Each interior edge is seen from its two triangles: counted twice, which the mean
  // does not mind.
  for (const glm::uvec3& t : mesh.triangles) {
    const std::array<std::uint32_t, 3> v{t.x, t.y, t.z};
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = v[static_cast<std::size_t>(e)];
      const std::uint32_t b = v[static_cast<std::size_t>((e + 1) % 3)];
      const glm::vec3 dp = mesh.positions[a] - mesh.positions[b];
      const float len2 = glm::dot(dp, dp);
      if (!(len2 > 0.0f)) continue;
      const float k = glm::dot(normals[a] - normals[b], dp) / len2;
      sum[a] += k;
      sum[b] += k;
      count[a] += 1.0f;
      count[b] += 1.0f;
    }
  }
  std::vector<float> out(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) out[i] = count[i] > 0.0f ? std::abs(sum[i] / count[i]) : 0.0f;
  return out;
}

void addSkinAttributes(const face::Face& face, VertexAttributes& a) {
  const face::TriMesh& skin = face.skin;
  const std::size_t n = skin.positions.size();
  const std::vector<float> curvature = vertexCurvature(skin);
  // The beard: in eye separations from the point between the eyes, as the skin zones
  // (face/skin_zones.h): the upper lip under the nose, the chin and the jaw to below the
  // ears, in front of the neck's underside.
  const glm::vec3 mid = 0.5f * (face.eyes[0].centre + face.eyes[1].centre);
  float sep = std::abs(face.eyes[1].centre.x - face.eyes[0].centre.x);
  if (!(sep > 1.0f)) sep = 63.0f;
  // The vermilion border: skin vertices of a lip triangle that also touch another
  // material.
  std::vector<std::uint8_t> onLips(n, 0), offLips(n, 0);
  for (std::size_t t = 0; t < skin.triangles.size(); ++t) {
    const bool lip = t < skin.materials.size() && skin.materials[t] == face::Material::kLips;
    const bool outer = t < skin.materials.size() && skin.materials[t] == face::Material::kSkin;
    for (std::uint32_t v : {skin.triangles[t].x, skin.triangles[t].y, skin.triangles[t].z}) {
      if (lip) onLips[v] = 1;
      if (outer) offLips[v] = 1;
    }
  }
  std::vector<glm::vec3> border;
  float mouthHalfWidth = 0.0f;
  for (std::size_t v = 0; v < n; ++v) {
    // The mouth's lips only (the lips material also lines the lids' inner margins).
    if (!onLips[v] || (skin.positions[v].y - mid.y) / sep >= -0.7f) continue;
    mouthHalfWidth = std::max(mouthHalfWidth, std::abs(skin.positions[v].x - mid.x));
    if (offLips[v]) border.push_back(skin.positions[v]);
  }
  constexpr float kBorderMm = 2.0f;
  for (std::size_t v = 0; v < n; ++v) {
    a.set(v, VertexAttribute::kCurvature, curvature[v]);
    const glm::vec3 q = (skin.positions[v] - mid) / sep;
    const float ax = std::abs(q.x);
    const float front = smoothstep(-1.4f, -1.0f, q.z);
    // The upper lip from the vermilion's top (-0.93) to under the nose (-0.74); the chin
    // and the jaw below a line rising from the mouth's corners towards the ear lobes.
    const float upperLip = smoothstep(-0.96f, -0.92f, q.y) *
                           (1.0f - smoothstep(-0.8f, -0.72f, q.y)) *
                           (1.0f - smoothstep(0.3f, 0.45f, ax));
    const float jaw = (1.0f - smoothstep(-1.3f, -1.15f, q.y - 0.45f * ax)) *
                      smoothstep(-2.1f, -1.85f, q.y) * (1.0f - smoothstep(1.0f, 1.1f, ax));
    a.set(v, VertexAttribute::kBeard, std::max(upperLip, jaw) * front);
    float nearest = kBorderMm;
    for (const glm::vec3& b : border)
      nearest = std::min(nearest, glm::length(skin.positions[v] - b));
    a.set(v, VertexAttribute::kLipBorder, 1.0f - smoothstep(0.0f, kBorderMm, nearest));
    a.set(v, VertexAttribute::kMouth, 1.0f - smoothstep(-0.75f, -0.65f, q.y));
    if (mouthHalfWidth > 0.0f) {
      const float fromMidline = std::abs(skin.positions[v].x - mid.x) / mouthHalfWidth;
      a.set(v, VertexAttribute::kLipCorner, smoothstep(0.55f, 1.0f, fromMidline));
    }
  }
}

float valueNoise(glm::vec3 p, std::uint32_t seed, glm::vec3* gradient) {
  const glm::vec3 fl(std::floor(p.x), std::floor(p.y), std::floor(p.z));
  const int ix = static_cast<int>(fl.x), iy = static_cast<int>(fl.y), iz = static_cast<int>(fl.z);
  const glm::vec3 f = p - fl;
  // Quintic fade u = 6f⁵ − 15f⁴ + 10f³ and its derivative 30f²(f − 1)².
  const glm::vec3 u = f * f * f * (f * (f * 6.0f - 15.0f) + 10.0f);
  const glm::vec3 du = 30.0f * f * f * (f * (f - 2.0f) + 1.0f);
  const float a = lattice(ix, iy, iz, seed), b = lattice(ix + 1, iy, iz, seed);
  const float c = lattice(ix, iy + 1, iz, seed), d = lattice(ix + 1, iy + 1, iz, seed);
  const float e = lattice(ix, iy, iz + 1, seed), g = lattice(ix + 1, iy, iz + 1, seed);
  const float h = lattice(ix, iy + 1, iz + 1, seed), k = lattice(ix + 1, iy + 1, iz + 1, seed);
  const float k0 = a, k1 = b - a, k2 = c - a, k3 = e - a, k4 = a - b - c + d, k5 = a - c - e + h,
              k6 = a - b - e + g, k7 = -a + b + c - d + e - g - h + k;
  if (gradient != nullptr) {
    *gradient = du * glm::vec3(k1 + k4 * u.y + k6 * u.z + k7 * u.y * u.z,
                               k2 + k5 * u.z + k4 * u.x + k7 * u.z * u.x,
                               k3 + k6 * u.x + k5 * u.y + k7 * u.x * u.y);
  }
  return k0 + k1 * u.x + k2 * u.y + k3 * u.z + k4 * u.x * u.y + k5 * u.y * u.z + k6 * u.z * u.x +
         k7 * u.x * u.y * u.z;
}

SkinDetail skinDetail(const SkinLook& look, face::Material material, glm::vec3 rest,
                      glm::vec3 normal, glm::vec3 toEye, const glm::mat3& restGradientToWorld,
                      const SurfaceAttributes& a, float footprintMm) {
  SkinDetail d;
  d.normal = normal;
  glm::vec3 grad(0.0f);  // of the relief's height (mm per mm), rest space
  const float oil = a[VertexAttribute::kOil], flush = a[VertexAttribute::kFlush];
  const float border = a[VertexAttribute::kLipBorder];
  if (material == face::Material::kLips) {
    // Fine vertical lines: grooves where the phase φ = f·x + a wavy offset is whole,
    // groove(φ) = ((1 + cos 2πφ)/2)^k; k is smaller (the groove wider) where the pixel
    // is larger, so a groove never falls between the samples. Each line is broken into
    // short segments of varying depth: the depth is a noise about one line apart across
    // and ~1 mm along the lines, cut to 0 where it is low (about half of it), and the
    // lines fade out over the 2 mm next to the vermilion border.
    const float mouth = a[VertexAttribute::kMouth] * (1.0f - border);
    if (look.lipLines > 0.0f && mouth > 0.0f) {
      glm::vec3 gw, gm;
      const float warp = valueNoise(rest * 0.4f, 0x11b0U, &gw);
      const glm::vec3 ms(1.5f, 1.0f, 1.5f);
      const float mn = valueNoise(rest * ms, 0x11b1U, &gm);
      const float m = smoothstep(-0.1f, 0.7f, mn);
      const glm::vec3 gradM = smoothstepSlope(-0.1f, 0.7f, mn) * ms * gm;
      const float phase = kLipLineFrequency * rest.x + 0.45f * warp;
      const glm::vec3 gradPhase = glm::vec3(kLipLineFrequency, 0.0f, 0.0f) + 0.45f * 0.4f * gw;
      const float fade = octaveFade(kLipLineFrequency, footprintMm);
      const float k = std::clamp(0.5f / (kLipLineFrequency * footprintMm), 2.0f, 6.0f);
      const float c = 0.5f + 0.5f * std::cos(2.0f * kPi * phase);
      const float groove = std::pow(c, k);
      const float dGroove =
          c > 0.0f ? k * groove / c * (-kPi * std::sin(2.0f * kPi * phase)) : 0.0f;
      const float depth = look.lipLines * kLipLineSlope / (2.0f * kPi * kLipLineFrequency);
      grad -= mouth * fade * depth * (m * dGroove * gradPhase + groove * gradM);
      const float slope = look.lipLines * kLipLineSlope;
      d.lostSlope2 += mouth * (1.0f - fade) * 0.25f * slope * slope;
      d.albedoScale *= 1.0f - mouth * std::min(1.0f, look.lipLines) * 0.05f * m * groove * fade;
    }
    // A little darker towards the corners, where the lips turn in (the mouth's lips
    // only: the lips material also lines the lids, where kMouth is 0).
    const float corner = a[VertexAttribute::kLipCorner];
    d.albedoScale *= 1.0f - 0.2f * a[VertexAttribute::kMouth] * corner;
    // A moist film, not a plastic one: its sheen weaker facing the eye and stronger
    // towards grazing (the film's Fresnel), and a little darker at the border.
    const float facing = std::clamp(glm::dot(normal, toEye), 0.0f, 1.0f);
    const float grazing = 1.0f - facing;
    d.glossScale = 0.7f + 1.3f * grazing * grazing;
    d.albedoScale *= 1.0f - 0.1f * border;
  } else {
    // Pores and micro-relief, larger pores on the nose and cheeks.
    const float strength = look.pores * (0.7f + 0.6f * std::max(oil, flush));
    if (strength > 0.0f) {
      for (const Octave& o : kSkinOctaves) {
        const float fade = octaveFade(o.frequency, footprintMm);
        const float slope = strength * o.slope;
        if (fade > 0.0f) {
          glm::vec3 gn;
          valueNoise(rest * o.frequency, o.seed, &gn);
          grad += fade * (slope / o.frequency) * o.frequency * gn * 0.5f;
        }
        d.lostSlope2 += (1.0f - fade) * 0.5f * slope * slope;
      }
      const float fade = octaveFade(kPoreFrequency, footprintMm);
      const float slope = strength * kPoreSlope;
      if (fade > 0.0f) {
        glm::vec3 gn;
        const float n = valueNoise(rest * kPoreFrequency, 0x9043U, &gn);
        const float pore = smoothstep(0.35f, 0.8f, n);
        grad -= fade * (slope / kPoreFrequency) * smoothstepSlope(0.35f, 0.8f, n) * kPoreFrequency *
                gn * 0.5f;
        d.albedoScale *= 1.0f - 0.05f * pore * fade * std::min(1.0f, look.pores);
      }
      d.lostSlope2 += (1.0f - fade) * 0.25f * slope * slope;
    }
    // Faint blotches: the redness and the lightness vary over a few millimetres.
    if (look.blotches > 0.0f) {
      const float red = 0.65f * valueNoise(rest * (1.0f / 9.0f), 0xb107U) +
                        0.35f * valueNoise(rest * (1.0f / 3.5f), 0xb108U);
      const float light = valueNoise(rest * (1.0f / 6.0f), 0xb109U);
      d.albedoScale *= (1.0f + look.blotches * 0.025f * light) *
                       (glm::vec3(1.0f) - look.blotches * red * glm::vec3(0.0f, 0.05f, 0.06f));
    }
    // The beard's shadow, stubble under the skin: darker and less red; the stubble's
    // dots fade to their mean where the pixel cannot resolve them.
    const float beard = look.beard * a[VertexAttribute::kBeard];
    if (beard > 0.0f) {
      const float fade = octaveFade(3.0f, footprintMm);
      const float dots = smoothstep(0.0f, 0.7f, valueNoise(rest * 3.0f, 0xbea4U));
      const float dark = beard * ((1.0f - fade) * 0.6f + fade * (0.35f + 0.9f * dots));
      d.albedoScale *= glm::vec3(1.0f) - dark * glm::vec3(0.3f, 0.26f, 0.17f);
      d.roughnessScale *= 1.0f + 0.3f * beard;
    }
    // The vermilion border's white roll: a paler band on the skin along the lips.
    d.albedoScale *= glm::vec3(1.0f) + border * glm::vec3(0.07f, 0.1f, 0.1f);
    // Zoned sheen: the T-zone smoother, the cheeks rougher.
    d.roughnessScale *= (1.0f - 0.2f * oil) * (1.0f + 0.25f * flush);
  }
  const glm::vec3 g = restGradientToWorld * grad;
  const glm::vec3 tilted = normal - (g - glm::dot(g, normal) * normal);
  d.normal = glm::normalize(tilted);
  return d;
}

glm::vec3 shadeSkin(const MaterialParams& m, const ShadeConstants& k, const SurfaceLook& look,
                    const SkinDetail& detail, bool scattering, glm::vec3 smoothNormal,
                    float curvature, glm::vec3 toLight, glm::vec3 toEye, glm::vec3 irradiance) {
  ShadeConstants zoned = k;
  if (detail.roughnessScale != 1.0f || detail.lostSlope2 > 0.0f) {
    const float r0 = m.roughness * detail.roughnessScale;
    const float r = std::min(1.0f, std::sqrt(r0 * r0 + detail.lostSlope2));
    zoned.exponent = std::max(2.0f / (r * r) - 2.0f, 0.0f);
    zoned.specNorm = (zoned.exponent + 8.0f) * 0.125f;
  }
  SurfaceLook l = look;
  l.gloss *= detail.glossScale;
  if (!scattering) return shade(m, zoned, l, detail.normal, toLight, toEye, irradiance);
  const glm::vec3 albedo = l.albedo;
  l.albedo = glm::vec3(0.0f);
  glm::vec3 result = shade(m, zoned, l, detail.normal, toLight, toEye, irradiance);
  // Red light travels farthest under the skin: it sees the smooth surface, blue the
  // detailed one (Penner 2011, "normal blurring" by channel).
  const float fine = glm::dot(detail.normal, toLight);
  const float smooth = glm::dot(smoothNormal, toLight);
  const ScatteringTable& table = ScatteringTable::get();
  const glm::vec3 blend(0.8f, 0.45f, 0.2f);
  glm::vec3 diffuse;
  for (int c = 0; c < 3; ++c)
    diffuse[c] = table.lookup(fine + blend[c] * (smooth - fine), curvature)[c];
  result += albedo * diffuse * irradiance;
  return result;
}

}  // namespace faceanim::render
