#include "face/skin_zones.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace faceanim::face {

namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

SkinZone skinZoneAt(const Face& face, glm::vec3 p) {
  // Distances in eye separations from the point between the eyeball centres (63 mm on
  // the default face), so the zones follow any face's proportions.
  const glm::vec3 mid = 0.5f * (face.eyes[0].centre + face.eyes[1].centre);
  float sep = std::abs(face.eyes[1].centre.x - face.eyes[0].centre.x);
  if (!(sep > 1.0f)) sep = 63.0f;
  const glm::vec3 q = (p - mid) / sep;
  const float ax = std::abs(q.x);
  const float front = smoothstep(-0.35f, 0.0f, q.z);
  // Oily: the forehead (above the brows, below the hairline) and the nose.
  const float forehead = smoothstep(0.3f, 0.55f, q.y) * (1.0f - smoothstep(1.0f, 1.35f, q.y)) *
                         (1.0f - smoothstep(0.35f, 0.7f, ax));
  const float nose = smoothstep(-0.8f, -0.62f, q.y) * (1.0f - smoothstep(0.0f, 0.2f, q.y)) *
                     (1.0f - smoothstep(0.1f, 0.28f, ax));
  const float oil = std::max(forehead, nose) * front;
  // Flushed: the cheeks, the nose tip, the ears.
  const float cheek = 1.0f - smoothstep(0.12f, 0.42f, glm::length(glm::vec2(ax - 0.62f, q.y + 0.45f)));
  const float tip = 1.0f - smoothstep(0.08f, 0.25f, glm::length(glm::vec2(q.x, q.y + 0.55f)));
  const float ear = smoothstep(1.0f, 1.12f, ax) * (1.0f - smoothstep(0.25f, 0.5f, std::abs(q.y + 0.3f)));
  const float flush = std::max(std::max(cheek, tip) * front, ear);
  return {oil, flush};
}

std::vector<SkinZone> skinZonesFromLandmarks(const Face& face) {
  std::vector<SkinZone> zones;
  zones.reserve(face.skin.positions.size());
  for (const glm::vec3& p : face.skin.positions) zones.push_back(skinZoneAt(face, p));
  return zones;
}

}  // namespace faceanim::face
