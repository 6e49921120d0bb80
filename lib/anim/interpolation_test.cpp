#include "anim/interpolation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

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

TEST(Interpolation, NamesRoundTrip) {
  for (Interpolation i : {Interpolation::kSmooth, Interpolation::kCosine}) {
    EXPECT_EQ(parseInterpolation(interpolationName(i)), i);
  }
  EXPECT_EQ(interpolationName(Interpolation::kSmooth), "smooth");
  EXPECT_EQ(interpolationName(Interpolation::kCosine), "cosine");
  EXPECT_FALSE(parseInterpolation("linear").has_value());
  EXPECT_FALSE(parseInterpolation("").has_value());
}

TEST(MonotoneTangent, KnownValues) {
  // Equal intervals: the harmonic mean of the two slopes.
  EXPECT_NEAR(monotoneTangent(0.1, 1.0, 0.1, 3.0), 2.0 * 1.0 * 3.0 / (1.0 + 3.0), 1e-12);
  EXPECT_NEAR(monotoneTangent(0.1, -2.0, 0.1, -2.0), -2.0, 1e-12);
  // Fritsch & Butland's weights on unequal intervals: w1 = 2·0.2 + 0.1, w2 = 0.2 + 2·0.1.
  EXPECT_NEAR(monotoneTangent(0.1, 1.0, 0.2, 2.0), (0.5 + 0.4) / (0.5 / 1.0 + 0.4 / 2.0), 1e-12);
  // An extremum, a hold, an empty interval: flat.
  EXPECT_EQ(monotoneTangent(0.1, 1.0, 0.1, -1.0), 0.0);
  EXPECT_EQ(monotoneTangent(0.1, 0.0, 0.1, 5.0), 0.0);
  EXPECT_EQ(monotoneTangent(0.0, 1.0, 0.1, 1.0), 0.0);
  // Never more than twice the smaller slope (keeps the midpoint quadratic monotone).
  EXPECT_NEAR(monotoneTangent(1.0, 1.0, 0.01, 100.0), 2.0, 1e-12);
}

TEST(MidpointQuadratic, ExactAtTheEndsAndC1InTheMiddle) {
  const double v0 = 0.3, v1 = 8.0, m0 = 20.0, m1 = 50.0, h = 0.07;
  EXPECT_EQ(midpointQuadratic(v0, v1, m0, m1, h, 0.0), v0);
  EXPECT_EQ(midpointQuadratic(v0, v1, m0, m1, h, 1.0), v1);
  // Its end slopes are m0 and m1, and the two parabolas meet with one slope.
  const double e = 1e-6;
  auto at = [&](double u) { return midpointQuadratic(v0, v1, m0, m1, h, u); };
  EXPECT_NEAR((at(e) - at(0.0)) / (e * h), m0, 1e-3);
  EXPECT_NEAR((at(1.0) - at(1.0 - e)) / (e * h), m1, 1e-3);
  EXPECT_NEAR((at(0.5) - at(0.5 - e)) / (e * h), (at(0.5 + e) - at(0.5)) / (e * h), 1e-3);
  // Still ends: even acceleration and braking, half the move at the midpoint.
  EXPECT_NEAR(midpointQuadratic(0.0, 1.0, 0.0, 0.0, 1.0, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(midpointQuadratic(0.0, 1.0, 0.0, 0.0, 1.0, 0.25), 0.125, 1e-12);
}

/// Knots like a stretch of speech: a rest, a rise, a hold, an extremum, a fall, uneven
/// times, and two keys at one instant.
struct Knots {
  std::vector<double> t{0.0, 0.2, 0.25, 0.3, 0.395, 0.46, 0.525, 0.62, 0.67, 0.72, 0.72, 0.9};
  std::vector<double> v{0.0, 0.15, 0.15, 8.0, 3.0, 4.5, 12.0, 0.15, 0.15, 8.0, 6.0, 0.0};
};

/// The curve at time `t` (seconds), as a frame would sample it.
double curveAt(const Knots& k, double t) {
  const auto it = std::upper_bound(k.t.begin(), k.t.end(), t);
  const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - k.t.begin() - 1, 0));
  if (i + 1 >= k.t.size()) return monotoneSpline(k.t, k.v, i, 0.0);
  return monotoneSpline(k.t, k.v, i, (t - k.t[i]) / (k.t[i + 1] - k.t[i]));
}

TEST(MonotoneSpline, ExactAtEveryKnot) {
  const Knots k;
  for (std::size_t i = 0; i + 1 < k.t.size(); ++i) {
    EXPECT_EQ(monotoneSpline(k.t, k.v, i, 0.0), k.v[i]) << i;
    EXPECT_EQ(monotoneSpline(k.t, k.v, i, 1.0), k.v[i + 1]) << i;
  }
  EXPECT_EQ(monotoneSpline(k.t, k.v, k.t.size() - 1, 0.3), k.v.back());  // past the end
}

TEST(MonotoneSpline, NeverLeavesTheTwoKeysAndHoldsAreFlat) {
  const Knots k;
  for (std::size_t i = 0; i + 1 < k.t.size(); ++i) {
    const double lo = std::min(k.v[i], k.v[i + 1]), hi = std::max(k.v[i], k.v[i + 1]);
    double prev = k.v[i];
    for (int j = 1; j <= 200; ++j) {
      const double v = monotoneSpline(k.t, k.v, i, j / 200.0);
      EXPECT_GE(v, lo) << i;
      EXPECT_LE(v, hi) << i;
      // Monotone: every step goes the way of the interval (or nowhere).
      EXPECT_GE((v - prev) * (k.v[i + 1] - k.v[i]), -1e-12) << i << " at " << j;
      if (k.v[i] == k.v[i + 1]) {
        EXPECT_EQ(v, k.v[i]) << "hold " << i;
      }
      prev = v;
    }
  }
}

TEST(MonotoneSpline, C1AtTheKnots) {
  // The slope just before a knot equals the slope just after it (no velocity jump), and
  // is zero at a hold's ends, at an extremum and at the first and last knots.
  const Knots k;
  const double e = 1e-7;
  for (std::size_t i = 1; i + 1 < k.t.size(); ++i) {
    if (k.t[i] == k.t[i - 1] || k.t[i + 1] == k.t[i]) continue;  // two keys at one instant jump
    const double before = (curveAt(k, k.t[i]) - curveAt(k, k.t[i] - e)) / e;
    const double after = (curveAt(k, k.t[i] + e) - curveAt(k, k.t[i])) / e;
    EXPECT_NEAR(before, after, 1e-3 * (1.0 + std::abs(after))) << "knot " << i;
    const bool extremum = (k.v[i] - k.v[i - 1]) * (k.v[i + 1] - k.v[i]) <= 0.0;
    if (extremum) {
      EXPECT_NEAR(after, 0.0, 1e-3) << "knot " << i;
    }
  }
  EXPECT_NEAR((curveAt(k, e) - curveAt(k, 0.0)) / e, 0.0, 1e-3);
}

TEST(MonotoneSpline, LocalSoAWindowOfFourKnotsIsTheWholeCurve) {
  const Knots k;
  for (std::size_t i = 0; i + 1 < k.t.size(); ++i) {
    const std::size_t first = i > 0 ? i - 1 : 0;
    const std::size_t last = std::min(i + 2, k.t.size() - 1);
    const std::span<const double> t(k.t.data() + first, last - first + 1);
    const std::span<const double> v(k.v.data() + first, last - first + 1);
    for (double u : {0.1, 0.37, 0.5, 0.8}) {
      EXPECT_EQ(monotoneSpline(t, v, i - first, u), monotoneSpline(k.t, k.v, i, u)) << i;
    }
  }
}

TEST(MonotoneSpline, SpeedChangesLittleBetweenSamples) {
  // Rest to rest over h: constant acceleration 4Δ/h² against a peak speed of 2Δ/h, so
  // sampled every dt the speed changes by at most 2·dt/h of its peak (0.167 at 240 fps on
  // 50 ms, the shortest move of the bundled timing), where the cosine scheme jumps from
  // rest to full speed.
  const std::vector<double> t{0.0, 0.05};
  const std::vector<double> v{0.0, 1.0};
  const double dt = 1.0 / 240.0;
  std::vector<double> x;
  for (double time = 0.0; time <= 0.05 + 1e-12; time += dt) x.push_back(monotoneSpline(t, v, 0, time / 0.05));
  double peak = 0.0, jump = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) peak = std::max(peak, std::abs(x[i + 1] - x[i]));
  for (std::size_t i = 0; i + 2 < x.size(); ++i) jump = std::max(jump, std::abs(x[i + 2] - 2 * x[i + 1] + x[i]));
  EXPECT_LE(jump, 0.2 * peak);
  EXPECT_NEAR(jump, 4.0 * dt * dt / (0.05 * 0.05), 1e-9);
}

}  // namespace
}  // namespace faceanim::anim
