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
  penumbraRays_ = n < kPenumbraSamples ? (kPenumbraSamples + n - 1) / n : 1;
  const std::uint32_t pn = n * penumbraRays_;
  penumbraPatterns_.resize(penumbraRays_ > 1 ? kPatterns * pn : 0);
  if (penumbraRays_ > 1) {
    for (std::uint32_t p = 0; p < kPatterns; ++p) {
      for (std::uint32_t j = 0; j < pn; ++j) {
        penumbraPatterns_[p * pn + j] =
            concentricDisc(cmj(j, pn, hash32(p ^ 0x7e4b2a91U) + kSceneSeed));
      }
    }
  }
  spp_ = n;
}

}  // namespace faceanim::render
