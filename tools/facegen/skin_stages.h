#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <utility>
#include <vector>

#include "face/face.h"
#include "half_mesh.h"
#include "sculpt.h"

// The stages that build the skin (buildSkin in mesher.cpp runs them in order) and the
// files they live in. Each adds to the half mesh (half_mesh.h) and gets what it needs
// from the stages before it as arguments.
//
//   grid.cpp       the (azimuth, elevation) grid cast onto the sculpt, its hairline
//   neck.cpp       the triangles of the neck's and shoulders' rows below the head's
//   mouth.cpp      the mouth's loops, the lips' inner side and the mouth cavity
//   eyes.cpp       the right eye's loops (lids and brow) and the cup behind the lids
//   lids.cpp       the lids' rig and their per-vertex weights
//   holes.cpp      the holes cut in the grid for the mouth and the eye, and the seams
//   ear.cpp, tongue.cpp, nostril.cpp   closed parts of their own
//   jaw_weights.cpp  the jaw weights, regions and tags of the mirrored skin

namespace faceanim::facegen {

// --- the grid (grid.cpp) and the neck's rows (neck.cpp) -------------------------------

/// Rows of the grid below the head's, on the neck and shoulders (bottom up).
inline constexpr int kNeckRows = 6;

/// The grid's vertices: `columns` columns of azimuth from the back of the head (−π) to
/// the front midline (0), each with kNeckRows neck rows and then one row per elevation.
struct Grid {
  std::vector<float> thetaRad;  ///< column azimuths
  std::vector<float> phiRad;    ///< the head rows' elevations (before underChinPhi)
  int columns = 0;
  int rows = 0;                    ///< kNeckRows + phiRad.size()
  std::vector<std::uint32_t> ids;  ///< the vertex of column i, row j at j · columns + i
  std::uint32_t at(int i, int j) const { return ids[static_cast<std::size_t>(j * columns + i)]; }
  float theta(int i) const { return thetaRad[static_cast<std::size_t>(i)]; }
  /// The elevation of row j, one of the head's (j ≥ kNeckRows).
  float phi(int j) const { return phiRad[static_cast<std::size_t>(j - kNeckRows)]; }
};

/// The unit vector at azimuth θ about the vertical (0 = +z, −π/2 = −x) and elevation φ.
glm::vec3 gridDir(float thetaRad, float phiRad);
/// The grid's vertices, cast onto the sculpt (no triangles yet): the head's rows from a
/// point inside the head, the neck's rows (not star-shaped from it) horizontally from
/// the neck's axis.
Grid castGrid(HalfMesh& h);
/// Moves the grid vertices next to the hairline onto it (flagging them onHairline), so
/// that the hair's edge runs along mesh edges instead of stepping from cell to cell.
void snapToHairline(HalfMesh& h, const Grid& grid);

/// The skin's poles: the crown, and the bottom on the cut under the bust.
struct Poles {
  std::uint32_t bottom, top;
};
Poles addPoles(HalfMesh& h);

// --- the mouth (mouth.cpp) ------------------------------------------------------------

/// The mouth's loops; their right half (with the midline) holds loop indices
/// kMouthTop..kMouthBottom.
inline constexpr int kMouthLoop = 48;  ///< vertices per full loop
inline constexpr int kMouthTop = kMouthLoop / 4;
inline constexpr int kMouthBottom = 3 * kMouthLoop / 4;

/// Adds the mouth: its rings from the lip line out over the lips and the skin round
/// them, the lips' inner surface and the cavity behind, with their triangles. Returns
/// the outermost ring, which the grid's mouth hole is stitched to.
Ring buildMouth(HalfMesh& h);
/// The front-view outline of the mouth's outermost ring, the whole loop (both halves).
std::vector<glm::vec2> mouthOutline();

// --- the eye (eyes.cpp, lids.cpp) -----------------------------------------------------

inline constexpr int kEyeLoop = 32;      ///< vertices per eye loop
inline constexpr int kEyeRingCount = 8;  ///< loops from the lid margin (0) to the orbit's skin
inline constexpr int kCupRings = 2;      ///< loops of the cup behind the lid margin
/// The angle ψ of eye-loop index m: counter-clockwise seen from the front, ψ = 0 pointing
/// to +x (the right eye's inner corner), ψ = π at its outer corner.
inline float eyeLoopPsi(int m) {
  return 2.0f * kPi * static_cast<float>(m) / kEyeLoop;
}
/// The right eye's vertex rings: `rings` from the lid margin outwards over the lids to
/// the brow and the orbit's skin, `cup` from the margin back round the eyeball.
struct EyeRings {
  std::vector<Ring> rings, cup;
  const Ring& outer() const { return rings.back(); }
};

/// Adds the right eye's rings, the cup and their triangles, and sets `lids` (the lids'
/// rig) with every ring vertex's lid weights.
EyeRings buildEye(HalfMesh& h, face::Lids& lids);
/// The lids' rig and the eye's vertices' lid weights (lids.cpp).
face::Lids lidWeights(HalfMesh& h, const EyeRings& eye);
/// The front-view outline of the eye's outermost ring.
std::vector<glm::vec2> eyeOutline(const HalfMesh& h, const EyeRings& eye);

// --- the holes and seams (holes.cpp) --------------------------------------------------

/// What became of each grid cell.
enum class Cell : std::uint8_t { kKept, kMouth, kEye };

/// The grid's cells (columns − 1 by rows − 1), with the holes cut for the mouth and the
/// eye.
struct Holes {
  int columns = 0, rows = 0;
  std::vector<Cell> cells;
  Cell& operator()(int i, int j) { return cells[static_cast<std::size_t>(j * columns + i)]; }
  Cell operator()(int i, int j) const { return cells[static_cast<std::size_t>(j * columns + i)]; }
  /// The cell with the mirror half across the midline column and nothing (kept) beyond
  /// the rows.
  Cell at(int i, int j) const;
};

/// Cuts the holes: the cells with a corner inside (or near) an outline, then the notches
/// and pinches filled so that each hole's edge is one simple loop.
Holes cutHoles(const HalfMesh& h, const Grid& grid, const std::vector<glm::vec2>& mouth,
               const std::vector<glm::vec2>& eye);
/// The grid edges split at their midpoint, by their end vertices (smaller index first).
using EdgeMidpoints = std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t>;
/// The grid's cells split in four over the nose's underside (grid.cpp): the midpoints of
/// their edges and every vertex the split added.
struct GridRefinement {
  EdgeMidpoints midpoints;
  std::vector<std::uint32_t> added;
};
/// The head's grid quads that stay, the cells split over the nose's underside and the cap
/// round the top pole (grid.cpp).
GridRefinement triangulateGrid(HalfMesh& h, const Grid& grid, const Holes& holes,
                               std::uint32_t topPole);
/// Evens out the grid's vertices over the nose's underside along the sculpt's surface
/// (the grid's rays graze it, so its cells there are long and folded at the subnasale
/// and the alar base); the vertices of the loops and seams round it stay (grid.cpp).
void relaxNoseUnderside(HalfMesh& h, const Grid& grid, const GridRefinement& refined);
/// The neck's rows, their seam to the head's lowest row and the cap round the bottom pole
/// (neck.cpp).
void triangulateNeck(HalfMesh& h, const Grid& grid, std::uint32_t bottomPole);
/// Stitches the mouth's outermost ring into its hole, whose edge takes in the midpoints
/// of the grid edges split on it.
void stitchMouth(HalfMesh& h, const Grid& grid, const Holes& holes, const Ring& mouthOuter,
                 const EdgeMidpoints& split);
/// Stitches the eye's outermost ring into its hole and evens out the seam.
void stitchEye(HalfMesh& h, const Grid& grid, const Holes& holes, const Ring& eyeOuter);

// --- closed parts of their own --------------------------------------------------------

/// The right ear, a shell sunk into the side of the head (ear.cpp).
void addEar(HalfMesh& h);
/// The tongue on the floor of the mouth (tongue.cpp).
void addTongue(HalfMesh& h);
/// The right nostril's dark lens across the nose's floor (nostril.cpp).
void addNostril(HalfMesh& h);

// --- the mirrored skin's per-vertex rig data (jaw_weights.cpp) --------------------------

/// The jaw weights, regions and vertex tags of `face.skin`, whose vertex i comes from the
/// half-mesh vertex src[i] (mirrorSkin).
void assignJawWeights(const HalfMesh& h, const std::vector<std::uint32_t>& src, face::Face& face);

}  // namespace faceanim::facegen
