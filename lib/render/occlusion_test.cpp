// The per-vertex ambient occlusion: where it is retraced (nearMovement), that a frame's
// occlusion does not depend on the frames rendered before it, that an occluder moved
// away stops occluding, and that the fibres' term darkens the skin under them.

#include "render/occlusion.h"

#include <gtest/gtest.h>

#include <cstring>
#include <glm/gtc/matrix_transform.hpp>

#include "deform/normals.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/fixtures/render_checks.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::render {
namespace {

std::vector<std::vector<std::uint8_t>> near1(const std::vector<glm::vec3>& rest,
                                             const std::vector<glm::vec3>& current,
                                             std::vector<glm::uvec3> triangles, float reachMm) {
  const std::vector<std::vector<glm::vec3>> r{rest};
  const std::vector<std::vector<glm::vec3>> c{current};
  const std::vector<std::span<const glm::uvec3>> t{triangles};
  return nearMovement(r, c, t, AmbientOcclusion::kMovedToleranceMm, reachMm);
}

TEST(NearMovement, NothingMovedFlagsNothing) {
  const std::vector<glm::vec3> p{{0, 0, 0}, {10, 0, 0}, {0, 40, 3}};
  std::vector<glm::vec3> q = p;
  q[1].x += 0.5f * AmbientOcclusion::kMovedToleranceMm;  // within the tolerance
  const auto near = near1(p, q, {{0, 1, 2}}, 20.0f);
  EXPECT_EQ(near[0], (std::vector<std::uint8_t>{0, 0, 0}));
}

TEST(NearMovement, FlagsWhatIsWithinReachOfWhereAPointIsAndWhereItWas) {
  // Point 0 goes from x = 0 to x = 300; reach 20.
  const std::vector<glm::vec3> rest{{0, 0, 0}, {10, 0, 0}, {30, 0, 0}, {100, 0, 0}, {310, 0, 0}};
  std::vector<glm::vec3> now = rest;
  now[0].x = 300.0f;
  const auto near = near1(rest, now, {}, 20.0f);
  // Moved; 10 from where it was; 30 and 100 from either place; 10 from where it is.
  EXPECT_EQ(near[0], (std::vector<std::uint8_t>{1, 1, 0, 0, 1}));
}

TEST(NearMovement, AMovedTriangleReachesAlongItsWholeLength) {
  // A long thin triangle whose corner at the origin moves 1 mm; a vertex 10 mm beside
  // the middle of its long edge, 50 mm from every corner, is within reach 15 of it.
  const std::vector<glm::vec3> rest{{0, 0, 0}, {100, 0, 0}, {100, 5, 0}, {50, 10, 0}};
  std::vector<glm::vec3> now = rest;
  now[0].y = 1.0f;
  EXPECT_EQ(near1(rest, now, {{0, 1, 2}}, 15.0f)[0][3], 1);
  EXPECT_EQ(near1(rest, now, {}, 15.0f)[0][3], 0);
}

TEST(NearMovement, PointsTooFarApartForTheGridAreAllRetraced) {
  // Flat but 10 km across: a grid of reach-sized cells would not fit in memory.
  const std::vector<glm::vec3> rest{{0, 0, 0}, {1e7f, 1e7f, 0}, {5e6f, 0, 0}};
  std::vector<glm::vec3> now = rest;
  now[0].x = 1.0f;
  EXPECT_EQ(near1(rest, now, {}, 20.0f)[0], (std::vector<std::uint8_t>{1, 1, 1}));
}

/// A sphere of radius 50 with a slab 5 mm above its top as the lower teeth (an
/// instance, moved by Pose::lowerTeeth), lit by one unshadowed light from the camera.
face::Face sphereUnderSlab() {
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(50.0f), 64, 32, face::Material::kSkin);
  f.lowerTeeth.positions = {{-200, 55, -200}, {200, 55, -200}, {200, 55, 200}, {-200, 55, 200}};
  f.lowerTeeth.triangles = {{0, 2, 1}, {0, 3, 2}};
  f.lowerTeeth.materials = {face::Material::kTeeth, face::Material::kTeeth};
  return f;
}

Scene slabScene(float occlusionMm) {
  Scene s = fixtures::smallScene(33, 33, 4);
  s.camera.position = {0.0f, 0.0f, 500.0f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.fovDeg = 20.0f;
  s.ambient = {};
  s.ambient.occlusionMm = occlusionMm;
  s.background.colour = glm::vec3(0.0f);
  Light l;
  l.direction = {0.0f, 0.0f, 1.0f};
  l.intensity = 1.0f;
  l.shadows = false;
  s.lights = {l};
  s.skin.subdivisionLevels = 0;
  return s;
}

using fixtures::sameBits;

TEST(AmbientOcclusion, AnOccluderMovedAwayStopsOccludingAndComesBack) {
  const face::Face f = sphereUnderSlab();
  deform::Pose away = deform::restPose(f);
  away.lowerTeeth = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1000.0f, 0.0f));
  Renderer open(f, slabScene(0.0f));
  open.setPose(away);
  Image a;
  open.render(a);
  Renderer occluded(f, slabScene(25.0f));
  Image atRest;
  occluded.render(atRest);
  occluded.setPose(away);
  Image moved;
  occluded.render(moved);
  // Row 8 sees the sphere's top, 13 mm under the slab at rest.
  EXPECT_LT(atRest.at(16, 8)[0], 0.8f * a.at(16, 8)[0]);
  EXPECT_FLOAT_EQ(moved.at(16, 8)[0], a.at(16, 8)[0]);
  occluded.setPose(deform::restPose(f));
  Image back;
  occluded.render(back);
  EXPECT_TRUE(sameBits(back, atRest));
}

TEST(AmbientOcclusion, AFramesOcclusionDoesNotDependOnTheFramesBefore) {
  // As a shard renders it: the same pose gives the same bits whether the renderer drew
  // other poses before it or not (the occlusion is kept only for what did not move).
  const face::Face f = fixtures::makeTestFace();
  Scene s = fixtures::smallScene(40, 30, 2);
  s.ambient.occlusionMm = 25.0f;
  deform::Pose a = deform::restPose(f);
  for (glm::vec3& p : a.skinPositions) p.y -= 0.04f * std::max(0.0f, -p.y);
  deform::computeVertexNormals(a.skinPositions, f.skin.triangles, a.skinNormals);
  a.lowerTeeth = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -3.0f, 0.0f));
  deform::Pose b = deform::restPose(f);
  for (glm::vec3& p : b.skinPositions) p.x *= 1.0f + 0.002f * std::max(0.0f, p.y);
  deform::computeVertexNormals(b.skinPositions, f.skin.triangles, b.skinNormals);
  b.head = glm::rotate(glm::mat4(1.0f), 0.05f, glm::vec3(0.0f, 1.0f, 0.0f));
  Renderer after(f, s);
  after.setPose(a);
  Image ia;
  after.render(ia);
  after.setPose(b);
  Image ib;
  after.render(ib);
  Renderer fresh(f, s);
  fresh.setPose(b);
  Image jb;
  fresh.render(jb);
  EXPECT_TRUE(sameBits(ib, jb));
  EXPECT_FALSE(sameBits(ia, ib));
}

/// A sphere of radius 50 whose top is matted with 400 fibres 20 mm long lying nearly
/// flat on it.
face::Face mattedSphere() {
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(50.0f), 64, 32, face::Material::kSkin);
  for (std::size_t t = 0; t < f.skin.triangles.size(); ++t) {
    const glm::uvec3 tri = f.skin.triangles[t];
    const float y =
        (f.skin.positions[tri.x].y + f.skin.positions[tri.y].y + f.skin.positions[tri.z].y) / 3.0f;
    if (y < 45.0f) continue;
    for (int k = 0; k < 4 && f.fibres.fibres.size() < 400; ++k) {
      face::Fibre fb;
      fb.kind = face::FibreKind::kHair;
      fb.triangle = static_cast<std::uint32_t>(t);
      fb.bary = {0.2f + 0.15f * static_cast<float>(k % 2),
                 0.2f + 0.15f * static_cast<float>(k / 2)};
      fb.lengthMm = 20.0f;
      fb.azimuthDeg = 90.0f * static_cast<float>(k);
      fb.elevationDeg = 8.0f;
      f.fibres.fibres.push_back(fb);
    }
  }
  f.fibres.rootRadiusMm = {0.4f, 0.4f, 0.4f};
  f.fibres.tipRadiusMm = {0.3f, 0.3f, 0.3f};
  return f;
}

TEST(AmbientOcclusion, TheFibresDarkenTheSkinUnderThem) {
  const face::Face f = mattedSphere();
  ASSERT_GT(f.fibres.fibres.size(), 100U);
  SamplePatterns patterns;
  patterns.prepare(4);
  const deform::Pose rest = deform::restPose(f);
  auto topAo = [&](bool fibres) {
    FaceGeometry g(f, 0, fibres);
    g.setPose(rest);
    g.commit();
    AmbientOcclusion ao;
    ao.update(g, patterns, 25.0f, rest, rest);
    const Part& skin = g.parts()[0];
    std::size_t top = 0;
    for (std::size_t v = 0; v < skin.mesh->positions.size(); ++v) {
      if (skin.mesh->positions[v].y > skin.mesh->positions[top].y) top = v;
    }
    return skin.ao[top];
  };
  EXPECT_FLOAT_EQ(topAo(false), 1.0f);  // a ball's top sees the whole sky
  EXPECT_LT(topAo(true), 0.9f);
}

}  // namespace
}  // namespace faceanim::render
