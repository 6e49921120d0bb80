#include "anim/interpolation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace faceanim::anim {

std::string_view interpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kSmooth: return "smooth";
    case Interpolation::kCosine: return "cosine";
  }
  return "smooth";
}

std::optional<Interpolation> parseInterpolation(std::string_view name) {
  for (Interpolation i : {Interpolation::kSmooth, Interpolation::kCosine}) {
    if (name == interpolationName(i)) return i;
  }
  return std::nullopt;
}

double cosineInbetweenTimeSec(double t1Sec, double deltaSec, int i, int n) {
  // Paper, section 5.2: tB_i = t1 + Δt(1 − cos θ), θ = iπ/(2(n+1)).
  const double theta = static_cast<double>(i) * std::numbers::pi / (2.0 * static_cast<double>(n + 1));
  return t1Sec + deltaSec * (1.0 - std::cos(theta));
}

double cosineInbetweenFraction(int i, int n) {
  return static_cast<double>(i) / static_cast<double>(n + 1);
}

double cosineShapeFraction(double u) {
  // design.md, "Timing": s = (2/π) arccos(1 − u), the inverse of the paper's tB_i.
  if (!(u > 0.0)) return 0.0;  // also NaN
  if (u >= 1.0) return 1.0;
  return std::clamp(2.0 / std::numbers::pi * std::acos(1.0 - u), 0.0, 1.0);
}

double cosineNormalisedTime(double s) {
  if (!(s > 0.0)) return 0.0;
  if (s >= 1.0) return 1.0;
  return 1.0 - std::cos(s * std::numbers::pi / 2.0);
}

double monotoneTangent(double hBeforeSec, double slopeBefore, double hAfterSec, double slopeAfter) {
  // Fritsch & Carlson (1980), tangents by Fritsch & Butland's (1984) weighted harmonic
  // mean (Moler, "Numerical Computing with MATLAB", pchip).
  if (!(hBeforeSec > 0.0) || !(hAfterSec > 0.0)) return 0.0;
  if (!(slopeBefore * slopeAfter > 0.0)) return 0.0;  // opposite signs, a hold, NaN
  const double w1 = 2.0 * hAfterSec + hBeforeSec;
  const double w2 = hAfterSec + 2.0 * hBeforeSec;
  const double m = (w1 + w2) / (w1 / slopeBefore + w2 / slopeAfter);
  // The midpoint quadratic stays monotone for end slopes up to twice the secant's.
  const double limit = 2.0 * std::min(std::abs(slopeBefore), std::abs(slopeAfter));
  return std::clamp(m, -limit, limit);
}

double midpointQuadratic(double v0, double v1, double m0, double m1, double hSec, double u) {
  if (!(u > 0.0)) return v0;  // also NaN
  if (u >= 1.0 || !(hSec > 0.0)) return v1;
  // Schumaker (1983): two parabolas with a common slope at x = h/2.
  const double mid = 2.0 * (v1 - v0) / hSec - 0.5 * (m0 + m1);
  if (u <= 0.5) {
    const double x = u * hSec;
    return v0 + m0 * x + (mid - m0) * x * x / hSec;
  }
  const double y = (1.0 - u) * hSec;
  return v1 - m1 * y + (m1 - mid) * y * y / hSec;
}

double monotoneSpline(std::span<const double> timesSec, std::span<const double> values, std::size_t interval,
                      double u) {
  const std::size_t n = std::min(timesSec.size(), values.size());
  if (n == 0) return 0.0;
  if (interval + 1 >= n) return values[n - 1];
  const std::size_t a = interval;
  const std::size_t b = interval + 1;
  const double h = timesSec[b] - timesSec[a];
  if (!(h > 0.0)) return u >= 1.0 ? values[b] : values[a];
  auto slope = [&](std::size_t i) {  // the secant of the interval from knot i to i + 1
    const double hi = timesSec[i + 1] - timesSec[i];
    return hi > 0.0 ? (values[i + 1] - values[i]) / hi : 0.0;
  };
  auto tangent = [&](std::size_t i) {  // zero at the first and the last knot
    if (i == 0 || i + 1 >= n) return 0.0;
    return monotoneTangent(timesSec[i] - timesSec[i - 1], slope(i - 1), timesSec[i + 1] - timesSec[i], slope(i));
  };
  const double v = midpointQuadratic(values[a], values[b], tangent(a), tangent(b), h, u);
  // Rounding may step a hair past a key; the monotone curve never does.
  return std::clamp(v, std::min(values[a], values[b]), std::max(values[a], values[b]));
}

double smoothRamp(double x) {
  if (!(x > 0.0)) return 0.0;
  if (x >= 1.0) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * x));
}

}  // namespace faceanim::anim
