// The tongue: a flattened ellipsoid in the lower dental arch on the floor of the mouth (its
// right half and the midline), a closed surface of its own inside the mouth cavity.

#include <cmath>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {

using face::Material;
using glm::vec3;

void addTongue(HalfMesh& h) {
  // It lies in the lower dental arch, below the occlusal plane, its tip ~4 mm behind the
  // lower incisors' lingual faces, its sides clear of the lower gums and its back of the
  // cavity's floor, so that the tongue's rig (rig.cpp, buildTongue) can raise it without
  // going through the teeth or the mouth's walls.
  constexpr int kLon = 10, kLat = 6;  // half: longitudes −π..0
  const vec3 c{0.0f, kStomionY - 5.5f, -19.5f};
  const vec3 r{12.0f, 4.5f, 16.0f};
  std::vector<std::vector<std::uint32_t>> t(kLat, std::vector<std::uint32_t>(kLon + 1));
  for (int la = 0; la < kLat; ++la) {
    const float ph = -kPi / 2.0f + kPi * static_cast<float>(la + 1) / (kLat + 1);
    for (int lo = 0; lo <= kLon; ++lo) {
      const float th = -kPi + kPi * static_cast<float>(lo) / kLon;
      vec3 p = c + r * gridDir(th, ph);
      if (p.y > c.y) p.y = c.y + (p.y - c.y) * 0.8f;  // flatter on top
      t[static_cast<std::size_t>(la)][static_cast<std::size_t>(lo)] =
          h.add(p, lo == 0 || lo == kLon, Part::kTongue);
    }
  }
  const std::uint32_t bot = h.add(c - vec3(0.0f, r.y, 0.0f), true, Part::kTongue);
  const std::uint32_t top = h.add(c + vec3(0.0f, r.y * 0.8f, 0.0f), true, Part::kTongue);
  for (int la = 0; la + 1 < kLat; ++la)
    for (int lo = 0; lo < kLon; ++lo) {
      const auto a = t[static_cast<std::size_t>(la)][static_cast<std::size_t>(lo)];
      const auto b = t[static_cast<std::size_t>(la)][static_cast<std::size_t>(lo + 1)];
      const auto cc = t[static_cast<std::size_t>(la + 1)][static_cast<std::size_t>(lo + 1)];
      const auto d = t[static_cast<std::size_t>(la + 1)][static_cast<std::size_t>(lo)];
      h.tri(a, b, cc, Material::kTongue);
      h.tri(a, cc, d, Material::kTongue);
    }
  for (int lo = 0; lo < kLon; ++lo) {
    h.tri(t[0][static_cast<std::size_t>(lo)], bot, t[0][static_cast<std::size_t>(lo + 1)],
          Material::kTongue);
    h.tri(t[kLat - 1][static_cast<std::size_t>(lo)], t[kLat - 1][static_cast<std::size_t>(lo + 1)],
          top, Material::kTongue);
  }
}

}  // namespace faceanim::facegen
