#include "deform/muscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace faceanim::deform {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// V1 at the origin, V2 on +x: α is the angle from +x, D the distance from the origin.
face::Muscle axisMuscle() {
  face::Muscle m;
  m.name = "test";
  m.v1 = {0.0f, 0.0f, 0.0f};
  m.v2 = {10.0f, 0.0f, 0.0f};
  m.zoneDeg = 45.0f;
  m.fallStart = 5.0f;
  m.fallFinish = 15.0f;
  m.springK = 2.0f;
  m.clampMin = -0.5f;
  m.clampMax = 1.0f;
  return m;
}

glm::vec3 atAngle(float distance, float alphaDeg) {
  const float a = alphaDeg * kPi / 180.0f;
  return {distance * std::cos(a), distance * std::sin(a), 0.0f};
}

TEST(MuscleFormula, OnAxisAfterRs) {
  // D = 8: r = cos(((8 − 5)/(15 − 5))·π/2) = cos(0.15π) = 0.891007; a = 1; k = 2.
  const glm::vec3 d = unitMuscleDisplacement(axisMuscle(), {8.0f, 0.0f, 0.0f});
  EXPECT_NEAR(d.x, -2.0f * 0.891007f, 1e-5f);  // towards V1
  EXPECT_FLOAT_EQ(d.y, 0.0f);
  EXPECT_FLOAT_EQ(d.z, 0.0f);
}

TEST(MuscleFormula, OnAxisBeforeRs) {
  // D = 3: r = cos((1 − 3/5)·π/2) = cos(0.2π) = 0.809017 (we read the paper's
  // "(1 − D)/Rs" as 1 − D/Rs).
  const glm::vec3 d = unitMuscleDisplacement(axisMuscle(), {3.0f, 0.0f, 0.0f});
  EXPECT_NEAR(d.x, -2.0f * 0.809017f, 1e-5f);
}

TEST(MuscleFormula, RadialTermPeaksAtRsAndVanishesAtV1AndRf) {
  EXPECT_FLOAT_EQ(radialFalloff(5.0f, 5.0f, 15.0f), 1.0f);
  EXPECT_NEAR(radialFalloff(0.0f, 5.0f, 15.0f), 0.0f, 1e-7f);
  EXPECT_NEAR(radialFalloff(2.5f, 5.0f, 15.0f), std::cos(kPi / 4.0f), 1e-6f);
  EXPECT_NEAR(radialFalloff(10.0f, 5.0f, 15.0f), std::cos(kPi / 4.0f), 1e-6f);
  EXPECT_EQ(radialFalloff(15.0f, 5.0f, 15.0f), 0.0f);
  EXPECT_EQ(radialFalloff(20.0f, 5.0f, 15.0f), 0.0f);
}

TEST(MuscleFormula, ExactlyAtRfDoesNotMove) {
  const glm::vec3 d = unitMuscleDisplacement(axisMuscle(), {15.0f, 0.0f, 0.0f});
  EXPECT_EQ(d, glm::vec3(0.0f));
  EXPECT_EQ(unitMuscleDisplacement(axisMuscle(), {15.5f, 0.0f, 0.0f}), glm::vec3(0.0f));
}

TEST(MuscleFormula, InsideZoneSmoothAngularTerm) {
  // α = 30°, θ = 45°: a = cos((30/45)·π/2) = cos(π/3) = 0.5; D = 5 so r = 1.
  const glm::vec3 p = atAngle(5.0f, 30.0f);
  const glm::vec3 d = unitMuscleDisplacement(axisMuscle(), p);
  const glm::vec3 expected = -2.0f * 0.5f * p / 5.0f;
  EXPECT_NEAR(d.x, expected.x, 1e-5f);
  EXPECT_NEAR(d.y, expected.y, 1e-5f);
}

TEST(MuscleFormula, InsideZonePrintedCosine) {
  // The paper's printed a = cos α = cos 30° = 0.866025.
  const glm::vec3 p = atAngle(5.0f, 30.0f);
  const glm::vec3 d = unitMuscleDisplacement(axisMuscle(), p, AngularFalloff::kPrintedCosine);
  EXPECT_NEAR(glm::length(d), 2.0f * 0.866025f, 1e-5f);
}

TEST(MuscleFormula, ZoneEdgeSmoothFadesButPrintedSteps) {
  // Just inside the edge the smooth term is nearly 0, the printed one nearly cos 45°.
  const glm::vec3 inside = atAngle(5.0f, 44.9f);
  EXPECT_LT(glm::length(unitMuscleDisplacement(axisMuscle(), inside)), 0.01f);
  EXPECT_NEAR(glm::length(unitMuscleDisplacement(axisMuscle(), inside,
                                                 AngularFalloff::kPrintedCosine)),
              2.0f * std::cos(44.9f * kPi / 180.0f), 1e-4f);
  EXPECT_NEAR(angularFalloff(kPi / 4.0f, kPi / 4.0f, AngularFalloff::kSmooth), 0.0f, 1e-7f);
  EXPECT_NEAR(angularFalloff(kPi / 4.0f, kPi / 4.0f, AngularFalloff::kPrintedCosine),
              std::cos(kPi / 4.0f), 1e-7f);
}

TEST(MuscleFormula, OutsideZoneDoesNotMove) {
  for (AngularFalloff f : {AngularFalloff::kSmooth, AngularFalloff::kPrintedCosine}) {
    EXPECT_EQ(unitMuscleDisplacement(axisMuscle(), atAngle(5.0f, 46.0f), f), glm::vec3(0.0f));
    EXPECT_EQ(unitMuscleDisplacement(axisMuscle(), atAngle(5.0f, 180.0f), f), glm::vec3(0.0f));
  }
}

TEST(MuscleFormula, ApexDoesNotMoveAndGivesNoNaN) {
  const glm::vec3 d = unitMuscleDisplacement(axisMuscle(), {0.0f, 0.0f, 0.0f});
  EXPECT_EQ(d, glm::vec3(0.0f));
}

TEST(MuscleFormula, WorksInThreeDimensions) {
  // The cone is a cone, not a wedge: a point off the axis in z behaves like one in y.
  const glm::vec3 dy = unitMuscleDisplacement(axisMuscle(), atAngle(8.0f, 20.0f));
  const glm::vec3 pz = {8.0f * std::cos(20.0f * kPi / 180.0f), 0.0f,
                        8.0f * std::sin(20.0f * kPi / 180.0f)};
  const glm::vec3 dz = unitMuscleDisplacement(axisMuscle(), pz);
  EXPECT_NEAR(glm::length(dy), glm::length(dz), 1e-6f);
  EXPECT_NEAR(dz.y, 0.0f, 1e-7f);
}

TEST(MuscleFormula, SpringConstantScalesLinearly) {
  face::Muscle m = axisMuscle();
  const glm::vec3 d1 = unitMuscleDisplacement(m, {8.0f, 1.0f, 0.0f});
  m.springK = 6.0f;
  const glm::vec3 d3 = unitMuscleDisplacement(m, {8.0f, 1.0f, 0.0f});
  EXPECT_NEAR(d3.x, 3.0f * d1.x, 1e-5f);
  EXPECT_NEAR(d3.y, 3.0f * d1.y, 1e-5f);
}

TEST(MuscleFormula, ContractionClamp) {
  const face::Muscle m = axisMuscle();
  EXPECT_FLOAT_EQ(clampContraction(m, 0.25f), 0.25f);
  EXPECT_FLOAT_EQ(clampContraction(m, 3.0f), 1.0f);
  EXPECT_FLOAT_EQ(clampContraction(m, -2.0f), -0.5f);
  EXPECT_FLOAT_EQ(clampContraction(m, std::nanf("")), 0.0f);
  EXPECT_FLOAT_EQ(clampContraction(m, INFINITY), 0.0f);
}

}  // namespace
}  // namespace faceanim::deform
