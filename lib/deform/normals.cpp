#include "deform/normals.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace faceanim::deform {

void computeVertexNormals(std::span<const glm::vec3> positions,
                          std::span<const glm::uvec3> triangles, std::vector<glm::vec3>& normals) {
  normals.assign(positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : triangles) {
    const glm::vec3 n =
        glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
    normals[t.x] += n;
    normals[t.y] += n;
    normals[t.z] += n;
  }
  for (glm::vec3& n : normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

Pose restPose(const face::Face& face) {
  Pose pose;
  pose.skinPositions = face.skin.positions;
  computeVertexNormals(pose.skinPositions, face.skin.triangles, pose.skinNormals);
  // Pose::eyes maps the eyeball model (centred at the origin) into the world: at rest,
  // a translation to each eye's centre.
  for (size_t e = 0; e < 2; ++e) pose.eyes[e] = glm::translate(glm::mat4(1.0f), face.eyes[e].centre);
  return pose;
}

}  // namespace faceanim::deform
