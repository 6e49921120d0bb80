#pragma once

namespace faceanim::anim {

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

/// The smooth ramp used for expression changes: (1 − cos(πx))/2 for x in [0, 1]
/// (clamped), zero slope at both ends.
double smoothRamp(double x);

}  // namespace faceanim::anim
