// The skin's grid: columns of azimuth and rows of elevation, cast from a point inside
// the head onto the sculpt's surface, with the grid vertices next to the hairline moved
// onto it. Below the head's lowest row the neck, the trapezius and the shoulders are not
// star-shaped from that point: their rows are cast horizontally from the neck's axis
// (neck.cpp stitches them). The holes for the mouth and the eye are cut by holes.cpp.

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <tuple>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {
namespace {

using glm::vec3;

/// The point the head's rows are cast from: the whole head above the neck is
/// star-shaped from it.
constexpr vec3 kGridOrigin{0.0f, -12.0f, -66.0f};
/// The box (mm, on the right half) whose grid cells NoseRefinement splits: the nose's
/// underside from the alar base to the columella, above the mouth's loops.
constexpr float kNoseUndersideHalfWidthMm = 22.0f;
constexpr float kNoseUndersideBottomY = -49.0f, kNoseUndersideTopY = -31.0f;
constexpr float kNoseUndersideBackZ = 5.0f;
/// The top of the box whose vertices relaxNoseUnderside evens out.
constexpr float kNoseRelaxTopY = -22.0f;
/// Rounds of relaxNoseUnderside's smoothing.
constexpr int kNoseRelaxIterations = 20;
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
/// sparse over the back of the head (two columns 27.5° apart under the hair and down
/// the nape, which pay for the nose's split cells), denser over the ears and the
/// cheeks, densest over the nose.
std::vector<float> gridTheta() {
  std::vector<float> t;
  span(t, -180.0f, -125.0f, 2);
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

/// The head's grid point at azimuth θ and elevation φ (before underChinPhi), as
/// castGrid places its vertices.
vec3 headGridPoint(float thetaRad, float phiRad) {
  const float ph = underChinPhi(phiRad, thetaRad);
  const vec3 dir = gridDir(thetaRad, ph);
  return ph < kFirstExitBelowRad ? castOutward(kGridOrigin, dir, kRayReachMm)
                                 : castFromGridOrigin(dir);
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

/// The nose's underside (the alar base, the nostril sill, the columella's foot and the
/// subnasale) turns through 70-100° within a few millimetres, more than the grid's
/// ~4.7 mm cells there can carry: folded over one cell's edge, it showed as a dark
/// pointed notch under each wing. The cells there are split in four (their edges'
/// midpoints and their centre cast onto the sculpt like the grid's own vertices), and
/// each kept cell next to them fans from the midpoints on its edges, so that the mesh has
/// no T-junctions.
class NoseRefinement {
 public:
  NoseRefinement(HalfMesh& h, const Grid& g, const Holes& holes) : g_(g), holes_(holes) {
    split_.assign(holes.cells.size(), 0);
    for (int j = kNeckRows; j < g.rows - 1; ++j)
      for (int i = 0; i < g.columns - 1; ++i) split_[index(i, j)] = splits(h, i, j) ? 1 : 0;
  }

  /// Adds the triangles of cell (i, j) if it is split or borders a split cell; false
  /// (nothing added) for a plain cell.
  bool triangulate(HalfMesh& h, int i, int j) {
    // Round the cell counter-clockwise: its corners and the midpoints of split edges (an
    // edge on the mouth hole's edge gets its midpoint here too, for stitchMouth).
    const std::uint32_t a = g_.at(i, j), b = g_.at(i + 1, j), c = g_.at(i + 1, j + 1),
                        d = g_.at(i, j + 1);
    const int mids[4][3] = {{0, i, j}, {1, i + 1, j}, {0, i, j + 1}, {1, i, j}};
    const std::uint32_t corners[4] = {a, b, c, d};
    std::vector<std::uint32_t> loop;
    int firstMid = -1, midCount = 0;
    for (int e = 0; e < 4; ++e) {
      loop.push_back(corners[e]);
      if (!edgeSplit(mids[e][0], mids[e][1], mids[e][2])) continue;
      if (firstMid < 0) firstMid = static_cast<int>(loop.size());
      loop.push_back(midpoint(h, mids[e][0], mids[e][1], mids[e][2]));
      ++midCount;
    }
    if (midCount == 0) return false;
    const auto n = static_cast<int>(loop.size());
    auto at = [&](int k) { return loop[static_cast<std::size_t>(((k % n) + n) % n)]; };
    if (midCount == 1) {
      // One split edge: a fan from its midpoint over the cell's other corners.
      for (int k = 1; k + 1 < n; ++k)
        skinTri(h, at(firstMid), at(firstMid + k), at(firstMid + k + 1));
      return true;
    }
    // Two or more: a fan from the cell's centre (a split cell's four quarters, each cut
    // along its diagonal through the centre).
    const float th = 0.5f * (g_.theta(i) + g_.theta(i + 1)),
                ph = 0.5f * (g_.phi(j) + g_.phi(j + 1));
    const std::uint32_t centre = h.add(headGridPoint(th, ph), false, Part::kSkin);
    refined_.added.push_back(centre);
    for (int k = 0; k < n; ++k) skinTri(h, centre, at(k), at(k + 1));
    return true;
  }

  /// The midpoints of the split edges and the vertices added.
  const GridRefinement& refined() const { return refined_; }

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j * holes_.columns + i); }

  /// Whether cell (i, j) is a kept cell on the nose's underside (the mouth's seam takes
  /// in the midpoints on its hole's edge, stitchMouth).
  bool splits(const HalfMesh& h, int i, int j) const {
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (holes_.at(i + di, j + dj) == Cell::kEye) return false;
    if (holes_(i, j) != Cell::kKept) return false;
    const vec3 m = 0.25f * (h.pos[g_.at(i, j)] + h.pos[g_.at(i + 1, j)] +
                            h.pos[g_.at(i + 1, j + 1)] + h.pos[g_.at(i, j + 1)]);
    return std::abs(m.x) < kNoseUndersideHalfWidthMm && m.y > kNoseUndersideBottomY &&
           m.y < kNoseUndersideTopY && m.z > kNoseUndersideBackZ;
  }
  bool isSplit(int i, int j) const {
    if (j < kNeckRows || j >= g_.rows - 1) return false;
    if (i >= holes_.columns) i = 2 * holes_.columns - 1 - i;  // the mirror half's cell
    if (i < 0) return false;
    return split_[index(i, j)] != 0;
  }
  /// Edge kind 0 runs from (i, j) to (i + 1, j), kind 1 from (i, j) to (i, j + 1).
  bool edgeSplit(int kind, int i, int j) const {
    return kind == 0 ? isSplit(i, j) || isSplit(i, j - 1) : isSplit(i, j) || isSplit(i - 1, j);
  }
  std::uint32_t midpoint(HalfMesh& h, int kind, int i, int j) {
    const auto key = std::make_tuple(kind, i, j);
    if (const auto it = mid_.find(key); it != mid_.end()) return it->second;
    const bool onMidline = kind == 1 && i == g_.columns - 1;
    const float th = kind == 0 ? 0.5f * (g_.theta(i) + g_.theta(i + 1)) : g_.theta(i);
    const float ph = kind == 1 ? 0.5f * (g_.phi(j) + g_.phi(j + 1)) : g_.phi(j);
    const std::uint32_t v = h.add(headGridPoint(th, ph), onMidline, Part::kSkin);
    mid_.emplace(key, v);
    const std::uint32_t a = g_.at(i, j), b = kind == 0 ? g_.at(i + 1, j) : g_.at(i, j + 1);
    refined_.midpoints.emplace(std::minmax(a, b), v);
    refined_.added.push_back(v);
    return v;
  }

  const Grid& g_;
  const Holes& holes_;
  std::vector<std::uint8_t> split_;
  std::map<std::tuple<int, int, int>, std::uint32_t> mid_;
  GridRefinement refined_;
};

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
    for (int i = 0; i < nc; ++i) P(i, j) = headGridPoint(g.theta(i), g.phi(j));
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

GridRefinement triangulateGrid(HalfMesh& h, const Grid& g, const Holes& holes,
                               std::uint32_t topPole) {
  NoseRefinement fine(h, g, holes);
  for (int j = kNeckRows; j < g.rows - 1; ++j)
    for (int i = 0; i < g.columns - 1; ++i) {
      if (holes(i, j) != Cell::kKept) continue;
      const std::uint32_t a = g.at(i, j), b = g.at(i + 1, j), c = g.at(i + 1, j + 1),
                          d = g.at(i, j + 1);
      if (fine.triangulate(h, i, j)) continue;
      // Split along the hairline where it crosses the quad diagonally, else along the
      // shorter diagonal; each triangle's material from where it lies.
      const bool acOnLine = h.onHairline[a] && h.onHairline[c],
                 bdOnLine = h.onHairline[b] && h.onHairline[d];
      skinQuadSplit(h, a, b, c, d, acOnLine || (!bdOnLine && acIsShorter(h, a, b, c, d)));
    }
  for (int i = 0; i < g.columns - 1; ++i)
    skinTri(h, g.at(i, g.rows - 1), g.at(i + 1, g.rows - 1), topPole);
  return fine.refined();
}

void relaxNoseUnderside(HalfMesh& h, const Grid& g, const GridRefinement& refined) {
  // The split cells and the nose's sides above them, up to where the wings end.
  auto inBox = [](const vec3& p) {
    return std::abs(p.x) < kNoseUndersideHalfWidthMm && p.y > kNoseUndersideBottomY &&
           p.y < kNoseRelaxTopY && p.z > kNoseUndersideBackZ;
  };
  std::vector<std::uint8_t> moves(h.pos.size(), 0);
  for (const std::uint32_t v : g.ids) moves[v] = inBox(h.pos[v]) && !h.onHairline[v] ? 1 : 0;
  for (const std::uint32_t v : refined.added) moves[v] = inBox(h.pos[v]) ? 1 : 0;
  std::vector<std::vector<std::uint32_t>> ring(h.pos.size());
  for (const glm::uvec3& t : h.tris)
    for (int k = 0; k < 3; ++k)
      if (moves[t[k]]) {
        ring[t[k]].push_back(t[(k + 1) % 3]);
        ring[t[k]].push_back(t[(k + 2) % 3]);
      }
  // Onto the sculpt's surface: Newton steps along the field's gradient (fieldGradient is
  // the central difference over 0.1 mm, 0.1 × the gradient).
  auto project = [](vec3 p, bool mid) {
    for (int it = 0; it < 8; ++it) {
      const vec3 gr = fieldGradient(p);
      p -= headField(p) * 0.1f * gr / glm::dot(gr, gr);
      if (mid) p.x = 0.0f;
    }
    return p;
  };
  // Tangential Laplacian smoothing (each vertex halfway to its neighbours' mean, along the
  // surface), Jacobi-style so that the order of the vertices does not matter. A midline
  // vertex's neighbours in the mirror half are its neighbours' mirror images, so its mean
  // lies on the midline.
  for (int iteration = 0; iteration < kNoseRelaxIterations; ++iteration) {
    std::vector<vec3> next = h.pos;
    for (std::size_t v = 0; v < h.pos.size(); ++v) {
      if (!moves[v] || ring[v].empty()) continue;
      vec3 mean{0.0f};
      for (const std::uint32_t u : ring[v]) mean += h.pos[u];
      mean /= static_cast<float>(ring[v].size());
      const bool mid = h.midline[v] != 0;
      if (mid) mean.x = 0.0f;
      const vec3 n = glm::normalize(fieldGradient(h.pos[v]));
      vec3 d = mean - h.pos[v];
      d -= glm::dot(d, n) * n;
      next[v] = project(h.pos[v] + 0.5f * d, mid);
    }
    h.pos = std::move(next);
  }
}

}  // namespace faceanim::facegen
