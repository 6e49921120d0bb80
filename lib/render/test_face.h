#pragma once

#include "face/face.h"

namespace faceanim::render {

/// A stand-in face for developing and testing the renderer before (and beside) the
/// real one: an ellipsoid "head" (hair cap, brows, a lips band with a dark cavity slit)
/// on a neck, two eyeballs with sclera, iris and pupil, and box teeth showing in the
/// slit. About 8k triangles, like the real face. Follows face/face.h's frame: the
/// origin between the eyeball centres, +y up, +z towards the viewer, millimetres. It
/// has no muscles; the rig arrays are filled so that the Face is valid.
face::Face makeTestFace();

/// A UV sphere (slices around, stacks from pole to pole) of one material, wound
/// counter-clockwise seen from outside.
face::TriMesh makeSphere(glm::vec3 centre, glm::vec3 radii, int slices, int stacks,
                         face::Material material);

}  // namespace faceanim::render
