// The skin of the default head: an (azimuth, elevation) grid cast from a point inside
// the head onto the implicit surface of sculpt.cpp, with concentric edge loops around
// the mouth and each eye stitched into holes cut in the grid. The neck's and shoulders'
// rows are cast horizontally from the neck's axis instead (they are not star-shaped
// from the head's point), and each ear is a closed shell of its own sunk into the side
// of the head. Only the face's right half (x ≤ 0) and the midline are built; the left
// half is its exact mirror image.
//
// buildSkin runs the stages of skin_stages.h in order; each adds its vertices and
// triangles to the half mesh (half_mesh.h). The order is part of the output: it fixes
// the vertices' and triangles' indices in data/face.

#include "facegen.h"
#include "half_mesh.h"
#include "skin_stages.h"

namespace faceanim::facegen {

void buildSkin(face::Face& face) {
  HalfMesh h;
  // The grid's vertices, the hairline along its edges, and its poles.
  const Grid grid = castGrid(h);
  snapToHairline(h, grid);
  const Poles poles = addPoles(h);
  // The loops round the mouth and the right eye, with their triangles.
  const Ring mouthOuter = buildMouth(h);
  const EyeRings eye = buildEye(h, face.lids);
  // The holes for them in the grid; the grid's and the neck's triangles round them.
  const Holes holes = cutHoles(h, grid, mouthOutline(), eyeOutline(h, eye));
  const GridRefinement refined = triangulateGrid(h, grid, holes, poles.top);
  triangulateNeck(h, grid, poles.bottom);
  // The seams between the holes' edges and the loops.
  stitchMouth(h, grid, holes, mouthOuter, refined.midpoints);
  stitchEye(h, grid, holes, eye.outer());
  relaxNoseUnderside(h, grid, refined);
  // Closed parts of their own.
  addEar(h);
  addTongue(h);
  addNostril(h);
  // The whole skin and its per-vertex rig data.
  const std::vector<std::uint32_t> src = mirrorSkin(h, face);
  assignJawWeights(h, src, face);
}

}  // namespace faceanim::facegen
