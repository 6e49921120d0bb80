// The mouth: concentric rings of kMouthLoop vertices from the lip line out over the
// vermilion and the skin round the lips, then inwards the lips' inner surface and the
// dark mouth cavity closing at a pole. The lip line is duplicated (ring 0's upper and
// lower halves coincide but are separate vertices), so the mouth opens.

#include <algorithm>
#include <cmath>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {
namespace {

using face::Material;
using glm::vec2;
using glm::vec3;

constexpr int kMouthCorner = kMouthLoop / 2;  ///< loop index of the right mouth corner

/// A ring on the lips or the skin round them.
struct MouthRing {
  float extendMm;     ///< beyond the corner at x = ±kMouthHalfWidth
  float vermilion;    ///< fraction of the vermilion height (rings on the lips), or
  float skinUpperMm;  ///< above the upper vermilion border (rings on the skin)
  float skinLowerMm;  ///< below the lower vermilion border
};

// The vermilion's rings reach little beyond the lip line's end (0.4-1.2 mm), so that the
// lips meet in the commissure's pit instead of wrapping round it in a rounded cap.
constexpr MouthRing kMouthRings[] = {
    {0.0f, 0.0f, 0.0f, 0.0f},  {0.4f, 0.3f, 0.0f, 0.0f},    {0.8f, 0.64f, 0.0f, 0.0f},
    {1.2f, 1.0f, 0.0f, 0.0f},  {3.3f, 1.0f, 2.2f, 3.0f},    {5.5f, 1.0f, 5.0f, 7.5f},
    {8.5f, 1.0f, 8.5f, 12.5f}, {12.5f, 1.0f, 12.5f, 19.0f},
};
constexpr int kMouthRingCount = static_cast<int>(sizeof(kMouthRings) / sizeof(kMouthRings[0]));
constexpr int kLipRings = 4;  ///< rings 0..3 are the vermilion (lips material between them)

/// The lips' inner surface, from ring 0 inwards: narrower, rolled up (or down) and back.
struct InnerRing {
  float widthScale, riseMm, depthMm;
};
constexpr InnerRing kLipInner[] = {{0.93f, 1.3f, 3.0f}, {0.85f, 4.2f, 6.8f}};
constexpr int kLipInnerCount = static_cast<int>(sizeof(kLipInner) / sizeof(kLipInner[0]));

/// A ring of the mouth cavity: at depth zc − curve·x², `halfWidthMm` wide, reaching up
/// and down from the stomion's height.
struct CavityRing {
  float zc, curve, halfWidthMm, upMm, downMm;
};
constexpr CavityRing kCavity[] = {{10.0f, 0.018f, 24.0f, 13.0f, 12.0f},
                                  {-1.0f, 0.012f, 28.0f, 18.0f, 18.0f},
                                  {-20.0f, 0.0f, 26.0f, 15.0f, 15.0f},
                                  {-35.0f, 0.0f, 17.0f, 10.0f, 10.0f}};
constexpr int kCavityCount = static_cast<int>(sizeof(kCavity) / sizeof(kCavity[0]));
/// The cavity's pole: the back of the mouth.
constexpr vec3 kCavityPole{0.0f, kStomionY, -41.0f};

float mouthPsi(int m) {
  return 2.0f * kPi * static_cast<float>(m) / kMouthLoop;
}
bool onMidline(int m) {
  return m == kMouthTop || m == kMouthBottom;
}
/// +1 on the upper lip's half of the loop, −1 on the lower's, 0 at the corner.
int lipSideOf(int m) {
  return m < kMouthCorner ? 1 : (m > kMouthCorner ? -1 : 0);
}

/// Front-view position of mouth ring `k` at loop index m (right half: x ≤ 0).
vec2 mouthRingXY(int k, int m) {
  const MouthRing& r = kMouthRings[k];
  const bool upper = m < kMouthCorner;
  // Compute from the upper-half angle so that the two lips of ring 0 coincide exactly.
  const int mu = upper ? m : kMouthLoop - m;
  const float psi = mouthPsi(mu);
  const float a = kMouthHalfWidth + r.extendMm;
  float x = a * std::cos(psi);
  if (mu == kMouthTop) x = 0.0f;
  const float s = std::max(std::sin(psi), 0.0f);
  const float xs = x * kMouthHalfWidth / a;  // the lip's x this ring point belongs to
  const float up = r.vermilion * upperVermilionHeight(xs) + r.skinUpperMm * std::pow(s, 0.8f);
  const float down = r.vermilion * lowerVermilionHeight(xs) + r.skinLowerMm * std::pow(s, 0.8f);
  // The corner lies between the two lips' curves.
  const float y = lipLineY(x) + (m == kMouthCorner ? 0.5f * (up - down) : upper ? up : -down);
  return {x, y};
}

/// The rings on the lips and the skin round them, projected onto the sculpt.
std::vector<Ring> addOuterRings(HalfMesh& h) {
  std::vector<Ring> rings(kMouthRingCount, Ring(kMouthLoop));
  for (int k = 0; k < kMouthRingCount; ++k)
    for (int m = kMouthTop; m <= kMouthBottom; ++m) {
      const vec2 xy = mouthRingXY(k, m);
      rings[static_cast<std::size_t>(k)][m] = h.add(projectFront(xy.x, xy.y), onMidline(m),
                                                    Part::kSkin, k < kLipRings ? lipSideOf(m) : 0);
    }
  // Ring 0's lips coincide: make the lower lip's positions the upper's bit for bit.
  for (int m = kMouthCorner + 1; m <= kMouthBottom; ++m)
    h.pos[rings[0][m]] = h.pos[rings[0][kMouthLoop - m]];
  return rings;
}

/// The lips' inner surface behind ring 0, then the cavity's rings, inwards.
std::vector<Ring> addInnerRings(HalfMesh& h, const Ring& lipLine) {
  std::vector<Ring> inner(kLipInnerCount + kCavityCount, Ring(kMouthLoop));
  for (int k = 0; k < kLipInnerCount; ++k)
    for (int m = kMouthTop; m <= kMouthBottom; ++m) {
      const InnerRing& r = kLipInner[k];
      const bool upper = m < kMouthCorner;
      const float s = std::sin(mouthPsi(m));
      const vec3& p0 = h.pos[lipLine[upper ? m : kMouthLoop - m]];
      const float sign = upper ? 1.0f : -1.0f;
      const float rise = r.riseMm * std::pow(std::abs(s), 0.5f) * (m == kMouthCorner ? 0.0f : sign);
      inner[static_cast<std::size_t>(k)][m] =
          h.add({p0.x * r.widthScale, p0.y + rise, p0.z - r.depthMm}, onMidline(m), Part::kLipInner,
                lipSideOf(m));
      h.lipScale.back() = r.widthScale;
      h.lipDepthMm.back() = r.depthMm;
    }
  for (int k = 0; k < kCavityCount; ++k)
    for (int m = kMouthTop; m <= kMouthBottom; ++m) {
      const CavityRing& r = kCavity[k];
      const float psi = mouthPsi(m);
      const float s = std::sin(psi);
      const float x = r.halfWidthMm * std::cos(psi);
      const float y = kStomionY + (s > 0.0f ? r.upMm : r.downMm) * s;
      // The roof stays, the floor turns with the jaw, the sides stretch between.
      const float jawWeight = 0.5f - 0.5f * std::clamp(s * 2.5f, -1.0f, 1.0f);
      inner[static_cast<std::size_t>(kLipInnerCount + k)][m] =
          h.add({x, y, r.zc - r.curve * x * x}, onMidline(m), Part::kCavity, 0, jawWeight);
    }
  return inner;
}

}  // namespace

Ring buildMouth(HalfMesh& h) {
  const std::vector<Ring> outer = addOuterRings(h);
  const std::vector<Ring> inner = addInnerRings(h, outer[0]);
  const std::uint32_t cavityPole = h.add(kCavityPole, true, Part::kCavity, 0, 0.5f);

  // Quads between consecutive rings, inner to outer: the pole, the cavity's rings, the
  // lips' inner surface, ring 0 (the lip line), …, the outermost ring.
  std::vector<const Ring*> chain;
  for (auto it = inner.rbegin(); it != inner.rend(); ++it) chain.push_back(&*it);
  for (const Ring& r : outer) chain.push_back(&r);
  for (int m = kMouthTop; m < kMouthBottom; ++m)
    h.tri(cavityPole, (*chain[0])[m], (*chain[0])[m + 1], Material::kCavity);
  for (std::size_t c = 0; c + 1 < chain.size(); ++c) {
    // The strip's outer ring: cavity rings and the lips' inner ones are negative, ring 0
    // is the lip line.
    const int outerRing = static_cast<int>(c) + 1 - static_cast<int>(inner.size());
    for (int m = kMouthTop; m < kMouthBottom; ++m) {
      const std::uint32_t a = (*chain[c])[m], b = (*chain[c + 1])[m];
      const std::uint32_t cc = (*chain[c + 1])[m + 1], d = (*chain[c])[m + 1];
      if (outerRing <= -kLipInnerCount)
        h.quad(a, b, cc, d, Material::kCavity);
      else if (outerRing < kLipRings)
        h.quad(a, b, cc, d, Material::kLips);
      else
        skinQuad(h, a, b, cc, d);
    }
  }
  return outer.back();
}

std::vector<vec2> mouthOutline() {
  std::vector<vec2> poly;
  for (int m = 0; m < kMouthLoop; ++m) {
    // The left half is the mirror of the right.
    const bool right = m >= kMouthTop && m <= kMouthBottom;
    const int mr = right ? m : ((kMouthCorner - m) % kMouthLoop + kMouthLoop) % kMouthLoop;
    vec2 xy = mouthRingXY(kMouthRingCount - 1, mr);
    if (!right) xy.x = -xy.x;
    poly.push_back(xy);
  }
  return poly;
}

}  // namespace faceanim::facegen
