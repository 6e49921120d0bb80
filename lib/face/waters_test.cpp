#include "face/waters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/paths.h"

namespace faceanim::face {
namespace {

namespace fs = std::filesystem;

/// Waters' data are reference material outside the repository: the tests that need
/// them skip when they are absent.
fs::path watersDir() {
  if (const char* env = std::getenv("FACEANIM_WATERS_DIR")) return env;
  return core::sourceDir() / ".." / "shared" / "reference" / "waters-geoface";
}

bool haveWaters() { return fs::exists(watersDir() / "faceline.dat"); }

#define SKIP_WITHOUT_WATERS() \
  if (!haveWaters()) GTEST_SKIP() << "Waters' geoface data not found at " << watersDir()

class WatersFace : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (haveWaters()) face_ = new Face(loadWatersFace(watersDir()));
  }
  static void TearDownTestSuite() {
    delete face_;
    face_ = nullptr;
  }
  static Face* face_;
};
Face* WatersFace::face_ = nullptr;

TEST_F(WatersFace, MirroredCountsAndMuscles) {
  SKIP_WITHOUT_WATERS();
  const Face& f = *face_;
  // 256 half-face vertices, 34 on the midline: 2·256 − 34; 441 triangles per half.
  EXPECT_EQ(f.skin.positions.size(), 478u);
  EXPECT_EQ(f.skin.triangles.size(), 882u);
  EXPECT_EQ(f.skin.materials.size(), 882u);
  EXPECT_EQ(f.vertexTags.size(), 478u);
  EXPECT_EQ(f.jawWeights.size(), 478u);
  EXPECT_EQ(f.regions.size(), 478u);
  ASSERT_EQ(f.muscles.size(), 18u);
  for (const char* name : {"zygomatic_major", "depressor_anguli_oris", "frontalis_inner",
                           "frontalis_major", "frontalis_outer", "levator_labii_superioris",
                           "levator_labii_superioris_alaeque_nasi", "corrugator_supercilii",
                           "frontalis_secondary"}) {
    const int r = f.findMuscle(std::string(name) + "_r");
    const int l = f.findMuscle(std::string(name) + "_l");
    ASSERT_GE(r, 0) << name;
    ASSERT_GE(l, 0) << name;
    EXPECT_EQ(f.muscles[static_cast<size_t>(r)].mirror, l);
    EXPECT_EQ(f.muscles[static_cast<size_t>(l)].mirror, r);
    EXPECT_LT(f.muscles[static_cast<size_t>(r)].v2.x, 0.0f);
  }
}

TEST_F(WatersFace, ZygomaticMajorInMillimetres) {
  SKIP_WITHOUT_WATERS();
  const Face& f = *face_;
  const Muscle& m = f.muscles[static_cast<size_t>(f.findMuscle("zygomatic_major_r"))];
  // His L_Zygomatic_Major: head (−1.57, −2.221, 7.82), tail (−3.805, 0.868, 6.6) cm,
  // Rs 0.1, Rf 4.8 cm, zone 45°, clamp 1.
  EXPECT_NEAR(m.v1.x, -38.05f, 1e-3f);
  EXPECT_NEAR(m.v2.x, -15.7f, 1e-3f);
  EXPECT_NEAR(m.v1.y - m.v2.y, 30.89f, 1e-3f);
  EXPECT_NEAR(m.v1.z - m.v2.z, -12.2f, 1e-3f);
  EXPECT_FLOAT_EQ(m.fallStart, 1.0f);
  EXPECT_FLOAT_EQ(m.fallFinish, 48.0f);
  EXPECT_FLOAT_EQ(m.zoneDeg, 45.0f);
  EXPECT_FLOAT_EQ(m.clampMax, 1.0f);
  EXPECT_FLOAT_EQ(m.clampMin, 0.0f);
  EXPECT_NEAR(m.springK, (std::sqrt(2.0f) - 1.0f) * glm::length(m.v2 - m.v1), 1e-3f);
}

TEST_F(WatersFace, ExactMirrorAndOutwardWinding) {
  SKIP_WITHOUT_WATERS();
  const Face& f = *face_;
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    const glm::vec3 p = f.skin.positions[v];
    const glm::vec3 q = f.skin.positions[f.mirrorOf[v]];
    EXPECT_EQ(q.x, -p.x);
    EXPECT_EQ(q.y, p.y);
    EXPECT_EQ(q.z, p.z);
    EXPECT_EQ(f.mirrorOf[f.mirrorOf[v]], v);
  }
  float front = 0.0f;
  for (const auto& t : f.skin.triangles) {
    const auto& p = f.skin.positions;
    front += glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]).z;
  }
  EXPECT_GT(front, 0.0f);
}

TEST_F(WatersFace, OriginAtTheEyesAndJawBelowTheMouth) {
  SKIP_WITHOUT_WATERS();
  const Face& f = *face_;
  EXPECT_NEAR(f.eyes[0].centre.y, 0.0f, 1e-4f);
  EXPECT_NEAR(f.eyes[0].centre.z, 0.0f, 1e-4f);
  EXPECT_LT(f.eyes[0].centre.x, -10.0f);
  EXPECT_EQ(f.eyes[1].centre.x, -f.eyes[0].centre.x);
  // The chin follows the jaw fully, the forehead not at all.
  size_t lowest = 0, highest = 0;
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    if (f.skin.positions[v].y < f.skin.positions[lowest].y) lowest = v;
    if (f.skin.positions[v].y > f.skin.positions[highest].y) highest = v;
    EXPECT_GE(f.jawWeights[v], 0.0f);
    EXPECT_LE(f.jawWeights[v], 1.0f);
    EXPECT_EQ(f.jawWeights[v], f.jawWeights[f.mirrorOf[v]]);
  }
  EXPECT_EQ(f.jawWeights[lowest], 1.0f);
  EXPECT_EQ(f.regions[lowest], Region::kLower);
  EXPECT_EQ(f.jawWeights[highest], 0.0f);
  EXPECT_EQ(f.regions[highest], Region::kUpper);
  EXPECT_LT(f.jaw.jointRight.x, 0.0f);
  EXPECT_EQ(f.jaw.jointLeft.x, -f.jaw.jointRight.x);
}

TEST_F(WatersFace, UpperAndLowerLipsAreSeparated) {
  SKIP_WITHOUT_WATERS();
  const Face& f = *face_;
  // The two midline vertices at the lip line: his vertices 1 (0, −2.28, 8.875) and
  // 78 (0, −2.278, 8.878); the first is on the lower lip, the second on the upper.
  EXPECT_EQ(f.jawWeights[0], 1.0f);
  EXPECT_EQ(f.jawWeights[77], 0.0f);
}

TEST(WatersErrors, MissingFolderIsAnIoError) {
  EXPECT_THROW(loadWatersFace("/nonexistent/waters"), core::IoError);
}

class WatersBadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("faceanim_waters_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    write("faceline.dat", "3\n0 0 1\n-1 0 1\n-1 1 1\n");
    write("index.dat", "1\n1000 1 2 3\n");
    write("muscle.dat", "1\nm\n0 0 1  -1 1 1\n0.1 2 40 1\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string error() {
    try {
      loadWatersFace(dir_);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(WatersBadFiles, TruncatedVertices) {
  write("faceline.dat", "3\n0 0 1\n-1 0 1\n-1 1\n");
  EXPECT_EQ(error(), (dir_ / "faceline.dat").string() +
                         ":5:1: error: unexpected end of file: expected z of vertex 3");
}

TEST_F(WatersBadFiles, NotANumber) {
  write("faceline.dat", "3\n0 0 1\n-1 nan 1\n-1 1 1\n");
  EXPECT_EQ(error(), (dir_ / "faceline.dat").string() +
                         ":3:4: error: y of vertex 2 is not a finite number: 'nan'");
  write("faceline.dat", "3\n0 0 1\n-1 x 1\n-1 1 1\n");
  EXPECT_EQ(error(), (dir_ / "faceline.dat").string() +
                         ":3:4: error: expected y of vertex 2, found 'x'");
}

TEST_F(WatersBadFiles, BadCount) {
  write("faceline.dat", "-3\n");
  EXPECT_EQ(error(), (dir_ / "faceline.dat").string() +
                         ":1:1: error: the vertex count is -3, outside [3, 1000000]");
  write("faceline.dat", "3\n0 0 1\n-1 0 1\n-1 1 1\n5\n");
  EXPECT_EQ(error(), (dir_ / "faceline.dat").string() +
                         ":5:1: error: unexpected '5' after the 3 vertices");
}

TEST_F(WatersBadFiles, IndexOutOfRange) {
  write("index.dat", "1\n1000 1 2 4\n");
  EXPECT_EQ(error(), (dir_ / "index.dat").string() +
                         ":2:10: error: vertex 4 of polygon 1 is 4, outside [1, 3]");
}

TEST_F(WatersBadFiles, RepeatedIndex) {
  write("index.dat", "1\n1 2 2 3\n");
  EXPECT_EQ(error(), (dir_ / "index.dat").string() + ":2:5: error: polygon 1 uses vertex 2 twice");
}

TEST_F(WatersBadFiles, MuscleWithV1EqualV2) {
  write("muscle.dat", "1\nm\n0 0 1  0 0 1\n0.1 2 40 1\n");
  EXPECT_EQ(error(), (dir_ / "muscle.dat").string() +
                         ":2:1: error: muscle 'm' has its head at its tail (V1 = V2)");
}

TEST_F(WatersBadFiles, MuscleFallOrder) {
  write("muscle.dat", "1\nm\n0 0 1  -1 1 1\n3 2 40 1\n");
  EXPECT_EQ(error(), (dir_ / "muscle.dat").string() +
                         ":2:1: error: muscle 'm': fall start 3 and fall finish 2 must satisfy "
                         "0 <= Rs < Rf");
}

TEST_F(WatersBadFiles, NoHolesToPlaceEyesAndJaw) {
  EXPECT_NE(error().find("cannot find the eye openings"), std::string::npos);
}

}  // namespace
}  // namespace faceanim::face
