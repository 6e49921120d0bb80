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

/// The head's range, degrees either way about each axis; FaceState::headDeg is clamped
/// to it. The cervical spine turns ~80° sideways and bends ~50° each way; speakers'
/// head motion stays within a few degrees, and the neck's skin is checked to ±20°.
inline constexpr float kMaxHeadDeg = 20.0f;

/// The head turned by `headDeg` (FaceState::headDeg: yaw, pitch, roll) about
/// head.pivot: translate(pivot) · Ry(yaw) · Rx(−pitch) · Rz(−roll) · translate(−pivot).
/// Roll first, then pitch, then yaw (the intrinsic yaw–pitch–roll of a turned head:
/// the pitch is about the turned head's ear-to-ear axis, so a turned head nods as it
/// would facing forward). Yaw turns +z towards +x, pitch turns +z towards +y (the chin
/// rises), roll turns +y towards +x. Used as given (no clamp).
glm::mat4 headTransform(const face::Head& head, glm::vec3 headDeg);

/// The rigid transform of the lower jaw opened by `jawDeg` (paper section 4.3): a
/// rotation about the axis through jaw.jointRight and jaw.jointLeft, positive opening
/// (the chin goes down and back). `jawDeg` is used as given (no clamp).
glm::mat4 jawTransform(const face::Jaw& jaw, float jawDeg);

/// Eyeball → world for an eye looking `gazeDeg` away from straight ahead (paper
/// section 4.4): translate(eye centre) · Ry(yaw = gazeDeg.x) · Rx(−pitch = −gazeDeg.y).
/// The eye turns about the vertical and the horizontal axes only, never about its line
/// of sight, so its horizontal axis stays horizontal (no roll). Used as given (no clamp).
glm::mat4 eyeTransform(const face::Eye& eye, glm::vec2 gazeDeg);

/// The turn of each lid about its eye's horizontal axis, degrees, positive up: what
/// deform() applies to a vertex with lid weight 1.
struct LidAngles {
  float upperDeg = 0.0f;
  float lowerDeg = 0.0f;
};

/// The lid angles of eye `eye` (0 right, 1 left) for a clamped state (face::Lids):
///   lower = L·lowerRaiseDeg (L ≥ 0) or L·lowerDropDeg (L < 0) + followGazeLower·pitch,
///           at most rest + closeDeg (never above the upper lid's rest margin),
///   rest  = followGazeUpper·pitch (where the upper lid sits for this gaze),
///   upper = rest + U·upperRaiseDeg (U ≥ 0), or rest + U·(closeDeg + rest − lower) (U < 0),
/// so U = −1 puts the upper margin on the lower one (upper − lower = −closeDeg; the
/// weights are proportional to the opening, so the whole fissure shuts at once) whatever
/// the gaze and the lower lid, and U > −1 never crosses it.
/// Zero for a face without lids.
LidAngles lidAngles(const face::Face& face, const core::FaceState& clamped, int eye);

/// The state deform() really applies: contractions clamped to each muscle's
/// [clampMin, clampMax] (one per muscle, missing ones 0), jaw clamped to
/// [0, jaw.maxOpenDeg], gaze to ±kMaxGazeYawDeg / ±kMaxGazePitchDeg, lids to −1..1, each
/// of headDeg to ±kMaxHeadDeg, the tongue's tip and back and the lip seal to 0..1; any
/// non-finite number counts as 0. Throws core::InternalError when the state has more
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
    float sealWeight;  ///< face::Face::lipSealWeights, 0 without
  };
  struct TongueVertex {
    std::uint32_t vertex;
    float tipWeight;
    float backWeight;
  };
  struct DriverIndex {
    std::uint32_t muscle;
    float weight;
  };
  struct HeadVertex {
    std::uint32_t vertex;
    float weight;  ///< 0 < weight < 1 (weight 1: headRigid_)
  };
  struct LidVertex {
    std::uint32_t vertex;
    std::uint8_t eye;     ///< 0 right, 1 left
    float upperWeight;
    float lowerWeight;
  };
  /// Adds the folds' displacements to their drivers' influences.
  void addFolds(const face::Face& rest);

  const face::Face& rest_;
  std::vector<MuscleInfluence> muscles_;
  std::vector<JawVertex> jawVertices_;
  std::vector<LidVertex> lidVertices_;
  std::vector<std::uint32_t> headRigid_;   ///< skin vertices of head weight 1
  std::vector<HeadVertex> headPartial_;    ///< those of weight strictly between 0 and 1
  std::vector<TongueVertex> tongueVertices_;
  std::vector<std::vector<DriverIndex>> wrinkleDrivers_;  ///< per face.wrinkles entry
};

/// The deformed face (paper section 4): a pure function of the rest face and the
/// state.
///  1. Muscles (Waters 1987, unitMuscleDisplacement): every muscle's displacement is
///     computed on the rest pose with its clamped contraction and the displacements
///     are summed, so the order of the muscles does not matter. A muscle moves a
///     vertex only when Table 1 says so (face::moves(muscle.tag, vertex tag)). The
///     folds (face::Fold) add to their drivers' displacements: along the rest normal,
///     linear in the contraction like the muscle itself.
///  2. Lids (face::Lids): each lid vertex turns about its eye's horizontal axis by its
///     weights' share of lidAngles(); on the sphere it lies on, so a lid never enters
///     the eyeball.
///  3. Jaw (section 4.3): each vertex that the jaw motion moves (Table 1: LOWER, BOTH,
///     JAWROT) turns about the jaw axis by
///         jawWeights[v] · (1 − lipSeal · lipSealWeights[v]) · jawDeg,
///     so the intermediate band stretches smoothly; the lower teeth turn rigidly by the
///     full angle. The seal (AU24, b m p) takes the lips out of the jaw's turn: at
///     lipSeal 1 the lips (seal weight 1) stay together while the chin below them,
///     whose seal weight fades to 0, takes the opening (docs/face.md, "The lip seal").
///  3b. Tongue (face::Tongue), after the jaw has carried it: with A' the jaw-carried tip
///     anchor and B' the back anchor, each tongue vertex moves by
///         tip · tipWeight[v] · (ridge − A') + back · backWeight[v] · (palate − B'),
///     so at tip = 1 the anchor lands on the ridge whatever the jaw opening (and at
///     back = 1 the back one on the palate); at 0 and 0 it lies on the floor of the mouth.
///  4. Head (face::Head): each skin vertex turns about the pivot by headTransform of
///     its head weight's share of headDeg (all three angles scaled), so a vertex of
///     weight 1 gets the head's rigid transform exactly and the neck bends and twists
///     smoothly; the upper teeth turn with the head (Pose::head).
///  5. Eyes (section 4.4): both turn by gazeDeg within the head (head · eye); the lower
///     teeth are head · jaw.
///  6. Skin normals are recomputed (computeVertexNormals); each wrinkle's strength is
///     clamp(Σ weight·contraction, 0, 1) over its drivers.
/// The state is clamped first (clampState). Never produces NaN for a valid face.
/// Builds a Deformer each call; per frame, keep a Deformer instead.
Pose deform(const face::Face& rest, const core::FaceState& state, const DeformOptions& opts = {});

}  // namespace faceanim::deform
