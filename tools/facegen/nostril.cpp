// The right nostril: a thin flat closed lens in the cavity's dark material across the
// hollow of the nose's floor (sculpt.cpp; even the split cells there, ~2.4 mm, are too
// coarse to outline the opening itself), so that from below the floor shows a dark
// teardrop and from the front the lens, 0.05 mm thick at its rim, hides under the tip. Its long
// axis runs from beside the columella back and out towards the alar base.

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {

using face::Material;
using glm::vec2;
using glm::vec3;

void addNostril(HalfMesh& h) {
  constexpr int kAround = 20;
  constexpr float kCx = kRightNostrilXZ.x, kCz = kRightNostrilXZ.y;  // centre in the floor's (x, z)
  constexpr float kHalfLen = 3.3f, kHalfWid = 1.9f;
  constexpr float kAngle = 0.45f;  // long axis turned out from the midline
  constexpr float kBelowFloorMm = 0.35f;  // the lens's plane under the floor's
  auto floorY = [](float x, float z) {
    // Straight down from the nose's inside: the first exit through its floor.
    float y = -36.0f;
    while (headField({x, y, z}) >= 0.0f && y > -48.0f) y -= 0.1f;  // into the nose
    while (headField({x, y, z}) < 0.0f && y > -48.0f) y -= 0.1f;   // out through the floor
    float lo = y, hi = y + 0.1f;                                   // f(lo) ≥ 0 > f(hi)
    for (int i = 0; i < 20; ++i) {
      const float m = 0.5f * (lo + hi);
      (headField({x, m, z}) >= 0.0f ? lo : hi) = m;
    }
    return 0.5f * (lo + hi);
  };
  const vec2 ax{std::sin(kAngle), std::cos(kAngle)};  // (x, z) towards the tip, medial
  const vec2 aw{std::cos(kAngle), -std::sin(kAngle)};
  std::vector<vec2> outline, innerXZ;
  std::vector<float> rimY, innerY;
  for (int i = 0; i < kAround; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i) / kAround;
    // A teardrop: rounder at the back, narrower towards the tip.
    const float wid = kHalfWid * (1.0f - 0.25f * std::cos(a));
    const vec2 o = kHalfLen * std::cos(a) * ax + wid * std::sin(a) * aw;
    outline.push_back(vec2(kCx, kCz) + o);
    innerXZ.push_back(vec2(kCx, kCz) + 0.55f * o);
    rimY.push_back(floorY(outline.back().x, outline.back().y));
    innerY.push_back(0.0f);
  }
  // One plane fitted (least squares) through the floor round the opening, kBelowFloorMm
  // below it: the skin over the nose's underside (split and evened out, grid.cpp)
  // follows the floor, so the lens lies just outside it round the rim and shows where
  // the hollow rises above it; it stays under the floor's slope instead of cutting
  // through it (a level plane at the median height did, in thin dark slivers).
  glm::mat3 normal{0.0f};
  vec3 rhs{0.0f};
  for (int i = 0; i < kAround; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const vec3 row{1.0f, outline[u].x - kCx, outline[u].y - kCz};
    normal += glm::outerProduct(row, row);
    rhs += rimY[u] * row;
  }
  const vec3 plane = glm::inverse(normal) * rhs;  // y = plane.x + plane.y·dx + plane.z·dz
  auto planeY = [&](const vec2& xz) {
    return plane.x + plane.y * (xz.x - kCx) + plane.z * (xz.y - kCz) - kBelowFloorMm;
  };
  for (int i = 0; i < kAround; ++i) {
    const auto u = static_cast<std::size_t>(i);
    rimY[u] = planeY(outline[u]);
    innerY[u] = planeY(innerXZ[u]);
  }
  const float yc = planeY({kCx, kCz});
  std::vector<std::uint32_t> below, rim, above;
  for (int i = 0; i < kAround; ++i) {
    const auto u = static_cast<std::size_t>(i);
    rim.push_back(h.add({outline[u].x, rimY[u], outline[u].y}, false, Part::kSkin));
    below.push_back(h.add({innerXZ[u].x, innerY[u], innerXZ[u].y}, false, Part::kSkin));
    above.push_back(h.add({innerXZ[u].x, innerY[u] + 0.4f, innerXZ[u].y}, false, Part::kSkin));
  }
  // The rim's upper edge: 0.05 mm above the lower face.
  std::vector<std::uint32_t> rimTop;
  for (int i = 0; i < kAround; ++i) {
    const auto u = static_cast<std::size_t>(i);
    rimTop.push_back(h.add({outline[u].x, rimY[u] + 0.05f, outline[u].y}, false, Part::kSkin));
  }
  const std::uint32_t cb = h.add({kCx, yc, kCz}, false, Part::kSkin);
  const std::uint32_t ca = h.add({kCx, yc + 0.5f, kCz}, false, Part::kSkin);
  const vec3 mid{kCx, yc + 0.2f, kCz};
  auto tri = [&](std::uint32_t p, std::uint32_t q, std::uint32_t r, bool down) {
    // Lower faces point down, the rest away from the lens's middle.
    const vec3 n = glm::cross(h.pos[q] - h.pos[p], h.pos[r] - h.pos[p]);
    const vec3 out = down ? vec3(0.0f, -1.0f, 0.0f) : (h.pos[p] + h.pos[q] + h.pos[r]) / 3.0f - mid;
    if (glm::dot(n, out) >= 0.0f)
      h.tri(p, q, r, Material::kCavity);
    else
      h.tri(p, r, q, Material::kCavity);
  };
  for (int i = 0; i < kAround; ++i) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>((i + 1) % kAround);
    tri(cb, below[ui], below[uj], true);
    tri(below[ui], rim[ui], rim[uj], true);
    tri(below[ui], rim[uj], below[uj], true);
    tri(rim[ui], rimTop[ui], rimTop[uj], false);
    tri(rim[ui], rimTop[uj], rim[uj], false);
    tri(rimTop[ui], above[ui], above[uj], false);
    tri(rimTop[ui], above[uj], rimTop[uj], false);
    tri(ca, above[uj], above[ui], false);
  }
}

}  // namespace faceanim::facegen
