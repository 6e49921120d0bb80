#include "render/subdivision.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <limits>
#include <map>
#include <utility>

#include "deform/normals.h"
#include "face/face_io.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::render {
namespace {

/// An n × n grid of unit squares in the z = 0 plane, two triangles each.
face::TriMesh grid(int n) {
  face::TriMesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i)
      m.positions.emplace_back(static_cast<float>(i), static_cast<float>(j), 0.0f);
  }
  const auto at = [n](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      m.materials.push_back(face::Material::kSkin);
      m.materials.push_back((i + j) % 2 == 0 ? face::Material::kSkin : face::Material::kLips);
    }
  }
  return m;
}

/// The closest point to `p` on triangle (a, b, c) (Ericson, Real-Time Collision
/// Detection, §5.1.5).
glm::vec3 closestOnTriangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

glm::vec3 facetNormal(const face::TriMesh& m, std::size_t t) {
  const glm::uvec3 v = m.triangles[t];
  return glm::normalize(
      glm::cross(m.positions[v.y] - m.positions[v.x], m.positions[v.z] - m.positions[v.x]));
}

/// The angles (degrees) between the facets on either side of each edge whose two
/// triangles have every vertex inside `inside`, sorted.
template <class Inside>
std::vector<float> facetAnglesDeg(const face::TriMesh& m, Inside inside) {
  std::map<std::pair<unsigned, unsigned>, std::size_t> firstTriangle;
  std::vector<float> angles;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::uvec3 v = m.triangles[t];
    if (!inside(m.positions[v.x]) || !inside(m.positions[v.y]) || !inside(m.positions[v.z]))
      continue;
    const unsigned ids[3] = {v.x, v.y, v.z};
    for (int k = 0; k < 3; ++k) {
      const auto key = std::minmax(ids[k], ids[(k + 1) % 3]);
      auto [it, inserted] = firstTriangle.try_emplace({key.first, key.second}, t);
      if (inserted) continue;
      const float c =
          std::clamp(glm::dot(facetNormal(m, it->second), facetNormal(m, t)), -1.0f, 1.0f);
      angles.push_back(glm::degrees(std::acos(c)));
    }
  }
  std::sort(angles.begin(), angles.end());
  return angles;
}

/// The fraction `q` quantile of sorted `v`.
float quantile(const std::vector<float>& v, double q) {
  return v.empty() ? 0.0f : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(LoopSubdivision, ZeroLevelsIsTheCage) {
  const face::TriMesh g = grid(3);
  const LoopSubdivision s = loopSubdivide(g, 0);
  EXPECT_EQ(s.mesh.positions, g.positions);
  EXPECT_EQ(s.mesh.triangles, g.triangles);
  EXPECT_EQ(s.mesh.materials, g.materials);
}

TEST(LoopSubdivision, EachLevelMakesFourTrianglesThatKeepTheirParentsMaterial) {
  const face::TriMesh g = grid(4);
  for (int levels = 1; levels <= kMaxSubdivisionLevels; ++levels) {
    const LoopSubdivision s = loopSubdivide(g, levels);
    const std::size_t factor = std::size_t{1} << (2 * levels);
    ASSERT_EQ(s.mesh.triangles.size(), factor * g.triangles.size());
    ASSERT_EQ(s.mesh.materials.size(), s.mesh.triangles.size());
    for (std::size_t t = 0; t < s.mesh.triangles.size(); ++t) {
      ASSERT_LT(s.parentTriangle[t], g.triangles.size());
      EXPECT_EQ(s.mesh.materials[t], g.materials[s.parentTriangle[t]]) << t;
    }
    // V' = V + E for a triangle mesh.
    EXPECT_GT(s.vertexCount(), g.positions.size());
  }
}

TEST(LoopSubdivision, AFlatGridStaysFlatAndInsideItsBorder) {
  // Affine invariance: every row's weights sum to 1, so a plane maps into itself, and
  // the crease (border) rules keep the limit inside the border.
  const LoopSubdivision s = loopSubdivide(grid(5), 2);
  for (std::size_t r = 0; r < s.vertexCount(); ++r) {
    float sum = 0.0f;
    for (std::uint32_t k = s.offsets[r]; k < s.offsets[r + 1]; ++k) sum += s.weights[k];
    EXPECT_NEAR(sum, 1.0f, 1e-5f) << r;
  }
  for (const glm::vec3& p : s.mesh.positions) {
    EXPECT_EQ(p.z, 0.0f);
    EXPECT_GE(p.x, -1e-5f);
    EXPECT_LE(p.x, 5.0f + 1e-5f);
    EXPECT_GE(p.y, -1e-5f);
    EXPECT_LE(p.y, 5.0f + 1e-5f);
  }
}

TEST(LoopSubdivision, LocateFindsTheCagePointOnTheRefinedSurface) {
  // Loop's rules reproduce linear functions on a regular grid, so away from its border
  // the limit surface of a flat grid of one material is the grid's own parameter plane:
  // the located point must be the cage triangle's point with the same barycentrics.
  face::TriMesh cage = grid(8);
  std::fill(cage.materials.begin(), cage.materials.end(), face::Material::kSkin);
  for (int levels : {1, 2}) {
    const LoopSubdivision s = loopSubdivide(cage, levels);
    int checked = 0;
    for (std::uint32_t t = 0; t < cage.triangles.size(); ++t) {
      const glm::uvec3 v = cage.triangles[t];
      const bool inner = std::all_of(&v.x, &v.x + 3, [&](unsigned i) {
        const glm::vec3 p = cage.positions[i];
        return p.x >= 2.0f && p.x <= 6.0f && p.y >= 2.0f && p.y <= 6.0f;
      });
      if (!inner) continue;
      for (glm::vec2 b : {glm::vec2(0.0f, 0.0f), glm::vec2(0.5f, 0.0f), glm::vec2(0.1f, 0.2f),
                          glm::vec2(0.3f, 0.3f), glm::vec2(0.05f, 0.9f), glm::vec2(0.6f, 0.35f),
                          glm::vec2(0.26f, 0.49f)}) {
        const glm::vec3 want = (1.0f - b.x - b.y) * cage.positions[v.x] +
                               b.x * cage.positions[v.y] + b.y * cage.positions[v.z];
        const LoopSubdivision::SurfacePoint sp = s.locate(t, b);
        ASSERT_LT(sp.triangle, s.mesh.triangles.size());
        EXPECT_EQ(s.parentTriangle[sp.triangle], t);
        EXPECT_NEAR(sp.weights.x + sp.weights.y + sp.weights.z, 1.0f, 1e-5f);
        EXPECT_GE(std::min({sp.weights.x, sp.weights.y, sp.weights.z}), -1e-5f);
        const glm::uvec3 c = s.mesh.triangles[sp.triangle];
        const glm::vec3 got = sp.weights.x * s.mesh.positions[c.x] +
                              sp.weights.y * s.mesh.positions[c.y] +
                              sp.weights.z * s.mesh.positions[c.z];
        EXPECT_LT(glm::length(got - want), 1e-4f)
            << "levels " << levels << " triangle " << t << " at " << b.x << ", " << b.y;
        ++checked;
      }
    }
    EXPECT_GT(checked, 100);
  }
}

TEST(LoopSubdivision, SphereCageConvergesTowardsTheSphere) {
  // A UV sphere's cage lies inside the sphere and Loop's limit inside the cage's hull:
  // the limit points are within the cage's own sagitta of the sphere, and its facets
  // meet at smaller angles than the cage's.
  const float r = 50.0f;
  const face::TriMesh cage =
      fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(r), 24, 12, face::Material::kSkin);
  const LoopSubdivision s = loopSubdivide(cage, 1);
  float cageInner = r;
  for (std::size_t t = 0; t < cage.triangles.size(); ++t) {
    const glm::uvec3 v = cage.triangles[t];
    cageInner = std::min(
        cageInner,
        glm::length((cage.positions[v.x] + cage.positions[v.y] + cage.positions[v.z]) / 3.0f));
  }
  for (const glm::vec3& p : s.mesh.positions) {
    EXPECT_LE(glm::length(p), r * (1.0f + 1e-5f));
    EXPECT_GE(glm::length(p), cageInner - 0.5f * (r - cageInner));
  }
  const auto everywhere = [](glm::vec3) { return true; };
  EXPECT_LT(facetAnglesDeg(s.mesh, everywhere).back(),
            0.7f * facetAnglesDeg(cage, everywhere).back());
}

TEST(LoopSubdivision, ApplyGivesTheSameBitsOnOneAndTwoThreads) {
  const face::TriMesh cage = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(40.0f, 50.0f, 45.0f),
                                                  48, 24, face::Material::kSkin);
  const LoopSubdivision s = loopSubdivide(cage, 2);
  std::vector<glm::vec3> moved = cage.positions;
  for (std::size_t i = 0; i < moved.size(); ++i)
    moved[i] += glm::vec3(0.1f * std::sin(0.3f * static_cast<float>(i)), 0.0f, 0.0f);
  std::vector<glm::vec3> a(s.vertexCount()), b(s.vertexCount());
  tbb::task_arena(1).execute([&] { s.apply(moved, a.data()); });
  tbb::task_arena(2).execute([&] { s.apply(moved, b.data()); });
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)), 0);
}

/// The bundled face's skin, the surface that is rendered.
class FaceSkinSubdivision : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    face_ = new face::Face(face::loadFace(face::defaultFacePath()));
    sub_ = new LoopSubdivision(loopSubdivide(face_->skin, 1, kSkinCreaseAngleDeg));
  }
  static void TearDownTestSuite() {
    delete sub_;
    delete face_;
  }
  static face::Face* face_;
  static LoopSubdivision* sub_;
};
face::Face* FaceSkinSubdivision::face_ = nullptr;
LoopSubdivision* FaceSkinSubdivision::sub_ = nullptr;

TEST_F(FaceSkinSubdivision, LimitSurfaceStaysCloseToTheCage) {
  // Each limit point lies near the cage around the triangle it refines (that triangle
  // and those sharing a vertex with it), measured against their mean edge length: the
  // surface rounds the facets off, it does not move.
  const face::TriMesh& cage = face_->skin;
  std::vector<std::vector<std::size_t>> trianglesAt(cage.positions.size());
  for (std::size_t t = 0; t < cage.triangles.size(); ++t) {
    for (unsigned v : {cage.triangles[t].x, cage.triangles[t].y, cage.triangles[t].z})
      trianglesAt[v].push_back(t);
  }
  float worst = 0.0f;
  double sum = 0.0;
  for (std::size_t t = 0; t < sub_->mesh.triangles.size(); ++t) {
    const glm::uvec3 parent = cage.triangles[sub_->parentTriangle[t]];
    std::vector<std::size_t> ring;
    for (unsigned v : {parent.x, parent.y, parent.z})
      ring.insert(ring.end(), trianglesAt[v].begin(), trianglesAt[v].end());
    double edges = 0.0;
    for (std::size_t r : ring) {
      const glm::uvec3 c = cage.triangles[r];
      edges += static_cast<double>(glm::length(cage.positions[c.y] - cage.positions[c.x]) +
                                   glm::length(cage.positions[c.z] - cage.positions[c.y]) +
                                   glm::length(cage.positions[c.x] - cage.positions[c.z]));
    }
    const float meanEdge = static_cast<float>(edges / static_cast<double>(3 * ring.size()));
    const glm::vec3 p = sub_->mesh.positions[sub_->mesh.triangles[t].x];
    float d = std::numeric_limits<float>::infinity();
    for (std::size_t r : ring) {
      const glm::uvec3 c = cage.triangles[r];
      d = std::min(d, glm::length(p - closestOnTriangle(p, cage.positions[c.x], cage.positions[c.y],
                                                        cage.positions[c.z])));
    }
    worst = std::max(worst, d / meanEdge);
    sum += static_cast<double>(d / meanEdge);
  }
  const double mean = sum / static_cast<double>(sub_->mesh.triangles.size());
  EXPECT_LT(worst, 0.3f);
  EXPECT_LT(mean, 0.05);
}

TEST_F(FaceSkinSubdivision, CheeksAndEyesFacetsMeetAtSmallerAngles) {
  // The cheek and eye area in front (the box the three-quarter view showed lumpy):
  // the angles between neighbouring facets of the rendered surface, its median and
  // its 95th percentile, are well under the cage's (the creases it keeps, the lid
  // margins, are in the last few percent). The shading normals (area-weighted, shared
  // by the facets at a vertex) are continuous across every edge by construction.
  const auto cheeksAndEyes = [](glm::vec3 p) {
    return p.y > -70.0f && p.y < 15.0f && std::abs(p.x) > 12.0f && std::abs(p.x) < 70.0f &&
           p.z > 0.0f;
  };
  const std::vector<float> cage = facetAnglesDeg(face_->skin, cheeksAndEyes);
  const std::vector<float> refined = facetAnglesDeg(sub_->mesh, cheeksAndEyes);
  for (double q : {0.5, 0.95}) {
    EXPECT_LT(quantile(refined, q), 0.5f * quantile(cage, q)) << q;
  }
}

TEST_F(FaceSkinSubdivision, DeformedCageMapsToTheSameSurfaceAsItsRestWhenUnmoved) {
  std::vector<glm::vec3> out(sub_->vertexCount());
  sub_->apply(face_->skin.positions, out.data());
  EXPECT_EQ(out, sub_->mesh.positions);
}

}  // namespace
}  // namespace faceanim::render
