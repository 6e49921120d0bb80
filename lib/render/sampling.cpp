#include "render/sampling.h"

namespace faceanim::render {

SamplePatterns::SamplePatterns() {
  for (std::uint32_t r = 0; r < kRotations; ++r) {
    const float a = 6.28318531f * static_cast<float>(r) / static_cast<float>(kRotations);
    rotations_[r] = {std::cos(a), std::sin(a)};
  }
}

void SamplePatterns::prepare(int spp) {
  const auto n = static_cast<std::uint32_t>(spp);
  if (spp_ == n) return;
  pixelPatterns_.resize(kPatterns * n);
  lightPatterns_.resize(kPatterns * n);
  for (std::uint32_t p = 0; p < kPatterns; ++p) {
    for (std::uint32_t k = 0; k < n; ++k) {
      pixelPatterns_[p * n + k] = cmj(k, n, hash32(2 * p + 1 + kSceneSeed));
      lightPatterns_[p * n + k] = concentricDisc(cmj(k, n, hash32(2 * p + 2 + kSceneSeed)));
    }
  }
  spp_ = n;
}

}  // namespace faceanim::render
