// The per-vertex ambient occlusion: where it is retraced (nearMovement), that a frame's
// occlusion does not depend on the frames rendered before it, that an occluder moved
// away stops occluding, that the fibres' term darkens the skin under them, and that
// partly occluded skin is smooth (smoothOverRings) while a contact shadow stays put.

#include "render/occlusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>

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

/// The per-vertex ambient occlusion of f's skin at rest (25 mm, the cage, with or
/// without its fibres), as the renderer computes it.
std::vector<float> restSkinOcclusion(const face::Face& f, bool fibres) {
  SamplePatterns patterns;
  patterns.prepare(4);
  const deform::Pose rest = deform::restPose(f);
  FaceGeometry g(f, 0, fibres);
  g.setPose(rest);
  g.commit();
  AmbientOcclusion ao;
  ao.update(g, patterns, 25.0f, rest, rest);
  const Part& skin = g.parts()[0];
  return {skin.ao.begin(), skin.ao.end()};
}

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
  std::size_t top = 0;
  for (std::size_t v = 0; v < f.skin.positions.size(); ++v) {
    if (f.skin.positions[v].y > f.skin.positions[top].y) top = v;
  }
  const std::vector<float> bare = restSkinOcclusion(f, false);
  ASSERT_EQ(bare.size(), f.skin.positions.size());
  EXPECT_FLOAT_EQ(bare[top], 1.0f);  // a ball's top sees the whole sky
  EXPECT_LT(restSkinOcclusion(f, true)[top], 0.9f);
}

TEST(AmbientOcclusion, PartlyOccludedSkinIsSmooth) {
  // The sphere under the slab is symmetric about the y axis: every vertex of one of its
  // rings of latitude has the same true occlusion, so the spread of the values along a
  // ring is the rays' noise alone, the speckle a viewer sees from vertex to vertex.
  const face::Face f = sphereUnderSlab();
  const std::vector<float> ao = restSkinOcclusion(f, false);
  constexpr int kSlices = 64;  // sphereUnderSlab's rings: vertex 1 + (ring − 1) · 64 + i
  double spread = 0.0;
  double ringMeanDrop = 0.0;
  int rings = 0;
  double previousMean = 0.0;
  for (int ring = 1; ring < 16; ++ring) {
    double sum = 0.0;
    double sum2 = 0.0;
    for (int i = 0; i < kSlices; ++i) {
      const double a = ao[static_cast<std::size_t>(1 + (ring - 1) * kSlices + i)];
      sum += a;
      sum2 += a * a;
    }
    const double mean = sum / kSlices;
    if (ring > 1) ringMeanDrop = std::max(ringMeanDrop, previousMean - mean);
    previousMean = mean;
    if (mean < 0.05 || mean > 0.95) continue;  // not partly occluded
    spread += std::sqrt(std::max(0.0, (sum2 / kSlices) - (mean * mean)));
    ++rings;
  }
  ASSERT_GE(rings, 5);
  spread /= rings;
  std::cout << "mean standard deviation of the occlusion along " << rings
            << " partly occluded rings: " << spread << "\n";
  // Below a quarter of one ray's step (1/8): no vertex stands out from its ring.
  EXPECT_LT(spread, 0.25 / AmbientOcclusion::kRays);
  // The open sky grows from the top (under the slab) down to the equator, ring by ring.
  EXPECT_LT(ringMeanDrop, 0.25 / AmbientOcclusion::kRays);
  EXPECT_LT(ao[0], 0.8f);  // the top stays in the slab's shadow
}

/// A flat strip of `columns` × 3 vertices 1 mm apart in the xy plane, facing +z.
struct Strip {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::uvec3> triangles;
};
Strip flatStrip(int columns) {
  Strip s;
  for (int c = 0; c < columns; ++c) {
    for (int r = 0; r < 3; ++r) {
      s.positions.push_back({static_cast<float>(c), static_cast<float>(r), 0.0f});
      s.normals.push_back({0.0f, 0.0f, 1.0f});
    }
  }
  for (int c = 0; c + 1 < columns; ++c) {
    for (int r = 0; r + 1 < 3; ++r) {
      const auto a = static_cast<std::uint32_t>((c * 3) + r);
      s.triangles.push_back({a, a + 3, a + 4});
      s.triangles.push_back({a, a + 4, a + 1});
    }
  }
  return s;
}

TEST(SmoothOverRings, RingsAreEachVertexsNeighboursOnce) {
  const Strip s = flatStrip(3);
  const VertexRings r = vertexRings(s.positions.size(), s.triangles);
  ASSERT_EQ(r.start.size(), s.positions.size() + 1);
  // The middle vertex (column 1, row 1) touches all 6 around it, in ascending order.
  const std::vector<std::uint32_t> middle(r.neighbours.begin() + r.start[4],
                                          r.neighbours.begin() + r.start[5]);
  EXPECT_EQ(middle, (std::vector<std::uint32_t>{0, 1, 3, 5, 7, 8}));
  EXPECT_EQ(r.neighbours.size(), 2U * 16U);  // a 3 × 3 grid with its diagonals: 16 edges
}

TEST(SmoothOverRings, AContactShadowStaysInPlaceAndSpreadsOnlyThePassesEdges) {
  // Columns 0–9 in shadow (0), 10–19 open (1): a sharp contact shadow's edge.
  constexpr int kColumns = 20;
  const Strip s = flatStrip(kColumns);
  const VertexRings rings = vertexRings(s.positions.size(), s.triangles);
  std::vector<float> open(s.positions.size());
  for (std::size_t v = 0; v < open.size(); ++v) open[v] = v / 3 < 10 ? 0.0f : 1.0f;
  const std::vector<float> before = open;
  smoothOverRings(rings, s.positions.data(), s.normals, open);
  for (std::size_t v = 0; v < open.size(); ++v) {
    const int column = static_cast<int>(v / 3);
    const int edges = column < 10 ? 9 - column : column - 10;  // to the other side
    if (edges >= kOcclusionSmoothingPasses) {
      EXPECT_EQ(open[v], before[v]) << "column " << column;
    }
    // The edge stays where it was: the last shaded column darker than half, the first
    // open one lighter.
    if (column == 9) {
      EXPECT_LT(open[v], 0.5f);
    }
    if (column == 10) {
      EXPECT_GT(open[v], 0.5f);
    }
  }
}

TEST(SmoothOverRings, NothingCrossesAFoldOfARightAngleOrMore) {
  // Columns 0–9 face +z in shadow, 10–19 face +x open: a crease like the lips' edge.
  Strip s = flatStrip(20);
  const VertexRings rings = vertexRings(s.positions.size(), s.triangles);
  std::vector<float> open(s.positions.size());
  for (std::size_t v = 0; v < open.size(); ++v) {
    const bool second = v / 3 >= 10;
    open[v] = second ? 1.0f : 0.0f;
    if (second) s.normals[v] = {1.0f, 0.0f, 0.0f};
  }
  const std::vector<float> before = open;
  smoothOverRings(rings, s.positions.data(), s.normals, open);
  EXPECT_EQ(open, before);
}

}  // namespace
}  // namespace faceanim::render
