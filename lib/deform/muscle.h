#pragma once

#include <glm/vec3.hpp>

#include "face/face.h"

namespace faceanim::deform {

/// The angular term a of the linear muscle (paper section 4.2, Figure 3).
enum class AngularFalloff {
  /// a = cos((α/θ)·π/2): 1 on the muscle's axis, fading smoothly to 0 at the zone's
  /// edge α = θ (design.md, "Face model and rig"). The default.
  kSmooth,
  /// a = cos(α) as the paper prints it: it steps from cos θ to 0 at the zone's edge
  /// (and turns negative past 90° for the orbicularis oris' 140° zones).
  kPrintedCosine,
};

/// Options of the deformation that are not part of the face state.
struct DeformOptions {
  AngularFalloff angular = AngularFalloff::kSmooth;
};

/// The displacement of the rest-pose point `p` by muscle `m` at contraction 1, in mm:
/// the linear muscle of Waters (1987) as the paper's section 4.2 states it,
///   P' = P + k·a·r·(P→V1)/|P→V1|,
/// for P inside the cone with apex V1 around V1→V2 (α = ∠(V1→P, V1→V2) ≤ θ) and
/// D = |P − V1| < Rf; zero outside (and at D = Rf exactly, where r = 0). With
///   r = cos((1 − D/Rs)·π/2)            for D ≤ Rs (the paper prints "(1 − D)/Rs"),
///   r = cos(((D − Rs)/(Rf − Rs))·π/2)   for Rs < D < Rf.
/// The displacement is linear in the contraction c: multiply the result by c (already
/// clamped to [m.clampMin, m.clampMax]). Never NaN: a point at V1 does not move.
glm::vec3 unitMuscleDisplacement(const face::Muscle& m, const glm::vec3& p,
                                 AngularFalloff angular = AngularFalloff::kSmooth);

/// The radial term r(D) above, 0 outside [0, Rf).
float radialFalloff(float distance, float fallStart, float fallFinish);

/// The angular term a(α) above for α ≤ θ (angles in radians), 0 outside the zone.
float angularFalloff(float alphaRad, float zoneRad, AngularFalloff angular);

/// `c` clamped to the muscle's [clampMin, clampMax]; a non-finite value counts as 0.
float clampContraction(const face::Muscle& m, float c);

}  // namespace faceanim::deform
