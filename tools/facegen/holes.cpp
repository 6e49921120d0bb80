// The holes cut in the grid for the mouth's and the eye's loops, and the seams that
// stitch each hole's edge to the outermost loop: the cells with a corner inside (or near)
// a loop's outline are removed, the notches and pinches filled so that each hole's
// boundary is one simple chain (the mouth: midline to midline) or loop (the eye), and
// the two are zipped together.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/error.h"
#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {
namespace {

using glm::uvec3;
using glm::vec2;
using glm::vec3;

/// Grid vertices this close to an outline (front view) count as inside it.
constexpr float kHoleMarginMm = 1.8f;
/// Steps in a hole's edge this close to its loops make the zipper's triangles fold.
constexpr float kStepNearLoopMm = 9.0f;
/// Only grid vertices in front of this depth can lie in a hole (the outlines are front
/// views; the back of the head overlaps them).
constexpr float kHoleBehindZ = -25.0f;
/// The centre the mouth's seam is zipped round (front view).
constexpr vec2 kMouthSeamCentre{0.0f, kStomionY - 3.0f};

/// Whether p lies inside the closed polygon `poly` (even-odd rule).
bool pointInPolygon(const vec2& p, const std::vector<vec2>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const vec2 &a = poly[i], &b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

/// The distance from p to the nearest edge of the closed polygon `poly`.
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
void zipChains(HalfMesh& h, const std::vector<std::uint32_t>& inner,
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
    bool advanceInner = j + 1 >= outer.size() || (i + 1 < inner.size() && ai[i + 1] < ao[j + 1]);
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
void relaxEyeSeam(HalfMesh& h, const std::vector<std::uint32_t>& holeEdge,
                  std::size_t firstZipTri) {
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
    return !loop[v] && !h.midline[v] && h.part[v] == Part::kSkin && !h.onHairline[v];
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

/// Whether a grid vertex at p lies in the hole of the outline `poly`.
bool inHole(const vec3& p, const std::vector<vec2>& poly) {
  if (p.z < kHoleBehindZ) return false;
  const vec2 xy{p.x, p.y};
  return pointInPolygon(xy, poly) || distToPolygon(xy, poly) < kHoleMarginMm;
}

/// A hole's boundary as directed edges of its cells (counter-clockwise round the hole):
/// `next` maps each edge's start to its end, `incoming` counts the edges ending at a vertex.
struct Boundary {
  std::map<std::uint32_t, std::uint32_t> next;
  std::map<std::uint32_t, int> incoming;
};

Boundary holeBoundary(const Grid& g, const Holes& holes, Cell hole) {
  Boundary out;
  for (int j = 0; j < holes.rows; ++j)
    for (int i = 0; i < holes.columns; ++i) {
      if (holes(i, j) != hole) continue;
      const std::uint32_t a = g.at(i, j), b = g.at(i + 1, j), c = g.at(i + 1, j + 1),
                          d = g.at(i, j + 1);
      const std::array<std::tuple<std::uint32_t, std::uint32_t, int, int>, 4> edges{
          {{a, b, i, j - 1}, {b, c, i + 1, j}, {c, d, i, j + 1}, {d, a, i - 1, j}}};
      for (const auto& [from, to, ni, nj] : edges) {
        if (holes.at(ni, nj) == hole) continue;
        if (ni >= holes.columns) continue;  // the midline column: continues in the mirror half
        if (out.next.count(from))
          throw core::InternalError(
              fmt::format("facegen: hole {} boundary is not simple at cell ({}, {})",
                          static_cast<int>(hole), i, j));
        out.next[from] = to;
        ++out.incoming[to];
      }
    }
  return out;
}

}  // namespace

Cell Holes::at(int i, int j) const {
  if (j < 0 || j >= rows) return Cell::kKept;
  if (i >= columns) i = 2 * columns - 1 - i;
  if (i < 0) i = -1 - i;
  return (*this)(i, j);
}

Holes cutHoles(const HalfMesh& h, const Grid& g, const std::vector<vec2>& mouth,
               const std::vector<vec2>& eye) {
  Holes holes;
  holes.columns = g.columns - 1;
  holes.rows = g.rows - 1;
  holes.cells.assign(static_cast<std::size_t>(holes.columns * holes.rows), Cell::kKept);
  for (int j = 0; j < holes.rows; ++j)
    for (int i = 0; i < holes.columns; ++i)
      for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        const vec3& p = h.pos[g.at(i + di, j + dj)];
        if (inHole(p, mouth))
          holes(i, j) = Cell::kMouth;
        else if (inHole(p, eye))
          holes(i, j) = Cell::kEye;
      }
  // Fill notches and pinches so that each hole's boundary is one simple loop.
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 0; j < holes.rows; ++j)
      for (int i = 0; i < holes.columns; ++i) {
        if (holes(i, j) != Cell::kKept) continue;
        for (Cell hole : {Cell::kMouth, Cell::kEye}) {
          const bool l = holes.at(i - 1, j) == hole, r = holes.at(i + 1, j) == hole;
          const bool d = holes.at(i, j - 1) == hole, u = holes.at(i, j + 1) == hole;
          // Two hole cells touching only at a corner of this cell.
          const bool pinch = (l && u && holes.at(i - 1, j + 1) != hole) ||
                             (u && r && holes.at(i + 1, j + 1) != hole) ||
                             (r && d && holes.at(i + 1, j - 1) != hole) ||
                             (d && l && holes.at(i - 1, j - 1) != hole);
          // Fill a cell in the corner of a step when it is close to the loops.
          bool step = false;
          if (((l || r) && (u || d))) {
            const vec3 cc = 0.25f * (h.pos[g.at(i, j)] + h.pos[g.at(i + 1, j)] +
                                     h.pos[g.at(i + 1, j + 1)] + h.pos[g.at(i, j + 1)]);
            step =
                distToPolygon({cc.x, cc.y}, hole == Cell::kMouth ? mouth : eye) < kStepNearLoopMm;
          }
          if ((l && r) || (u && d) || (l + r + u + d >= 3) || pinch || step) {
            holes(i, j) = hole;
            changed = true;
            break;
          }
        }
      }
  }
  if (std::getenv("FACEGEN_DEBUG")) {
    for (int j = holes.rows - 1; j >= 0; --j) {
      std::string line;
      for (int i = 0; i < holes.columns; ++i) line += ".me"[static_cast<int>(holes(i, j))];
      fmt::print(stderr, "{:2} {}\n", j, line);
    }
  }
  return holes;
}

void stitchMouth(HalfMesh& h, const Grid& g, const Holes& holes, const Ring& mouthOuter,
                 const EdgeMidpoints& split) {
  // An open chain from the top midline vertex round the right to the bottom one.
  auto [next, incoming] = holeBoundary(g, holes, Cell::kMouth);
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
  std::vector<std::uint32_t> withMidpoints{outer.front()};
  for (std::size_t k = 1; k < outer.size(); ++k) {
    if (const auto it = split.find(std::minmax(outer[k - 1], outer[k])); it != split.end())
      withMidpoints.push_back(it->second);
    withMidpoints.push_back(outer[k]);
  }
  outer = std::move(withMidpoints);
  std::vector<std::uint32_t> ringChain;
  for (int m = kMouthTop; m <= kMouthBottom; ++m) ringChain.push_back(mouthOuter[m]);
  zipChains(h, ringChain, outer, kMouthSeamCentre);
}

void stitchEye(HalfMesh& h, const Grid& g, const Holes& holes, const Ring& eyeOuter) {
  // A closed loop, starting at the grid vertex nearest in angle to the outer ring's vertex 0.
  auto [next, incoming] = holeBoundary(g, holes, Cell::kEye);
  if (next.empty()) throw core::InternalError("facegen: no eye hole");
  const vec2 centre = kRightOrbitCentre;
  const vec3& r0 = h.pos[eyeOuter[0]];
  const float a0 = std::atan2(r0.y - centre.y, r0.x - centre.x);
  std::uint32_t start = next.begin()->first;
  float best = 1e9f;
  for (const auto& [from, to] : next) {
    const vec3& p = h.pos[from];
    float da =
        std::abs(std::remainder(std::atan2(p.y - centre.y, p.x - centre.x) - a0, 2.0f * kPi));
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
    if (outer.size() > next.size() + 1)
      throw core::InternalError("facegen: the eye hole's boundary is not one loop");
  }
  if (outer.size() != next.size() + 1)
    throw core::InternalError("facegen: the eye hole's boundary is not one loop");
  std::vector<std::uint32_t> ringChain;
  for (int m = 0; m <= kEyeLoop; ++m) ringChain.push_back(eyeOuter[m % kEyeLoop]);
  const std::size_t firstZipTri = h.tris.size();
  zipChains(h, ringChain, outer, centre);
  relaxEyeSeam(h, outer, firstZipTri);
}

}  // namespace faceanim::facegen
