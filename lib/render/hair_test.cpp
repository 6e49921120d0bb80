#include "render/hair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

namespace faceanim::render {
namespace {

constexpr float kPi = 3.14159265f;

glm::vec3 inXZ(float deg) {
  return {std::sin(deg * kPi / 180.0f), 0.0f, std::cos(deg * kPi / 180.0f)};
}

TEST(ShadeFibre, DiffuseIsKajiyaKaySine) {
  FibreLook look;
  look.colour = glm::vec3(0.4f, 0.3f, 0.2f);
  look.specular = 0.0f;
  const glm::vec3 t(1, 0, 0), n(0, 0, 1), v(0, 0, 1);
  // Across the fibre: the whole albedo; along it: nothing; between: sin(T, L).
  EXPECT_NEAR(shadeFibre(look, t, n, glm::vec3(0, 0, 1), v, glm::vec3(2.0f)).x, 0.8f, 1e-6f);
  EXPECT_NEAR(glm::length(shadeFibre(look, t, n, glm::vec3(1, 0, 0), v, glm::vec3(1.0f))), 0.0f,
              1e-6f);
  EXPECT_NEAR(shadeFibre(look, t, n, inXZ(60.0f), v, glm::vec3(1.0f)).y,
              0.3f * std::sin(30.0f * kPi / 180.0f), 1e-5f);
  // The light's side of the ribbon does not matter (the fibre is round).
  EXPECT_NEAR(shadeFibre(look, t, n, glm::vec3(0, 1, 0), v, glm::vec3(1.0f)).x, 0.4f, 1e-6f);
}

TEST(ShadeFibre, PrimaryHighlightIsShiftedTowardsTheTip) {
  FibreLook look;
  look.colour = glm::vec3(0.0f);  // no diffuse, no tinted secondary lobe
  look.specular = 0.5f;
  look.shiftDeg = 6.0f;
  const glm::vec3 t(1, 0, 0), n(0, 0, 1), v(0, 0, 1);
  // The lobe peaks where H is perpendicular to T' = normalize(T − tan(shift)·N): H
  // tilted by `shift` towards the tip, so L by 2·shift.
  float bestDeg = 0.0f, best = -1.0f;
  for (float deg = -40.0f; deg <= 40.0f; deg += 0.5f) {
    const float c = shadeFibre(look, t, n, inXZ(deg), v, glm::vec3(1.0f)).x;
    if (c > best) {
      best = c;
      bestDeg = deg;
    }
  }
  EXPECT_NEAR(bestDeg, 12.0f, 1.0f);
  EXPECT_GT(best, 0.45f);
  EXPECT_GT(shadeFibre(look, t, n, inXZ(12.0f), v, glm::vec3(1.0f)).x,
            4.0f * shadeFibre(look, t, n, inXZ(-12.0f), v, glm::vec3(1.0f)).x);
}

TEST(ShadeFibre, SecondaryHighlightIsTintedAndTowardsTheRoot) {
  FibreLook look;
  look.colour = glm::vec3(0.2f, 0.1f, 0.05f);
  look.specular = 0.5f;
  look.shiftDeg = 6.0f;
  const glm::vec3 t(1, 0, 0), n(0, 0, 1), v(0, 0, 1);
  // At L tilted 3·shift towards the root (the secondary lobe's peak) the colour minus
  // the diffuse is the hair's hue.
  const glm::vec3 l = inXZ(-18.0f);
  const glm::vec3 c = shadeFibre(look, t, n, l, v, glm::vec3(1.0f));
  FibreLook flat = look;
  flat.specular = 0.0f;
  const glm::vec3 spec = c - shadeFibre(flat, t, n, l, v, glm::vec3(1.0f));
  EXPECT_GT(spec.x, 0.05f);
  EXPECT_GT(spec.x, spec.y);
  EXPECT_GT(spec.y, spec.z);
}

}  // namespace
}  // namespace faceanim::render
