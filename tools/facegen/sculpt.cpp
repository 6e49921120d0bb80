#include "sculpt.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace faceanim::facegen {
namespace {

using glm::vec3;

// Signed-distance style primitives (approximate distances are enough: the mesher only
// needs the zero set and a field that grows roughly like a distance near it).

/// Ellipsoid (Quilez' bound: k0·(k0 − 1)/k1), exact on the surface.
float ellipsoid(const vec3& p, const vec3& c, const vec3& r) {
  const vec3 q = p - c;
  const float k0 = glm::length(q / r);
  const float k1 = glm::length(q / (r * r));
  if (k1 < 1e-6f) return -std::min(r.x, std::min(r.y, r.z));
  return k0 * (k0 - 1.0f) / k1;
}

/// A capsule whose radius goes linearly from ra at a to rb at b.
float cone(const vec3& p, const vec3& a, const vec3& b, float ra, float rb) {
  const vec3 ab = b - a;
  const float h = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
  return glm::length(p - a - h * ab) - (ra + (rb - ra) * h);
}

/// Polynomial smooth minimum (union) with blend width k.
float smin(float a, float b, float k) {
  const float h = std::max(k - std::abs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}
/// Smooth subtraction of b from a.
float ssub(float a, float b, float k) { return -smin(-a, b, k); }

float gauss(float x, float sigma) { return std::exp(-(x * x) / (2.0f * sigma * sigma)); }

/// Mirror-symmetric: everything is built for x ≥ 0 and evaluated at |x|.
vec3 sym(const vec3& p) { return {std::abs(p.x), p.y, p.z}; }

/// Distance from the 2-D point p to the segment ab, signed by the side (positive to the
/// left of a→b), and the position t ∈ [0, 1] along it.
float segmentSide(const glm::vec2& p, const glm::vec2& a, const glm::vec2& b, float& t) {
  const glm::vec2 ab = b - a;
  t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
  const glm::vec2 d = p - (a + t * ab);
  const float cross = ab.x * (p - a).y - ab.y * (p - a).x;
  return cross >= 0.0f ? glm::length(d) : -glm::length(d);
}

// --- the neck and shoulders -----------------------------------------------------------

/// The neck, leaning forward: its centre moves back ~21 mm per 100 mm down, so that the
/// throat runs from under the chin (z ≈ −38) down and back to the sternal notch
/// (z ≈ −54) and the nape from under the skull down and back to the shoulders. The
/// sternocleidomastoids run from behind the ears to the sternum, the trapezius from the
/// nape out to the shoulders; the chest and shoulders are cut flat at the portrait
/// frame's bottom (kBustCutY). q is on the x ≥ 0 side.
float neckField(const vec3& q) {
  const float zc = neckAxisZ(q.y);
  // Slimmer under the jaw (the submandibular hollow), so that the mandible's border
  // stands out over it; fuller towards the base.
  const float base = smoothstep(-200.0f, -110.0f, q.y);
  const glm::vec2 r{52.0f - 8.0f * base, 54.0f - 4.0f * base};
  const glm::vec2 nq{q.x / r.x, (q.z - zc) / r.y};
  float neck = (glm::length(nq) - 1.0f) * std::min(r.x, r.y);
  neck = std::max(neck, q.y + 20.0f);
  // Sternocleidomastoid: mastoid → side of the neck → the sternum's head.
  // Broad and low: the grid of the neck is coarse, so only its planes are shown.
  float scm = cone(q, {56.0f, -38.0f, -102.0f}, {36.0f, -128.0f, -72.0f}, 13.0f, 13.0f);
  scm = smin(scm, cone(q, {36.0f, -128.0f, -72.0f}, {14.0f, -208.0f, -66.0f}, 13.0f, 12.0f), 10.0f);
  neck = smin(neck, scm, 20.0f);
  // Trapezius: from the nape down and out to the shoulder.
  neck = smin(neck, cone(q, {22.0f, -150.0f, -124.0f}, {155.0f, -245.0f, -108.0f}, 9.0f, 21.0f), 24.0f);
  // Upper chest and shoulders (deltoid caps).
  float bust = ellipsoid(q, {0.0f, -295.0f, -100.0f}, {165.0f, 75.0f, 82.0f});
  bust = smin(bust, ellipsoid(q, {160.0f, -262.0f, -102.0f}, {38.0f, 42.0f, 46.0f}), 20.0f);
  neck = smin(neck, bust, 30.0f);
  return std::max(neck, -(q.y - kBustCutY));
}

// --- the lips (offsets in mm, added in front of the muzzle) ---------------------------

/// How far the lips' meeting point at each corner is set back (the commissure's pit).
constexpr float kCommissureDepthMm = 3.0f;

/// 1 across the mouth, 0 at and beyond the corners.
float mouthTaper(float x, float power) {
  const float t = std::abs(x) / (kMouthHalfWidth + 0.5f);
  return t >= 1.0f ? 0.0f : std::pow(1.0f - t * t, power);
}

}  // namespace

float lipOffset(float x, float y) {
  const float dy = y - lipLineY(x);
  // The vermilion stands proud most at the middle of each lip and little at the corners
  // (a graded protrusion, not a pillow of one thickness); across its height it rises from
  // the lip line to a crest ~40 % of the way up, eases back towards the border, and
  // drops over the border. The corners (commissures) are pits where the lips meet: set
  // back kCommissureDepthMm at the corner itself, on both lips so that their ends tuck
  // into it, with the skin beyond standing up round it (the modiolus). The pit is small
  // (σ 1.8 mm), so that the muscles' insertions 3 mm above and below the corner stay
  // nearly where they were (a taller one let SADNESS fold the skin under the corner).
  const float ax = std::abs(x);
  const float commissure =
      -kCommissureDepthMm * gauss(ax - kMouthHalfWidth - 0.5f, 1.8f) * gauss(dy, 1.8f) +
      0.5f * gauss(ax - kMouthHalfWidth - 5.0f, 2.5f) * gauss(dy, 5.0f);
  if (dy >= 0.0f) {
    const float hb = upperVermilionHeight(x);
    const float grade = mouthTaper(x, 0.9f);
    const float rise = 0.55f + 0.45f * smoothstep(-0.5f, 0.4f * hb, dy);
    const float ease = 1.0f - 0.3f * smoothstep(0.4f * hb, hb, dy);
    const float drop = 1.0f - smoothstep(hb - 1.2f, hb + 1.6f, dy);
    const float vermilion = 2.4f * grade * rise * ease * drop;
    // The tubercle: a small bead on the upper lip's middle, below the bow's dip.
    const float tubercle = 0.4f * gauss(x, 3.2f) * gauss(dy - 0.3f * hb, 1.6f);
    const float roll = 0.45f * mouthTaper(x, 0.6f) * gauss(dy - hb, 0.8f);
    // The upper lip's skin (philtrum) stands a little in front of the muzzle and slopes
    // back to the nose; the philtral columns run from the bow's peaks to the columella.
    const float skinFade = (1.0f - smoothstep(hb, hb + 15.0f, dy)) * smoothstep(hb - 2.0f, hb, dy);
    const float skin = 1.4f * mouthTaper(x * 0.8f, 1.0f) * skinFade;
    const float up = std::clamp((dy - hb) / 14.0f, 0.0f, 1.0f);
    // (Wide enough for the mouth loops' ~3.5 mm spacing to carry them.)
    const float colX = 5.0f - 1.6f * up;
    const float columns = 1.0f * skinFade * (gauss(std::abs(x) - colX, 1.7f)) -
                          0.35f * skinFade * gauss(x, 1.9f);
    return vermilion + tubercle + roll + skin + columns + commissure;
  }
  const float hb = lowerVermilionHeight(x);
  // The lower lip fuller in its middle third.
  const float grade = mouthTaper(x, 0.9f) * (0.9f + 0.12f * gauss(x, 7.0f));
  const float d = -dy;
  const float rise = 0.55f + 0.45f * smoothstep(-0.5f, 0.45f * hb, d);
  const float ease = 1.0f - 0.3f * smoothstep(0.45f * hb, hb, d);
  const float drop = 1.0f - smoothstep(hb - 2.5f, hb + 2.0f, d);
  const float vermilion = 2.75f * grade * rise * ease * drop;
  // The labiomental fold under the lower lip, then the chin.
  const float fold = -1.8f * mouthTaper(x * 0.75f, 1.0f) * gauss(d - hb - 4.5f, 3.0f);
  return vermilion + fold + commissure;
}

namespace {

// --- the nose ------------------------------------------------------------------------

constexpr vec3 kAlaCentre{11.8f, -38.5f, 18.5f};
constexpr vec3 kAlaRadii{5.8f, 5.6f, 7.5f};

float noseField(const vec3& p) {
  const vec3 q = sym(p);
  // Dorsum from the nasion down to the tip lobule; the tip sits ~36 mm in front of the
  // eye centres (nose protrusion subnasale–pronasale ~19 mm).
  float d = cone(q, {0.0f, 7.0f, 11.0f}, {0.0f, -33.0f, 27.5f}, 5.0f, 8.0f);
  // Tip lobule, a little wider than the dorsum.
  d = smin(d, ellipsoid(q, {0.0f, -35.5f, 27.5f}, {8.5f, 7.0f, 8.5f}), 4.0f);
  // Alae (wings): alar width 2 × 17.5 = 35; blended into the tip about as widely as the
  // tip into the dorsum, so that the groove between the wing and the tip is a rounded
  // valley (a 2.5 mm blend folded the mesh there by 95°, a dark dot in the front view).
  d = smin(d, ellipsoid(q, kAlaCentre, kAlaRadii), 6.0f);
  // Columella down to the subnasale.
  d = smin(d, cone(q, {0.0f, -38.0f, 28.0f}, {0.0f, -42.0f, 18.0f}, 3.4f, 3.0f), 3.0f);
  return d;
}

}  // namespace

float smoothstep(float e0, float e1, float x) {
  // A step where the edges meet (a lip's height is 0 beyond the corner), not 0 / 0.
  if (e1 == e0) return x < e0 ? 0.0f : 1.0f;
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

float lipLineY(float x) {
  const float t = std::min(std::abs(x) / kMouthHalfWidth, 1.4f);
  return kStomionY + 0.9f * t * t;
}

/// The vermilion's fall-off towards the corner: full across the middle, tapering late
/// and quickly, (1 − t⁴)^0.7 with t = |x| / (half-width + 0.5): 0.72 at 80 % of the
/// half-width and 0.52 at 90 % (an ellipse's (1 − t²)^0.55 is 0.57 and 0.43 there),
/// ~0.15 at the corner, so that the lips end blunt, not in a point.
float vermilionTaper(float x) {
  const float t = std::min(std::abs(x) / (kMouthHalfWidth + 0.5f), 1.0f);
  const float t2 = t * t;
  return std::pow(1.0f - t2 * t2, 0.7f);
}

float upperVermilionHeight(float x) {
  const float ax = std::abs(x);
  // Cupid's bow: peaks at x = ±5 mm, a dip on the midline.
  const float bow = kUpperVermilion + 1.3f * gauss(ax - 5.0f, 2.2f) - 0.9f * gauss(ax, 1.8f);
  return bow * vermilionTaper(x);
}

float lowerVermilionHeight(float x) {
  // Fuller in the middle third.
  const float full = 0.93f + 0.1f * gauss(x, 7.0f);
  return kLowerVermilion * full * vermilionTaper(x);
}

float headAzimuth(const vec3& p) { return std::atan2(p.x, p.z - kHeadAxisZ); }

float hairlineY(float azimuthRad) {
  // Through the knots of landmarks.h in |azimuth|, with a gentle waviness (±0.7 mm, a
  // few cm long) so that it is not drawn with a ruler.
  constexpr int kN = static_cast<int>(sizeof(kHairlineY) / sizeof(kHairlineY[0]));
  const float a = std::abs(azimuthRad);
  const float wave = 0.7f * std::sin(9.0f * a + 0.6f) * (1.0f - smoothstep(1.1f, 1.3f, a));
  for (int i = 0; i + 1 < kN; ++i) {
    if (a <= kHairlineAzimuthRad[i + 1]) {
      // Smooth between the knots (a cosine ease) so that the line has no corners.
      const float t = (a - kHairlineAzimuthRad[i]) / (kHairlineAzimuthRad[i + 1] - kHairlineAzimuthRad[i]);
      const float e = 0.5f - 0.5f * std::cos(kPi * t);
      const float lin = i >= 5 && i <= 7 ? t : e;  // the sideburn's edges stay straight
      return kHairlineY[i] + lin * (kHairlineY[i + 1] - kHairlineY[i]) + wave;
    }
  }
  return kHairlineY[kN - 1];
}

float headField(const vec3& p) {
  const vec3 q = sym(p);
  // Cranium: head length glabella–opisthocranion ~195, breadth ~155, vertex ~120 above the eyes.
  float d = ellipsoid(q, {0.0f, 30.0f, -73.0f}, {76.0f, 90.0f, 97.0f});
  // A fuller, more upright forehead.
  d = smin(d, ellipsoid(q, {0.0f, 46.0f, -34.0f}, {56.0f, 46.0f, 50.0f}), 14.0f);
  // Midface (maxilla) and cheekbones: bizygomatic width ~136.
  d = smin(d, ellipsoid(q, {0.0f, -27.0f, -34.0f}, {60.0f, 46.0f, 50.0f}), 14.0f);
  d = smin(d, ellipsoid(q, {45.0f, -16.0f, -15.0f}, {21.0f, 13.0f, 16.0f}), 18.0f);
  // Zygomatic arch from the cheekbone back to the ear: the face's widest line (zygion).
  d = smin(d, cone(q, {49.0f, -13.0f, -22.0f}, {60.0f, -11.0f, -64.0f}, 6.0f, 6.0f), 12.0f);
  // The lower face's soft tissue over the mandible and the molars, broad in front (the
  // dental arch is ~60 mm across the molars), so that the face does not taper to a wedge.
  d = smin(d, ellipsoid(q, {0.0f, -70.0f, -43.0f}, {54.0f, 36.0f, 50.0f}), 20.0f);
  // Masseter: the flat, full side of the jaw from the arch down to the angle.
  d = smin(d, ellipsoid(q, {45.0f, -50.0f, -50.0f}, {10.0f, 34.0f, 22.0f}), 16.0f);
  // Its outer face, wide under the arch and narrowing to the angle, so that the side of
  // the face runs on from the cheekbone instead of sinking behind it.
  d = smin(d, cone(q, {53.0f, -24.0f, -50.0f}, {45.0f, -72.0f, -56.0f}, 8.0f, 6.0f), 14.0f);
  // The masseter's front half under the arch, where it meets the cheek's fullness below:
  // without it a groove ran down between the cheekbone, the cheek and the masseter's outer
  // face to the jaw (a fold in three-quarter view).
  d = smin(d, ellipsoid(q, {50.0f, -32.0f, -36.0f}, {12.0f, 24.0f, 16.0f}), 16.0f);
  // The parotid gland over the ramus's back edge, in front of and below the ear: it fills
  // the hollow between the ramus and the mastoid's sternocleidomastoid (whose half-hidden
  // sky the ambient occlusion showed as a dark, speckled patch in profile).
  d = smin(d, ellipsoid(q, {55.0f, -46.0f, -80.0f}, {8.0f, 28.0f, 22.0f}), 12.0f);
  // The cheek's fullness between the cheekbone and the jaw (buccal fat over the buccinator).
  d = smin(d, ellipsoid(q, {39.0f, -36.0f, -20.0f}, {20.0f, 22.0f, 21.0f}), 18.0f);
  // Cheek fat pads beside the mouth.
  d = smin(d, ellipsoid(q, {33.0f, -47.0f, -8.0f}, {19.0f, 18.0f, 15.0f}), 16.0f);
  // The muzzle over the dental arches.
  d = smin(d, ellipsoid(q, {0.0f, -65.0f, -13.0f}, {31.0f, 25.0f, 33.0f}), 16.0f);
  // Mandible: chin (menton at y −115), body to the angle (gonion–gonion ~107), ramus.
  float jaw = ellipsoid(q, {0.0f, -97.0f, -3.0f}, {21.0f, 18.0f, 18.0f});
  jaw = smin(jaw, cone(q, {10.0f, -103.0f, -2.0f}, {42.0f, -90.0f, -60.0f}, 9.0f, 8.0f), 10.0f);
  jaw = smin(jaw, cone(q, {42.0f, -90.0f, -60.0f}, {46.0f, -35.0f, -68.0f}, 8.0f, 9.0f), 8.0f);
  // The floor of the mouth under the chin (submental plane), level from the chin back to
  // the throat, so that the jaw line and the under-chin read from the front.
  jaw = smin(jaw, ellipsoid(q, {0.0f, -109.0f, -42.0f}, {36.0f, 12.0f, 40.0f}), 14.0f);
  d = smin(d, jaw, 16.0f);
  // Brow ridge over the eyes.
  d = smin(d, cone(q, {0.0f, 17.0f, 17.5f}, {21.0f, 17.5f, 14.0f}, 6.5f, 6.0f), 8.0f);
  d = smin(d, cone(q, {21.0f, 17.5f, 14.0f}, {44.0f, 15.0f, 1.5f}, 6.0f, 5.5f), 8.0f);
  // Neck and shoulders, blended into the skull with a smaller width than the jaw so that
  // the jaw line and the under-chin stay crisp.
  d = smin(d, neckField(q), 10.0f);
  // The ears are shells of their own (ear.cpp), sunk into the side of the head.
  // Eye sockets: the orbits recede around the eyeballs; the lids are shaped separately.
  d = ssub(d, ellipsoid(q, {kEyeX, 0.5f, 3.5f}, {16.5f, 12.5f, 11.0f}), 5.0f);
  // The nose, blended into the face widely enough that the wing rounds into the cheek
  // and the nostril sill into the upper lip (a 5 mm blend folded the mesh along the sill
  // by 79°, a 7 mm one by 69°).
  d = smin(d, noseField(p), 8.0f);
  // Nostrils: hollows ~2 mm deep in the nose's underside either side of the columella,
  // set back under the tip lobule so that the front view does not see into them (the
  // mesher lines them with a dark lens, nostril.cpp). The alar crease round each wing is
  // the wing's own blend: the ~2.4 mm cells over the nose's underside (grid.cpp) cannot
  // carry a narrower groove, whose samples folded the mesh behind the wing by over 85°,
  // past the subdivision's crease angle, into a jagged edge.
  d = ssub(d, ellipsoid(q, {7.0f, -43.6f, 21.0f}, {2.6f, 2.4f, 4.0f}), 1.5f);

  // Offsets (positive = the surface moves out), only on the front of the face.
  const float front = smoothstep(-15.0f, 5.0f, p.z);
  float out = 0.0f;
  if (front > 0.0f) {
    out += lipOffset(p.x, p.y);
    // Nasolabial folds: the cheek above the fold stands out, with a crease along it.
    float t = 0.0f;
    const float s = segmentSide({q.x, q.y}, {16.5f, -43.0f}, {33.0f, -80.0f}, t);
    // s > 0: towards the cheek (left of a→b going down and out is the lateral side).
    const float along = smoothstep(0.0f, 0.15f, t) * (1.0f - smoothstep(0.75f, 1.0f, t));
    out += along * (1.6f * smoothstep(-1.0f, 5.0f, s) * std::exp(-std::max(s - 5.0f, 0.0f) / 14.0f) -
                    0.6f * gauss(s, 1.4f));
    // Chin boss.
    out += 1.5f * gauss(q.x, 9.0f) * gauss(q.y + 101.0f, 6.0f);
    // Infraorbital hollow: the lower lid meets the cheek.
    out -= 0.5f * gauss(q.x - 32.0f, 9.0f) * gauss(q.y + 15.0f, 3.5f);
    out *= front;
  }
  // Hair: short adult male hair, thin at its edge and growing over ~15 mm behind it
  // (no step at the hairline), ~4.5 mm on the sides and the nape, ~9 mm over the crown
  // and the top of the forehead, where it is longest and stands up.
  const float hairY = hairlineY(headAzimuth(p));
  const float crown = smoothstep(45.0f, 105.0f, p.y);
  out += (4.5f + 4.5f * crown) * smoothstep(hairY - 1.5f, hairY + 15.0f, p.y);
  return d - out;
}

vec3 fieldGradient(const vec3& p) {
  const float h = 0.05f;
  return {headField(p + vec3(h, 0, 0)) - headField(p - vec3(h, 0, 0)),
          headField(p + vec3(0, h, 0)) - headField(p - vec3(0, h, 0)),
          headField(p + vec3(0, 0, h)) - headField(p - vec3(0, 0, h))};
}

vec3 castInward(const vec3& origin, const vec3& dir, float maxT) {
  const float step = 1.0f;
  float t = maxT;
  float prev = headField(origin + t * dir);
  while (t > 0.0f) {
    const float tn = t - step;
    const float f = headField(origin + tn * dir);
    if (f < 0.0f && prev >= 0.0f) {
      float lo = tn, hi = t;  // f(lo) < 0 ≤ f(hi)
      for (int i = 0; i < 30; ++i) {
        const float mid = 0.5f * (lo + hi);
        (headField(origin + mid * dir) < 0.0f ? lo : hi) = mid;
      }
      return origin + 0.5f * (lo + hi) * dir;
    }
    prev = f;
    t = tn;
  }
  return origin;
}

vec3 castOutward(const vec3& origin, const vec3& dir, float maxT) {
  const float step = 1.0f;
  for (float t = 0.0f; t < maxT; t += step) {
    if (headField(origin + (t + step) * dir) >= 0.0f) {
      float lo = t, hi = t + step;  // f(lo) < 0 ≤ f(hi)
      for (int i = 0; i < 30; ++i) {
        const float mid = 0.5f * (lo + hi);
        (headField(origin + mid * dir) < 0.0f ? lo : hi) = mid;
      }
      return origin + 0.5f * (lo + hi) * dir;
    }
  }
  return origin + maxT * dir;
}

vec3 projectFront(float x, float y) { return castInward({x, y, -40.0f}, {0.0f, 0.0f, 1.0f}, 120.0f); }

}  // namespace faceanim::facegen
