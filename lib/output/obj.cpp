#include "output/obj.h"

#include <fmt/format.h>

#include <glm/mat4x4.hpp>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"
#include "deform/normals.h"
#include "face/obj.h"

namespace faceanim::output {

namespace {

/// Appends one part (face::appendObjObject) unless it is empty; `base` counts the
/// vertices written before it (OBJ is 1-based).
void appendPart(std::string& out, std::string_view name, std::span<const glm::vec3> positions,
                std::span<const glm::vec3> normals, const face::TriMesh& mesh, size_t& base) {
  if (positions.empty() || mesh.triangles.empty()) return;
  face::appendObjObject(out, name, mesh, base, {positions, normals, true});
  base += positions.size();
}

void appendRigid(std::string& out, std::string_view name, const face::TriMesh& mesh,
                 const glm::mat4& transform, size_t& base) {
  std::vector<glm::vec3> p;
  p.reserve(mesh.positions.size());
  for (const glm::vec3& q : mesh.positions) p.emplace_back(transform * glm::vec4(q, 1.0f));
  std::vector<glm::vec3> n;
  deform::computeVertexNormals(p, mesh.triangles, n);
  appendPart(out, name, p, n, mesh, base);
}

}  // namespace

std::string objText(const face::Face& face, const deform::Pose& pose, const std::string& mtlName) {
  if (pose.skinPositions.size() != face.skin.positions.size() ||
      pose.skinNormals.size() != face.skin.positions.size()) {
    throw core::InternalError(fmt::format("pose has {} skin vertices and {} normals, face '{}' has {}",
                                          pose.skinPositions.size(), pose.skinNormals.size(),
                                          face.name, face.skin.positions.size()));
  }
  std::string out = fmt::format("# faceanim pose of face '{}'\n", face.name);
  if (!mtlName.empty()) out += fmt::format("mtllib {}\n", mtlName);
  size_t base = 0;
  appendPart(out, "skin", pose.skinPositions, pose.skinNormals, face.skin, base);
  appendRigid(out, "upper_teeth", face.upperTeeth, pose.head, base);
  appendRigid(out, "lower_teeth", face.lowerTeeth, pose.lowerTeeth, base);
  appendRigid(out, "eye_r", face.eyeball, pose.eyes[0], base);
  appendRigid(out, "eye_l", face.eyeball, pose.eyes[1], base);
  return out;
}

std::string mtlText() {
  // Linear-ish diffuse colours, only for viewing in mesh tools.
  static constexpr float kKd[static_cast<size_t>(face::Material::kCount)][3] = {
      {0.80f, 0.58f, 0.47f},  // skin
      {0.70f, 0.36f, 0.36f},  // lips
      {0.25f, 0.17f, 0.12f},  // brow
      {0.20f, 0.14f, 0.10f},  // hair
      {0.15f, 0.04f, 0.05f},  // cavity
      {0.70f, 0.30f, 0.32f},  // tongue
      {0.75f, 0.40f, 0.42f},  // gums
      {0.92f, 0.90f, 0.84f},  // teeth
      {0.95f, 0.94f, 0.92f},  // sclera
      {0.30f, 0.40f, 0.30f},  // iris
      {0.02f, 0.02f, 0.02f},  // pupil
  };
  std::string out = "# faceanim materials\n";
  for (size_t i = 0; i < static_cast<size_t>(face::Material::kCount); ++i) {
    out += fmt::format("newmtl {}\nKd {} {} {}\n\n", face::materialName(static_cast<face::Material>(i)),
                       kKd[i][0], kKd[i][1], kKd[i][2]);
  }
  return out;
}

void writeObj(const std::filesystem::path& path, const face::Face& face, const deform::Pose& pose) {
  std::filesystem::path mtl = path;
  mtl.replace_extension(".mtl");
  const std::string text = objText(face, pose, mtl.filename().string());
  core::writeFileAtomically(mtl, mtlText());
  core::writeFileAtomically(path, text);
}

}  // namespace faceanim::output
