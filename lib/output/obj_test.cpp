#include "output/obj.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/error.h"
#include "deform/deform.h"
#include "deform/grid_face.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

face::Face testFace() {
  face::Face f = deform::testing::makeGridFace(2, 10.0f);  // 5×5 vertices, 32 triangles
  f.eyeball.positions = {{0, 0, 12}, {12, 0, 0}, {0, 12, 0}, {0, 0, -12}};
  f.eyeball.triangles = {{0, 1, 2}, {1, 3, 2}, {0, 2, 3}, {0, 3, 1}};
  f.eyeball.materials = {face::Material::kIris, face::Material::kSclera, face::Material::kSclera,
                         face::Material::kSclera};
  f.skin.materials[5] = face::Material::kLips;
  return f;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

size_t count(const std::vector<std::string>& ls, const std::string& prefix) {
  size_t n = 0;
  for (const auto& l : ls) n += l.rfind(prefix, 0) == 0;
  return n;
}

TEST(Obj, NamedPartsInOrderWithNormalsAndMaterials) {
  const face::Face f = testFace();
  const deform::Pose p = deform::deform(f, {});
  const auto ls = lines(objText(f, p, "pose.mtl"));
  EXPECT_EQ(ls[1], "mtllib pose.mtl");
  std::vector<std::string> objects;
  for (const auto& l : ls)
    if (l.rfind("o ", 0) == 0) objects.push_back(l.substr(2));
  EXPECT_EQ(objects, (std::vector<std::string>{"skin", "upper_teeth", "lower_teeth", "eye_r", "eye_l"}));
  const size_t nv = 25 + 8 + 8 + 4 + 4;
  EXPECT_EQ(count(ls, "v "), nv);
  EXPECT_EQ(count(ls, "vn "), nv);
  EXPECT_EQ(count(ls, "f "), 32u + 4u + 4u + 4u + 4u);
  EXPECT_EQ(count(ls, "g "), 5u);
  // Skin: skin, lips, skin; teeth: teeth; each eye: iris, sclera.
  EXPECT_EQ(count(ls, "usemtl skin"), 2u);
  EXPECT_EQ(count(ls, "usemtl lips"), 1u);
  EXPECT_EQ(count(ls, "usemtl teeth"), 2u);
  EXPECT_EQ(count(ls, "usemtl iris"), 2u);
  EXPECT_EQ(count(ls, "usemtl sclera"), 2u);
  // Indices are global and 1-based: the last face of eye_l uses the last vertices.
  EXPECT_EQ(ls.back(), fmt::format("f {}//{} {}//{} {}//{}", nv - 3, nv - 3, nv, nv, nv - 2, nv - 2));
}

TEST(Obj, EyesAndLowerTeethFollowThePose) {
  const face::Face f = testFace();
  core::FaceState s;
  s.jawDeg = 10.0f;
  const deform::Pose p = deform::deform(f, s);
  const auto ls = lines(objText(f, p));
  // The first eye_r vertex is the eyeball's (0, 0, 12) placed at the right eye.
  size_t i = 0;
  while (ls[i] != "o eye_r") ++i;
  const glm::vec3 c = f.eyes[0].centre;
  EXPECT_EQ(ls[i + 2], fmt::format("v {} {} {}", c.x, c.y, c.z + 12.0f));
  while (ls[i] != "o lower_teeth") --i;
  const glm::vec3 q = glm::vec3(p.lowerTeeth * glm::vec4(f.lowerTeeth.positions[0], 1.0f));
  EXPECT_EQ(ls[i + 2], fmt::format("v {} {} {}", q.x, q.y, q.z));
}

TEST(Obj, EmptyPartsAreLeftOut) {
  face::Face f = testFace();
  f.eyeball = {};
  f.upperTeeth = {};
  const auto ls = lines(objText(f, deform::deform(f, {})));
  EXPECT_EQ(count(ls, "o "), 2u);
}

TEST(Obj, WritesObjAndMtlAtomically) {
  const fs::path dir =
      fs::temp_directory_path() / ("faceanim_obj_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const face::Face f = testFace();
  writeObj(dir / "pose.obj", f, deform::deform(f, {}));
  EXPECT_TRUE(fs::exists(dir / "pose.obj"));
  EXPECT_TRUE(fs::exists(dir / "pose.mtl"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // no temporaries
  std::ifstream mtl(dir / "pose.mtl");
  std::stringstream ss;
  ss << mtl.rdbuf();
  EXPECT_NE(ss.str().find("newmtl pupil"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Obj, UnwritableFolderIsAnIoError) {
  const face::Face f = testFace();
  EXPECT_THROW(writeObj("/nonexistent/folder/pose.obj", f, deform::deform(f, {})), core::IoError);
}

TEST(Obj, PoseOfAnotherFaceIsOurBug) {
  const face::Face f = testFace();
  deform::Pose p = deform::deform(f, {});
  p.skinPositions.pop_back();
  EXPECT_THROW(objText(f, p), core::InternalError);
}

}  // namespace
}  // namespace faceanim::output
