#pragma once

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <vector>

#include "core/face_state.h"
#include "deform/muscle.h"
#include "deform/pose.h"
#include "face/face.h"

namespace faceanim::deform {

/// The gaze range the deformation allows, in degrees either way; FaceState::gazeDeg is
/// clamped to it (a human eye turns about 45° sideways and 30–40° up or down; we stay
/// inside that so the iris never disappears into the socket).
inline constexpr float kMaxGazeYawDeg = 35.0f;
inline constexpr float kMaxGazePitchDeg = 25.0f;

/// The rigid transform of the lower jaw opened by `jawDeg` (paper section 4.3): a
/// rotation about the axis through jaw.jointRight and jaw.jointLeft, positive opening
/// (the chin goes down and back). `jawDeg` is used as given (no clamp).
glm::mat4 jawTransform(const face::Jaw& jaw, float jawDeg);

/// Eyeball → world for an eye looking `gazeDeg` away from straight ahead (paper
/// section 4.4): translate(eye centre) · Ry(yaw = gazeDeg.x) · Rx(−pitch = −gazeDeg.y).
/// The eye turns about the vertical and the horizontal axes only, never about its line
/// of sight, so its horizontal axis stays horizontal (no roll). Used as given (no clamp).
glm::mat4 eyeTransform(const face::Eye& eye, glm::vec2 gazeDeg);

/// The state deform() really applies: contractions clamped to each muscle's
/// [clampMin, clampMax] (one per muscle, missing ones 0), jaw clamped to
/// [0, jaw.maxOpenDeg], gaze to ±kMaxGazeYawDeg / ±kMaxGazePitchDeg; any non-finite
/// number counts as 0. Throws core::InternalError when the state has more
/// contractions than the face has muscles (a state made for another face).
core::FaceState clampState(const face::Face& face, const core::FaceState& state);

/// A rest face prepared for fast per-frame deformation. The muscle displacements are
/// linear in the contractions, so the constructor evaluates every muscle once on the
/// rest pose (vertex list and displacement per unit contraction, honouring Table 1) and
/// deform() only adds c·Δ per muscle, turns the jaw and recomputes normals.
/// deform(state) gives exactly the same result as the free function deform().
/// The Deformer keeps a reference to `rest`, which must outlive it.
class Deformer {
 public:
  explicit Deformer(const face::Face& rest, const DeformOptions& opts = {});

  /// The deformed face for `state` (see the free function deform()).
  Pose deform(const core::FaceState& state) const;
  /// The same, reusing `out`'s buffers (no allocation after the first frame).
  void deform(const core::FaceState& state, Pose& out) const;

  const face::Face& rest() const { return rest_; }
  /// How many skin vertices muscle `m` moves at all.
  size_t influencedVertexCount(size_t m) const { return muscles_[m].vertices.size(); }

 private:
  struct MuscleInfluence {
    std::vector<std::uint32_t> vertices;
    std::vector<glm::vec3> unitDisplacements;  ///< per vertex, mm per unit contraction
  };
  struct JawVertex {
    std::uint32_t vertex;
    float weight;
  };
  const face::Face& rest_;
  std::vector<MuscleInfluence> muscles_;
  std::vector<JawVertex> jawVertices_;
};

/// The deformed face (paper section 4): a pure function of the rest face and the
/// state.
///  1. Muscles (Waters 1987, unitMuscleDisplacement): every muscle's displacement is
///     computed on the rest pose with its clamped contraction and the displacements
///     are summed, so the order of the muscles does not matter. A muscle moves a
///     vertex only when Table 1 says so (face::moves(muscle.tag, vertex tag)).
///  2. Jaw (section 4.3): each vertex that the jaw motion moves (Table 1: LOWER, BOTH,
///     JAWROT) turns about the jaw axis by jawWeights[v]·jawDeg, so the intermediate
///     band stretches smoothly; the lower teeth turn rigidly by the full angle.
///  3. Eyes (section 4.4): both turn by gazeDeg; the upper teeth never move.
///  4. Skin normals are recomputed (computeVertexNormals).
/// The state is clamped first (clampState). Never produces NaN for a valid face.
/// Builds a Deformer each call; per frame, keep a Deformer instead.
Pose deform(const face::Face& rest, const core::FaceState& state, const DeformOptions& opts = {});

}  // namespace faceanim::deform
