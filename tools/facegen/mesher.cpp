// The skin of the default head: a (azimuth, elevation) grid cast from a point inside
// the head onto the implicit surface of sculpt.cpp, with concentric edge loops around
// the mouth and each eye stitched into holes cut in the grid. The neck's and shoulders'
// rows are cast horizontally from the neck's axis instead (they are not star-shaped
// from the head's point), and each ear is a closed shell of its own sunk into the side
// of the head. Only the face's right half (x ≤ 0) and the midline are built; the left
// half is its exact mirror image.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "facegen.h"
#include "sculpt.h"

namespace faceanim::facegen {
namespace {

using face::Material;
using glm::uvec3;
using glm::vec2;
using glm::vec3;

constexpr float kPi = 3.14159265358979f;

enum class Part : std::uint8_t { kSkin, kLipInner, kCavity, kTongue, kEyeCup, kEar };

/// The right half of the skin: vertices with x ≤ 0 (midline ones flagged) and the
/// triangles among them.
struct HalfMesh {
  std::vector<vec3> pos;
  std::vector<std::uint8_t> midline;
  std::vector<std::int8_t> lipSide;  ///< +1 upper lip set, −1 lower lip set, 0 neither
  std::vector<Part> part;
  std::vector<float> cavityWeight;   ///< jaw weight of cavity vertices (−1: computed)
  std::vector<float> lipScale;       ///< the lips' inner rings are narrower: x / lipScale is on the lip line
  std::vector<float> upperLid;       ///< share of the upper lid's turn (face::Lids)
  std::vector<float> lowerLid;       ///< share of the lower lid's turn
  std::vector<uvec3> tris;
  std::vector<Material> mats;

  std::uint32_t add(vec3 p, bool mid, Part pt, int side = 0, float cw = -1.0f) {
    if (mid) p.x = 0.0f;
    if (p.x > 0.0f) p.x = 0.0f;  // never cross the midline
    pos.push_back(p);
    midline.push_back(mid ? 1 : 0);
    lipSide.push_back(static_cast<std::int8_t>(side));
    part.push_back(pt);
    cavityWeight.push_back(cw);
    lipScale.push_back(1.0f);
    upperLid.push_back(0.0f);
    lowerLid.push_back(0.0f);
    return static_cast<std::uint32_t>(pos.size() - 1);
  }
  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c, Material m) {
    if (a == b || b == c || a == c) return;
    tris.emplace_back(a, b, c);
    mats.push_back(m);
  }
};

/// The material of a skin triangle from where it is: hair above the hairline, brow,
/// plain skin. (The nostrils are dark ovals of their own, see addNostril.)
Material skinMaterial(const vec3& c, const vec3& /*n*/) {
  if (c.y > hairlineY(headAzimuth(c))) return Material::kHair;
  if (c.z > -5.0f && inBrow(c.x, c.y)) return Material::kBrow;
  return Material::kSkin;
}

vec3 triNormal(const HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  return glm::cross(h.pos[b] - h.pos[a], h.pos[c] - h.pos[a]);
}

float aboveHairline(const vec3& p) { return p.y - hairlineY(headAzimuth(p)); }

/// A skin triangle with its material from where it lies (hair, nostril, skin; brow
/// only when `brows` — the eye loops draw the brows themselves).
void skinTri(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c, bool brows = false) {
  const vec3 centroid = (h.pos[a] + h.pos[b] + h.pos[c]) / 3.0f;
  vec3 n = triNormal(h, a, b, c);
  const float len = glm::length(n);
  if (len > 0.0f) n /= len;
  // Hair where all three corners are on or above the hairline (grid vertices next to
  // it are moved onto it), so that its edge follows mesh edges.
  constexpr float kOnLine = -0.05f;
  if (aboveHairline(h.pos[a]) >= kOnLine && aboveHairline(h.pos[b]) >= kOnLine &&
      aboveHairline(h.pos[c]) >= kOnLine) {
    h.tri(a, b, c, Material::kHair);
    return;
  }
  Material m = skinMaterial(centroid, n);
  if (m == Material::kHair) m = Material::kSkin;
  // Brow where the centroid and at least two corners are in it (no slivers).
  int inBrowCorners = 0;
  for (std::uint32_t v : {a, b, c}) inBrowCorners += h.pos[v].z > -5.0f && inBrow(h.pos[v].x, h.pos[v].y);
  if (m == Material::kBrow && (inBrowCorners < 2 || !brows)) m = Material::kSkin;
  if (brows && m == Material::kSkin && inBrowCorners == 3) m = Material::kBrow;
  h.tri(a, b, c, m);
}

bool pointInPolygon(const vec2& p, const std::vector<vec2>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const vec2 &a = poly[i], &b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

float distToPolygon(const vec2& p, const std::vector<vec2>& poly) {
  float best = 1e9f;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const vec2 ab = poly[i] - poly[j];
    const float t = std::clamp(glm::dot(p - poly[j], ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    best = std::min(best, glm::length(p - poly[j] - t * ab));
  }
  return best;
}

/// Stitches the open chain `inner` to the open chain `outer` (both running the same
/// way round a hole, counter-clockwise seen from outside, and starting and ending
/// together) with triangles, advancing along whichever chain is behind in angle
/// around `centre`.
void zipper(HalfMesh& h, const std::vector<std::uint32_t>& inner,
            const std::vector<std::uint32_t>& outer, const vec2& centre) {
  auto angles = [&](const std::vector<std::uint32_t>& chain) {
    std::vector<float> a;
    float prev = 0.0f;
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const vec3& p = h.pos[chain[i]];
      float ang = std::atan2(p.y - centre.y, p.x - centre.x);
      if (i > 0) {
        while (ang < prev - kPi) ang += 2.0f * kPi;
        while (ang > prev + kPi) ang -= 2.0f * kPi;
      }
      a.push_back(ang);
      prev = ang;
    }
    return a;
  };
  std::vector<float> ai = angles(inner), ao = angles(outer);
  // Normalise both to [0, 1] so that they start and end together.
  auto norm = [](std::vector<float>& a) {
    const float a0 = a.front(), a1 = a.back();
    for (float& x : a) x = (x - a0) / (a1 - a0);
  };
  norm(ai);
  norm(ao);
  // Counter-clockwise seen from outside: the normal agrees with the field's gradient.
  auto ccw = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const vec3 n = glm::cross(h.pos[b] - h.pos[a], h.pos[c] - h.pos[a]);
    return glm::dot(n, fieldGradient((h.pos[a] + h.pos[b] + h.pos[c]) / 3.0f)) > 0.0f;
  };
  std::size_t i = 0, j = 0;
  while (i + 1 < inner.size() || j + 1 < outer.size()) {
    bool advanceInner =
        j + 1 >= outer.size() || (i + 1 < inner.size() && ai[i + 1] < ao[j + 1]);
    // Prefer the other choice when the angle rule's triangle would fold over.
    if (advanceInner && j + 1 < outer.size() && !ccw(inner[i], outer[j], inner[i + 1]) &&
        ccw(inner[i], outer[j], outer[j + 1]))
      advanceInner = false;
    else if (!advanceInner && i + 1 < inner.size() && !ccw(inner[i], outer[j], outer[j + 1]) &&
             ccw(inner[i], outer[j], inner[i + 1]))
      advanceInner = true;
    if (advanceInner) {
      skinTri(h, inner[i], outer[j], inner[i + 1]);
      ++i;
    } else {
      skinTri(h, inner[i], outer[j], outer[j + 1]);
      ++j;
    }
  }
}

/// Evens out the seam between an eye's outer loop and the grid round its hole: the
/// hole's cells are whole grid cells, so the zipper's triangles are long slivers and
/// fans where the loop runs diagonally across the grid, and the vertex normals there
/// are tilted by them (flat bright patches on the cheek beside and below the outer
/// corner). The grid's vertices on the hole's edge and two rows of their grid
/// neighbours slide over the sculpted surface towards the mean of their neighbours
/// (Laplacian smoothing, each step pulled back onto the surface along the field's
/// gradient); the eye's loops themselves stay where they are.
void relaxEyeSeam(HalfMesh& h, const std::vector<std::uint32_t>& holeEdge, std::size_t firstZipTri,
                  const std::vector<std::uint8_t>& onHairline) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> nbrs;
  auto link = [&](std::uint32_t a, std::uint32_t b) {
    auto& na = nbrs[a];
    if (std::find(na.begin(), na.end(), b) == na.end()) na.push_back(b);
  };
  for (const uvec3& t : h.tris) {
    link(t.x, t.y), link(t.y, t.x), link(t.y, t.z), link(t.z, t.y), link(t.z, t.x), link(t.x, t.z);
  }
  // The loop's vertices: the zipper's corners that are not on the hole's edge.
  std::vector<std::uint8_t> loop(h.pos.size(), 0), moving(h.pos.size(), 0);
  for (std::uint32_t v : holeEdge) moving[v] = 1;
  for (std::size_t t = firstZipTri; t < h.tris.size(); ++t)
    for (std::uint32_t v : {h.tris[t].x, h.tris[t].y, h.tris[t].z})
      if (!moving[v]) loop[v] = 1;
  auto movable = [&](std::uint32_t v) {
    return !loop[v] && !h.midline[v] && h.part[v] == Part::kSkin && !(v < onHairline.size() && onHairline[v]);
  };
  std::vector<std::uint32_t> set;
  for (std::uint32_t v : holeEdge)
    if (movable(v) && std::find(set.begin(), set.end(), v) == set.end()) set.push_back(v);
  for (int ringOut = 0; ringOut < 2; ++ringOut) {
    const std::size_t n = set.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t w : nbrs[set[i]])
        if (!moving[w] && movable(w)) {
          moving[w] = 1;
          set.push_back(w);
        }
  }
  // The outermost row moves least, so that the grid beyond stays untouched.
  std::vector<float> weight(set.size(), 1.0f);
  for (std::size_t i = 0; i < set.size(); ++i) {
    bool outer = false;
    for (std::uint32_t w : nbrs[set[i]]) outer = outer || (!moving[w] && !loop[w]);
    if (outer) weight[i] = 0.35f;
  }
  for (int iter = 0; iter < 12; ++iter) {
    std::vector<vec3> next(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) {
      vec3 mean(0.0f);
      for (std::uint32_t w : nbrs[set[i]]) mean += h.pos[w];
      mean /= static_cast<float>(nbrs[set[i]].size());
      vec3 p = h.pos[set[i]] + 0.5f * weight[i] * (mean - h.pos[set[i]]);
      for (int k = 0; k < 4; ++k) {  // back onto the surface (Newton along the gradient)
        const vec3 g = fieldGradient(p) * 10.0f;  // fieldGradient's differences span 0.1 mm
        const float gg = glm::dot(g, g);
        if (gg > 0.0f) p -= headField(p) * g / gg;
      }
      next[i] = p;
    }
    for (std::size_t i = 0; i < set.size(); ++i) h.pos[set[i]] = next[i];
  }
}

// --- the grid -------------------------------------------------------------------------

constexpr vec3 kGridOrigin{0.0f, -12.0f, -66.0f};

/// Column azimuths of the right half, from the back (−π) to the front midline (0):
/// sparse over the back of the head, denser over the ears and the cheeks, densest
/// over the nose.
std::vector<float> gridTheta() {
  std::vector<float> t;
  auto span = [&](float from, float to, int n) {
    for (int i = 0; i < n; ++i) t.push_back(from + (to - from) * static_cast<float>(i) / static_cast<float>(n));
  };
  span(-180.0f, -125.0f, 3);
  span(-125.0f, -70.0f, 10);
  span(-70.0f, -25.0f, 10);
  span(-25.0f, 0.0f, 8);
  t.push_back(0.0f);
  for (float& x : t) x *= kPi / 180.0f;
  t.front() = -kPi;
  return t;
}

std::vector<float> gridPhi() {
  // Elevation rows (degrees): sparse on the neck and the crown, dense over the face.
  std::vector<float> phi;
  auto span = [&](float from, float to, int n) {
    for (int i = 0; i < n; ++i) phi.push_back(from + (to - from) * static_cast<float>(i) / static_cast<float>(n));
  };
  // Under the chin: two rows below −60° whose elevation the mesher narrows away from
  // the front (see underChinPhi), so that the submental plane has rows of its own.
  phi.push_back(-69.0f);
  phi.push_back(-64.0f);
  span(-60.0f, 27.0f, 28);
  span(27.0f, 84.0f, 6);  // over the hair: six rows, so that its outline stays round
  phi.push_back(84.0f);
  for (float& p : phi) p *= kPi / 180.0f;
  return phi;
}

vec3 gridDir(float theta, float phi) {
  return {std::cos(phi) * std::sin(theta), std::sin(phi), std::cos(phi) * std::cos(theta)};
}

// Below the head's lowest row the neck, the trapezius and the shoulders are not
// star-shaped from kGridOrigin, so their rows are cast horizontally from the neck's axis,
// each column's rows evenly spaced in height from just below the head's lowest row down
// to the bust's bottom edge; the bottom pole sits on the flat cut under the bust.
constexpr int kNeckRows = 6;

/// The rows below −60° cover the under-chin plane at the front; at the sides and the
/// back, where the −60° row already lies on the neck, they close up to it.
float underChinPhi(float phi, float theta) {
  const float lowest = -60.0f * kPi / 180.0f;
  if (phi < lowest) {
    const float front = 1.0f - smoothstep(25.0f * kPi / 180.0f, 65.0f * kPi / 180.0f, std::abs(theta));
    phi = lowest + (phi - lowest) * (0.15f + 0.85f * front);
  }
  // Behind the ears the rays below −50° graze the nape and would reach far down it:
  // close them up too, and leave the nape to the neck's rows.
  const float knee = -50.0f * kPi / 180.0f;
  if (phi >= knee) return phi;
  const float back = smoothstep(90.0f * kPi / 180.0f, 140.0f * kPi / 180.0f, std::abs(theta));
  return knee + (phi - knee) * (1.0f - 0.8f * back);
}
constexpr float kNeckBottomY = -284.0f;

vec3 neckRowPoint(float theta, float topY, int k) {
  const float t = static_cast<float>(k + 1) / static_cast<float>(kNeckRows);
  const float y = topY + (kNeckBottomY - topY) * t;
  return castInward({0.0f, y, neckAxisZ(y)}, gridDir(theta, 0.0f), 400.0f);
}

// --- the mouth ------------------------------------------------------------------------

constexpr int kMouthLoop = 48;      // vertices per full loop; the right half is 14..42
constexpr int kMouthTop = kMouthLoop / 4;
constexpr int kMouthBottom = 3 * kMouthLoop / 4;

struct MouthRing {
  float extendMm;       // beyond the corner at x = ±kMouthHalfWidth
  float vermilion;      // fraction of the vermilion height (rings on the lips), or
  float skinUpper;      // mm above the vermilion border (rings on the skin)
  float skinLower;      // mm below the lower vermilion border
};

constexpr MouthRing kMouthRings[] = {
    {0.0f, 0.0f, 0.0f, 0.0f},  {0.7f, 0.3f, 0.0f, 0.0f},  {1.4f, 0.64f, 0.0f, 0.0f},
    {2.0f, 1.0f, 0.0f, 0.0f},  {3.3f, 1.0f, 2.2f, 3.0f},  {5.5f, 1.0f, 5.0f, 7.5f},
    {8.5f, 1.0f, 8.5f, 12.5f}, {12.5f, 1.0f, 12.5f, 19.0f},
};
constexpr int kMouthRingCount = static_cast<int>(sizeof(kMouthRings) / sizeof(kMouthRings[0]));
constexpr int kLipRings = 4;  // rings 0..3 are the vermilion (lips material between them)

float mouthPsi(int m) { return 2.0f * kPi * static_cast<float>(m) / kMouthLoop; }

/// Front-view position of mouth ring `k` at loop index m (right half: x ≤ 0).
vec2 mouthRingXY(int k, int m) {
  const MouthRing& r = kMouthRings[k];
  const bool upper = m < kMouthLoop / 2;
  // Compute from the upper-half angle so that the two lips of ring 0 coincide exactly.
  const int mu = upper ? m : kMouthLoop - m;
  const float psi = mouthPsi(mu);
  const float a = kMouthHalfWidth + r.extendMm;
  float x = a * std::cos(psi);
  if (mu == kMouthTop) x = 0.0f;
  const float s = std::max(std::sin(psi), 0.0f);
  const float xs = x * kMouthHalfWidth / a;  // the lip's x this ring point belongs to
  const float up = r.vermilion * upperVermilionHeight(xs) + r.skinUpper * std::pow(s, 0.8f);
  const float down = r.vermilion * lowerVermilionHeight(xs) + r.skinLower * std::pow(s, 0.8f);
  // The corner (m = loop/2) lies between the two lips' curves.
  const float y = lipLineY(x) + (m == kMouthLoop / 2 ? 0.5f * (up - down) : upper ? up : -down);
  return {x, y};
}

// --- the eyes (right eye; the left is its mirror) --------------------------------------

constexpr int kEyeLoop = 32;
constexpr vec3 kEyeCentre{-kEyeX, 0.0f, 0.0f};

/// The lid margin (palpebral fissure) at loop angle ψ (CCW seen from the front, ψ = 0
/// pointing to +x, i.e. to the inner corner of the right eye). An almond, not an
/// ellipse: the upper lid is highest a little medial of the pupil and covers the top
/// ~1.5 mm of the iris; the lower lid is lowest a little lateral of it and just meets
/// the iris's lower edge; the outer corner sits ~2 mm above the inner (canthal tilt).
/// The corners lie inside the fissure's face-facts length (28 mm) so that the lids can
/// wrap round the eyeball to meet there instead of leaving a wedge open beside it.
constexpr float kLidInnerX = 16.4f, kLidOuterX = 44.6f;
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
  // Below; above, squarer and taller medially so that the loops cover the whole brow,
  // its head included (see browEdges).
  if (s <= 0.0f) return {-32.0f + rx * c, 3.0f + 18.5f * s};
  return {-32.0f + rx * c, 3.0f + (24.0f + 1.5f * c) * std::pow(s, 0.75f)};
}

/// How much of the upper eye loops at angle ψ the brow may move: its whole arc but
/// the loops' lateral and medial ends, which run down beside the eye.
/// Medially the ramp is long, so that the brow's head does not turn a sharp corner of
/// the loops (a crease there).
float browArc(float psi) {
  return std::cos(psi) > 0.0f ? smoothstep(0.1f, 0.6f, std::sin(psi)) : smoothstep(0.25f, 0.55f, std::sin(psi));
}

/// The brow's lower and upper edge heights at |x| = ax (front view) and how much of it
/// there is (1 over its length, 0 beyond its ends): its lower edge just below the
/// orbital rim at the head, at the rim over the pupil, a few mm above it at the tail;
/// the arch's peak ~0.95 eye widths from the inner corner (face-facts.md, "Profile");
/// ~9 mm tall at the blunt head, tapering to a point at the tail.
struct BrowEdges {
  float lower, upper, weight;
};
BrowEdges browEdges(float ax) {
  static constexpr float kX[] = {14.0f, 17.0f, 21.0f, 31.5f, 42.0f, 47.0f, 51.5f};
  static constexpr float kLo[] = {12.0f, 12.2f, 12.9f, 14.4f, 16.0f, 16.4f, 16.6f};
  static constexpr float kUp[] = {18.0f, 20.0f, 21.4f, 22.6f, 22.6f, 20.8f, 17.0f};
  BrowEdges e{kLo[0], kUp[0], 0.0f};
  const float x = std::clamp(ax, kX[0], kX[6]);
  for (int i = 0; i + 1 < 7; ++i)
    if (x <= kX[i + 1]) {
      const float t = (x - kX[i]) / (kX[i + 1] - kX[i]);
      e.lower = kLo[i] + t * (kLo[i + 1] - kLo[i]);
      e.upper = kUp[i] + t * (kUp[i + 1] - kUp[i]);
      break;
    }
  e.weight = smoothstep(13.0f, 16.5f, ax) * (1.0f - smoothstep(51.0f, 54.0f, ax));
  return e;
}

struct EyeRing {
  float blendToOuter;  // 0 = the lid margin's shape, 1 = the outer egg
  float lidRadius;     // distance from the eyeball centre of the lid surface
  float toSurface;     // 0 = on the lid sphere, 1 = on the sculpted surface
};

constexpr EyeRing kEyeRings[] = {
    {0.0f, 12.35f, 0.0f}, {0.035f, 13.3f, 0.0f}, {0.1f, 13.9f, 0.0f}, {0.22f, 14.2f, 0.15f},
    {0.4f, 14.5f, 0.5f},  {0.62f, 15.0f, 0.85f}, {0.82f, 15.0f, 1.0f}, {1.0f, 15.0f, 1.0f},
};
constexpr int kEyeRingCount = static_cast<int>(sizeof(kEyeRings) / sizeof(kEyeRings[0]));

vec3 eyeRingPoint(int k, int m) {
  const float psi = 2.0f * kPi * static_cast<float>(m) / kEyeLoop;
  const EyeRing& r = kEyeRings[k];
  vec2 xy = lidMargin(psi) * (1.0f - r.blendToOuter) + eyeOuter(psi) * r.blendToOuter;
  // Loops 4, 5 and 6 carry the brow: 4 along its lower edge, 6 along its upper, 5 down
  // its middle (a little above, where the hairs stand densest), never crossing loops 3
  // and 7.
  float browLift = 0.0f;
  float toSurface = r.toSurface;
  if (k >= 4 && k <= 6 && std::sin(psi) > 0.0f) {
    // Each loop's target, clamped so that 4 < 5 < 6 < 7 stay in order.
    float y6 = 0.0f, y5 = 0.0f, y4 = 0.0f;
    for (int kk = 6; kk >= 4; --kk) {
      const EyeRing& rr = kEyeRings[kk];
      const vec2 q = lidMargin(psi) * (1.0f - rr.blendToOuter) + eyeOuter(psi) * rr.blendToOuter;
      const BrowEdges e = browEdges(-q.x);
      const float w = e.weight * browArc(psi);
      const float target = kk == 4 ? e.lower : kk == 6 ? e.upper : 0.45f * e.lower + 0.55f * e.upper;
      float y = q.y + w * (target - q.y);
      const float bottom = lidMargin(psi).y * 0.78f + eyeOuter(psi).y * 0.22f + 0.5f;
      if (kk == 6) y = std::min(y, eyeOuter(psi).y - 0.9f);
      if (kk == 5) y = std::min(y, y6 - 0.3f);
      if (kk == 4) y = std::min(y, y5 - 0.3f);
      y = std::max(y, bottom + 0.3f * static_cast<float>(kk - 4));
      (kk == 6 ? y6 : kk == 5 ? y5 : y4) = y;
      if (kk == k) {
        // The volume swells in from the head (a bump at the loops' sharp turn there
        // creased the skin) and tapers off to the tail.
        browLift = w * (k == 5 ? 1.0f : 0.3f) * (0.5f + 0.7f * (1.0f - smoothstep(20.0f, 50.0f, -q.x))) *
                   smoothstep(15.0f, 23.0f, -q.x);
        // Lifted onto the brow, the loop sits on the brow's skin, not on the lid sphere
        // (left behind it, the lower loops folded the brow's head into a 113° crease).
        toSurface = std::max(toSurface, w);
      }
    }
    xy.y = k == 6 ? y6 : k == 5 ? y5 : y4;
  }
  const vec2 d{xy.x - kEyeCentre.x, xy.y - kEyeCentre.y};
  const float rho2 = glm::dot(d, d);
  // The upper lid's crease: the third loop tucks in under the orbit's skin fold.
  const float lidR = r.lidRadius - (k == 3 && std::sin(psi) > 0.2f ? 0.8f * std::sin(psi) : 0.0f);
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
  if (k >= 4) toSurface = std::max(toSurface, smoothstep(lidR - 0.5f, lidR + 1.5f, rho));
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
  const vec3 fromEye = p - kEyeCentre;
  if (glm::length(fromEye) < minR) p = kEyeCentre + glm::normalize(fromEye) * minR;
  return p;
}

/// The lids' rig (face::Lids) and every eye-ring and cup vertex's lid weights. The
/// lids turn about the line through the eye centre parallel to the line between the
/// eye's corners (the canthi, which the canthal tendons hold), so the corners stay put
/// and the margin near them moves little. The weight at loop index m is the margin's
/// angular opening about that axis there (upper margin to the lower one in the same
/// column) over the opening in the middle, so turning both lids by the middle's opening
/// shuts the fissure along its whole length at once; it fades from the margin up into
/// the brow and down into the cheek ring by ring. The cup behind the margin (the
/// conjunctiva) turns with it, so the lid's inside never shows across the eye.
face::Lids lidWeights(HalfMesh& h, const std::vector<std::vector<std::uint32_t>>& eye,
                      const std::vector<std::vector<std::uint32_t>>& cup) {
  // Share of the margin's turn per eye ring, upper lid and lower lid: the upper lid
  // unfolds from under its crease (ring 3), the lower lid drags the skin below it less.
  static constexpr float kUpperRing[] = {1.0f, 1.0f, 0.8f, 0.4f, 0.0f, 0.0f, 0.0f, 0.0f};
  static constexpr float kLowerRing[] = {1.0f, 0.95f, 0.7f, 0.35f, 0.1f, 0.0f, 0.0f, 0.0f};
  static_assert(sizeof(kUpperRing) / sizeof(float) == kEyeRingCount);
  static constexpr float kCupRing[] = {1.0f, 0.7f};
  constexpr float kLowerRaiseDeg = 14.0f;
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
    const vec3 d = h.pos[v] - kEyeCentre;
    return std::atan2(glm::dot(d, up), std::max(glm::dot(d, fwd), 0.5f));
  };
  // The middle: the column where the fissure is tallest (above the pupil).
  std::vector<float> opening(kEyeLoop, 0.0f);
  float middle = 0.0f, tallest = 0.0f;
  for (int m = 1; m < kEyeLoop / 2; ++m) {
    // m on the upper margin (sin ψ > 0), kEyeLoop − m below it in the same column.
    const std::uint32_t hi = eye[0][static_cast<std::size_t>(m)];
    const std::uint32_t lo = eye[0][static_cast<std::size_t>(kEyeLoop - m)];
    const float a = elevation(hi) - elevation(lo);
    opening[static_cast<std::size_t>(m)] = opening[static_cast<std::size_t>(kEyeLoop - m)] = std::max(a, 0.0f);
    if (h.pos[hi].y - h.pos[lo].y > tallest) tallest = h.pos[hi].y - h.pos[lo].y, middle = a;
  }
  // A vertex and its partner across the fissure (same ring and column) must not pass
  // each other when the upper lid shuts onto a raised lower lid: where they lie close
  // (near the corners) the weight is capped by their own opening.
  auto capped = [&](float w, std::uint32_t v, std::uint32_t partner, bool upper) {
    const float a = upper ? elevation(v) - elevation(partner) : elevation(partner) - elevation(v);
    return std::min(w, std::max(a, 0.0f) / (middle + kLowerRaiseDeg * kPi / 180.0f));
  };
  // 0 at the corners' x, 1 from 6 mm inside them.
  auto nearCorner = [&](std::uint32_t v) {
    const float d = std::min(std::abs(h.pos[v].x - inner.x), std::abs(h.pos[v].x - outer.x));
    return smoothstep(0.0f, 6.0f, d);
  };
  for (int m = 0; m < kEyeLoop; ++m) {
    const float psi = 2.0f * kPi * static_cast<float>(m) / kEyeLoop;
    const bool upper = std::sin(psi) > 0.0f;
    const std::size_t mi = static_cast<std::size_t>(m), pi = static_cast<std::size_t>((kEyeLoop - m) % kEyeLoop);
    // Near the corners, where the margin lies round the side of the eyeball, the
    // angular opening may exceed the middle's: those vertices turn by the middle's angle.
    const float w = std::min(opening[mi] / middle, 1.0f);
    // Off the margin the lids' skin stays put towards the corners (the canthal
    // tendons hold it), so that it never slides past the corners' own vertices.
    const float u = 0.5f * (1.0f - std::cos(psi));
    const float corner = smoothstep(0.0f, 0.3f, std::min(u, 1.0f - u));
    for (int k = 0; k < kEyeRingCount; ++k) {
      const auto& ring = eye[static_cast<std::size_t>(k)];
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

/// The right nostril: a thin flat closed lens in the cavity's dark material across the
/// hollow of the nose's floor (sculpt.cpp; the grid's cells are too coarse to outline
/// the opening itself), so that from below the floor shows a dark teardrop and from
/// the front the lens, 0.05 mm thick at its rim, hides under the tip. Its long
/// axis runs from beside the columella back and out towards the alar base.
void addNostril(HalfMesh& h) {
  constexpr int kAround = 20;
  constexpr float kCx = -6.7f, kCz = 21.4f;   // centre in the floor's (x, z)
  constexpr float kHalfLen = 3.3f, kHalfWid = 1.9f;
  constexpr float kAngle = 0.45f;             // long axis turned out from the midline
  auto floorY = [](float x, float z) {
    // Straight down from the nose's inside: the first exit through its floor.
    float y = -36.0f;
    while (headField({x, y, z}) >= 0.0f && y > -48.0f) y -= 0.1f;  // into the nose
    while (headField({x, y, z}) < 0.0f && y > -48.0f) y -= 0.1f;   // out through the floor
    float lo = y, hi = y + 0.1f;  // f(lo) ≥ 0 > f(hi)
    for (int i = 0; i < 20; ++i) {
      const float m = 0.5f * (lo + hi);
      (headField({x, m, z}) >= 0.0f ? lo : hi) = m;
    }
    return 0.5f * (lo + hi);
  };
  const vec2 ax{std::sin(kAngle), std::cos(kAngle)};  // (x, z) towards the tip, medial
  const vec2 aw{std::cos(kAngle), -std::sin(kAngle)};
  std::vector<vec2> outline, innerXZ;
  std::vector<float> rimY, innerY;
  for (int i = 0; i < kAround; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i) / kAround;
    // A teardrop: rounder at the back, narrower towards the tip.
    const float wid = kHalfWid * (1.0f - 0.25f * std::cos(a));
    const vec2 o = kHalfLen * std::cos(a) * ax + wid * std::sin(a) * aw;
    outline.push_back(vec2(kCx, kCz) + o);
    innerXZ.push_back(vec2(kCx, kCz) + 0.55f * o);
    rimY.push_back(floorY(outline.back().x, outline.back().y) - 0.25f);
    innerY.push_back(floorY(innerXZ.back().x, innerXZ.back().y) - 0.25f);
  }
  // One plane through the floor round the opening (its median height): the lens shows
  // where the hollow rises above it and hides inside the nose where the floor is lower
  // (towards the subnasale), so no part of it can hang forward under the tip.
  std::vector<float> sorted = rimY;
  std::sort(sorted.begin(), sorted.end());
  const float yc = sorted[sorted.size() / 2];
  for (float& y : rimY) y = yc;
  for (float& y : innerY) y = yc;
  std::vector<std::uint32_t> below, rim, above;
  for (int i = 0; i < kAround; ++i) {
    const auto u = static_cast<std::size_t>(i);
    rim.push_back(h.add({outline[u].x, rimY[u], outline[u].y}, false, Part::kSkin));
    below.push_back(h.add({innerXZ[u].x, innerY[u], innerXZ[u].y}, false, Part::kSkin));
    above.push_back(h.add({innerXZ[u].x, innerY[u] + 0.4f, innerXZ[u].y}, false, Part::kSkin));
  }
  // The rim's upper edge: 0.05 mm above the lower face.
  std::vector<std::uint32_t> rimTop;
  for (int i = 0; i < kAround; ++i) {
    const auto u = static_cast<std::size_t>(i);
    rimTop.push_back(h.add({outline[u].x, rimY[u] + 0.05f, outline[u].y}, false, Part::kSkin));
  }
  const std::uint32_t cb = h.add({kCx, yc, kCz}, false, Part::kSkin);
  const std::uint32_t ca = h.add({kCx, yc + 0.5f, kCz}, false, Part::kSkin);
  const vec3 mid{kCx, yc + 0.2f, kCz};
  auto tri = [&](std::uint32_t p, std::uint32_t q, std::uint32_t r, bool down) {
    // Lower faces point down, the rest away from the lens's middle.
    const vec3 n = glm::cross(h.pos[q] - h.pos[p], h.pos[r] - h.pos[p]);
    const vec3 out = down ? vec3(0.0f, -1.0f, 0.0f) : (h.pos[p] + h.pos[q] + h.pos[r]) / 3.0f - mid;
    if (glm::dot(n, out) >= 0.0f) h.tri(p, q, r, Material::kCavity);
    else h.tri(p, r, q, Material::kCavity);
  };
  for (int i = 0; i < kAround; ++i) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>((i + 1) % kAround);
    tri(cb, below[ui], below[uj], true);
    tri(below[ui], rim[ui], rim[uj], true);
    tri(below[ui], rim[uj], below[uj], true);
    tri(rim[ui], rimTop[ui], rimTop[uj], false);
    tri(rim[ui], rimTop[uj], rim[uj], false);
    tri(rimTop[ui], above[ui], above[uj], false);
    tri(rimTop[ui], above[uj], rimTop[uj], false);
    tri(ca, above[uj], above[ui], false);
  }
}

// --- the ear (right; the left is its mirror) ------------------------------------------

/// The right ear: a closed shell of its own whose inner half is sunk into the side of the
/// head (the grid's cells, ~6 mm, are too coarse for an ear's folds). Its lateral face is
/// a polar grid round the concha, rings running parallel to the outline, with the
/// simple forms of an auricle: the concha's bowl sinking into the head behind the
/// tragus, the antihelix ridge, the scapha's groove, the helix's rolled rim and the
/// solid lobe; the plate stands off the head more at the back (the auricle's ~25°
/// protrusion). Length ~62 mm from the brow's level to the nose base's, width ~35,
/// tilted back ~15°, behind the jaw joint (face-facts.md).
void addEar(HalfMesh& h) {
  constexpr int kAround = 18;  // 14 left the rim and the concha's edge polygonal
  // Lateral rings from the concha's centre (s = 0) to the outline (s = 1), then the
  // medial (back) face's rings back towards the head.
  constexpr float kRingS[] = {0.2f, 0.38f, 0.56f, 0.72f, 0.87f, 1.0f};
  constexpr int kRings = static_cast<int>(sizeof(kRingS) / sizeof(kRingS[0]));
  constexpr float kMedialS[] = {0.8f};
  constexpr int kMedial = static_cast<int>(sizeof(kMedialS) / sizeof(kMedialS[0]));
  const float tilt = 15.0f * kPi / 180.0f;
  const vec3 up{0.0f, std::cos(tilt), -std::sin(tilt)};  // U: along the ear, top leaning back
  const vec3 back{0.0f, -std::sin(tilt), -std::cos(tilt)};  // V: across it, towards the back
  const vec3 out{-1.0f, 0.0f, 0.0f};                     // W: away from the head
  // The concha's centre, on the side of the head (the ear canal's opening).
  const vec3 centre = castInward({0.0f, -19.0f, -88.0f}, out, 150.0f);
  auto gauss = [](float x, float sigma) { return std::exp(-(x * x) / (2.0f * sigma * sigma)); };
  // The outline round the centre at angle a (0 back, π/2 up, π forward, 3π/2 down):
  // taller above the canal than below it, the lobe narrower than the top.
  auto outline = [](float a) {
    const float c = std::cos(a), sn = std::sin(a);
    // Rounded, a little squarer than an ellipse (|cos|^0.85).
    const float cv = std::copysign(std::pow(std::abs(c), 0.85f), c);
    const float su = std::copysign(std::pow(std::abs(sn), 0.85f), sn);
    const float dv = (c > 0.0f ? 20.0f : 13.0f) * cv * (sn < 0.0f ? 1.0f + 0.3f * sn : 1.0f);
    const float du = (sn > 0.0f ? 36.0f : 26.0f) * su;
    return vec2{dv, du};
  };
  // Stand-off of the ear's plate from the head at position v across it (mm).
  auto standOff = [](float v, float u) {
    const float t = std::clamp((v + 14.0f) / 34.0f, 0.0f, 1.0f);
    return 4.0f + 18.0f * t * (u < 0.0f ? 1.0f + u / 60.0f : 1.0f);
  };
  // The lateral face's height above the head at ring s, angle a.
  auto lateral = [&](float s, float a, float v, float u) {
    const float base = standOff(v, u);
    const float sn = std::sin(a), c = std::cos(a);
    const float lobe = smoothstep(0.2f, 0.8f, -sn);  // 1 at the bottom
    const float front = smoothstep(0.3f, 0.9f, -c);  // 1 towards the face
    // The concha: a bowl from its floor (a third of the plate's stand-off above the
    // head's surface: deeper, it was a black hole from the side) up to its rim at s ≈ 0.4.
    const float floor = 0.3f * base - 1.0f;
    const float bowl = floor + (base - floor) * smoothstep(0.05f, 0.42f, s);
    // Ridges outside it: the antihelix (back and top) or the tragus (front), the scapha's
    // groove, the helix's rim, and the rim's edge curling back.
    const float antihelix = 3.4f * gauss(s - 0.56f, 0.07f) * (1.0f - front) * (1.0f - lobe);
    const float tragus = 3.5f * gauss(s - 0.5f, 0.1f) * front * (1.0f - lobe);
    const float scapha = -1.5f * gauss(s - 0.72f, 0.08f) * (1.0f - front) * (1.0f - lobe);  // wider, not a crack
    const float rim = 3.5f * gauss(s - 0.87f, 0.07f) * (1.0f - lobe * 0.6f) * (1.0f - 0.7f * front);
    const float edge = -2.5f * smoothstep(0.9f, 1.0f, s);
    // The lobe is solid: no bowl below the antitragus, a soft cushion instead.
    const float cushion = base + 2.5f * std::sin(kPi * std::clamp((s - 0.3f) / 0.7f, 0.0f, 1.0f));
    const float upper = std::max(bowl, s > 0.4f ? base : bowl) + antihelix + tragus + scapha + rim + edge;
    return upper * (1.0f - lobe) + (std::max(bowl, cushion) + edge) * lobe;
  };
  auto point = [&](float s, float a, bool medial) {
    const vec2 o = outline(a) * s;
    const float v = o.x, u = o.y;
    float w;
    if (!medial) {
      w = lateral(s, a, v, u);
    } else {
      // The back of the ear: ~3 mm behind the rim, then into the head.
      w = s > 0.8f ? standOff(v, u) - 3.0f : -8.0f;
    }
    return centre + u * up + v * back + w * out;
  };
  auto angle = [](int m) { return 2.0f * kPi * static_cast<float>(m) / kAround; };
  std::vector<std::vector<std::uint32_t>> rings;
  const std::uint32_t latPole = h.add(centre + (0.3f * standOff(0.0f, 0.0f) - 1.6f) * out, false, Part::kEar);
  for (int k = 0; k < kRings; ++k) {
    rings.emplace_back();
    for (int m = 0; m < kAround; ++m) rings.back().push_back(h.add(point(kRingS[k], angle(m), false), false, Part::kEar));
  }
  for (int k = 0; k < kMedial; ++k) {
    rings.emplace_back();
    for (int m = 0; m < kAround; ++m) rings.back().push_back(h.add(point(kMedialS[k], angle(m), true), false, Part::kEar));
  }
  const std::uint32_t medPole = h.add(centre + (-10.0f) * out, false, Part::kEar);
  // Triangles, then their winding from the shell's volume (outwards: positive).
  std::vector<uvec3> t;
  for (int m = 0; m < kAround; ++m) {
    const auto i = static_cast<std::size_t>(m), j = static_cast<std::size_t>((m + 1) % kAround);
    t.emplace_back(latPole, rings.front()[i], rings.front()[j]);
    for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
      t.emplace_back(rings[k][i], rings[k + 1][i], rings[k + 1][j]);
      t.emplace_back(rings[k][i], rings[k + 1][j], rings[k][j]);
    }
    t.emplace_back(medPole, rings.back()[j], rings.back()[i]);
  }
  float volume = 0.0f;
  for (const uvec3& tr : t)
    volume += glm::dot(h.pos[tr.x] - centre, glm::cross(h.pos[tr.y] - centre, h.pos[tr.z] - centre));
  for (const uvec3& tr : t) {
    if (volume > 0.0f) h.tri(tr.x, tr.y, tr.z, Material::kSkin);
    else h.tri(tr.x, tr.z, tr.y, Material::kSkin);
  }
}

}  // namespace

void buildSkin(face::Face& face) {
  HalfMesh h;

  // --- grid -----------------------------------------------------------------------
  const std::vector<float> theta = gridTheta();
  const std::vector<float> phi = gridPhi();
  const int nc = static_cast<int>(theta.size());  // columns 0..kColumns/2
  const int nr = static_cast<int>(phi.size()) + kNeckRows;
  std::vector<std::uint32_t> gid(static_cast<std::size_t>(nc * nr));
  auto G = [&](int i, int j) -> std::uint32_t& { return gid[static_cast<std::size_t>(j * nc + i)]; };
  // Rows 0..kNeckRows−1 are the neck's (bottom up), the rest the head's.
  std::vector<vec3> gridPos(static_cast<std::size_t>(nc * nr));
  auto P = [&](int i, int j) -> vec3& { return gridPos[static_cast<std::size_t>(j * nc + i)]; };
  // The head's lowest rows would pass over the shoulders to their far side: they take
  // the ray's first exit instead (those rows pass below the ears, so nothing overhangs).
  constexpr float kFirstExitBelowRad = -35.0f * kPi / 180.0f;
  for (int j = kNeckRows; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      const float th = theta[static_cast<std::size_t>(i)];
      const float ph = underChinPhi(phi[static_cast<std::size_t>(j - kNeckRows)], th);
      const vec3 dir = gridDir(th, ph);
      P(i, j) = ph < kFirstExitBelowRad ? castOutward(kGridOrigin, dir, 400.0f) : castInward(kGridOrigin, dir, 400.0f);
    }
  for (int i = 0; i < nc; ++i)
    for (int k = 0; k < kNeckRows; ++k)
      P(i, kNeckRows - 1 - k) = neckRowPoint(theta[static_cast<std::size_t>(i)], P(i, kNeckRows).y, k);
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) G(i, j) = h.add(P(i, j), i == 0 || i == nc - 1, Part::kSkin);
  // Move, in each column, the grid vertex nearest the hairline onto it, so that the
  // hair's edge runs along mesh edges instead of stepping from cell to cell.
  std::vector<std::uint8_t> onHairline(h.pos.size(), 0);
  for (int i = 0; i < nc; ++i) {
    const float th = theta[static_cast<std::size_t>(i)];
    for (int j = kNeckRows; j + 1 < nr; ++j) {
      const float f0 = aboveHairline(h.pos[G(i, j)]), f1 = aboveHairline(h.pos[G(i, j + 1)]);
      if (!(f0 < 0.0f && f1 >= 0.0f)) continue;
      float lo = phi[static_cast<std::size_t>(j - kNeckRows)], hi = phi[static_cast<std::size_t>(j + 1 - kNeckRows)];
      for (int it = 0; it < 24; ++it) {
        const float mid = 0.5f * (lo + hi);
        (aboveHairline(castInward(kGridOrigin, gridDir(th, mid), 400.0f)) < 0.0f ? lo : hi) = mid;
      }
      const std::uint32_t v = -f0 < f1 ? G(i, j) : G(i, j + 1);
      vec3 p = castInward(kGridOrigin, gridDir(th, hi), 400.0f);
      if (h.midline[v]) p.x = 0.0f;
      h.pos[v] = p;
      onHairline[v] = 1;
    }
  }
  // Where the hairline runs steeply (the sideburns, behind the ears) it crosses rows
  // between columns and the columns' moves leave steps: move, in each such row, the
  // vertex nearer the line sideways onto it.
  for (int j = kNeckRows; j < nr; ++j) {
    const float ph = phi[static_cast<std::size_t>(j - kNeckRows)];
    if (ph < kFirstExitBelowRad) continue;
    for (int i = 0; i + 1 < nc; ++i) {
      const std::uint32_t a = G(i, j), b = G(i + 1, j);
      if (onHairline[a] || onHairline[b]) continue;
      const float fa = aboveHairline(h.pos[a]), fb = aboveHairline(h.pos[b]);
      if ((fa < 0.0f) == (fb < 0.0f) || std::abs(headAzimuth(h.pos[a])) < 1.0f) continue;
      float lo = theta[static_cast<std::size_t>(i)], hi = theta[static_cast<std::size_t>(i + 1)];
      for (int it = 0; it < 24; ++it) {
        const float mid = 0.5f * (lo + hi);
        const bool asA = (aboveHairline(castInward(kGridOrigin, gridDir(mid, ph), 400.0f)) < 0.0f) == (fa < 0.0f);
        (asA ? lo : hi) = mid;
      }
      const std::uint32_t v = std::abs(fa) < std::abs(fb) ? a : b;
      if (h.midline[v]) continue;
      h.pos[v] = castInward(kGridOrigin, gridDir(hi, ph), 400.0f);
      onHairline[v] = 1;
    }
  }
  onHairline.resize(h.pos.size() + 4096, 0);

  const std::uint32_t bottomPole =
      h.add(castInward({0.0f, kNeckBottomY, neckAxisZ(kNeckBottomY)}, {0.0f, -1.0f, 0.0f}, 400.0f), true,
            Part::kSkin);
  const std::uint32_t topPole =
      h.add(castInward(kGridOrigin, {0.0f, 1.0f, 0.0f}, 400.0f), true, Part::kSkin);

  // --- the mouth's rings, its lips' inner surface and the cavity ----------------------
  // ring index r: 0..kMouthRingCount−1 outwards; inner rings −1, −2 (lips' inner
  // surface) and −3..−6 (cavity) stored as mouthInner[0..5].
  std::vector<std::vector<std::uint32_t>> mouth(kMouthRingCount,
                                                std::vector<std::uint32_t>(kMouthLoop, 0));
  std::vector<vec3> ring0(kMouthLoop);
  for (int k = 0; k < kMouthRingCount; ++k)
    for (int m = kMouthTop; m <= kMouthBottom; ++m) {
      const vec2 xy = mouthRingXY(k, m);
      const vec3 p = projectFront(xy.x, xy.y);
      if (k == 0) ring0[static_cast<std::size_t>(m)] = p;
      const bool mid = m == kMouthTop || m == kMouthBottom;
      int side = 0;
      if (k < kLipRings) side = m < kMouthLoop / 2 ? 1 : (m > kMouthLoop / 2 ? -1 : 0);
      mouth[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)] = h.add(p, mid, Part::kSkin, side);
    }
  // Ring 0's lips coincide: make the lower lip's positions the upper's bit for bit.
  for (int m = kMouthLoop / 2 + 1; m <= kMouthBottom; ++m)
    h.pos[mouth[0][static_cast<std::size_t>(m)]] = h.pos[mouth[0][static_cast<std::size_t>(kMouthLoop - m)]];

  struct InnerRing {
    float widthScale, rise, depth;  // lips' inner surface: from ring 0
  };
  constexpr InnerRing kLipInner[] = {{0.93f, 1.3f, 3.0f}, {0.85f, 4.2f, 6.8f}};
  struct CavityRing {
    float zc, curve, halfWidth, up, down;
  };
  constexpr CavityRing kCavity[] = {{10.0f, 0.018f, 24.0f, 13.0f, 12.0f},
                                    {-1.0f, 0.012f, 28.0f, 18.0f, 18.0f},
                                    {-20.0f, 0.0f, 26.0f, 15.0f, 15.0f},
                                    {-35.0f, 0.0f, 17.0f, 10.0f, 10.0f}};
  constexpr int kInnerCount = 2 + 4;
  std::vector<std::vector<std::uint32_t>> inner(kInnerCount, std::vector<std::uint32_t>(kMouthLoop, 0));
  for (int k = 0; k < kInnerCount; ++k)
    for (int m = kMouthTop; m <= kMouthBottom; ++m) {
      const bool upper = m < kMouthLoop / 2;
      const float psi = mouthPsi(m);
      const float s = std::sin(psi);
      const bool mid = m == kMouthTop || m == kMouthBottom;
      vec3 p;
      float cw = -1.0f;
      Part pt = Part::kLipInner;
      int side = m < kMouthLoop / 2 ? 1 : (m > kMouthLoop / 2 ? -1 : 0);
      if (k < 2) {
        const InnerRing& r = kLipInner[k];
        const int mu = upper ? m : kMouthLoop - m;
        const vec3& p0 = ring0[static_cast<std::size_t>(mu)];
        const float sign = upper ? 1.0f : -1.0f;
        const float rise = r.rise * std::pow(std::abs(s), 0.5f) * (m == kMouthLoop / 2 ? 0.0f : sign);
        p = {p0.x * r.widthScale, p0.y + rise, p0.z - r.depth};
      } else {
        const CavityRing& r = kCavity[k - 2];
        const float x = r.halfWidth * std::cos(psi);
        const float y = kStomionY + (s > 0.0f ? r.up : r.down) * s;
        p = {x, y, r.zc - r.curve * x * x};
        pt = Part::kCavity;
        side = 0;
        // The roof stays, the floor turns with the jaw, the sides stretch between.
        cw = 0.5f - 0.5f * std::clamp(s * 2.5f, -1.0f, 1.0f);
      }
      inner[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)] = h.add(p, mid, pt, side, cw);
      if (k < 2) h.lipScale.back() = kLipInner[k].widthScale;
    }
  const std::uint32_t cavityPole = h.add({0.0f, kStomionY, -41.0f}, true, Part::kCavity, 0, 0.5f);

  // Quads between consecutive mouth rings, inner to outer:
  // pole → cavity −6..−3 → lips' inner −2, −1 → ring 0 (the lip line) → … → outer ring.
  std::vector<const std::vector<std::uint32_t>*> chain;
  for (int k = kInnerCount - 1; k >= 0; --k) chain.push_back(&inner[static_cast<std::size_t>(k)]);
  for (int k = 0; k < kMouthRingCount; ++k) chain.push_back(&mouth[static_cast<std::size_t>(k)]);
  for (int m = kMouthTop; m < kMouthBottom; ++m)
    h.tri(cavityPole, (*chain[0])[static_cast<std::size_t>(m)], (*chain[0])[static_cast<std::size_t>(m + 1)],
          Material::kCavity);
  for (std::size_t c = 0; c + 1 < chain.size(); ++c) {
    const int outerRing = static_cast<int>(c) + 1 - kInnerCount;  // ring index of chain[c+1]
    for (int m = kMouthTop; m < kMouthBottom; ++m) {
      const std::uint32_t a = (*chain[c])[static_cast<std::size_t>(m)];
      const std::uint32_t b = (*chain[c + 1])[static_cast<std::size_t>(m)];
      const std::uint32_t cc = (*chain[c + 1])[static_cast<std::size_t>(m + 1)];
      const std::uint32_t d = (*chain[c])[static_cast<std::size_t>(m + 1)];
      Material mat = Material::kSkin;
      if (outerRing <= -2) mat = Material::kCavity;
      else if (outerRing < kLipRings) mat = Material::kLips;
      if (mat == Material::kSkin) {
        skinTri(h, a, b, cc);
        skinTri(h, a, cc, d);
      } else {
        h.tri(a, b, cc, mat);
        h.tri(a, cc, d, mat);
      }
    }
  }

  // --- the right eye's rings and the cup behind its lids -----------------------------
  std::vector<std::vector<std::uint32_t>> eye(kEyeRingCount, std::vector<std::uint32_t>(kEyeLoop));
  for (int k = 0; k < kEyeRingCount; ++k)
    for (int m = 0; m < kEyeLoop; ++m)
      eye[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)] = h.add(eyeRingPoint(k, m), false, Part::kSkin);
  // The cup: from the lid margin back round the eyeball (conjunctiva), so that the eye
  // corners never show the inside of the head.
  constexpr int kCupRings = 2;
  constexpr float kCupRadius = 12.3f;
  std::vector<std::vector<std::uint32_t>> cup(kCupRings, std::vector<std::uint32_t>(kEyeLoop));
  for (int k = 0; k < kCupRings; ++k)
    for (int m = 0; m < kEyeLoop; ++m) {
      const vec3 d0 = glm::normalize(h.pos[eye[0][static_cast<std::size_t>(m)]] - kEyeCentre);
      const float polar = std::acos(std::clamp(d0.z, -1.0f, 1.0f)) + (k == 0 ? 0.3f : 0.9f);
      const float az = std::atan2(d0.y, d0.x);
      const float sp = std::sin(std::min(polar, 2.8f));
      const vec3 d{sp * std::cos(az), sp * std::sin(az), std::cos(std::min(polar, 2.8f))};
      cup[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)] =
          h.add(kEyeCentre + kCupRadius * d, false, Part::kEyeCup);
    }
  const std::uint32_t cupPole = h.add(kEyeCentre + vec3(0.0f, 0.0f, -kCupRadius), false, Part::kEyeCup);
  face.lids = lidWeights(h, eye, cup);
  {
    std::vector<const std::vector<std::uint32_t>*> ec;
    ec.push_back(&cup[1]);
    ec.push_back(&cup[0]);
    for (int k = 0; k < kEyeRingCount; ++k) ec.push_back(&eye[static_cast<std::size_t>(k)]);
    for (int m = 0; m < kEyeLoop; ++m) {
      const int m1 = (m + 1) % kEyeLoop;
      h.tri(cupPole, cup[1][static_cast<std::size_t>(m)], cup[1][static_cast<std::size_t>(m1)], Material::kCavity);
    }
    for (std::size_t c = 0; c + 1 < ec.size(); ++c)
      for (int m = 0; m < kEyeLoop; ++m) {
        const int m1 = (m + 1) % kEyeLoop;
        const std::uint32_t a = (*ec[c])[static_cast<std::size_t>(m)];
        const std::uint32_t b = (*ec[c + 1])[static_cast<std::size_t>(m)];
        const std::uint32_t cc = (*ec[c + 1])[static_cast<std::size_t>(m1)];
        const std::uint32_t d = (*ec[c])[static_cast<std::size_t>(m1)];
        if (c == 0) {
          // The conjunctiva's fold deep behind the lids: pink like its front part, so
          // that the gap between lid and eyeball never shows a dark ring.
          h.tri(a, b, cc, Material::kLips);
          h.tri(a, cc, d, Material::kLips);
        } else if (c == 2 && upperLash(m)) {
          // The upper lid's margin carries the lashes: a dark line along it.
          h.tri(a, b, cc, Material::kBrow);
          h.tri(a, cc, d, Material::kBrow);
        } else if (c == 1) {
          h.tri(a, b, cc, Material::kLips);  // conjunctiva / caruncle, pink
          h.tri(a, cc, d, Material::kLips);
        } else {
          // The brow: the upper arcs of the loops between the 5th and 7th eye loops,
          // so that its edges follow the loops instead of cutting across triangles.
          const int k = static_cast<int>(c) - 2;  // this strip runs from eye loop k to k + 1
          const vec3 qc = 0.25f * (h.pos[a] + h.pos[b] + h.pos[cc] + h.pos[d]);
          const float ax = std::abs(qc.x);
          const BrowEdges e = browEdges(ax);
          // Only where the brow moved both ends of the strip onto its edges.
          const float arc = std::min(browArc(2.0f * kPi * static_cast<float>(m) / kEyeLoop),
                                     browArc(2.0f * kPi * static_cast<float>(m + 1) / kEyeLoop));
          const bool brow = (k == 4 || k == 5) && qc.y > 7.0f && e.weight * arc > 0.5f && e.upper - e.lower > 1.0f;
          if (brow) {
            h.tri(a, b, cc, Material::kBrow);
            h.tri(a, cc, d, Material::kBrow);
          } else {
            skinTri(h, a, b, cc, false);
            skinTri(h, a, cc, d, false);
          }
        }
      }
  }

  // --- holes in the grid for the mouth and the eye -----------------------------------
  std::vector<vec2> mouthPoly, eyePoly;
  for (int m = 0; m < kMouthLoop; ++m) {
    // The full loop for the inside test: the left half is the mirror of the right.
    const bool right = m >= kMouthTop && m <= kMouthBottom;
    const int mr = right ? m : ((kMouthLoop / 2 - m) % kMouthLoop + kMouthLoop) % kMouthLoop;
    vec2 xy = mouthRingXY(kMouthRingCount - 1, mr);
    if (!right) xy.x = -xy.x;
    mouthPoly.push_back(xy);
  }
  for (int m = 0; m < kEyeLoop; ++m) {
    const vec3& p = h.pos[eye[kEyeRingCount - 1][static_cast<std::size_t>(m)]];
    eyePoly.emplace_back(p.x, p.y);
  }
  constexpr float kHoleMarginMm = 1.8f;
  auto inHole = [&](const vec3& p, const std::vector<vec2>& poly) {
    if (p.z < -25.0f) return false;
    const vec2 xy{p.x, p.y};
    return pointInPolygon(xy, poly) || distToPolygon(xy, poly) < kHoleMarginMm;
  };
  const int ncell = nc - 1, nrow = nr - 1;
  std::vector<int> removed(static_cast<std::size_t>(ncell * nrow), 0);  // 0 kept, 1 mouth, 2 eye
  auto R = [&](int i, int j) -> int& { return removed[static_cast<std::size_t>(j * ncell + i)]; };
  for (int j = 0; j < nrow; ++j)
    for (int i = 0; i < ncell; ++i)
      for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        const vec3& p = h.pos[G(i + di, j + dj)];
        if (inHole(p, mouthPoly)) R(i, j) = 1;
        else if (inHole(p, eyePoly)) R(i, j) = 2;
      }
  // Cell state with the mirror across the midline column and nothing beyond the rows.
  auto cellAt = [&](int i, int j) -> int {
    if (j < 0 || j >= nrow) return 0;
    if (i >= ncell) i = 2 * ncell - 1 - i;
    if (i < 0) i = -1 - i;
    return R(i, j);
  };
  // Fill notches and pinches so that each hole's boundary is one simple loop.
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 0; j < nrow; ++j)
      for (int i = 0; i < ncell; ++i) {
        if (R(i, j) != 0) continue;
        for (int hole : {1, 2}) {
          const bool l = cellAt(i - 1, j) == hole, r = cellAt(i + 1, j) == hole;
          const bool d = cellAt(i, j - 1) == hole, u = cellAt(i, j + 1) == hole;
          // Two hole cells touching only at a corner of this cell.
          const bool pinch = (l && u && cellAt(i - 1, j + 1) != hole) ||
                             (u && r && cellAt(i + 1, j + 1) != hole) ||
                             (r && d && cellAt(i + 1, j - 1) != hole) ||
                             (d && l && cellAt(i - 1, j - 1) != hole);
          // Steps in the hole's edge right next to the loops make zipper triangles fold:
          // fill a cell in the corner of a step when it is that close.
          bool step = false;
          if (((l || r) && (u || d))) {
            const vec3 cc = 0.25f * (h.pos[G(i, j)] + h.pos[G(i + 1, j)] + h.pos[G(i + 1, j + 1)] + h.pos[G(i, j + 1)]);
            step = distToPolygon({cc.x, cc.y}, hole == 1 ? mouthPoly : eyePoly) < 9.0f;
          }
          if ((l && r) || (u && d) || (l + r + u + d >= 3) || pinch || step) {
            R(i, j) = hole;
            changed = true;
            break;
          }
        }
      }
  }
  if (std::getenv("FACEGEN_DEBUG")) {
    for (int j = nrow - 1; j >= 0; --j) {
      std::string line;
      for (int i = 0; i < ncell; ++i) line += ".me"[R(i, j)];
      fmt::print(stderr, "{:2} {}\n", j, line);
    }
  }
  // Grid quads that stay.
  for (int j = kNeckRows; j < nrow; ++j)
    for (int i = 0; i < ncell; ++i) {
      if (R(i, j) != 0) continue;
      const std::uint32_t a = G(i, j), b = G(i + 1, j), c = G(i + 1, j + 1), d = G(i, j + 1);
      // Split along the hairline where it crosses the quad diagonally, else along the
      // shorter diagonal; each triangle's material from where it lies.
      const bool acOnLine = onHairline[a] && onHairline[c], bdOnLine = onHairline[b] && onHairline[d];
      const bool splitAC = acOnLine || (!bdOnLine && glm::length(h.pos[a] - h.pos[c]) <= glm::length(h.pos[b] - h.pos[d]));
      if (splitAC) {
        skinTri(h, a, b, c);
        skinTri(h, a, c, d);
      } else {
        skinTri(h, a, b, d);
        skinTri(h, b, c, d);
      }
    }
  for (int i = 0; i < ncell; ++i) skinTri(h, G(i, nr - 1), G(i + 1, nr - 1), topPole);
  // The neck's and shoulders' rows: only the columns at least kNeckColumnDeg apart
  // (the face's columns are 3–5° apart; on the neck's smaller girth and its 25 mm rows
  // that made 12:1 slivers whose normals striped the neck), zipped by azimuth to the
  // head's lowest row.
  {
    constexpr float kNeckColumnRad = 7.0f * kPi / 180.0f;
    std::vector<int> cols{0};
    for (int i = 1; i < nc; ++i)
      if (i == nc - 1 || theta[static_cast<std::size_t>(i)] - theta[static_cast<std::size_t>(cols.back())] >= kNeckColumnRad)
        cols.push_back(i);
    if (theta[static_cast<std::size_t>(nc - 1)] - theta[static_cast<std::size_t>(cols[cols.size() - 2])] < 0.5f * kNeckColumnRad &&
        cols.size() > 2)
      cols.erase(cols.end() - 2);  // no sliver column beside the front midline
    for (int j = 0; j + 1 < kNeckRows; ++j)
      for (std::size_t c = 0; c + 1 < cols.size(); ++c) {
        const std::uint32_t a = G(cols[c], j), b = G(cols[c + 1], j), cc = G(cols[c + 1], j + 1), d = G(cols[c], j + 1);
        if (glm::length(h.pos[a] - h.pos[cc]) <= glm::length(h.pos[b] - h.pos[d])) {
          skinTri(h, a, b, cc);
          skinTri(h, a, cc, d);
        } else {
          skinTri(h, a, b, d);
          skinTri(h, b, cc, d);
        }
      }
    // The top neck row (sparse) to the head's lowest row (every column).
    const int top = kNeckRows - 1;
    std::size_t p = 0;
    int q = 0;
    while (p + 1 < cols.size() || q + 1 < nc) {
      const bool lower = q + 1 >= nc ||
                         (p + 1 < cols.size() && theta[static_cast<std::size_t>(cols[p + 1])] <= theta[static_cast<std::size_t>(q + 1)]);
      if (lower) {
        skinTri(h, G(cols[p], top), G(cols[p + 1], top), G(q, top + 1));
        ++p;
      } else {
        skinTri(h, G(cols[p], top), G(q + 1, top + 1), G(q, top + 1));
        ++q;
      }
    }
    for (std::size_t c = 0; c + 1 < cols.size(); ++c) skinTri(h, G(cols[c], 0), bottomPole, G(cols[c + 1], 0));
  }
  // Each hole's boundary, as directed edges of its cells (counter-clockwise round the hole).
  auto boundary = [&](int hole) {
    std::map<std::uint32_t, std::uint32_t> next;
    std::map<std::uint32_t, int> incoming;
    for (int j = 0; j < nrow; ++j)
      for (int i = 0; i < ncell; ++i) {
        if (R(i, j) != hole) continue;
        const std::uint32_t a = G(i, j), b = G(i + 1, j), c = G(i + 1, j + 1), d = G(i, j + 1);
        const std::array<std::tuple<std::uint32_t, std::uint32_t, int, int>, 4> edges{
            {{a, b, i, j - 1}, {b, c, i + 1, j}, {c, d, i, j + 1}, {d, a, i - 1, j}}};
        for (const auto& [from, to, ni, nj] : edges) {
          if (cellAt(ni, nj) == hole) continue;
          if (ni >= ncell) continue;  // the midline column: continues in the mirror half
          if (next.count(from))
            throw core::InternalError(fmt::format("facegen: hole {} boundary is not simple at cell ({}, {})", hole, i, j));
          next[from] = to;
          ++incoming[to];
        }
      }
    return std::pair{next, incoming};
  };
  {  // mouth: an open chain from the top midline vertex round the right to the bottom one
    auto [next, incoming] = boundary(1);
    std::uint32_t start = 0;
    int starts = 0;
    for (const auto& [from, to] : next)
      if (!incoming.count(from)) {
        start = from;
        ++starts;
      }
    if (starts != 1) throw core::InternalError("facegen: the mouth hole's boundary is not one chain");
    std::vector<std::uint32_t> outer{start};
    while (next.count(outer.back())) outer.push_back(next[outer.back()]);
    if (outer.size() != next.size() + 1 || !h.midline[outer.front()] || !h.midline[outer.back()])
      throw core::InternalError("facegen: the mouth hole's boundary does not run midline to midline");
    std::vector<std::uint32_t> ringChain;
    for (int m = kMouthTop; m <= kMouthBottom; ++m)
      ringChain.push_back(mouth[kMouthRingCount - 1][static_cast<std::size_t>(m)]);
    zipper(h, ringChain, outer, {0.0f, kStomionY - 3.0f});
  }
  {  // eye: a closed loop
    auto [next, incoming] = boundary(2);
    if (next.empty()) throw core::InternalError("facegen: no eye hole");
    // Start at the grid vertex nearest in angle to the outer ring's vertex 0.
    const vec2 centre{-32.0f, 3.0f};
    const vec3& r0 = h.pos[eye[kEyeRingCount - 1][0]];
    const float a0 = std::atan2(r0.y - centre.y, r0.x - centre.x);
    std::uint32_t start = next.begin()->first;
    float best = 1e9f;
    for (const auto& [from, to] : next) {
      const vec3& p = h.pos[from];
      float da = std::abs(std::remainder(std::atan2(p.y - centre.y, p.x - centre.x) - a0, 2.0f * kPi));
      if (da < best) {
        best = da;
        start = from;
      }
    }
    std::vector<std::uint32_t> outer{start};
    while (true) {
      const std::uint32_t n = next.at(outer.back());
      outer.push_back(n);
      if (n == start) break;
      if (outer.size() > next.size() + 1) throw core::InternalError("facegen: the eye hole's boundary is not one loop");
    }
    if (outer.size() != next.size() + 1) throw core::InternalError("facegen: the eye hole's boundary is not one loop");
    std::vector<std::uint32_t> ringChain;
    for (int m = 0; m <= kEyeLoop; ++m)
      ringChain.push_back(eye[kEyeRingCount - 1][static_cast<std::size_t>(m % kEyeLoop)]);
    const std::size_t firstZipTri = h.tris.size();
    zipper(h, ringChain, outer, centre);
    relaxEyeSeam(h, outer, firstZipTri, onHairline);
  }

  addEar(h);

  // --- the tongue: a flattened ellipsoid on the floor of the mouth --------------------
  // It lies in the lower dental arch, below the occlusal plane, its tip ~4 mm behind the
  // lower incisors' lingual faces, its sides clear of the lower gums and its back of the
  // cavity's floor, so that the tongue's rig (rig.cpp, buildTongue) can raise it without
  // going through the teeth or the mouth's walls.
  {
    constexpr int kLon = 10, kLat = 6;  // half: longitudes −π..0
    const vec3 c{0.0f, kStomionY - 5.5f, -19.5f};
    const vec3 r{12.0f, 4.5f, 16.0f};
    std::vector<std::vector<std::uint32_t>> t(kLat, std::vector<std::uint32_t>(kLon + 1));
    for (int la = 0; la < kLat; ++la) {
      const float ph = -kPi / 2.0f + kPi * static_cast<float>(la + 1) / (kLat + 1);
      for (int lo = 0; lo <= kLon; ++lo) {
        const float th = -kPi + kPi * static_cast<float>(lo) / kLon;
        vec3 p = c + r * gridDir(th, ph);
        if (p.y > c.y) p.y = c.y + (p.y - c.y) * 0.8f;  // flatter on top
        t[static_cast<std::size_t>(la)][static_cast<std::size_t>(lo)] =
            h.add(p, lo == 0 || lo == kLon, Part::kTongue);
      }
    }
    const std::uint32_t bot = h.add(c - vec3(0.0f, r.y, 0.0f), true, Part::kTongue);
    const std::uint32_t top = h.add(c + vec3(0.0f, r.y * 0.8f, 0.0f), true, Part::kTongue);
    for (int la = 0; la + 1 < kLat; ++la)
      for (int lo = 0; lo < kLon; ++lo) {
        const auto a = t[static_cast<std::size_t>(la)][static_cast<std::size_t>(lo)];
        const auto b = t[static_cast<std::size_t>(la)][static_cast<std::size_t>(lo + 1)];
        const auto cc = t[static_cast<std::size_t>(la + 1)][static_cast<std::size_t>(lo + 1)];
        const auto d = t[static_cast<std::size_t>(la + 1)][static_cast<std::size_t>(lo)];
        h.tri(a, b, cc, Material::kTongue);
        h.tri(a, cc, d, Material::kTongue);
      }
    for (int lo = 0; lo < kLon; ++lo) {
      h.tri(t[0][static_cast<std::size_t>(lo)], bot, t[0][static_cast<std::size_t>(lo + 1)], Material::kTongue);
      h.tri(t[kLat - 1][static_cast<std::size_t>(lo)], t[kLat - 1][static_cast<std::size_t>(lo + 1)], top,
            Material::kTongue);
    }
  }

  addNostril(h);

  // --- drop unused vertices, mirror, and fill in the rig's per-vertex data ------------
  std::vector<std::int64_t> remap(h.pos.size(), -1);
  for (const uvec3& t : h.tris)
    for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
  std::vector<std::uint32_t> keep;
  for (std::size_t v = 0; v < h.pos.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<std::int64_t>(keep.size());
      keep.push_back(static_cast<std::uint32_t>(v));
    }
  const std::size_t nRight = keep.size();
  std::vector<std::uint32_t> mirrorIdx(nRight);
  std::vector<std::uint32_t> src;  // half-mesh vertex of every full vertex
  for (std::uint32_t v : keep) src.push_back(v);
  for (std::size_t i = 0; i < nRight; ++i) {
    if (h.midline[keep[i]]) {
      mirrorIdx[i] = static_cast<std::uint32_t>(i);
    } else {
      mirrorIdx[i] = static_cast<std::uint32_t>(src.size());
      src.push_back(keep[i]);
    }
  }
  face::TriMesh& skin = face.skin;
  skin = {};
  const std::size_t n = src.size();
  skin.positions.resize(n);
  std::vector<std::uint32_t> mirrorOf(n);
  for (std::size_t i = 0; i < nRight; ++i) {
    const vec3 p = h.pos[keep[i]];
    skin.positions[i] = p;
    mirrorOf[i] = mirrorIdx[i];
    if (mirrorIdx[i] != i) {
      skin.positions[mirrorIdx[i]] = {-p.x, p.y, p.z};
      mirrorOf[mirrorIdx[i]] = static_cast<std::uint32_t>(i);
    }
  }
  for (std::size_t t = 0; t < h.tris.size(); ++t) {
    const uvec3& tr = h.tris[t];
    const uvec3 r{static_cast<std::uint32_t>(remap[tr.x]), static_cast<std::uint32_t>(remap[tr.y]),
                  static_cast<std::uint32_t>(remap[tr.z])};
    skin.triangles.push_back(r);
    skin.materials.push_back(h.mats[t]);
  }
  for (std::size_t t = 0; t < h.tris.size(); ++t) {
    const uvec3 r = skin.triangles[t];
    const uvec3 m{mirrorIdx[r.x], mirrorIdx[r.z], mirrorIdx[r.y]};
    // A triangle with all three corners on the midline is its own mirror image.
    if (m.x == r.x && m.y == r.z && m.z == r.y) continue;
    skin.triangles.push_back(m);
    skin.materials.push_back(skin.materials[t]);
  }
  face.mirrorOf = mirrorOf;
  face.upperLidWeights.assign(n, 0.0f);
  face.lowerLidWeights.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    face.upperLidWeights[i] = h.upperLid[src[i]];
    face.lowerLidWeights[i] = h.lowerLid[src[i]];
  }

  // Jaw weights (paper section 4.3, Figure 1): 1 on the chin and lower lip, 0 on the
  // upper face, a smooth band through the mouth corners that widens over the cheeks.
  face.jawWeights.assign(n, 0.0f);
  face.vertexTags.assign(n, face::VertexTag::kUpper);
  face.regions.assign(n, face::Region::kUpper);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t hv = src[i];
    const vec3 p = skin.positions[i];
    const float ax = std::abs(p.x);
    float w = 0.0f;
    face::VertexTag tag = face::VertexTag::kBoth;
    switch (h.part[hv]) {
      case Part::kTongue:
        w = 1.0f;
        tag = face::VertexTag::kJawRot;
        break;
      case Part::kCavity:
        w = h.cavityWeight[hv];
        tag = face::VertexTag::kJawRot;
        break;
      case Part::kEyeCup:
      case Part::kEar:
        w = 0.0f;
        break;
      case Part::kSkin:
      case Part::kLipInner: {
        // Height below the line of the closed lips, extended back and up to the joints.
        const float line = lipLineY(std::min(ax, kMouthHalfWidth)) + 0.36f * std::max(8.0f - p.z, 0.0f);
        const float below = line - p.y;
        const float band = 5.0f + 0.75f * std::max(ax - 22.0f, 0.0f) + 0.1f * std::max(8.0f - p.z, 0.0f);
        const float base = smoothstep(-band, band, below);
        const float lipX = ax / h.lipScale[hv];
        const float corner = smoothstep(kMouthHalfWidth - 15.0f, kMouthHalfWidth - 0.5f, lipX);
        const int side = h.lipSide[hv];
        if (side > 0) w = base * corner;
        else if (side < 0) w = 1.0f - (1.0f - base) * corner;
        else w = base;
        // Nothing behind the jaw joints or down the neck follows the jaw.
        const float mandibleBorder = kMentonY + 0.42f * std::max(8.0f - p.z, 0.0f);
        const float underJaw = mandibleBorder - p.y;
        w *= smoothstep(-96.0f, -70.0f, p.z) * (1.0f - smoothstep(0.0f, 60.0f, underJaw));
        break;
      }
    }
    if (w < 1e-3f) w = 0.0f;
    if (w > 0.999f) w = 1.0f;
    face.jawWeights[i] = w;
    face::Region region = face::Region::kIntermediate;
    if (w == 0.0f) region = face::Region::kUpper;
    if (w == 1.0f) region = face::Region::kLower;
    face.regions[i] = region;
    if (tag != face::VertexTag::kJawRot) {
      tag = region == face::Region::kUpper   ? face::VertexTag::kUpper
            : region == face::Region::kLower ? face::VertexTag::kLower
                                             : face::VertexTag::kBoth;
    }
    face.vertexTags[i] = tag;
  }
}

}  // namespace faceanim::facegen
