// The lids' rig: the axis the lids turn about and how much of each lid's turn every
// vertex of the eye's loops and cup follows (face::Lids and the skin's lid weights).

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {

using glm::vec3;

/// The lids' rig (face::Lids) and every eye-ring and cup vertex's lid weights. The
/// lids turn about the line through the eye centre parallel to the line between the
/// eye's corners (the canthi, which the canthal tendons hold), so the corners stay put
/// and the margin near them moves little. The weight at loop index m is the margin's
/// angular opening about that axis there (upper margin to the lower one in the same
/// column) over the opening in the middle, so turning both lids by the middle's opening
/// shuts the fissure along its whole length at once; it fades from the margin up into
/// the brow and down into the cheek ring by ring. The cup behind the margin (the
/// conjunctiva) turns with it, so the lid's inside never shows across the eye.
face::Lids lidWeights(HalfMesh& h, const EyeRings& eyeRings) {
  const std::vector<Ring>& eye = eyeRings.rings;
  const std::vector<Ring>& cup = eyeRings.cup;
  // Share of the margin's turn per eye ring, upper lid and lower lid: the upper lid
  // unfolds from under its crease (ring 3), the lower lid drags the skin below it less.
  static constexpr float kUpperRing[] = {1.0f, 1.0f, 0.8f, 0.4f, 0.0f, 0.0f, 0.0f, 0.0f};
  static constexpr float kLowerRing[] = {1.0f, 0.95f, 0.7f, 0.35f, 0.1f, 0.0f, 0.0f, 0.0f};
  static_assert(sizeof(kUpperRing) / sizeof(float) == kEyeRingCount);
  static constexpr float kCupRing[] = {1.0f, 0.7f};
  static_assert(sizeof(kCupRing) / sizeof(float) == kCupRings);
  constexpr float kLowerRaiseDeg = 14.0f;  // AU6 + AU7 at full, see below
  // The axis: from the outer corner (m = kEyeLoop/2) to the inner one (m = 0), through
  // the eye centre; turning about it by a negative angle lifts the front of the eye.
  const vec3 inner = h.pos[eye[0][0]], outer = h.pos[eye[0][kEyeLoop / 2]];
  vec3 axis = inner - outer;
  axis.z = 0.0f;
  axis = glm::normalize(axis);
  const vec3 fwd = glm::normalize(vec3(0.0f, 0.0f, 1.0f) - axis.z * axis);
  const vec3 up = glm::cross(fwd, axis);
  // Elevation about the axis; where the margin wraps back round the eyeball near the
  // corners (in front of it by less than 0.5 mm) the opening closes to nothing, not
  // to a turn of 180°.
  auto elevation = [&](std::uint32_t v) {
    const vec3 d = h.pos[v] - kRightEyeCentre;
    return std::atan2(glm::dot(d, up), std::max(glm::dot(d, fwd), 0.5f));
  };
  // The middle: the column where the fissure is tallest (above the pupil).
  std::vector<float> opening(kEyeLoop, 0.0f);
  float middle = 0.0f, tallest = 0.0f;
  for (int m = 1; m < kEyeLoop / 2; ++m) {
    // m on the upper margin (sin ψ > 0), kEyeLoop − m below it in the same column.
    const std::uint32_t hi = eye[0][m];
    const std::uint32_t lo = eye[0][kEyeLoop - m];
    const float a = elevation(hi) - elevation(lo);
    opening[static_cast<std::size_t>(m)] = opening[static_cast<std::size_t>(kEyeLoop - m)] =
        std::max(a, 0.0f);
    if (h.pos[hi].y - h.pos[lo].y > tallest) tallest = h.pos[hi].y - h.pos[lo].y, middle = a;
  }
  // A vertex and its partner across the fissure (same ring and column) must not pass
  // each other when the upper lid shuts onto a raised lower lid: where they lie close
  // (near the corners) the weight is capped by their own opening.
  auto capped = [&](float w, std::uint32_t v, std::uint32_t partner, bool upper) {
    const float a = upper ? elevation(v) - elevation(partner) : elevation(partner) - elevation(v);
    return std::min(w, std::max(a, 0.0f) / (middle + degToRad(kLowerRaiseDeg)));
  };
  // 0 at the corners' x, 1 from 6 mm inside them.
  auto nearCorner = [&](std::uint32_t v) {
    const float d = std::min(std::abs(h.pos[v].x - inner.x), std::abs(h.pos[v].x - outer.x));
    return smoothstep(0.0f, 6.0f, d);
  };
  for (int m = 0; m < kEyeLoop; ++m) {
    const float psi = eyeLoopPsi(m);
    const bool upper = std::sin(psi) > 0.0f;
    const int mi = m, pi = (kEyeLoop - m) % kEyeLoop;  // pi: the partner across the fissure
    // Near the corners, where the margin lies round the side of the eyeball, the
    // angular opening may exceed the middle's: those vertices turn by the middle's angle.
    const float w = std::min(opening[static_cast<std::size_t>(mi)] / middle, 1.0f);
    // Off the margin the lids' skin stays put towards the corners (the canthal
    // tendons hold it), so that it never slides past the corners' own vertices.
    const float u = 0.5f * (1.0f - std::cos(psi));
    const float corner = smoothstep(0.0f, 0.3f, std::min(u, 1.0f - u));
    for (int k = 0; k < kEyeRingCount; ++k) {
      const Ring& ring = eye[static_cast<std::size_t>(k)];
      float wk = w * (upper ? kUpperRing : kLowerRing)[k];
      if (k > 0) wk = capped(wk * corner, ring[mi], ring[pi], upper);
      // The margin's vertices near a corner crowd within a millimetre of it, round the
      // eyeball's side: they ease in over the 6 mm next to each corner, so that
      // neighbours never pass each other (a sliver of the caruncle stays visible in a
      // shut eye, as it does on a person).
      if (k == 0) wk *= nearCorner(ring[mi]);
      (upper ? h.upperLid : h.lowerLid)[ring[mi]] = wk;
    }
    // The conjunctiva behind the margin goes with it, its deep fold less.
    for (std::size_t k = 0; k < cup.size(); ++k)
      (upper ? h.upperLid : h.lowerLid)[cup[k][mi]] =
          capped(w * kCupRing[k] * nearCorner(cup[k][mi]), cup[k][mi], cup[k][pi], upper);
  }
  face::Lids lids;
  lids.axisRight = axis;
  lids.closeDeg = middle * 180.0f / kPi;
  // AU5 at full: the upper margin ~2.8 mm higher, a rim of white above the iris.
  lids.upperRaiseDeg = 13.0f;
  // AU6 + AU7 at full: the lower margin ~3 mm higher (the narrowed eyes of a laugh).
  lids.lowerRaiseDeg = kLowerRaiseDeg;
  lids.lowerDropDeg = 6.0f;
  // Vertical gaze: the upper lid follows the eye almost fully, the lower lid partly.
  lids.followGazeUpper = 0.8f;
  lids.followGazeLower = 0.3f;
  return lids;
}

}  // namespace faceanim::facegen
