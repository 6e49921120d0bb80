// The triangles of the neck's and shoulders' rows (the grid's rows 0..kNeckRows−1, cast
// from the neck's axis by grid.cpp): a sparser set of columns, the seam up to the head's
// lowest row and the cap round the bottom pole on the cut under the bust.

#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {
namespace {

/// The neck's columns lie at least this far apart in azimuth: the face's columns are
/// 3–5° apart, and on the neck's smaller girth and its 25 mm rows those made 12:1
/// slivers whose normals striped the neck.
constexpr float kNeckColumnRad = degToRad(7.0f);

/// The grid columns that the neck's rows keep: the first and the last, and in between
/// those at least kNeckColumnRad past the last kept one.
std::vector<int> neckColumns(const Grid& g) {
  std::vector<int> cols{0};
  for (int i = 1; i < g.columns; ++i)
    if (i == g.columns - 1 || g.theta(i) - g.theta(cols.back()) >= kNeckColumnRad)
      cols.push_back(i);
  if (g.theta(g.columns - 1) - g.theta(cols[cols.size() - 2]) < 0.5f * kNeckColumnRad &&
      cols.size() > 2)
    cols.erase(cols.end() - 2);  // no sliver column beside the front midline
  return cols;
}

}  // namespace

void triangulateNeck(HalfMesh& h, const Grid& g, std::uint32_t bottomPole) {
  const std::vector<int> cols = neckColumns(g);
  for (int j = 0; j + 1 < kNeckRows; ++j)
    for (std::size_t c = 0; c + 1 < cols.size(); ++c) {
      const std::uint32_t a = g.at(cols[c], j), b = g.at(cols[c + 1], j),
                          cc = g.at(cols[c + 1], j + 1), d = g.at(cols[c], j + 1);
      skinQuadSplit(h, a, b, cc, d, acIsShorter(h, a, b, cc, d));
    }
  // The top neck row (sparse) to the head's lowest row (every column), zipped by azimuth.
  const int top = kNeckRows - 1;
  std::size_t p = 0;
  int q = 0;
  while (p + 1 < cols.size() || q + 1 < g.columns) {
    const bool lower =
        q + 1 >= g.columns || (p + 1 < cols.size() && g.theta(cols[p + 1]) <= g.theta(q + 1));
    if (lower) {
      skinTri(h, g.at(cols[p], top), g.at(cols[p + 1], top), g.at(q, top + 1));
      ++p;
    } else {
      skinTri(h, g.at(cols[p], top), g.at(q + 1, top + 1), g.at(q, top + 1));
      ++q;
    }
  }
  for (std::size_t c = 0; c + 1 < cols.size(); ++c)
    skinTri(h, g.at(cols[c], 0), bottomPole, g.at(cols[c + 1], 0));
}

}  // namespace faceanim::facegen
