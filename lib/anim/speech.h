#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "core/face_state.h"

namespace faceanim::anim {

/// The frame rule: how a letter shape and the active expressions make one face.
///
/// For one keyframe shape S and the summed expression contractions E (each active
/// expression's muscle vector at its current, ramped degree, added muscle by muscle):
///
///     c[m] = clamp(S[m] + E[m], min[m], max[m])   for an ordinary muscle,
///     c[m] = clamp(S[m],        min[m], max[m])   for a muscle S holds
///                                                  (articulation-critical: b m p, f v).
///
/// Expressions add because the muscles' displacements are linear and additive (Waters),
/// so a smile on top of "a" looks like a smiling "a"; taking the maximum instead would
/// lose a smile whenever a letter uses the same muscle a little. Held muscles are the
/// exception that keeps the speech readable: a smile may not pull the lips apart on
/// b/m/p nor pull the lower lip off the teeth on f/v.
///
/// The jaw: an expression may ask for a jaw opening (jaw_deg in its table: the dropped
/// jaw of SURPRISE, the open mouth of FEAR); E_jaw is the sum over the active expressions.
///
///     jaw = shape's jaw_deg                     for a shape that holds muscles
///                                               (b m p, f v, u ü: lips or teeth must meet),
///     jaw = max(shape's jaw_deg, x·E_jaw)       otherwise, x = the shape's expression_jaw
///                                               (default 1; the letters use 0.5),
///
/// clamped to the rig's range. The maximum, not the sum, so that a surprised "a" opens as
/// far as the wider of the two rather than beyond either, the rest mouth and the pauses
/// (jaw ~0) drop to the expression's jaw, and a letter never closes the mouth below what
/// the speech needs. Letters let only half of it through: a surprised speaker's mouth
/// stays open wider than usual but still moves with the speech instead of hanging at the
/// full drop. Shapes that hold muscles keep their own jaw so that a surprised face still
/// closes its lips on b/m/p.
///
/// The lids: like an ordinary muscle, the shape's value plus the expressions' (upper_lid,
/// lower_lid in their tables), the same for both eyes, clamped to −1..1:
///
///     upper = clamp(S_upper + E_upper),   lower = clamp(S_lower + E_lower).
///
/// The tongue (tongue_tip, tongue_back) and the lip seal (lip_seal) are the shape's
/// alone: expressions never move the tongue, and a bilabial seals whatever the face shows.
///
/// A frame at time t between keyframes A and B blends the combined keyframes rule(K, E),
/// with E taken at the frame's own time, so expression ramps stay smooth across keyframes
/// and each keyframe shows exactly rule(K, E). Channel by channel, by the interpolation
/// (anim::Interpolation):
///
///     cosine (paper section 5.2):  c = (1 − s)·rule(A, E) + s·rule(B, E), s the timeline's
///                                  cosine shape fraction (composeFrame);
///     smooth (the default):        c = the monotone C1 spline through rule(K, E) of the
///                                  keys around t at their times (anim::monotoneSpline;
///                                  smoothFrame): no velocity jump at a key, never past
///                                  either key.
///
/// Both stay between the two keys' values, so within the limits.
///
/// Every channel of the face follows the same two steps: combine at each keyframe
/// (combineKey: one line per channel), then blend the keyframes (forEachChannel: one line
/// per channel, used by both schemes). A new channel is a field of MouthShape,
/// ExpressionSum and core::FaceState and one line in each of the two.

/// What the active expressions bring to a frame, each at its (ramped) degree: their
/// contractions summed muscle by muscle and their jaw openings summed (E and E_jaw above).
struct ExpressionSum {
  std::vector<float> contractions;  ///< one per rig muscle; missing trailing entries are 0
  float jawDeg = 0.0f;              ///< the expressions' jaw_deg, summed
  float upperLid = 0.0f;            ///< the expressions' upper_lid, summed
  float lowerLid = 0.0f;            ///< the expressions' lower_lid, summed
};

/// The sum of the expressions at `degrees` (canonical name → degree), one contraction
/// per rig muscle. Muscles the rig lacks are ignored here (ExpressionDatabase::
/// validateMuscles reports them before a run), and so are names the database lacks.
ExpressionSum sumExpressions(const ExpressionDatabase& expressions,
                             const std::vector<std::pair<std::string, double>>& degrees,
                             const RigLimits& rig);

/// The muscles of one keyframe shape under the expressions' contractions (the rule
/// above), one per rig muscle.
std::vector<float> combineShape(const MouthShape& shape, std::span<const float> expressionSum,
                                const RigLimits& rig);

/// The jaw of one keyframe shape under expressions asking for `expressionJawDeg` (the
/// rule above), in [0, rig.maxJawDeg].
float combineJaw(const MouthShape& shape, float expressionJawDeg, const RigLimits& rig);

/// The face state of one keyframe: `shape` under the expressions, every channel
/// (muscles by combineShape, the jaw by combineJaw). Gaze stays 0. This is what `pose`
/// and `sheet` show and what `say` shows on a keyframe.
core::FaceState combineKey(const MouthShape& shape, const ExpressionSum& expressions,
                           const RigLimits& rig);

/// Calls `visit(channel)` once for every animated channel of a face state with `muscles`
/// contractions, where `channel(state)` is that channel's float of a (const or mutable)
/// core::FaceState. The blend of keyframes goes through this list, one line per channel:
/// a new field of core::FaceState is blended by both schemes once it is listed here.
template <typename Visit>
void forEachChannel(std::size_t muscles, Visit&& visit) {
  for (std::size_t m = 0; m < muscles; ++m) visit([m](auto& s) -> auto& { return s.contractions[m]; });
  visit([](auto& s) -> auto& { return s.jawDeg; });
  visit([](auto& s) -> auto& { return s.gazeDeg.x; });
  visit([](auto& s) -> auto& { return s.gazeDeg.y; });
  for (std::size_t e = 0; e < 2; ++e) {
    visit([e](auto& s) -> auto& { return s.lids[e].upper; });
    visit([e](auto& s) -> auto& { return s.lids[e].lower; });
  }
  visit([](auto& s) -> auto& { return s.headDeg.x; });
  visit([](auto& s) -> auto& { return s.headDeg.y; });
  visit([](auto& s) -> auto& { return s.headDeg.z; });
  visit([](auto& s) -> auto& { return s.tongue.tip; });
  visit([](auto& s) -> auto& { return s.tongue.back; });
  visit([](auto& s) -> auto& { return s.lipSeal; });
}

/// The face state of one frame between keyframe shapes `from` and `to` at shape fraction
/// `fraction` (0 = from, 1 = to): the linear blend of combineKey(from) and
/// combineKey(to), every channel (the paper's cosine scheme gives the fraction).
core::FaceState composeFrame(const MouthShape& from, const MouthShape& to, float fraction,
                             const ExpressionSum& expressions, const RigLimits& rig);

/// The face state of one frame on the smooth scheme: `shapes` are consecutive keyframe
/// shapes at `timesSec` (the frame's interval and up to one key on each side: more do
/// not change the result), the frame lies on the interval from shapes[interval] to
/// shapes[interval + 1] at normalised time u. Every channel is the monotone spline
/// (anim::monotoneSpline) through combineKey of each shape under `expressions` (the
/// frame's own). u = 0 gives exactly combineKey(shapes[interval]).
core::FaceState smoothFrame(std::span<const MouthShape* const> shapes, std::span<const double> timesSec,
                            std::size_t interval, double u, const ExpressionSum& expressions,
                            const RigLimits& rig);

/// The shape of no letter: every muscle at 0, the jaw closed, nothing held, all of the
/// expressions' jaw let through. combineKey of it is the face of the expressions alone
/// (`pose` without --letter).
MouthShape neutralShape(const RigLimits& rig);

}  // namespace faceanim::anim
