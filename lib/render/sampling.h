#pragma once

// Sample patterns: per-pixel seeds, Kensler's correlated multi-jittered points, the
// concentric disc mapping, tangent frames, and the tables of patterns the renderer
// draws its pixel, light and occlusion samples from.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace faceanim::render {

/// The seed every pattern of the renderer is derived from.
constexpr std::uint32_t kSceneSeed = 0x5eed1234U;

/// The cubic Hermite step from 0 at `e0` to 1 at `e1`, 3t² − 2t³ of t = (x − e0)/(e1 − e0)
/// clamped to [0, 1] (GLSL's smoothstep).
inline float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

/// A 32-bit integer hash (Chris Wellons' "lowbias32"), for per-pixel seeds.
inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

/// The seed of pixel (x, y): the same in every frame and whatever the thread count.
inline std::uint32_t pixelSeed(int x, int y, std::uint32_t sceneSeed) {
  return hash32(static_cast<std::uint32_t>(x) * 0x9e3779b1U ^
                hash32(static_cast<std::uint32_t>(y) ^ hash32(sceneSeed)));
}

/// Kensler's hashed permutation of 0..l-1 (Kensler 2013, "Correlated Multi-Jittered
/// Sampling", Listing 3).
inline std::uint32_t permute(std::uint32_t i, std::uint32_t l, std::uint32_t p) {
  std::uint32_t w = l - 1;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  do {
    i ^= p;
    i *= 0xe170893dU;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3fU;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1U | p >> 27;
    i *= 0x6935fa69U;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303U;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3U;
    i ^= (i & w) >> 2;
    i *= 0xc860a3dfU;
    i &= w;
    i ^= i >> 5;
  } while (i >= l);
  return (i + p) % l;
}

/// A hashed float in [0, 1) (Kensler 2013, Listing 4).
inline float randFloat(std::uint32_t i, std::uint32_t p) {
  i ^= p;
  i ^= i >> 17;
  i ^= i >> 10;
  i *= 0xb36534e5U;
  i ^= i >> 12;
  i ^= i >> 21;
  i *= 0x93fc4795U;
  i ^= 0xdf6e307fU;
  i ^= i >> 17;
  i *= 1U | p >> 18;
  return static_cast<float>(i >> 8) * (1.0f / 16777216.0f);
}

/// Sample s of n of a correlated multi-jittered pattern p in [0, 1)² (Kensler 2013,
/// Listing 5): stratified in 2D and in each axis alone.
inline glm::vec2 cmj(std::uint32_t s, std::uint32_t n, std::uint32_t p) {
  const auto m = static_cast<std::uint32_t>(std::sqrt(static_cast<float>(n)));
  const std::uint32_t k = (n + m - 1) / m;
  s = permute(s, n, p * 0x51633e2dU);
  const std::uint32_t sx = permute(s % m, m, p * 0x68bc21ebU);
  const std::uint32_t sy = permute(s / m, k, p * 0x02e5be93U);
  const float jx = randFloat(s, p * 0x967a889bU);
  const float jy = randFloat(s, p * 0x368cc8b7U);
  return {(static_cast<float>(sx) + (static_cast<float>(sy) + jx) / static_cast<float>(k)) /
              static_cast<float>(m),
          (static_cast<float>(s) + jy) / static_cast<float>(n)};
}

/// Maps a point of [0, 1)² to the unit disc, area-preserving (Shirley & Chiu 1997).
inline glm::vec2 concentricDisc(glm::vec2 u) {
  const float a = 2.0f * u.x - 1.0f;
  const float b = 2.0f * u.y - 1.0f;
  if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
  constexpr float kQuarterPi = 0.785398163f;
  if (a * a > b * b) {
    const float phi = kQuarterPi * (b / a);
    return {a * std::cos(phi), a * std::sin(phi)};
  }
  const float phi = 2.0f * kQuarterPi - kQuarterPi * (a / b);
  return {b * std::cos(phi), b * std::sin(phi)};
}

/// A tangent frame (t, b) around unit n (Duff et al. 2017, "Building an Orthonormal
/// Basis, Revisited", Listing 3).
inline void orthonormalBasis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

/// `d` turned by the unit rotation `rot` = (cos, sin).
inline glm::vec2 rotate(glm::vec2 rot, glm::vec2 d) {
  return {rot.x * d.x - rot.y * d.y, rot.y * d.x + rot.x * d.y};
}

/// The renderer's sample tables: kPatterns correlated multi-jittered sets of spp points
/// for pixel positions and as many, mapped to the unit disc, for light positions (a
/// pixel picks one of each by its seed: a cheap table instead of hashing every sample),
/// and kRotations unit rotations that turn light and occlusion patterns.
class SamplePatterns {
 public:
  static constexpr std::uint32_t kPatterns = 256;
  static constexpr std::uint32_t kRotations = 64;

  SamplePatterns();

  /// Builds the tables for `spp` samples per pixel (nothing to do if they are).
  void prepare(int spp);
  std::uint32_t spp() const { return spp_; }

  /// The spp sub-pixel positions in [0, 1)² of the pixel with seed `seed`.
  const glm::vec2* pixel(std::uint32_t seed) const { return &pixelPatterns_[(seed % kPatterns) * spp_]; }

  /// Sample k's point on the unit disc of light `li` at the pixel with seed `seed` and
  /// dither rotation `rot0` (pixelRotation): each light takes its own pattern and turn.
  glm::vec2 lightDisc(std::uint32_t seed, std::uint32_t rot0, std::uint32_t li, std::uint32_t k) const {
    const glm::vec2 d = lightPatterns_[((seed >> 8) + 97U * li) % kPatterns * spp_ + k];
    return rotate(rotation(rot0 + 23U * li), d);
  }

  /// Light samples per pixel where a soft light's penumbra crosses it: the pixel's
  /// shadow rays towards the light then disagree, and each of its samples traces
  /// penumbraRays() rays instead of one (Integrator::traceShadows).
  static constexpr std::uint32_t kPenumbraSamples = 32;

  /// Shadow rays per camera sample in a penumbra: kPenumbraSamples / spp, or 1 (no
  /// refinement) when spp is already that high.
  std::uint32_t penumbraRays() const { return penumbraRays_; }

  /// Ray j (< penumbraRays()) of sample k's penumbra refinement for light `li` at the
  /// pixel with seed `seed` and dither rotation `rot0`, on the unit disc: the pixel's
  /// spp · penumbraRays() points together are one correlated multi-jittered set.
  glm::vec2 penumbraDisc(std::uint32_t seed, std::uint32_t rot0, std::uint32_t li, std::uint32_t k,
                         std::uint32_t j) const {
    const std::uint32_t n = spp_ * penumbraRays_;
    const glm::vec2 d =
        penumbraPatterns_[((seed >> 8) + 97U * li) % kPatterns * n + k * penumbraRays_ + j];
    return rotate(rotation(rot0 + 23U * li), d);
  }

  /// Rotation i (mod kRotations) of kRotations evenly spaced ones.
  glm::vec2 rotation(std::uint32_t i) const { return rotations_[i % kRotations]; }

  /// The dither rotation of pixel (x, y): the light samples of neighbouring pixels are
  /// turned by a plastic-constant dither (Roberts' R2 sequence over pixels), so
  /// penumbrae look evenly grained.
  static std::uint32_t pixelRotation(int x, int y) {
    const double r2 = static_cast<double>(x) * 0.7548776662466927 +
                      static_cast<double>(y) * 0.5698402909980532;
    return static_cast<std::uint32_t>((r2 - std::floor(r2)) * kRotations);
  }

 private:
  std::uint32_t spp_ = 0;
  std::vector<glm::vec2> pixelPatterns_;
  std::vector<glm::vec2> lightPatterns_;
  std::uint32_t penumbraRays_ = 1;
  std::vector<glm::vec2> penumbraPatterns_;
  std::array<glm::vec2, kRotations> rotations_{};
};

}  // namespace faceanim::render
