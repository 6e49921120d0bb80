// The right ear (the left is its mirror): a closed shell of its own whose inner half is
// sunk into the side of the head (the grid's cells, ~6 mm, are too coarse for an ear's
// folds). Its lateral face is a polar grid round the concha, rings running parallel to
// the outline, with the simple forms of an auricle: the concha's bowl sinking into the head behind
// the tragus, the antihelix ridge, the scapha's groove, the helix's rolled rim and the solid lobe;
// the plate stands off the head more at the back (the auricle's ~25° protrusion). Length ~62 mm
// from the brow's level to the nose base's, width ~35, tilted back kEarTiltDeg, behind the jaw
// joint (face-facts.md).

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {

using face::Material;
using glm::uvec3;
using glm::vec2;
using glm::vec3;

void addEar(HalfMesh& h) {
  constexpr int kAround = 18;  // 14 left the rim and the concha's edge polygonal
  // Lateral rings from the concha's centre (s = 0) to the outline (s = 1), then the
  // medial (back) face's rings back towards the head.
  constexpr float kRingS[] = {0.2f, 0.38f, 0.56f, 0.72f, 0.87f, 1.0f};
  constexpr int kRings = static_cast<int>(sizeof(kRingS) / sizeof(kRingS[0]));
  constexpr float kMedialS[] = {0.8f};
  constexpr int kMedial = static_cast<int>(sizeof(kMedialS) / sizeof(kMedialS[0]));
  const float tilt = degToRad(kEarTiltDeg);
  const vec3 up{0.0f, std::cos(tilt), -std::sin(tilt)};     // U: along the ear, top leaning back
  const vec3 back{0.0f, -std::sin(tilt), -std::cos(tilt)};  // V: across it, towards the back
  const vec3 out{-1.0f, 0.0f, 0.0f};                        // W: away from the head
  // The concha's centre, on the side of the head (the ear canal's opening).
  const vec3 centre = castInward({0.0f, kEarCanalY, kEarCanalZ}, out, 150.0f);
  auto gauss = [](float x, float sigma) { return std::exp(-(x * x) / (2.0f * sigma * sigma)); };
  // The outline round the centre at angle a (0 back, π/2 up, π forward, 3π/2 down):
  // taller above the canal than below it, the lobe narrower than the top.
  auto outline = [](float a) {
    const float c = std::cos(a), sn = std::sin(a);
    // Rounded, a little squarer than an ellipse (|cos|^0.85).
    const float cv = std::copysign(std::pow(std::abs(c), 0.85f), c);
    const float su = std::copysign(std::pow(std::abs(sn), 0.85f), sn);
    const float dv = (c > 0.0f ? 20.0f : 13.0f) * cv * (sn < 0.0f ? 1.0f + 0.3f * sn : 1.0f);
    const float du = (sn > 0.0f ? 36.0f : 26.0f) * su;
    return vec2{dv, du};
  };
  // Stand-off of the ear's plate from the head at position v across it (mm).
  auto standOff = [](float v, float u) {
    const float t = std::clamp((v + 14.0f) / 34.0f, 0.0f, 1.0f);
    return 4.0f + 18.0f * t * (u < 0.0f ? 1.0f + u / 60.0f : 1.0f);
  };
  // The lateral face's height above the head at ring s, angle a.
  auto lateral = [&](float s, float a, float v, float u) {
    const float base = standOff(v, u);
    const float sn = std::sin(a), c = std::cos(a);
    const float lobe = smoothstep(0.2f, 0.8f, -sn);  // 1 at the bottom
    const float front = smoothstep(0.3f, 0.9f, -c);  // 1 towards the face
    // The concha: a bowl from its floor (a third of the plate's stand-off above the
    // head's surface: deeper, it was a black hole from the side) up to its rim at s ≈ 0.4.
    const float floor = 0.3f * base - 1.0f;
    const float bowl = floor + (base - floor) * smoothstep(0.05f, 0.42f, s);
    // Ridges outside it: the antihelix (back and top) or the tragus (front), the scapha's
    // groove, the helix's rim, and the rim's edge curling back.
    const float antihelix = 3.4f * gauss(s - 0.56f, 0.07f) * (1.0f - front) * (1.0f - lobe);
    const float tragus = 3.5f * gauss(s - 0.5f, 0.1f) * front * (1.0f - lobe);
    const float scapha =
        -1.5f * gauss(s - 0.72f, 0.08f) * (1.0f - front) * (1.0f - lobe);  // wider, not a crack
    const float rim = 3.5f * gauss(s - 0.87f, 0.07f) * (1.0f - lobe * 0.6f) * (1.0f - 0.7f * front);
    const float edge = -2.5f * smoothstep(0.9f, 1.0f, s);
    // The lobe is solid: no bowl below the antitragus, a soft cushion instead.
    const float cushion = base + 2.5f * std::sin(kPi * std::clamp((s - 0.3f) / 0.7f, 0.0f, 1.0f));
    const float upper =
        std::max(bowl, s > 0.4f ? base : bowl) + antihelix + tragus + scapha + rim + edge;
    return upper * (1.0f - lobe) + (std::max(bowl, cushion) + edge) * lobe;
  };
  auto point = [&](float s, float a, bool medial) {
    const vec2 o = outline(a) * s;
    const float v = o.x, u = o.y;
    float w;
    if (!medial) {
      w = lateral(s, a, v, u);
    } else {
      // The back of the ear: ~3 mm behind the rim, then into the head.
      w = s > 0.8f ? standOff(v, u) - 3.0f : -8.0f;
    }
    return centre + u * up + v * back + w * out;
  };
  auto angle = [](int m) { return 2.0f * kPi * static_cast<float>(m) / kAround; };
  std::vector<std::vector<std::uint32_t>> rings;
  const std::uint32_t latPole =
      h.add(centre + (0.3f * standOff(0.0f, 0.0f) - 1.6f) * out, false, Part::kEar);
  for (int k = 0; k < kRings; ++k) {
    rings.emplace_back();
    for (int m = 0; m < kAround; ++m)
      rings.back().push_back(h.add(point(kRingS[k], angle(m), false), false, Part::kEar));
  }
  for (int k = 0; k < kMedial; ++k) {
    rings.emplace_back();
    for (int m = 0; m < kAround; ++m)
      rings.back().push_back(h.add(point(kMedialS[k], angle(m), true), false, Part::kEar));
  }
  const std::uint32_t medPole = h.add(centre + (-10.0f) * out, false, Part::kEar);
  // Triangles, then their winding from the shell's volume (outwards: positive).
  std::vector<uvec3> t;
  for (int m = 0; m < kAround; ++m) {
    const auto i = static_cast<std::size_t>(m), j = static_cast<std::size_t>((m + 1) % kAround);
    t.emplace_back(latPole, rings.front()[i], rings.front()[j]);
    for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
      t.emplace_back(rings[k][i], rings[k + 1][i], rings[k + 1][j]);
      t.emplace_back(rings[k][i], rings[k + 1][j], rings[k][j]);
    }
    t.emplace_back(medPole, rings.back()[j], rings.back()[i]);
  }
  float volume = 0.0f;
  for (const uvec3& tr : t)
    volume +=
        glm::dot(h.pos[tr.x] - centre, glm::cross(h.pos[tr.y] - centre, h.pos[tr.z] - centre));
  for (const uvec3& tr : t) {
    if (volume > 0.0f)
      h.tri(tr.x, tr.y, tr.z, Material::kSkin);
    else
      h.tri(tr.x, tr.z, tr.y, Material::kSkin);
  }
}

}  // namespace faceanim::facegen
