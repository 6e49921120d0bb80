#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "deform/normals.h"
#include "render/brdf.h"
#include "render/terminator.h"
#include "render/tiles.h"
#include "tests/fixtures/render_checks.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::render {
namespace {

/// A face whose skin is one sphere of radius 50 at the origin, nothing else.
face::Face sphereFace(int slices = 128, int stacks = 64) {
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(50.0f), slices, stacks, face::Material::kSkin);
  return f;
}

/// A scene with one unshadowed directional light, no ambient, a plain Lambert skin
/// (without the skin model of skin.h).
Scene lambertScene(glm::vec3 toLight) {
  Scene s = defaultScene();
  s.skin.look = SkinLook::none();
  s.camera.position = {0.0f, 0.0f, 500.0f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.fovDeg = 20.0f;
  s.width = 33;
  s.height = 33;
  s.spp = 16;
  s.ambient = {};
  s.background.colour = glm::vec3(0.0f);
  Light l;
  l.direction = glm::normalize(toLight);
  l.intensity = 1.0f;
  l.shadows = false;
  s.lights = {l};
  MaterialParams& m = s.materials[static_cast<std::size_t>(face::Material::kSkin)];
  m.colour = glm::vec3(0.5f);
  m.specular = 0.0f;
  m.wrap = 0.0f;
  m.gloss = 0.0f;
  m.oilyGloss = -1.0f;
  m.flushColour = glm::vec3(1.0f);
  // The mesh's own triangles: these tests' answers are for the exact meshes (and the
  // terminator tests set the cage's normals); the subdivision has its own tests.
  s.skin.subdivisionLevels = 0;
  return s;
}

TEST(ShadeLight, LambertWithoutWrapOrSpecular) {
  MaterialParams m;
  m.colour = glm::vec3(0.5f);
  m.specular = 0.0f;
  m.wrap = 0.0f;
  const glm::vec3 n(0.0f, 0.0f, 1.0f);
  const glm::vec3 l = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
  const glm::vec3 c = shadeLight(m, n, l, n, glm::vec3(2.0f));
  EXPECT_NEAR(c.x, 0.5f * 2.0f * std::sqrt(0.5f), 1e-6f);
  // Behind the terminator nothing arrives, unless the light wraps.
  EXPECT_EQ(shadeLight(m, n, glm::vec3(0.0f, 0.0f, -1.0f), n, glm::vec3(1.0f)).x, 0.0f);
  m.wrap = 0.5f;
  m.wrapColour = glm::vec3(1.0f, 0.0f, 0.0f);
  const glm::vec3 w = shadeLight(m, n, glm::vec3(1.0f, 0.0f, 0.0f), n, glm::vec3(1.0f));
  EXPECT_NEAR(w.x, 0.5f * (0.5f / 1.5f), 1e-6f);  // (N·L + w) / (1 + w) at N·L = 0
  EXPECT_EQ(w.y, 0.0f);
}

TEST(Renderer, LitLambertSphereBrightness) {
  // Light from 60° to the side: the sphere's centre pixel sees N = +z, so its radiance
  // is albedo · E · cos 60° = 0.5 · 1 · 0.5 (the pixel covers ±2.4 mm, ±2.8° of normal;
  // its 16 samples average that out to second order).
  const face::Face f = sphereFace();
  const glm::vec3 toLight(std::sin(1.0471976f), 0.0f, std::cos(1.0471976f));
  Renderer r(f, lambertScene(toLight));
  Image img;
  r.render(img);
  const float* centre = img.at(16, 16);
  EXPECT_NEAR(centre[0], 0.25f, 0.004f);
  EXPECT_NEAR(centre[1], 0.25f, 0.004f);
  EXPECT_FLOAT_EQ(centre[3], 1.0f);
  // A corner sees the black background.
  EXPECT_FLOAT_EQ(img.at(0, 0)[0], 0.0f);
}

TEST(Renderer, IntersectFindsTheSphere) {
  const face::Face f = sphereFace();
  Renderer r(f, lambertScene({0.0f, 0.0f, 1.0f}));
  const auto hit = r.intersect({0.0f, 0.0f, 200.0f}, {0.0f, 0.0f, -1.0f});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 150.0f, 0.01f);
  EXPECT_NEAR(hit->normal.z, 1.0f, 1e-4f);
  EXPECT_EQ(hit->material, face::Material::kSkin);
  EXPECT_FALSE(r.intersect({0.0f, 0.0f, 200.0f}, {0.0f, 0.0f, 1.0f}).has_value());
}

TEST(Renderer, ShadowRayOccludedBySphere) {
  const face::Face f = sphereFace();
  Renderer r(f, lambertScene({0.0f, 0.0f, 1.0f}));
  EXPECT_TRUE(r.occluded({0.0f, 0.0f, -100.0f}, {0.0f, 0.0f, 100.0f}));
  EXPECT_FALSE(r.occluded({0.0f, 60.0f, -100.0f}, {0.0f, 60.0f, 100.0f}));
  EXPECT_FALSE(r.occluded({0.0f, 0.0f, 60.0f}, {0.0f, 0.0f, 100.0f}));
}

TEST(Renderer, ShadowedPointGetsNoKeyLight) {
  // Light from behind (−z) with shadows: the sphere's front faces away, and a second
  // geometry (the upper teeth as a big box) is not needed: the centre is dark.
  face::Face f = sphereFace();
  // A slab between the light and a point on the sphere's side.
  Scene s = lambertScene({0.0f, 1.0f, 0.0f});
  s.lights[0].shadows = true;
  // Occluder above the sphere: a box from y = 60 to 70 covering everything.
  f.upperTeeth.positions = {{-200, 60, -200}, {200, 60, -200}, {200, 60, 200}, {-200, 60, 200}};
  f.upperTeeth.triangles = {{0, 2, 1}, {0, 3, 2}};
  f.upperTeeth.materials = {face::Material::kTeeth, face::Material::kTeeth};
  Renderer shadowed(f, s);
  Image img;
  shadowed.render(img);
  // Pixel a little above the centre: its normal leans up, towards the light, but the
  // slab blocks the light.
  EXPECT_FLOAT_EQ(img.at(16, 12)[0], 0.0f);
  s.lights[0].shadows = false;
  Renderer unshadowed(f, s);
  unshadowed.render(img);
  EXPECT_GT(img.at(16, 12)[0], 0.05f);
}

TEST(Terminator, OriginOnAFlatPatchIsThePoint) {
  // All three normals equal the facet's: the smooth surface is the facet itself.
  const std::array<glm::vec3, 3> v{glm::vec3(0, 0, 0), glm::vec3(10, 0, 0), glm::vec3(0, 10, 0)};
  const glm::vec3 n(0, 0, 1);
  const glm::vec3 q = terminatorOrigin(v, {n, n, n}, {0.2f, 0.3f, 0.5f});
  EXPECT_NEAR(q.x, 3.0f, 1e-5f);
  EXPECT_NEAR(q.y, 5.0f, 1e-5f);
  EXPECT_NEAR(q.z, 0.0f, 1e-6f);
}

TEST(Terminator, OriginRisesOnAConvexPatchAndStaysOnAConcaveOne) {
  // A right triangle whose vertex normals lean outwards by 45° (a convex cap, like a
  // coarse sphere): at the centroid each tangent plane lies above the facet.
  const std::array<glm::vec3, 3> v{glm::vec3(0, 0, 0), glm::vec3(10, 0, 0), glm::vec3(0, 10, 0)};
  const float s = std::sqrt(0.5f);
  const std::array<glm::vec3, 3> convex{glm::normalize(glm::vec3(-1, -1, 1)), glm::vec3(s, 0, s),
                                        glm::vec3(0, s, s)};
  const glm::vec3 b(1.0f / 3.0f);
  const glm::vec3 q = terminatorOrigin(v, convex, b);
  // By hand, p = (10/3, 10/3, 0). Vertex 0: t = p, t·n₀ = −20/(3√3), lifted by that along
  // n₀: z += 20/9. Vertices 1 and 2: t·n = −(20/3)·√½, z += (20/3)·½ = 10/3 each.
  EXPECT_NEAR(q.z, (20.0f / 9.0f + 10.0f / 3.0f + 10.0f / 3.0f) / 3.0f, 1e-4f);
  EXPECT_GT(q.z, 2.0f);
  // Normals leaning inwards (a concave dish): every tᵢ·nᵢ ≥ 0, the point stays put.
  const std::array<glm::vec3, 3> concave{glm::normalize(glm::vec3(1, 1, 1)), glm::vec3(-s, 0, s),
                                         glm::vec3(0, -s, s)};
  const glm::vec3 c = terminatorOrigin(v, concave, b);
  EXPECT_NEAR(c.x, 10.0f / 3.0f, 1e-5f);
  EXPECT_NEAR(c.y, 10.0f / 3.0f, 1e-5f);
  EXPECT_NEAR(c.z, 0.0f, 1e-6f);
  // At a vertex nothing moves (tᵢ = 0 there, the others have weight 0).
  const glm::vec3 atVertex = terminatorOrigin(v, convex, {0.0f, 1.0f, 0.0f});
  EXPECT_NEAR(glm::length(atVertex - v[1]), 0.0f, 1e-6f);
}

TEST(Terminator, ClassifiesTheFirstHitOfARayThatDivesUnderItsSurface) {
  const glm::vec3 dir(0, 0, 1);
  EXPECT_EQ(classifyTerminatorHit(false, 0.0f, {}, dir, 12.0f), TerminatorHit::kLit);
  // Leaving the surface from inside (its outward normal along the ray), nearby: go on.
  EXPECT_EQ(classifyTerminatorHit(true, 3.0f, {0, 0.6f, 0.8f}, dir, 12.0f), TerminatorHit::kExit);
  // ... too far away (the ray crossed the head): shadowed.
  EXPECT_EQ(classifyTerminatorHit(true, 30.0f, {0, 0, 1}, dir, 12.0f), TerminatorHit::kShadowed);
  // Entering a surface from outside (a front face): shadowed.
  EXPECT_EQ(classifyTerminatorHit(true, 3.0f, {0, 0, -1}, dir, 12.0f), TerminatorHit::kShadowed);
}

/// A closed box of half-extents (a, a, h) around the origin, 4 vertices per side so that
/// each side's vertex normals can be set on their own; wound counter-clockwise outside.
face::TriMesh boxMesh(float a, float h) {
  face::TriMesh m;
  const std::array<std::array<glm::vec3, 3>, 6> sides{{
      {glm::vec3(0, 0, h), glm::vec3(a, 0, 0), glm::vec3(0, a, 0)},   // +z first
      {glm::vec3(0, 0, -h), glm::vec3(0, a, 0), glm::vec3(a, 0, 0)},
      {glm::vec3(a, 0, 0), glm::vec3(0, a, 0), glm::vec3(0, 0, h)},
      {glm::vec3(-a, 0, 0), glm::vec3(0, 0, h), glm::vec3(0, a, 0)},
      {glm::vec3(0, a, 0), glm::vec3(0, 0, h), glm::vec3(a, 0, 0)},
      {glm::vec3(0, -a, 0), glm::vec3(a, 0, 0), glm::vec3(0, 0, h)},
  }};
  for (const auto& [c, u, v] : sides) {
    const auto base = static_cast<unsigned>(m.positions.size());
    m.positions.insert(m.positions.end(), {c - u - v, c + u - v, c + u + v, c - u + v});
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
    m.materials.insert(m.materials.end(), 2, face::Material::kSkin);
  }
  return m;
}

TEST(Renderer, ShadowTerminatorRayThatLeavesItsSurfaceNearbyIsLit) {
  // A 40 × 40 × 10 mm slab seen from above, its top's vertex normals leaning towards +x
  // (smooth shading of a rounded edge on a coarse mesh) and a hard light from +x, 27°
  // below the top's plane: the smooth normal faces the light (N·L > 0), the flat top
  // does not. A shadow ray from 10 mm before the +x edge dives under the top and leaves
  // through the side 11.2 mm on: lit, like the smooth surface (Hanika's lift alone,
  // 3.3 mm there, is too little: the ray comes back onto the top 6.6 mm on). One from 35 mm before the edge
  // would cross 27 mm of the slab: shadowed (kMaxTerminatorExitMm).
  face::Face f;
  f.skin = boxMesh(20.0f, 5.0f);
  Scene s = lambertScene({1.0f, 0.0f, -0.5f});
  s.width = 64;
  s.height = 64;
  s.spp = 4;
  s.camera.fovDeg = 7.32f;  // 1 mm per pixel at the slab
  s.lights[0].shadows = true;
  s.lights[0].angleDeg = 0.0f;
  Renderer r(f, s);
  deform::Pose pose = deform::restPose(f);
  for (std::size_t i = 0; i < 4; ++i) pose.skinNormals[i] = glm::normalize(glm::vec3(0.6f, 0.0f, 1.0f));
  r.setPose(pose);
  Image img;
  r.render(img);
  const float lit = 0.5f * (0.6f - 0.5f) / (std::sqrt(1.36f) * std::sqrt(1.25f));
  EXPECT_NEAR(img.at(42, 32)[0], lit, 1e-4f);  // x = +10 mm
  EXPECT_EQ(img.at(17, 32)[0], 0.0f);          // x = −15 mm
}

TEST(ShadeLight, GlossLobeAndFlushFollowTheZones) {
  MaterialParams m;
  m.colour = glm::vec3(0.5f);
  m.specular = 0.0f;
  m.wrap = 0.0f;
  m.gloss = 0.01f;
  m.glossRoughness = 0.3f;
  m.oilyGloss = 0.05f;
  m.flushColour = {1.2f, 0.8f, 0.8f};
  const glm::vec3 n(0.0f, 0.0f, 1.0f);
  // Light and eye along the normal: N·H = 1, V·H = 1 (Fresnel = F0), so the gloss lobe
  // adds F0 · (n + 8)/8 with n = 2/0.09 − 2.
  const float norm = (2.0f / 0.09f - 2.0f + 8.0f) / 8.0f;
  const glm::vec3 dry = shadeLight(m, n, n, n, glm::vec3(1.0f), 0.0f, 0.0f);
  EXPECT_NEAR(dry.x, 0.5f + 0.01f * norm, 1e-4f);
  const glm::vec3 oily = shadeLight(m, n, n, n, glm::vec3(1.0f), 1.0f, 0.0f);
  EXPECT_NEAR(oily.x, 0.5f + 0.05f * norm, 1e-4f);
  const glm::vec3 flushed = shadeLight(m, n, n, n, glm::vec3(1.0f), 0.0f, 1.0f);
  EXPECT_NEAR(flushed.x, 0.6f + 0.01f * norm, 1e-4f);
  EXPECT_NEAR(flushed.y, 0.4f + 0.01f * norm, 1e-4f);
}

TEST(Renderer, HitsAndPixelsFollowTheFacesSkinZones) {
  face::Face f = sphereFace(32, 16);
  Scene s = lambertScene({0.0f, 0.0f, 1.0f});
  s.materials[static_cast<std::size_t>(face::Material::kSkin)].flushColour = {1.2f, 0.8f, 0.8f};
  Renderer plain(f, s);
  Image a;
  plain.render(a);
  const auto none = plain.intersect({0.0f, 0.0f, 200.0f}, {0.0f, 0.0f, -1.0f});
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->attributes[VertexAttribute::kFlush], 0.0f);  // a face without zones

  f.skinZones.assign(f.skin.positions.size(), face::SkinZone{0.25f, 1.0f});
  Renderer flushed(f, s);
  const auto hit = flushed.intersect({0.0f, 0.0f, 200.0f}, {0.0f, 0.0f, -1.0f});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->attributes[VertexAttribute::kOil], 0.25f, 1e-6f);
  EXPECT_NEAR(hit->attributes[VertexAttribute::kFlush], 1.0f, 1e-6f);
  Image b;
  flushed.render(b);
  EXPECT_NEAR(b.at(16, 16)[0], 1.2f * a.at(16, 16)[0], 1e-5f);
  EXPECT_NEAR(b.at(16, 16)[1], 0.8f * a.at(16, 16)[1], 1e-5f);

  // The zones are the skin material's: on lips they change nothing.
  for (face::Material& m : f.skin.materials) m = face::Material::kLips;
  s.materials[static_cast<std::size_t>(face::Material::kLips)] = s.material(face::Material::kSkin);
  Renderer lips(f, s);
  Image c;
  lips.render(c);
  EXPECT_EQ(c.at(16, 16)[0], a.at(16, 16)[0]);
}

TEST(Renderer, AmbientOcclusionDarkensACavity) {
  // A sphere with a slab just above it: with occlusion on, the unshadowed light on the
  // sphere's top is dimmed by the slab, on its side it is not.
  face::Face f = sphereFace(64, 32);
  f.upperTeeth.positions = {{-200, 55, -200}, {200, 55, -200}, {200, 55, 200}, {-200, 55, 200}};
  f.upperTeeth.triangles = {{0, 2, 1}, {0, 3, 2}};
  f.upperTeeth.materials = {face::Material::kTeeth, face::Material::kTeeth};
  Scene s = lambertScene({0.0f, 0.0f, 1.0f});
  Renderer open(f, s);
  Image a;
  open.render(a);
  s.ambient.occlusionMm = 25.0f;
  Renderer occluded(f, s);
  Image b;
  occluded.render(b);
  // Row 8 sees the sphere at y ≈ +42 mm, 13 mm under the slab.
  EXPECT_LT(b.at(16, 8)[0], 0.8f * a.at(16, 8)[0]);
  EXPECT_GT(a.at(16, 8)[0], 0.05f);
  // The centre sees open space.
  EXPECT_FLOAT_EQ(b.at(16, 16)[0], a.at(16, 16)[0]);
}

/// A ball of radius 20 mm hanging 60 mm in front of a large ball (its front a nearly
/// flat wall), lit from the camera's side by a directional light of angular radius
/// `angleDeg`: the small ball casts a soft shadow on the wall.
face::Face ballOverWall() {
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f, 0.0f, -1000.0f), glm::vec3(1000.0f), 256, 128,
                                face::Material::kSkin);
  const face::TriMesh ball = fixtures::makeSphere(glm::vec3(0.0f, 0.0f, 60.0f), glm::vec3(20.0f), 64, 32,
                                                  face::Material::kSkin);
  const auto base = static_cast<unsigned>(f.skin.positions.size());
  f.skin.positions.insert(f.skin.positions.end(), ball.positions.begin(), ball.positions.end());
  for (const glm::uvec3& t : ball.triangles) f.skin.triangles.push_back(t + glm::uvec3(base));
  f.skin.materials.insert(f.skin.materials.end(), ball.materials.begin(), ball.materials.end());
  return f;
}

/// The mean absolute difference of a and b's red channel where the reference `b` is in
/// the penumbra (strictly between the shadow's and the lit wall's levels), and how many
/// pixels that is.
std::pair<double, int> penumbraError(const Image& a, const Image& ref, float dark, float lit) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      const float r = ref.at(x, y)[0];
      if (r <= dark + 0.1f * (lit - dark) || r >= lit - 0.1f * (lit - dark)) continue;
      sum += std::abs(static_cast<double>(a.at(x, y)[0]) - static_cast<double>(r));
      ++n;
    }
  }
  return {n > 0 ? sum / n / static_cast<double>(lit - dark) : 0.0, n};
}

TEST(Renderer, SoftShadowsPenumbraIsCloseToManySamplesAtFour) {
  const face::Face f = ballOverWall();
  Scene s = lambertScene(glm::vec3(0.35f, 0.2f, 1.0f));
  s.width = 96;
  s.height = 96;
  s.camera.fovDeg = 24.0f;
  s.lights[0].shadows = true;
  s.lights[0].angleDeg = 8.0f;
  s.materials[static_cast<std::size_t>(face::Material::kSkin)].colour = glm::vec3(1.0f);
  s.spp = 64;
  Renderer r(f, s);
  Image ref;
  r.render(ref);
  // The wall's levels: the brightest pixel lit, and black in the umbra.
  float lit = 0.0f;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      lit = std::max(lit, ref.at(x, y)[0]);
    }
  }
  const float dark = 0.0f;  // no ambient: the umbra is black
  s.spp = 4;
  r.setScene(s);
  Image four;
  r.render(four);
  const auto [err, pixels] = penumbraError(four, ref, dark, lit);
  ASSERT_GT(pixels, 100);  // a penumbra the test can see
  // One ray per sample leaves each pixel one of five levels (1.7 % of the contrast off
  // on average here, measured with the refinement off); the refined penumbra traces 32
  // per pixel (0.6 %).
  EXPECT_LT(err, 0.01) << pixels << " penumbra pixels";
}

TEST(Renderer, SameBitsWhateverTheThreadCount) {
  const face::Face f = fixtures::makeTestFace();
  const Scene s = fixtures::smallScene(48, 36, 4);
  const deform::Pose rest = deform::restPose(f);
  EXPECT_TRUE(fixtures::sameBits(fixtures::renderOnThreads(f, s, 1, rest),
                                 fixtures::renderOnThreads(f, s, 2, rest)));
}

TEST(Renderer, SubdivisionLevelSetBySetSceneRendersAsAFreshRenderer) {
  // The subdivided skin differs from the cage's, and a renderer switched between
  // levels by setScene keeps the pose and gives a fresh renderer's bits.
  const face::Face f = fixtures::makeTestFace();
  Scene s = defaultScene();
  s.width = 40;
  s.height = 30;
  s.spp = 2;
  s.skin.subdivisionLevels = 0;
  Renderer switched(f, s);
  deform::Pose pose = deform::restPose(f);
  for (glm::vec3& p : pose.skinPositions) p.y -= 0.02f * std::max(0.0f, -p.y);
  deform::computeVertexNormals(pose.skinPositions, f.skin.triangles, pose.skinNormals);
  switched.setPose(pose);
  Image cage;
  switched.render(cage);
  s.skin.subdivisionLevels = 1;
  switched.setScene(s);
  Image a;
  switched.render(a);
  Renderer fresh(f, s);
  fresh.setPose(pose);
  Image b;
  fresh.render(b);
  EXPECT_TRUE(fixtures::sameBits(a, b));
  EXPECT_FALSE(fixtures::sameBits(a, cage));
}

TEST(Renderer, CancelStopsBetweenTilesAndReportsAnIncompleteFrame) {
  const face::Face f = fixtures::makeTestFace();
  Scene s = defaultScene();
  s.width = 64;  // 4 × 3 tiles of 16 × 16
  s.height = 48;
  s.spp = 1;
  s.threads = 1;  // one thread: the tiles are asked for in turn
  Renderer r(f, s);
  Image whole;
  r.render(whole);

  // Never cancelled: every tile, the same bits as render(out).
  std::atomic<int> asked{0};
  Image same;
  EXPECT_TRUE(r.render(same, [&] {
    ++asked;
    return false;
  }));
  EXPECT_EQ(asked.load(), 12);
  EXPECT_TRUE(fixtures::sameBits(same, whole));

  // Cancelled before the fourth tile: three tiles rendered, then nothing more is asked.
  asked = 0;
  Image part;
  EXPECT_FALSE(r.render(part, [&] { return ++asked > 3; }));
  EXPECT_EQ(asked.load(), 4);
  int rendered = 0;  // tiles holding any non-zero value (the background is opaque)
  for (int ty = 0; ty < 3; ++ty)
    for (int tx = 0; tx < 4; ++tx) rendered += part.at(tx * kTileSize, ty * kTileSize)[3] != 0.0f;
  EXPECT_EQ(rendered, 3);
}

TEST(Renderer, TransparentBackgroundHasZeroAlpha) {
  const face::Face f = sphereFace(32, 16);
  Scene s = lambertScene({0.0f, 0.0f, 1.0f});
  s.background.transparent = true;
  Renderer r(f, s);
  Image img;
  r.render(img);
  EXPECT_FLOAT_EQ(img.at(0, 0)[3], 0.0f);
  EXPECT_FLOAT_EQ(img.at(16, 16)[3], 1.0f);
}

TEST(Renderer, TransparentAlphaIsCoverageAndColourIsPremultiplied) {
  // Lit by an even ambient only, every sample that hits the sphere is albedo · ambient =
  // 0.5 · 0.4 = 0.2: a pixel's colour is then 0.2 · alpha exactly when alpha is the share
  // of its 16 samples that hit (premultiplied coverage). The sphere (r 50 at 500 mm, 20°
  // over 33 px) covers a disc of radius 33/2 · tan(asin 0.1) / tan 10° = 9.41 px.
  const face::Face f = sphereFace();
  Scene s = lambertScene({0.0f, 0.0f, 1.0f});
  s.lights.clear();
  s.ambient.sky = s.ambient.ground = glm::vec3(0.4f);
  s.background.transparent = true;
  Renderer r(f, s);
  Image img;
  r.render(img);
  const float radiusPx = 16.5f * std::tan(std::asin(0.1f)) / std::tan(10.0f * 3.14159265f / 180.0f);
  int fractional = 0;
  float covered = 0.0f;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const float* px = img.at(x, y);
      const float a = px[3];
      covered += a;
      EXPECT_NEAR(a * 16.0f, std::round(a * 16.0f), 1e-4f) << x << "," << y;  // k of 16 samples
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(px[c], 0.2f * a, 1e-6f) << x << "," << y;
      const float d = std::hypot(static_cast<float>(x) + 0.5f - 16.5f, static_cast<float>(y) + 0.5f - 16.5f);
      if (d < radiusPx - 0.75f) {
        EXPECT_EQ(a, 1.0f) << x << "," << y;
      } else if (d > radiusPx + 0.75f) {
        EXPECT_EQ(a, 0.0f) << x << "," << y;
      }
      if (a > 0.0f && a < 1.0f) ++fractional;
    }
  }
  EXPECT_GT(fractional, 20);  // the silhouette's pixels, about 2π · 9.4 of them
  const float discPx = 3.14159265f * radiusPx * radiusPx;
  EXPECT_NEAR(covered, discPx, 0.02f * discPx);

  // Over an opaque background the same pixels are composited: alpha 1 everywhere.
  s.background.transparent = false;
  s.background.colour = glm::vec3(1.0f);
  r.setScene(s);
  Image opaque;
  r.render(opaque);
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const float a = img.at(x, y)[3];
      EXPECT_EQ(opaque.at(x, y)[3], 1.0f);
      EXPECT_NEAR(opaque.at(x, y)[0], img.at(x, y)[0] + (1.0f - a), 1e-6f);
    }
  }
}

TEST(Renderer, PoseMovesTheEyes) {
  const face::Face f = fixtures::makeTestFace();
  Scene s = defaultScene();
  Renderer r(f, s);
  deform::Pose pose = deform::restPose(f);
  const auto before = r.intersect({32.0f, 0.0f, 100.0f}, {0.0f, 0.0f, -1.0f});
  ASSERT_TRUE(before.has_value());
  EXPECT_EQ(before->material, face::Material::kPupil);
  // Move the right-hand eye 3 mm forward: the hit comes 3 mm closer.
  pose.eyes[1][3].z += 3.0f;
  r.setPose(pose);
  const auto after = r.intersect({32.0f, 0.0f, 100.0f}, {0.0f, 0.0f, -1.0f});
  ASSERT_TRUE(after.has_value());
  EXPECT_NEAR(before->distance - after->distance, 3.0f, 1e-3f);
}

TEST(Renderer, PoseHeadMovesTheUpperTeeth) {
  // The upper teeth as a slab at y = 55 over the sphere: a ray straight down meets it
  // 45 mm below its origin; with the head moved 5 mm up, 40 mm; back at rest, 45 again.
  face::Face f = sphereFace(32, 16);
  f.upperTeeth.positions = {{-200, 55, -200}, {200, 55, -200}, {200, 55, 200}, {-200, 55, 200}};
  f.upperTeeth.triangles = {{0, 2, 1}, {0, 3, 2}};
  f.upperTeeth.materials = {face::Material::kTeeth, face::Material::kTeeth};
  Renderer r(f, lambertScene({0.0f, 0.0f, 1.0f}));
  const auto hitAt = [&] { return r.intersect({10.0f, 100.0f, 0.0f}, {0.0f, -1.0f, 0.0f}); };
  const auto rest = hitAt();
  ASSERT_TRUE(rest.has_value());
  EXPECT_EQ(rest->material, face::Material::kTeeth);
  EXPECT_NEAR(rest->distance, 45.0f, 1e-4f);
  deform::Pose pose = deform::restPose(f);
  pose.head = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 5.0f, 0.0f));
  r.setPose(pose);
  const auto up = hitAt();
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(up->distance, 40.0f, 1e-4f);
  // Tilted 30° about z: the slab's normal tilts with it.
  pose.head = glm::rotate(glm::mat4(1.0f), 0.5236f, glm::vec3(0.0f, 0.0f, 1.0f));
  r.setPose(pose);
  const auto tilted = hitAt();
  ASSERT_TRUE(tilted.has_value());
  EXPECT_NEAR(std::abs(tilted->geometricNormal.x), 0.5f, 1e-3f);
  pose.head = glm::mat4(1.0f);
  r.setPose(pose);
  const auto back = hitAt();
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->distance, rest->distance);
  EXPECT_EQ(back->normal, rest->normal);
}

TEST(Renderer, WrongPoseSizeIsAnInternalError) {
  const face::Face f = sphereFace(16, 8);
  Renderer r(f, defaultScene());
  deform::Pose p;
  EXPECT_THROW(r.setPose(p), core::InternalError);
}

}  // namespace
}  // namespace faceanim::render
