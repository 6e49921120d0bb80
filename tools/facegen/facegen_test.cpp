#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "face/face_io.h"
#include "facegen.h"

namespace faceanim::facegen {
namespace {

// The committed data/face is what the generator makes now: rerun faceanim_facegen
// after changing tools/facegen. This also checks that the generator is deterministic
// across builds (release, debug, sanitizers): positions compare within a micrometre.
TEST(Facegen, CommittedFaceIsUpToDate) {
  const face::Face made = buildFace();
  const face::Face stored = face::loadFace(face::defaultFacePath());
  ASSERT_EQ(made.skin.positions.size(), stored.skin.positions.size()) << "rerun faceanim_facegen";
  for (std::size_t i = 0; i < made.skin.positions.size(); ++i)
    ASSERT_LT(glm::length(made.skin.positions[i] - stored.skin.positions[i]), 1e-3f) << i;
  EXPECT_EQ(made.skin.triangles, stored.skin.triangles);
  EXPECT_EQ(made.skin.materials, stored.skin.materials);
  EXPECT_EQ(made.vertexTags, stored.vertexTags);
  EXPECT_EQ(made.regions, stored.regions);
  EXPECT_EQ(made.mirrorOf, stored.mirrorOf);
  for (std::size_t i = 0; i < made.jawWeights.size(); ++i)
    EXPECT_NEAR(made.jawWeights[i], stored.jawWeights[i], 1e-4f) << i;
  EXPECT_EQ(made.upperTeeth.triangles.size(), stored.upperTeeth.triangles.size());
  EXPECT_EQ(made.lowerTeeth.triangles.size(), stored.lowerTeeth.triangles.size());
  EXPECT_EQ(made.eyeball.triangles.size(), stored.eyeball.triangles.size());
  ASSERT_EQ(made.muscles.size(), stored.muscles.size());
  for (std::size_t i = 0; i < made.muscles.size(); ++i) {
    EXPECT_EQ(made.muscles[i].name, stored.muscles[i].name);
    EXPECT_LT(glm::length(made.muscles[i].v2 - stored.muscles[i].v2), 1e-3f) << made.muscles[i].name;
  }
}

}  // namespace
}  // namespace faceanim::facegen
