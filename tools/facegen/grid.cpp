// The skin's grid: columns of azimuth and rows of elevation, cast from a point inside
// the head onto the sculpt's surface, with the grid vertices next to the hairline moved
// onto it. Below the head's lowest row the neck, the trapezius and the shoulders are not
// star-shaped from that point: their rows are cast horizontally from the neck's axis
// (neck.cpp stitches them). The holes for the mouth and the eye are cut by holes.cpp.

#include <cmath>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {
namespace {

using glm::vec3;

/// The point the head's rows are cast from: the whole head above the neck is
/// star-shaped from it.
constexpr vec3 kGridOrigin{0.0f, -12.0f, -66.0f};
/// Longer than any ray from inside the head (or the neck's axis) to its surface.
constexpr float kRayReachMm = 400.0f;
/// The head's lowest rows would pass over the shoulders to their far side: they take
/// the ray's first exit instead (those rows pass below the ears, so nothing overhangs).
constexpr float kFirstExitBelowRad = degToRad(-35.0f);

/// The outermost surface point along `dir` from the grid's origin.
vec3 castFromGridOrigin(const vec3& dir) {
  return castInward(kGridOrigin, dir, kRayReachMm);
}

/// The grid's surface point at azimuth θ and elevation φ.
vec3 gridSurface(float thetaRad, float phiRad) {
  return castFromGridOrigin(gridDir(thetaRad, phiRad));
}

/// `n` values evenly spaced from `from` (included) towards `to` (not included).
void span(std::vector<float>& out, float from, float to, int n) {
  for (int i = 0; i < n; ++i)
    out.push_back(from + (to - from) * static_cast<float>(i) / static_cast<float>(n));
}

/// Column azimuths of the right half, from the back (−π) to the front midline (0):
/// sparse over the back of the head, denser over the ears and the cheeks, densest
/// over the nose.
std::vector<float> gridTheta() {
  std::vector<float> t;
  span(t, -180.0f, -125.0f, 3);
  span(t, -125.0f, -70.0f, 10);
  span(t, -70.0f, -25.0f, 10);
  span(t, -25.0f, 0.0f, 8);
  t.push_back(0.0f);
  for (float& x : t) x *= kPi / 180.0f;
  t.front() = -kPi;
  return t;
}

/// Elevation rows: sparse on the neck and the crown, dense over the face.
std::vector<float> gridPhi() {
  std::vector<float> phi;
  // Under the chin: two rows below −60° whose elevation underChinPhi narrows away from
  // the front, so that the submental plane has rows of its own.
  phi.push_back(-69.0f);
  phi.push_back(-64.0f);
  span(phi, -60.0f, 27.0f, 28);
  span(phi, 27.0f, 84.0f, 6);  // over the hair: six rows, so that its outline stays round
  phi.push_back(84.0f);
  for (float& p : phi) p *= kPi / 180.0f;
  return phi;
}

/// The rows below −60° cover the under-chin plane at the front; at the sides and the
/// back, where the −60° row already lies on the neck, they close up to it.
float underChinPhi(float phi, float theta) {
  const float lowest = degToRad(-60.0f);
  if (phi < lowest) {
    const float front = 1.0f - smoothstep(degToRad(25.0f), degToRad(65.0f), std::abs(theta));
    phi = lowest + (phi - lowest) * (0.15f + 0.85f * front);
  }
  // Behind the ears the rays below −50° graze the nape and would reach far down it:
  // close them up too, and leave the nape to the neck's rows.
  const float knee = degToRad(-50.0f);
  if (phi >= knee) return phi;
  const float back = smoothstep(degToRad(90.0f), degToRad(140.0f), std::abs(theta));
  return knee + (phi - knee) * (1.0f - 0.8f * back);
}

/// Bisects the interval [lo, hi] (in which `below` changes from true at lo to false at
/// hi) 24 times and returns its upper end.
template <class Below>
float bisectUpper(float lo, float hi, Below below) {
  for (int it = 0; it < 24; ++it) {
    const float mid = 0.5f * (lo + hi);
    (below(mid) ? lo : hi) = mid;
  }
  return hi;
}

/// Vertex `k` (0 = just below the head's lowest row) of the neck's rows in the column at
/// azimuth `thetaRad`, whose head row lies at height `topY`.
vec3 neckRowPoint(float thetaRad, float topY, int k) {
  // Each column's rows evenly spaced in height from just below the head's lowest row
  // down to the skin's bottom row, cast horizontally from the neck's axis.
  const float t = static_cast<float>(k + 1) / static_cast<float>(kNeckRows);
  const float y = topY + (kSkinBottomRowY - topY) * t;
  return castInward({0.0f, y, neckAxisZ(y)}, gridDir(thetaRad, 0.0f), kRayReachMm);
}

}  // namespace

vec3 gridDir(float thetaRad, float phiRad) {
  return {std::cos(phiRad) * std::sin(thetaRad), std::sin(phiRad),
          std::cos(phiRad) * std::cos(thetaRad)};
}

Grid castGrid(HalfMesh& h) {
  Grid g;
  g.thetaRad = gridTheta();
  g.phiRad = gridPhi();
  g.columns = static_cast<int>(g.thetaRad.size());
  g.rows = static_cast<int>(g.phiRad.size()) + kNeckRows;
  const int nc = g.columns, nr = g.rows;
  // Rows 0..kNeckRows−1 are the neck's (bottom up), the rest the head's.
  std::vector<vec3> pos(static_cast<std::size_t>(nc * nr));
  auto P = [&](int i, int j) -> vec3& { return pos[static_cast<std::size_t>(j * nc + i)]; };
  for (int j = kNeckRows; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      const float th = g.theta(i);
      const float ph = underChinPhi(g.phi(j), th);
      const vec3 dir = gridDir(th, ph);
      P(i, j) = ph < kFirstExitBelowRad ? castOutward(kGridOrigin, dir, kRayReachMm)
                                        : castFromGridOrigin(dir);
    }
  for (int i = 0; i < nc; ++i)
    for (int k = 0; k < kNeckRows; ++k)
      P(i, kNeckRows - 1 - k) = neckRowPoint(g.theta(i), P(i, kNeckRows).y, k);
  g.ids.resize(pos.size());
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i)
      g.ids[static_cast<std::size_t>(j * nc + i)] =
          h.add(P(i, j), i == 0 || i == nc - 1, Part::kSkin);
  return g;
}

void snapToHairline(HalfMesh& h, const Grid& g) {
  // In each column, the grid vertex nearest the hairline moves up or down the column onto it.
  for (int i = 0; i < g.columns; ++i) {
    const float th = g.theta(i);
    for (int j = kNeckRows; j + 1 < g.rows; ++j) {
      const float f0 = aboveHairline(h.pos[g.at(i, j)]), f1 = aboveHairline(h.pos[g.at(i, j + 1)]);
      if (!(f0 < 0.0f && f1 >= 0.0f)) continue;
      const float onLine = bisectUpper(g.phi(j), g.phi(j + 1), [&](float ph) {
        return aboveHairline(gridSurface(th, ph)) < 0.0f;
      });
      const std::uint32_t v = -f0 < f1 ? g.at(i, j) : g.at(i, j + 1);
      vec3 p = gridSurface(th, onLine);
      if (h.midline[v]) p.x = 0.0f;
      h.pos[v] = p;
      h.onHairline[v] = 1;
    }
  }
  // Where the hairline runs steeply (the sideburns, behind the ears) it crosses rows
  // between columns and the columns' moves leave steps: move, in each such row, the
  // vertex nearer the line sideways onto it.
  for (int j = kNeckRows; j < g.rows; ++j) {
    const float ph = g.phi(j);
    if (ph < kFirstExitBelowRad) continue;
    for (int i = 0; i + 1 < g.columns; ++i) {
      const std::uint32_t a = g.at(i, j), b = g.at(i + 1, j);
      if (h.onHairline[a] || h.onHairline[b]) continue;
      const float fa = aboveHairline(h.pos[a]), fb = aboveHairline(h.pos[b]);
      if ((fa < 0.0f) == (fb < 0.0f) || std::abs(headAzimuth(h.pos[a])) < 1.0f) continue;
      const float onLine = bisectUpper(g.theta(i), g.theta(i + 1), [&](float th) {
        return (aboveHairline(gridSurface(th, ph)) < 0.0f) == (fa < 0.0f);
      });
      const std::uint32_t v = std::abs(fa) < std::abs(fb) ? a : b;
      if (h.midline[v]) continue;
      h.pos[v] = gridSurface(onLine, ph);
      h.onHairline[v] = 1;
    }
  }
}

Poles addPoles(HalfMesh& h) {
  Poles p;
  p.bottom = h.add(castInward({0.0f, kSkinBottomRowY, neckAxisZ(kSkinBottomRowY)},
                              {0.0f, -1.0f, 0.0f}, kRayReachMm),
                   true, Part::kSkin);
  p.top = h.add(castFromGridOrigin({0.0f, 1.0f, 0.0f}), true, Part::kSkin);
  return p;
}

void triangulateGrid(HalfMesh& h, const Grid& g, const Holes& holes, std::uint32_t topPole) {
  for (int j = kNeckRows; j < g.rows - 1; ++j)
    for (int i = 0; i < g.columns - 1; ++i) {
      if (holes(i, j) != Cell::kKept) continue;
      const std::uint32_t a = g.at(i, j), b = g.at(i + 1, j), c = g.at(i + 1, j + 1),
                          d = g.at(i, j + 1);
      // Split along the hairline where it crosses the quad diagonally, else along the
      // shorter diagonal; each triangle's material from where it lies.
      const bool acOnLine = h.onHairline[a] && h.onHairline[c],
                 bdOnLine = h.onHairline[b] && h.onHairline[d];
      skinQuadSplit(h, a, b, c, d, acOnLine || (!bdOnLine && acIsShorter(h, a, b, c, d)));
    }
  for (int i = 0; i < g.columns - 1; ++i)
    skinTri(h, g.at(i, g.rows - 1), g.at(i + 1, g.rows - 1), topPole);
}

}  // namespace faceanim::facegen
