#include "render/sampling.h"

#include <gtest/gtest.h>

#include <set>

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

}  // namespace
}  // namespace faceanim::render
