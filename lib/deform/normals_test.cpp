#include "deform/normals.h"

#include <gtest/gtest.h>

namespace faceanim::deform {
namespace {

TEST(Normals, FlatQuadPointsAlongZ) {
  const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 5, 5}};
  const std::vector<glm::uvec3> t = {{0, 1, 2}, {0, 2, 3}};
  std::vector<glm::vec3> n;
  computeVertexNormals(p, t, n);
  ASSERT_EQ(n.size(), 5u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(n[i].x, 0.0f);
    EXPECT_FLOAT_EQ(n[i].y, 0.0f);
    EXPECT_FLOAT_EQ(n[i].z, 1.0f);
  }
  EXPECT_FLOAT_EQ(n[4].z, 1.0f);  // unused vertex gets the default
}

TEST(Normals, AreaWeighted) {
  // Two triangles sharing vertex 0: a large one in the xy plane, a small one in xz.
  const std::vector<glm::vec3> p = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -1}, {1, 0, 0}};
  const std::vector<glm::uvec3> t = {{0, 1, 2}, {0, 3, 4}};
  std::vector<glm::vec3> n;
  computeVertexNormals(p, t, n);
  // Sum at vertex 0: (0,0,16) + (0,-1,0) → mostly +z.
  EXPECT_NEAR(n[0].z, 16.0f / std::sqrt(257.0f), 1e-6f);
  EXPECT_NEAR(n[0].y, -1.0f / std::sqrt(257.0f), 1e-6f);
}

}  // namespace
}  // namespace faceanim::deform
