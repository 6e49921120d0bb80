#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "deform/pose.h"
#include "face/face.h"

namespace faceanim::deform {

/// Area-weighted vertex normals: each triangle adds its unnormalised face normal
/// (cross product, |n| = 2·area) to its three vertices; the sums are normalised. A
/// vertex that no triangle uses gets +z. Deterministic: triangles are summed in order.
void computeVertexNormals(std::span<const glm::vec3> positions,
                          std::span<const glm::uvec3> triangles, std::vector<glm::vec3>& normals);

/// The undeformed face as a Pose: rest positions, their normals, the lower teeth at
/// identity and each eye translated to its centre (looking straight ahead).
Pose restPose(const face::Face& face);

}  // namespace faceanim::deform
