#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace faceanim::anim {

/// How the face moves between keyframes (docs/anim.md, "In-betweens").
enum class Interpolation {
  /// The default: every channel of the face follows its own monotone C1 curve through
  /// the keyframe states (monotoneSpline): no velocity jump at a keyframe, exact at
  /// every key.
  kSmooth,
  /// The paper's cosine scheme (section 5.2, cosineShapeFraction): one shape fraction for
  /// every channel, fastest just after each keyframe.
  kCosine,
};

/// "smooth" or "cosine", as `say --interpolation` and timing.json spell it.
std::string_view interpolationName(Interpolation interpolation);
/// The scheme of a name interpolationName gives; nullopt for any other text.
std::optional<Interpolation> parseInterpolation(std::string_view name);

/// The paper's cosine in-between scheme (section 5.2): the in-between `i` of `n`
/// between the keyframes at t1 and t1 + Δt is displayed at
///   tB_i = t1 + Δt (1 − cos θ),   θ = iπ / (2(n + 1)),   i = 1..n,
/// so the in-betweens are evenly spaced in shape (in-between i shows the fraction
/// i/(n+1) of the way to the next key) and bunched in time towards t1.
double cosineInbetweenTimeSec(double t1Sec, double deltaSec, int i, int n);

/// The shape fraction of in-between i of n: i / (n + 1).
double cosineInbetweenFraction(int i, int n);

/// The same scheme read the other way, for frames at a fixed rate: a frame at
/// normalised time u = (t − t1)/Δt in [0, 1] shows the shape fraction
///   s = (2/π) · arccos(1 − u)
/// (solve u = 1 − cos(sπ/2) for s). u outside [0, 1] is clamped.
double cosineShapeFraction(double u);

/// Inverse of cosineShapeFraction: u = 1 − cos(sπ/2) for s in [0, 1].
double cosineNormalisedTime(double s);

/// The slope of the smooth in-between curve at a knot between an interval of hBeforeSec
/// with secant slope slopeBefore (value per second) and one of hAfterSec with slopeAfter:
/// Fritsch & Carlson's (1980) monotone choice, with Fritsch & Butland's (1984) weighted
/// harmonic mean for non-uniform knots (as Moler's pchip),
///     w1 = 2·hAfter + hBefore,  w2 = hAfter + 2·hBefore,
///     m  = (w1 + w2) / (w1/slopeBefore + w2/slopeAfter)   when both slopes share a sign,
///     m  = 0                                               otherwise (an extremum or a hold),
/// limited to |m| ≤ 2·min(|slopeBefore|, |slopeAfter|) (it binds only on unequal
/// intervals), which keeps the midpoint quadratic of each interval monotone; 0 next to an
/// empty interval (two keys at one time). Continuous in the slopes.
double monotoneTangent(double hBeforeSec, double slopeBefore, double hAfterSec, double slopeAfter);

/// The C1 curve between v0 and v1 over an interval of hSec with slopes m0 at its start and
/// m1 at its end (value per second), at normalised time u in [0, 1] (clamped): two
/// parabolas joined with a common slope at the interval's midpoint (Schumaker 1983, the
/// shape-preserving quadratic spline with its knot at the midpoint), so the velocity is
/// piecewise linear and the acceleration constant on each half:
///     mid slope  m̄ = 2·(v1 − v0)/hSec − (m0 + m1)/2,
///     x ≤ h/2:   v0 + m0·x + (m̄ − m0)·x²/h            (x = u·h),
///     x ≥ h/2:   v1 − m1·y + (m1 − m̄)·y²/h            (y = h − x).
/// Exactly v0 at u = 0 and v1 at u = 1; monotone when m0 and m1 have the sign of
/// v1 − v0 and at most twice its slope (monotoneTangent's limits). With m0 = m1 = 0 it
/// accelerates and brakes evenly, a peak acceleration of 2/h times its peak speed where
/// a cubic Hermite's is 4/h (docs/anim.md, "In-betweens: smooth").
double midpointQuadratic(double v0, double v1, double m0, double m1, double hSec, double u);

/// The smooth in-between curve (Interpolation::kSmooth) through knots (timesSec[i],
/// values[i]) (times non-decreasing, as many values as times) on the interval from knot
/// `interval` to knot `interval + 1`, at normalised time u in [0, 1]: midpointQuadratic
/// with monotoneTangent at every inner knot and slope 0 at the first and the last (the
/// face is still before and after). C1 at the knots, monotone between two knots (never
/// past either), flat where two neighbouring knots are equal (a hold) and at a local
/// extremum. Local: only the knots interval − 1 … interval + 2 matter, so a caller may
/// pass just those. Past the last knot (interval + 1 out of range) it is the last value.
double monotoneSpline(std::span<const double> timesSec, std::span<const double> values, std::size_t interval,
                      double u);

/// The smooth ramp used for expression changes: (1 − cos(πx))/2 for x in [0, 1]
/// (clamped), zero slope at both ends.
double smoothRamp(double x);

}  // namespace faceanim::anim
