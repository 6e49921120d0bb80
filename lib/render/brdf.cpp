#include "render/brdf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <glm/geometric.hpp>

namespace faceanim::render {

namespace {

/// x^n for x in (0, 1], n > 0, as 2^(n·log2 x) with cheap polynomial log2 and exp2
/// (relative error about 1e-5 · n; deterministic, unlike a library's vectorised pow).
float fastPow(float x, float n) {
  if (x <= 0.0f) return 0.0f;
  // log2: exponent bits plus a polynomial in the mantissa m ∈ [1, 2).
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const auto e = static_cast<float>(static_cast<int>((bits >> 23) & 0xffU) - 127);
  bits = (bits & 0x007fffffU) | 0x3f800000U;
  float m;
  std::memcpy(&m, &bits, 4);
  // ln m = 2·atanh(s) = 2(s + s³/3 + s⁵/5 + s⁷/7 + ...), s = (m − 1)/(m + 1) < 1/3.
  const float t = (m - 1.0f) / (m + 1.0f);
  const float t2 = t * t;
  const float lnm = 2.0f * t * (1.0f + t2 * (1.0f / 3.0f + t2 * (0.2f + t2 * (1.0f / 7.0f + t2 / 9.0f))));
  const float log2x = e + lnm * 1.4426950f;
  float y = n * log2x;
  if (y < -126.0f) return 0.0f;
  if (y > 0.0f) y = 0.0f;
  // exp2: integer part into the exponent, fraction by a polynomial.
  int yi = static_cast<int>(y);  // truncates towards zero: ceil for y ≤ 0
  if (static_cast<float>(yi) > y) --yi;
  const auto fl = static_cast<float>(yi);
  const float f = y - fl;
  const float p = 1.0f + f * (0.6931472f + f * (0.2402265f + f * (0.0555041f + f * (0.0096181f + f * (0.0013333f + f * 0.0001540f)))));
  std::uint32_t ebits = static_cast<std::uint32_t>(yi + 127) << 23;
  float scale;
  std::memcpy(&scale, &ebits, 4);
  return p * scale;
}

float blinnExponent(float roughness) { return std::max(2.0f / (roughness * roughness) - 2.0f, 0.0f); }

}  // namespace

ShadeConstants shadeConstants(const MaterialParams& m) {
  ShadeConstants k;
  k.exponent = blinnExponent(m.roughness);
  k.specNorm = (k.exponent + 8.0f) * 0.125f;
  k.glossExponent = blinnExponent(m.glossRoughness);
  k.glossNorm = (k.glossExponent + 8.0f) * 0.125f;
  k.invWrap = 1.0f / (1.0f + m.wrap);
  return k;
}

SurfaceLook lookAt(const MaterialParams& m, float oil, float flush) {
  SurfaceLook s;
  s.albedo = m.colour * (glm::vec3(1.0f) + flush * (m.flushColour - glm::vec3(1.0f)));
  const float oily = m.oilyGloss < 0.0f ? m.gloss : m.oilyGloss;
  s.gloss = m.gloss + oil * (oily - m.gloss);
  return s;
}

glm::vec3 shade(const MaterialParams& m, const ShadeConstants& k, const SurfaceLook& look,
                glm::vec3 n, glm::vec3 l, glm::vec3 v, glm::vec3 irradiance) {
  const float nDotL = glm::dot(n, l);
  if (nDotL <= -m.wrap) return glm::vec3(0.0f);
  const float lambert = std::max(0.0f, nDotL);
  // Green's wrap lighting: (N·L + w) / (1 + w) ≥ N·L; the extra light is tinted.
  const float wrapped = (nDotL + m.wrap) * k.invWrap;
  glm::vec3 result = look.albedo * (glm::vec3(lambert) + (wrapped - lambert) * m.wrapColour);
  const float f0 = m.specular + look.gloss;
  if (lambert > 0.0f && f0 > 0.0f) {
    const glm::vec3 hv = l + v;
    const glm::vec3 h = hv * (1.0f / std::sqrt(glm::dot(hv, hv)));
    const float nDotH = std::max(0.0f, glm::dot(n, h));
    const float vDotH = std::clamp(glm::dot(v, h), 0.0f, 1.0f);
    const float c = 1.0f - vDotH;
    const float f5 = (c * c) * (c * c) * c;
    // Schlick's Fresnel of the two lobes together, F0 + (1 − F0)(1 − V·H)⁵, shared
    // between them in proportion to their F0 (so grazing light is not reflected twice).
    const float fresnelScale = 1.0f + (1.0f / std::min(f0, 1.0f) - 1.0f) * f5;
    float spec = 0.0f;
    if (m.specular > 0.0f) spec += m.specular * k.specNorm * fastPow(nDotH, k.exponent);
    if (look.gloss > 0.0f) spec += look.gloss * k.glossNorm * fastPow(nDotH, k.glossExponent);
    result += glm::vec3(spec * fresnelScale * lambert);
  }
  return result * irradiance;
}

glm::vec3 shadeLight(const MaterialParams& m, glm::vec3 n, glm::vec3 l, glm::vec3 v,
                     glm::vec3 irradiance, float oil, float flush) {
  return shade(m, shadeConstants(m), lookAt(m, oil, flush), n, l, v, irradiance);
}

}  // namespace faceanim::render
