#include "anim/interpolation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace faceanim::anim {
namespace {

TEST(CosineScheme, InbetweenTimesFollowThePaper) {
  // n = 3 in-betweens between keys at t1 = 1 s and t1 + Δt = 1.4 s:
  // θ_i = iπ/8, tB_i = 1 + 0.4(1 − cos θ_i).
  const double t1 = 1.0;
  const double dt = 0.4;
  EXPECT_NEAR(cosineInbetweenTimeSec(t1, dt, 1, 3), 1.0 + 0.4 * (1.0 - std::cos(std::numbers::pi / 8)), 1e-12);
  EXPECT_NEAR(cosineInbetweenTimeSec(t1, dt, 2, 3), 1.0 + 0.4 * (1.0 - std::sqrt(0.5)), 1e-12);
  EXPECT_NEAR(cosineInbetweenTimeSec(t1, dt, 3, 3), 1.0 + 0.4 * (1.0 - std::cos(3 * std::numbers::pi / 8)), 1e-12);
  // Known values: n = 1 puts the only in-between at θ = π/4.
  EXPECT_NEAR(cosineInbetweenTimeSec(0.0, 1.0, 1, 1), 1.0 - std::sqrt(0.5), 1e-12);
  // i = n + 1 would be the next key itself.
  EXPECT_NEAR(cosineInbetweenTimeSec(2.0, 0.5, 4, 3), 2.5, 1e-12);
  // Times increase with i and stay inside the interval.
  double prev = t1;
  for (int i = 1; i <= 10; ++i) {
    const double t = cosineInbetweenTimeSec(t1, dt, i, 10);
    EXPECT_GT(t, prev);
    EXPECT_LT(t, t1 + dt);
    prev = t;
  }
}

TEST(CosineScheme, ShapeFractionAtKnownTimes) {
  EXPECT_DOUBLE_EQ(cosineShapeFraction(0.0), 0.0);
  EXPECT_DOUBLE_EQ(cosineShapeFraction(1.0), 1.0);
  EXPECT_NEAR(cosineShapeFraction(0.5), 2.0 / 3.0, 1e-12);  // arccos(1/2) = π/3
  EXPECT_NEAR(cosineShapeFraction(1.0 - std::sqrt(0.5)), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(cosineShapeFraction(-0.2), 0.0);
  EXPECT_DOUBLE_EQ(cosineShapeFraction(1.7), 1.0);
  EXPECT_DOUBLE_EQ(cosineShapeFraction(std::nan("")), 0.0);
}

TEST(CosineScheme, BothDirectionsAgree) {
  // The frame at the display time of in-between i shows the fraction i/(n+1).
  for (int n = 1; n <= 8; ++n) {
    for (int i = 1; i <= n; ++i) {
      const double t = cosineInbetweenTimeSec(3.0, 0.25, i, n);
      const double u = (t - 3.0) / 0.25;
      EXPECT_NEAR(cosineShapeFraction(u), cosineInbetweenFraction(i, n), 1e-12) << i << "/" << n;
    }
  }
  for (double s = 0.0; s <= 1.0; s += 0.05) {
    EXPECT_NEAR(cosineShapeFraction(cosineNormalisedTime(s)), s, 1e-9);
  }
}

TEST(CosineScheme, ShapeFractionIsMonotonic) {
  double prev = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double s = cosineShapeFraction(k / 100.0);
    EXPECT_GT(s, prev);
    prev = s;
  }
}

TEST(SmoothRamp, StartsAndEndsFlat) {
  EXPECT_DOUBLE_EQ(smoothRamp(0.0), 0.0);
  EXPECT_DOUBLE_EQ(smoothRamp(1.0), 1.0);
  EXPECT_NEAR(smoothRamp(0.5), 0.5, 1e-12);
  EXPECT_NEAR(smoothRamp(0.001), 0.0, 1e-5);
  EXPECT_NEAR(smoothRamp(0.999), 1.0, 1e-5);
  EXPECT_DOUBLE_EQ(smoothRamp(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(smoothRamp(2.0), 1.0);
}

}  // namespace
}  // namespace faceanim::anim
