#include "anim/interpolation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace faceanim::anim {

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

double smoothRamp(double x) {
  if (!(x > 0.0)) return 0.0;
  if (x >= 1.0) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * x));
}

}  // namespace faceanim::anim
