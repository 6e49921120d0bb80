#include "render/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <glm/geometric.hpp>

namespace faceanim::render {
namespace {

TEST(Sampling, PermuteIsAPermutation) {
  for (std::uint32_t n : {1U, 2U, 3U, 4U, 7U, 16U, 33U}) {
    std::set<std::uint32_t> seen;
    for (std::uint32_t i = 0; i < n; ++i) seen.insert(permute(i, n, 12345U));
    EXPECT_EQ(seen.size(), n);
    EXPECT_LT(*seen.rbegin(), n);
  }
}

TEST(Sampling, CmjIsStratifiedInEachAxis) {
  for (std::uint32_t n : {4U, 9U, 16U}) {
    std::set<int> xs, ys;
    for (std::uint32_t s = 0; s < n; ++s) {
      const glm::vec2 p = cmj(s, n, 777U);
      ASSERT_GE(p.x, 0.0f);
      ASSERT_LT(p.x, 1.0f);
      ASSERT_GE(p.y, 0.0f);
      ASSERT_LT(p.y, 1.0f);
      xs.insert(static_cast<int>(p.x * static_cast<float>(n)));
      ys.insert(static_cast<int>(p.y * static_cast<float>(n)));
    }
    EXPECT_EQ(xs.size(), n);
    EXPECT_EQ(ys.size(), n);
  }
}

TEST(Sampling, PixelSeedsDifferAndRepeat) {
  EXPECT_EQ(pixelSeed(3, 4, 1U), pixelSeed(3, 4, 1U));
  EXPECT_NE(pixelSeed(3, 4, 1U), pixelSeed(4, 3, 1U));
}

TEST(Sampling, ConcentricDiscStaysInside) {
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const glm::vec2 d = concentricDisc({0.0999f * static_cast<float>(i), 0.0999f * static_cast<float>(j)});
      EXPECT_LE(d.x * d.x + d.y * d.y, 1.0001f);
    }
  }
}

TEST(Sampling, OrthonormalBasisIsOrthonormal) {
  for (const glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0),
                            glm::normalize(glm::vec3(0.3f, -0.8f, 0.2f))}) {
    glm::vec3 t, b;
    orthonormalBasis(n, t, b);
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(b), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(t, n), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(b, n), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(t, b), 0.0f, 1e-6f);
  }
}

TEST(Sampling, PatternsHaveOnePointPerSampleInsideThePixel) {
  SamplePatterns p;
  p.prepare(4);
  EXPECT_EQ(p.spp(), 4U);
  for (std::uint32_t seed : {0U, 1U, 255U, 0xdeadbeefU}) {
    const glm::vec2* px = p.pixel(seed);
    for (std::uint32_t k = 0; k < 4; ++k) {
      EXPECT_GE(px[k].x, 0.0f);
      EXPECT_LT(px[k].x, 1.0f);
      EXPECT_GE(px[k].y, 0.0f);
      EXPECT_LT(px[k].y, 1.0f);
      const glm::vec2 d = p.lightDisc(seed, 5U, 2U, k);
      EXPECT_LE(glm::dot(d, d), 1.0001f);
    }
  }
  // Rotations are unit and wrap around.
  EXPECT_NEAR(glm::length(p.rotation(17U)), 1.0f, 1e-6f);
  EXPECT_EQ(p.rotation(3U), p.rotation(3U + SamplePatterns::kRotations));
  EXPECT_LT(SamplePatterns::pixelRotation(12, 34), SamplePatterns::kRotations);
}

TEST(Sampling, PenumbraPatternsFillTheDiscEvenly) {
  SamplePatterns p;
  p.prepare(4);
  ASSERT_EQ(p.penumbraRays(), SamplePatterns::kPenumbraSamples / 4);
  for (std::uint32_t seed : {0U, 77U, 0xdeadbeefU}) {
    glm::vec2 mean(0.0f);
    int right = 0;
    int up = 0;
    const std::uint32_t n = 4 * p.penumbraRays();
    for (std::uint32_t k = 0; k < 4; ++k) {
      for (std::uint32_t j = 0; j < p.penumbraRays(); ++j) {
        const glm::vec2 d = p.penumbraDisc(seed, 0U, 0U, k, j);
        EXPECT_LE(glm::dot(d, d), 1.0001f);
        mean += d;
        right += d.x > 0.0f;
        up += d.y > 0.0f;
      }
    }
    mean /= static_cast<float>(n);
    // A stratified set: its mean is near the centre and each half holds about half.
    EXPECT_LT(glm::length(mean), 0.12f) << seed;
    EXPECT_NEAR(right, static_cast<int>(n / 2), 3) << seed;
    EXPECT_NEAR(up, static_cast<int>(n / 2), 3) << seed;
  }
  // Enough samples per pixel already: no refinement.
  p.prepare(static_cast<int>(SamplePatterns::kPenumbraSamples));
  EXPECT_EQ(p.penumbraRays(), 1U);
  p.prepare(64);
  EXPECT_EQ(p.penumbraRays(), 1U);
}

}  // namespace
}  // namespace faceanim::render
