#pragma once

#include <filesystem>
#include <string>

#include "deform/pose.h"
#include "face/face.h"

namespace faceanim::output {

/// The deformed face as Wavefront OBJ text, for any mesh tool: objects (`o`) and groups
/// (`g`) named skin, upper_teeth, lower_teeth, eye_r, eye_l, in that order; `v` and
/// `vn` per vertex (the pose's skin normals; the rigid parts' normals recomputed after
/// their transforms), `usemtl NAME` (face::materialName) before each run of triangles
/// of one material, `f a//a b//b c//c` counter-clockwise seen from outside. Empty parts
/// are left out. Starts with `mtllib MTLNAME` when `mtlName` is not empty. Numbers are
/// written in their shortest exact form.
std::string objText(const face::Face& face, const deform::Pose& pose, const std::string& mtlName = {});

/// A material library giving every face::Material a plausible diffuse colour (Kd), so
/// mesh viewers show skin, lips, teeth and eyes apart.
std::string mtlText();

/// Writes `path` (OBJ) and, beside it, the material library with the same stem and the
/// extension .mtl, each to a temporary name in the same folder and renamed when
/// complete. Throws core::IoError naming the path and the system's reason.
void writeObj(const std::filesystem::path& path, const face::Face& face, const deform::Pose& pose);

}  // namespace faceanim::output
