// faceanim info: what a face holds (meshes, tags, regions, jaw, eyes, muscles) and the
// expressions the database offers.

#include <fmt/format.h>

#include <array>
#include <iostream>
#include <string>

#include "anim/expressions.h"
#include "app/commands.h"
#include "core/error.h"
#include "deform/deform.h"
#include "face/face_io.h"

namespace faceanim::app {

namespace {

std::string vec(const glm::vec3& v) { return fmt::format("({:.1f}, {:.1f}, {:.1f})", v.x, v.y, v.z); }

std::string meshLine(std::string_view what, const face::TriMesh& m) {
  std::array<size_t, static_cast<size_t>(face::Material::kCount)> perMaterial{};
  for (face::Material mat : m.materials) {
    if (static_cast<size_t>(mat) < perMaterial.size()) ++perMaterial[static_cast<size_t>(mat)];
  }
  std::string materials;
  for (size_t i = 0; i < perMaterial.size(); ++i) {
    if (perMaterial[i] == 0) continue;
    materials += fmt::format("{}{} {}", materials.empty() ? "" : ", ",
                             face::materialName(static_cast<face::Material>(i)), perMaterial[i]);
  }
  return fmt::format("  {:<12} {:>6} vertices {:>6} triangles{}\n", what, m.positions.size(),
                     m.triangles.size(), materials.empty() ? "" : "  (" + materials + ")");
}

void printInfo(const std::string& facePath, std::ostream& out) {
  const face::Face face = face::loadFace(facePath.empty() ? face::defaultFacePath() : std::filesystem::path(facePath));
  out << fmt::format("face: {}\nsource: {}\n\nmeshes:\n", face.name, face.source);
  out << meshLine("skin", face.skin) << meshLine("upper_teeth", face.upperTeeth)
      << meshLine("lower_teeth", face.lowerTeeth) << meshLine("eyeball", face.eyeball);

  std::array<size_t, 5> tags{};
  for (face::VertexTag t : face.vertexTags) ++tags[static_cast<size_t>(t)];
  out << "\nvertex tags:";
  for (size_t i = 0; i < tags.size(); ++i)
    out << fmt::format(" {} {}", face::tagName(static_cast<face::VertexTag>(i)), tags[i]);
  std::array<size_t, 3> regions{};
  for (face::Region r : face.regions) ++regions[static_cast<size_t>(r)];
  out << "\nregions:";
  for (size_t i = 0; i < regions.size(); ++i)
    out << fmt::format(" {} {}", face::regionName(static_cast<face::Region>(i)), regions[i]);
  size_t jawMoved = 0;
  for (float w : face.jawWeights) jawMoved += w > 0.0f;
  out << fmt::format("\n\njaw: axis through {} (right) and {} (left), opens 0..{}°, moves {} skin vertices\n",
                     vec(face.jaw.jointRight), vec(face.jaw.jointLeft), face.jaw.maxOpenDeg, jawMoved);
  out << fmt::format("eyes: right {} left {}, radius {} / {} mm, gaze ±{}° yaw, ±{}° pitch\n",
                     vec(face.eyes[0].centre), vec(face.eyes[1].centre), face.eyes[0].radiusMm,
                     face.eyes[1].radiusMm, deform::kMaxGazeYawDeg, deform::kMaxGazePitchDeg);

  const deform::Deformer deformer(face);
  out << fmt::format("\nmuscles ({}): V1 = bony end, V2 = insertion, mm; k = mm per unit contraction\n",
                     face.muscles.size());
  out << fmt::format("  {:<40} {:<6} {:<22} {:<22} {:>6} {:>6} {:>6} {:>6} {:>11} {:>5}\n", "name", "tag",
                     "V1", "V2", "zone°", "Rs", "Rf", "k", "clamp", "verts");
  for (size_t i = 0; i < face.muscles.size(); ++i) {
    const face::Muscle& m = face.muscles[i];
    out << fmt::format("  {:<40} {:<6} {:<22} {:<22} {:>6.1f} {:>6.1f} {:>6.1f} {:>6.2f} {:>11} {:>5}\n",
                       m.name, face::tagName(m.tag), vec(m.v1), vec(m.v2), m.zoneDeg, m.fallStart,
                       m.fallFinish, m.springK, fmt::format("[{}, {}]", m.clampMin, m.clampMax),
                       deformer.influencedVertexCount(i));
  }

  const auto path = anim::ExpressionDatabase::defaultPath();
  const anim::ExpressionDatabase db = anim::ExpressionDatabase::load(path);
  out << fmt::format("\nexpressions ({}, {}):\n", db.expressions().size(), path.string());
  for (const anim::Expression& e : db.expressions()) {
    out << fmt::format("  {:<12} degrees 1..{:<3} {} muscles  {}\n", e.name, e.degrees,
                       e.musclesAt(e.degrees).size(), e.description);
  }
}

}  // namespace

void addInfoCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a face: meshes, vertex tags, regions, jaw, eyes, muscles, expressions.");
  auto facePath = std::make_shared<std::string>();
  cmd->add_option("--face", *facePath,
                  "Face: a rig.toml, a folder holding one, or a folder with Waters' faceline.dat "
                  "(default: the bundled face)");
  cmd->callback([facePath, &status] {
    printInfo(*facePath, std::cout);
    status = 0;
  });
}

}  // namespace faceanim::app
