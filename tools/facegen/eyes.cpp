// The right eye (the left is its mirror): kEyeRingCount loops of kEyeLoop vertices from
// the lid margin (an almond round the eyeball) over the lids and the brow out to an egg
// round the orbit, and behind the margin a cup of conjunctiva back round the eyeball, so
// that the eye's corners never show the inside of the head. The brow is drawn along the
// loops, so that its edges follow mesh edges.

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {
namespace {

using face::Material;
using glm::vec2;
using glm::vec3;

/// The lid margin (palpebral fissure) at loop angle ψ. An almond, not an ellipse: the
/// upper lid is highest a little medial of the pupil and covers the top ~1.5 mm of the
/// iris; the lower lid is lowest a little lateral of it and just meets the iris's lower
/// edge; the outer corner sits ~2 mm above the inner (canthal tilt). Its corners are
/// the lid corners of landmarks.h.
vec2 lidMargin(float psi) {
  const float c = std::cos(psi), s = std::sin(psi);
  const float u = 0.5f * (1.0f - c);  // 0 at the inner corner, 1 at the outer
  const float x = -(kLidInnerX + (kLidOuterX - kLidInnerX) * u);
  const float yc = -0.6f + 2.0f * u;
  if (s >= 0.0f) {
    const float f = std::sin(kPi * std::pow(u, 0.82f));
    return {x, yc + 3.95f * std::pow(std::max(f, 0.0f), 0.55f)};
  }
  const float f = std::sin(kPi * std::pow(u, 1.2f));
  return {x, yc - 6.3f * std::pow(std::max(f, 0.0f), 0.6f)};
}

/// Whether the eye-loop segment from index m to m + 1 lies on the upper lid's lash line
/// (all of the upper margin but the inner corner).
bool upperLash(int m) {
  const float psi = 2.0f * kPi * (static_cast<float>(m) + 0.5f) / kEyeLoop;
  return std::sin(psi) > 0.0f && std::cos(psi) < 0.8f;
}

/// The loop that the eye's rings grow into: an egg round the orbit.
vec2 eyeOuter(float psi) {
  const float c = std::cos(psi), s = std::sin(psi);
  const float rx = c > 0.0f ? 17.5f : 24.0f;  // medial / lateral
  const vec2 o = kRightOrbitCentre;
  // Below; above, squarer and taller medially so that the loops cover the whole brow,
  // its head included (see browEdges).
  if (s <= 0.0f) return {o.x + rx * c, o.y + 18.5f * s};
  return {o.x + rx * c, o.y + (24.0f + 1.5f * c) * std::pow(s, 0.75f)};
}

/// How much of the upper eye loops at angle ψ the brow may move: its whole arc but
/// the loops' lateral and medial ends, which run down beside the eye.
/// Medially the ramp is long, so that the brow's head does not turn a sharp corner of
/// the loops (a crease there).
float browArc(float psi) {
  return std::cos(psi) > 0.0f ? smoothstep(0.1f, 0.6f, std::sin(psi))
                              : smoothstep(0.25f, 0.55f, std::sin(psi));
}

/// The brow's lower and upper edge heights at |x| = ax (front view) and how much of it
/// there is (1 over its length, 0 beyond its ends), between the knots of landmarks.h.
struct BrowEdges {
  float lower, upper, weight;
};
BrowEdges browEdges(float ax) {
  constexpr int kKnots = static_cast<int>(sizeof(kBrowX) / sizeof(kBrowX[0]));
  BrowEdges e{kBrowLowerY[0], kBrowUpperY[0], 0.0f};
  const float x = std::clamp(ax, kBrowX[0], kBrowX[kKnots - 1]);
  for (int i = 0; i + 1 < kKnots; ++i)
    if (x <= kBrowX[i + 1]) {
      const float t = (x - kBrowX[i]) / (kBrowX[i + 1] - kBrowX[i]);
      e.lower = kBrowLowerY[i] + t * (kBrowLowerY[i + 1] - kBrowLowerY[i]);
      e.upper = kBrowUpperY[i] + t * (kBrowUpperY[i + 1] - kBrowUpperY[i]);
      break;
    }
  e.weight = smoothstep(13.0f, 16.5f, ax) * (1.0f - smoothstep(51.0f, 54.0f, ax));
  return e;
}

struct EyeRing {
  float blendToOuter;  ///< 0 = the lid margin's shape, 1 = the outer egg
  float lidRadiusMm;   ///< distance from the eyeball centre of the lid surface
  float toSurface;     ///< 0 = on the lid sphere, 1 = on the sculpted surface
};

constexpr EyeRing kEyeRings[] = {
    {0.0f, 12.35f, 0.0f}, {0.035f, 13.3f, 0.0f}, {0.1f, 13.9f, 0.0f},  {0.22f, 14.2f, 0.15f},
    {0.4f, 14.5f, 0.5f},  {0.62f, 15.0f, 0.85f}, {0.82f, 15.0f, 1.0f}, {1.0f, 15.0f, 1.0f},
};
static_assert(sizeof(kEyeRings) / sizeof(kEyeRings[0]) == kEyeRingCount);
/// Loops 4, 5 and 6 carry the brow: 4 along its lower edge, 6 along its upper, 5 down its
/// middle.
constexpr int kBrowLowerLoop = 4, kBrowMiddleLoop = 5, kBrowUpperLoop = 6;
/// The loop of the upper lid's crease, which tucks in under the orbit's skin fold.
constexpr int kLidCreaseLoop = 3;

/// The front-view point of loop k at angle ψ before the brow moves it: between the lid
/// margin's shape and the outer egg.
vec2 loopShape(int k, float psi) {
  const EyeRing& r = kEyeRings[k];
  return lidMargin(psi) * (1.0f - r.blendToOuter) + eyeOuter(psi) * r.blendToOuter;
}

/// Where the brow moves a brow loop (kBrowLowerLoop..kBrowUpperLoop) at angle ψ (on the
/// upper half, sin ψ > 0): its front-view height, how far it swells out along the
/// surface's normal, and how much it sits on the sculpted skin rather than the lid sphere.
struct BrowPlacement {
  float y, liftMm, toSurface;
};
BrowPlacement browPlacement(int k, float psi, float toSurface) {
  // Each loop's target (a little above the middle for loop 5, where the hairs stand
  // densest), clamped so that 4 < 5 < 6 < 7 stay in order and never cross loop 3.
  float y6 = 0.0f, y5 = 0.0f, y4 = 0.0f;
  float lift = 0.0f;
  for (int kk = kBrowUpperLoop; kk >= kBrowLowerLoop; --kk) {
    const vec2 q = loopShape(kk, psi);
    const BrowEdges e = browEdges(-q.x);
    const float w = e.weight * browArc(psi);
    const float target = kk == kBrowLowerLoop   ? e.lower
                         : kk == kBrowUpperLoop ? e.upper
                                                : 0.45f * e.lower + 0.55f * e.upper;
    float y = q.y + w * (target - q.y);
    const float bottom = lidMargin(psi).y * 0.78f + eyeOuter(psi).y * 0.22f + 0.5f;
    if (kk == kBrowUpperLoop) y = std::min(y, eyeOuter(psi).y - 0.9f);
    if (kk == kBrowMiddleLoop) y = std::min(y, y6 - 0.3f);
    if (kk == kBrowLowerLoop) y = std::min(y, y5 - 0.3f);
    y = std::max(y, bottom + 0.3f * static_cast<float>(kk - kBrowLowerLoop));
    (kk == kBrowUpperLoop ? y6 : kk == kBrowMiddleLoop ? y5 : y4) = y;
    if (kk == k) {
      // The volume swells in from the head (a bump at the loops' sharp turn there
      // creased the skin) and tapers off to the tail.
      lift = w * (k == kBrowMiddleLoop ? 1.0f : 0.3f) *
             (0.5f + 0.7f * (1.0f - smoothstep(20.0f, 50.0f, -q.x))) *
             smoothstep(15.0f, 23.0f, -q.x);
      // Lifted onto the brow, the loop sits on the brow's skin, not on the lid sphere
      // (left behind it, the lower loops folded the brow's head into a 113° crease).
      toSurface = std::max(toSurface, w);
    }
  }
  return {k == kBrowUpperLoop ? y6 : k == kBrowMiddleLoop ? y5 : y4, lift, toSurface};
}

/// The vertex of eye loop k at loop index m before the outer corner is rounded: on a
/// sphere round the eyeball (the lids) near the margin, blending onto the sculpted skin
/// outwards.
vec3 eyeRingPointOnLids(int k, int m) {
  const float psi = eyeLoopPsi(m);
  const EyeRing& r = kEyeRings[k];
  vec2 xy = loopShape(k, psi);
  float browLift = 0.0f;
  float toSurface = r.toSurface;
  if (k >= kBrowLowerLoop && k <= kBrowUpperLoop && std::sin(psi) > 0.0f) {
    const BrowPlacement b = browPlacement(k, psi, toSurface);
    xy.y = b.y;
    browLift = b.liftMm;
    toSurface = b.toSurface;
  }
  const vec2 d{xy.x - kRightEyeCentre.x, xy.y - kRightEyeCentre.y};
  const float rho2 = glm::dot(d, d);
  // The upper lid's crease.
  const float lidR =
      r.lidRadiusMm - (k == kLidCreaseLoop && std::sin(psi) > 0.2f ? 0.8f * std::sin(psi) : 0.0f);
  // On the lid sphere; beyond 0.95 of its radius (the corners) the lid keeps going
  // back round the eyeball's side, steeper at the outer corner.
  const float rho = std::sqrt(rho2), rho0 = 0.95f * lidR;
  // Only at the corners (weighted by |cos ψ|): above and below the eye a loop beyond
  // the sphere stays at the sphere's rim height instead of falling back against the
  // eyeball's side (that tore a patch under the lower lid).
  const float corner = smoothstep(0.75f, 0.95f, std::abs(std::cos(psi)));
  const float zRim = lidR * std::sqrt(1.0f - 0.95f * 0.95f);
  float z = rho > rho0 ? zRim : std::sqrt(std::max(lidR * lidR - rho2, 0.0f));
  if (rho > rho0) {
    const float slope = d.x < 0.0f ? 1.9f : 1.1f;  // lateral : medial
    z -= corner * slope * (rho - rho0);
  }
  // Loops 4 on that lie well beyond the lid sphere (over the brow's head, past the
  // corners) sit on the sculpted skin rather than between it and the sphere's wrap.
  if (k >= kBrowLowerLoop)
    toSurface = std::max(toSurface, smoothstep(lidR - 0.5f, lidR + 1.5f, rho));
  vec3 onLid{xy.x, xy.y, z};
  vec3 p = onLid;
  if (toSurface > 0.0f) {
    // The sculpt's front projection falls into the open orbit where it reaches past the
    // lids (down to z ≈ -4 under the eye): away from the corners the target never lies
    // behind the lid sphere.
    vec3 surface = projectFront(xy.x, xy.y);
    surface.z = std::max(surface.z, (1.0f - corner) * z + corner * surface.z);
    p = onLid * (1.0f - toSurface) + surface * toSurface;
  }
  if (browLift > 0.0f) p += browLift * glm::normalize(fieldGradient(p));
  // Never inside the eyeball (with a margin for the lids' thickness).
  const float minR = k == 0 ? 12.3f : 12.9f;
  const vec3 fromEye = p - kRightEyeCentre;
  if (glm::length(fromEye) < minR) p = kRightEyeCentre + glm::normalize(fromEye) * minR;
  return p;
}

/// How much of the lateral canthus's rounding applies at loop angle ψ: 1 at the outer
/// corner, fading out along both lids within ~7 mm of it.
float lateralCanthus(float psi) {
  return smoothstep(0.75f, 0.98f, -std::cos(psi));
}

/// How much of the upper lid's crease is smoothed away at loop angle ψ: none over the
/// middle of the lid, all of it as the crease runs out towards the outer corner.
float creaseRunOut(float psi) {
  return std::sin(psi) > 0.0f ? smoothstep(0.3f, 0.9f, -std::cos(psi)) : 0.0f;
}

/// The height (z) at p of the straight line from a to b, by front-view distance from a.
float zOnLine(const vec3& p, const vec3& a, const vec3& b) {
  const auto front = [](const vec3& v) { return vec2(v.x, v.y); };
  const float span = std::max(glm::length(front(b) - front(a)), 1e-3f);
  const float t = std::clamp(glm::length(front(p) - front(a)) / span, 0.0f, 1.0f);
  return a.z + t * (b.z - a.z);
}

/// The vertex of eye loop k at loop index m. At the outer corner the lids meet in a soft
/// lateral canthus that fades into the temple: loops 1-3 there fall back from the margin
/// to loop 4 in a straight line, instead of standing on the lid sphere's larger radii in
/// front of the margin (a 1.2 mm ridge behind the corner that folded neighbouring
/// triangles by up to 74 degrees, a notch in three-quarter view). The upper lid's crease
/// runs out before the corner rather than ending in a 4 mm deep valley beside it.
vec3 eyeRingPoint(int k, int m) {
  vec3 p = eyeRingPointOnLids(k, m);
  if (k < 1 || k > kLidCreaseLoop) return p;
  const float psi = eyeLoopPsi(m);
  const float corner = lateralCanthus(psi), runOut = creaseRunOut(psi);
  if (corner <= 0.0f && runOut <= 0.0f) return p;
  const vec3 margin = eyeRingPointOnLids(0, m), beyond = eyeRingPointOnLids(kLidCreaseLoop + 1, m);
  p.z += corner * (zOnLine(p, margin, beyond) - p.z);
  if (k == kLidCreaseLoop && runOut > 0.0f) {
    vec3 lid = eyeRingPointOnLids(kLidCreaseLoop - 1, m);
    lid.z += corner * (zOnLine(lid, margin, beyond) - lid.z);
    p.z += runOut * (std::max(zOnLine(p, lid, beyond), p.z) - p.z);
  }
  return p;
}

/// The cup's radius round the eyeball centre: just outside the eyeball.
constexpr float kCupRadiusMm = 12.3f;

/// The cup: from the lid margin back round the eyeball (conjunctiva).
std::vector<Ring> addCup(HalfMesh& h, const Ring& margin) {
  std::vector<Ring> cup(kCupRings, Ring(kEyeLoop));
  for (int k = 0; k < kCupRings; ++k)
    for (int m = 0; m < kEyeLoop; ++m) {
      const vec3 d0 = glm::normalize(h.pos[margin[m]] - kRightEyeCentre);
      const float polar = std::acos(std::clamp(d0.z, -1.0f, 1.0f)) + (k == 0 ? 0.3f : 0.9f);
      const float az = std::atan2(d0.y, d0.x);
      const float sp = std::sin(std::min(polar, 2.8f));
      const vec3 d{sp * std::cos(az), sp * std::sin(az), std::cos(std::min(polar, 2.8f))};
      cup[static_cast<std::size_t>(k)][m] =
          h.add(kRightEyeCentre + kCupRadiusMm * d, false, Part::kEyeCup);
    }
  return cup;
}

/// The material of the strip between eye loops k and k + 1 from index m to m + 1, whose
/// corners are a b c d: the upper lid's margin carries the lashes (a dark line along it),
/// and the brow is the upper arcs of the strips between the 5th and 7th loops, only where
/// the brow moved both ends of the strip onto its edges. Otherwise plain skin.
Material lidStripMaterial(const HalfMesh& h, int k, int m, std::uint32_t a, std::uint32_t b,
                          std::uint32_t c, std::uint32_t d) {
  if (k == 0 && upperLash(m)) return Material::kBrow;
  const vec3 qc = 0.25f * (h.pos[a] + h.pos[b] + h.pos[c] + h.pos[d]);
  const BrowEdges e = browEdges(std::abs(qc.x));
  const float arc = std::min(browArc(eyeLoopPsi(m)), browArc(eyeLoopPsi(m + 1)));
  const bool brow = (k == kBrowLowerLoop || k == kBrowMiddleLoop) && qc.y > 7.0f &&
                    e.weight * arc > 0.5f && e.upper - e.lower > 1.0f;
  return brow ? Material::kBrow : Material::kSkin;
}

}  // namespace

EyeRings buildEye(HalfMesh& h, face::Lids& lids) {
  EyeRings eye;
  eye.rings.assign(kEyeRingCount, Ring(kEyeLoop));
  for (int k = 0; k < kEyeRingCount; ++k)
    for (int m = 0; m < kEyeLoop; ++m)
      eye.rings[static_cast<std::size_t>(k)][m] = h.add(eyeRingPoint(k, m), false, Part::kSkin);
  eye.cup = addCup(h, eye.rings[0]);
  const std::uint32_t cupPole =
      h.add(kRightEyeCentre + vec3(0.0f, 0.0f, -kCupRadiusMm), false, Part::kEyeCup);
  lids = lidWeights(h, eye);

  // Strips between consecutive loops from the cup's pole out: the cup's deep fold, the
  // conjunctiva up to the lid margin, then the loops over the lids and the brow.
  for (int m = 0; m < kEyeLoop; ++m)
    h.tri(cupPole, eye.cup[1][m], eye.cup[1][(m + 1) % kEyeLoop], Material::kCavity);
  std::vector<const Ring*> chain{&eye.cup[1], &eye.cup[0]};
  for (const Ring& r : eye.rings) chain.push_back(&r);
  for (std::size_t c = 0; c + 1 < chain.size(); ++c)
    for (int m = 0; m < kEyeLoop; ++m) {
      const int m1 = (m + 1) % kEyeLoop;
      const std::uint32_t a = (*chain[c])[m], b = (*chain[c + 1])[m];
      const std::uint32_t cc = (*chain[c + 1])[m1], d = (*chain[c])[m1];
      if (c < 2) {
        // The conjunctiva and its fold deep behind the lids, and the caruncle: pink, so
        // that the gap between lid and eyeball never shows a dark ring.
        h.quad(a, b, cc, d, Material::kLips);
        continue;
      }
      const Material mat = lidStripMaterial(h, static_cast<int>(c) - 2, m, a, b, cc, d);
      if (mat == Material::kSkin)
        skinQuad(h, a, b, cc, d);
      else
        h.quad(a, b, cc, d, mat);
    }
  return eye;
}

std::vector<vec2> eyeOutline(const HalfMesh& h, const EyeRings& eye) {
  std::vector<vec2> poly;
  for (int m = 0; m < kEyeLoop; ++m) {
    const vec3& p = h.pos[eye.outer()[m]];
    poly.emplace_back(p.x, p.y);
  }
  return poly;
}

}  // namespace faceanim::facegen
