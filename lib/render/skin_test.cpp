// The skin's shading (skin.h): the pre-integrated table against its profile, the
// red-shifted shadow edge, curvature, the noise's determinism, detail that sticks to the
// skin under a head turn, the [skin] keys' located errors.

#include "render/skin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "deform/deform.h"
#include "deform/normals.h"
#include "face/face_io.h"
#include "render/renderer.h"
#include "tests/fixtures/render_checks.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::render {
namespace {

TEST(SkinProfile, IsTheSumOfItsSixGaussians) {
  // R(0) = Σ wᵢ / (2π vᵢ), per channel.
  glm::vec3 expected(0.0f);
  for (const ProfileGaussian& g : kSkinProfile)
    expected += g.weight / (2.0f * 3.14159265f * g.varianceMm2);
  const glm::vec3 r0 = diffusionProfile(0.0f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r0[c], expected[c], 1e-3f * expected[c]);
  // Red reaches farthest: at 2 mm it is most of what is left.
  const glm::vec3 r2 = diffusionProfile(2.0f);
  EXPECT_GT(r2.x, 10.0f * r2.y);
  EXPECT_GT(r2.y, r2.z);
  // Scaling the distances: R_s(s·r) = R(r) / s².
  const glm::vec3 a = diffusionProfile(1.0f), b = diffusionProfile(2.0f, 2.0f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(b[c] * 4.0f, a[c], 1e-4f * a[c] + 1e-9f);
}

TEST(ScatteringTable, FlatLimitIsClampedNDotL) {
  const ScatteringTable& t = ScatteringTable::get();
  for (int i = 0; i <= 40; ++i) {
    const float c = -1.0f + 0.05f * static_cast<float>(i);
    const glm::vec3 d = t.lookup(c, 0.0f);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(d[ch], std::max(0.0f, c), 1e-5f) << c;
    // The integral itself tends to it for a nearly flat surface (r = 2 m).
    const glm::vec3 e = integrateScattering(c, 0.0005f);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(e[ch], std::max(0.0f, c), 2e-3f) << c;
  }
}

TEST(ScatteringTable, MatchesItsIntegralBetweenTheGridPoints) {
  const ScatteringTable& t = ScatteringTable::get();
  for (float k : {0.05f, 0.2f, 0.43f, 0.9f}) {
    for (float c : {-0.33f, -0.1f, 0.07f, 0.5f, 0.95f}) {
      const glm::vec3 a = t.lookup(c, k), b = integrateScattering(c, k);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], b[ch], 0.01f) << c << " " << k;
    }
  }
}

TEST(ScatteringTable, StrongCurvatureWrapsWiderAndRedder) {
  const ScatteringTable& t = ScatteringTable::get();
  // At the terminator of a 1 mm radius (the ear's rim) the light wraps past it, red
  // farthest; on a 20 mm radius (a cheek) much less.
  const glm::vec3 ear = t.lookup(0.0f, 1.0f);
  const glm::vec3 cheek = t.lookup(0.0f, 0.05f);
  EXPECT_GT(ear.x, ear.y);
  EXPECT_GT(ear.y, ear.z);
  EXPECT_GT(ear.z, 0.0f);
  EXPECT_GT(ear.x, 0.05f);
  EXPECT_GT(ear.x, 5.0f * cheek.x);
  EXPECT_GT(t.lookup(-0.3f, 1.0f).x, 0.02f);  // light behind the terminator
  EXPECT_EQ(t.lookup(-0.3f, 0.0f).x, 0.0f);
  // The light that wraps is taken from the lit side: facing the light, less than 1.
  const glm::vec3 face = t.lookup(1.0f, 1.0f);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_LT(face[ch], 1.0f);
    EXPECT_GT(face[ch], 0.5f);
  }
  EXPECT_LT(face.x, face.z);
}

TEST(ScatteredShadow, KeepsItsEndsAndBleedsRedIntoTheShadow) {
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_FLOAT_EQ(scatteredShadow(0.0f)[ch], 0.0f);
    EXPECT_FLOAT_EQ(scatteredShadow(1.0f)[ch], 1.0f);
  }
  for (float lit : {0.1f, 0.3f, 0.5f, 0.8f}) {
    const glm::vec3 s = scatteredShadow(lit);
    EXPECT_GT(s.x, s.y);
    EXPECT_GE(s.y, s.z);
    EXPECT_GE(s.z, lit);
    EXPECT_GT(scatteredShadow(lit, 2.0f).x, s.x);  // a wider profile bleeds farther
  }
}

TEST(SkinCurvature, IsOneOverTheRadiusOnASphere) {
  for (float radius : {10.0f, 40.0f}) {
    const face::TriMesh sphere =
        fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(radius), 64, 32, face::Material::kSkin);
    const std::vector<float> k = vertexCurvature(sphere);
    double sum = 0.0;
    for (float v : k) sum += static_cast<double>(v);
    EXPECT_NEAR(sum / static_cast<double>(k.size()), 1.0 / static_cast<double>(radius),
                0.05 / static_cast<double>(radius));
  }
}

TEST(SkinNoise, IsDeterministicAndTheSameBitsOnTwoThreads) {
  auto sample = [](std::size_t from, std::size_t to, std::vector<float>& out) {
    for (std::size_t i = from; i < to; ++i) {
      const float x = static_cast<float>(i);
      glm::vec3 g;
      out[i] =
          valueNoise({x * 0.37f - 80.0f, x * 0.11f, -x * 0.23f}, 0x51a1U, &g) + g.x + g.y + g.z;
    }
  };
  constexpr std::size_t kCount = 4000;
  std::vector<float> one(kCount), two(kCount);
  sample(0, kCount, one);
  std::thread a([&] { sample(0, kCount / 2, two); });
  std::thread b([&] { sample(kCount / 2, kCount, two); });
  a.join();
  b.join();
  EXPECT_EQ(std::memcmp(one.data(), two.data(), kCount * sizeof(float)), 0);
  // In [−1, 1], varied, and other seeds give other fields.
  float lo = 1.0f, hi = -1.0f;
  for (std::size_t i = 0; i < kCount; ++i) {
    const float v = valueNoise({static_cast<float>(i) * 0.37f, 0.5f, 0.25f}, 7U);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(lo, -1.0f);
  EXPECT_LE(hi, 1.0f);
  EXPECT_LT(lo, -0.6f);
  EXPECT_GT(hi, 0.6f);
  EXPECT_NE(valueNoise({1.3f, 2.2f, 0.7f}, 1U), valueNoise({1.3f, 2.2f, 0.7f}, 2U));
}

TEST(SkinNoise, GradientMatchesFiniteDifferences) {
  for (const glm::vec3 p : {glm::vec3(0.3f, 0.6f, 0.1f), glm::vec3(-5.4f, 2.2f, 9.9f)}) {
    glm::vec3 g;
    valueNoise(p, 3U, &g);
    constexpr float h = 1e-3f;
    for (int a = 0; a < 3; ++a) {
      glm::vec3 d(0.0f);
      d[a] = h;
      const float fd = (valueNoise(p + d, 3U) - valueNoise(p - d, 3U)) / (2.0f * h);
      EXPECT_NEAR(g[a], fd, 2e-2f);
    }
  }
}

TEST(SkinDetail, TurnsWithTheHead) {
  // The same rest point seen after the head turns 35°: the detail's normal turns with
  // it, its albedo stays.
  SkinLook look;
  SurfaceAttributes a;
  a[VertexAttribute::kBeard] = 0.7f;
  a[VertexAttribute::kMouth] = 1.0f;
  const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), glm::radians(35.0f), glm::vec3(0, 1, 0)));
  const glm::vec3 n = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
  const glm::vec3 eye(0, 0, 1);
  for (face::Material m : {face::Material::kSkin, face::Material::kLips}) {
    int tilted = 0;
    for (int i = 0; i < 32; ++i) {
      const glm::vec3 rest =
          glm::vec3(12.3f, -40.1f, 60.2f) + static_cast<float>(i) * glm::vec3(0.31f, 0.07f, 0.05f);
      const SkinDetail d0 = skinDetail(look, m, rest, n, eye, glm::mat3(1.0f), a, 0.05f);
      const SkinDetail d1 = skinDetail(look, m, rest, turn * n, turn * eye, turn, a, 0.05f);
      const glm::vec3 expected = turn * d0.normal;
      EXPECT_NEAR(glm::dot(d1.normal, expected), 1.0f, 1e-5f);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(d1.albedoScale[c], d0.albedoScale[c], 1e-6f);
      if (glm::dot(d0.normal, n) < 0.99999f) ++tilted;
    }
    EXPECT_GT(tilted, 4);  // there is detail to turn
  }
}

TEST(SkinDetail, FadesWhereThePixelCannotResolveIt) {
  SkinLook look;
  SurfaceAttributes a;
  const glm::vec3 n(0, 0, 1);
  float nearTilt = 0.0f, farTilt = 0.0f;
  for (int i = 0; i < 64; ++i) {
    const glm::vec3 rest(0.37f * static_cast<float>(i), 0.21f * static_cast<float>(i), 60.0f);
    nearTilt +=
        1.0f -
        glm::dot(
            skinDetail(look, face::Material::kSkin, rest, n, n, glm::mat3(1.0f), a, 0.05f).normal,
            n);
    const SkinDetail far =
        skinDetail(look, face::Material::kSkin, rest, n, n, glm::mat3(1.0f), a, 5.0f);
    farTilt += 1.0f - glm::dot(far.normal, n);
    EXPECT_GT(far.lostSlope2, 0.0f);  // the lost slopes widen the highlight instead
  }
  EXPECT_GT(nearTilt, 0.0f);
  EXPECT_LT(farTilt, 1e-4f * nearTilt + 1e-9f);
}

// The lips' lines are fine and shallow, and fade out at the vermilion border: at a
// close-up's pixel (0.05 mm) their grooves' walls tilt the lips' normal by under 22°
// (19° now; the deeper, wider-spaced lines that looked like bark tilted it by 34°), by
// something along the lip's middle, and not at all on the border itself.
TEST(SkinDetail, LipLinesAreShallowAndFadeAtTheVermilionBorder) {
  SkinLook look;
  SurfaceAttributes middle, onBorder;
  middle[VertexAttribute::kMouth] = 1.0f;
  onBorder[VertexAttribute::kMouth] = 1.0f;
  onBorder[VertexAttribute::kLipBorder] = 1.0f;
  const glm::vec3 n(0, 0, 1);
  float largest = 0.0f, onBorderTilt = 0.0f;
  for (int i = 0; i < 400; ++i) {
    const glm::vec3 rest(-20.0f + 0.1f * static_cast<float>(i),
                         -72.0f + 0.013f * static_cast<float>(i), 18.0f);
    const SkinDetail d =
        skinDetail(look, face::Material::kLips, rest, n, n, glm::mat3(1.0f), middle, 0.05f);
    largest = std::max(largest, std::acos(std::clamp(glm::dot(d.normal, n), -1.0f, 1.0f)));
    const SkinDetail b =
        skinDetail(look, face::Material::kLips, rest, n, n, glm::mat3(1.0f), onBorder, 0.05f);
    onBorderTilt = std::max(onBorderTilt, 1.0f - glm::dot(b.normal, n));
  }
  EXPECT_GT(largest, glm::radians(1.0f));
  EXPECT_LT(largest, glm::radians(22.0f));
  EXPECT_EQ(onBorderTilt, 0.0f);
}

// The lips darken towards the mouth's corners by the face's own mouth (kLipCorner):
// on the bundled face and on the same face 20 % wider, 0 on the lips' middle and 1 on
// the lip vertex farthest from the midline; on the wider face a point at the bundled
// corner's |x| is not yet at the corner.
TEST(SkinAttributes, LipCornersComeFromTheFacesOwnMouth) {
  face::Face f = face::loadFace(face::defaultFacePath());
  auto corner = [](const face::Face& face, std::size_t& far) {
    VertexAttributes a;
    a.resize(face.skin.positions.size());
    addSkinAttributes(face, a);
    far = 0;
    float farX = -1.0f;
    for (std::size_t t = 0; t < face.skin.triangles.size(); ++t) {
      if (face.skin.materials[t] != face::Material::kLips) continue;
      for (unsigned v :
           {face.skin.triangles[t].x, face.skin.triangles[t].y, face.skin.triangles[t].z}) {
        const glm::vec3 p = face.skin.positions[v];
        if (p.y < -40.0f && std::abs(p.x) > farX) {
          farX = std::abs(p.x);
          far = v;
        }
      }
    }
    return a;
  };
  std::size_t far = 0, wideFar = 0;
  const VertexAttributes a = corner(f, far);
  EXPECT_FLOAT_EQ(a.get(far, VertexAttribute::kLipCorner), 1.0f);
  const float bundledX = std::abs(f.skin.positions[far].x);
  face::Face wide = f;
  for (glm::vec3& p : wide.skin.positions) p.x *= 1.2f;
  const VertexAttributes w = corner(wide, wideFar);
  EXPECT_FLOAT_EQ(w.get(wideFar, VertexAttribute::kLipCorner), 1.0f);
  for (std::size_t v = 0; v < f.skin.positions.size(); ++v) {
    const glm::vec3 p = f.skin.positions[v];
    if (p.y < -60.0f && p.y > -80.0f && std::abs(p.x) < 10.0f) {
      EXPECT_EQ(a.get(v, VertexAttribute::kLipCorner), 0.0f) << v;
    }
  }
  // On the wide face the lip vertex nearest the bundled corner's |x| lies at ~1/1.2 of
  // its half-width, short of the corner (a constant half-width would call it 1).
  std::size_t nearest = 0;
  float best = 1e9f;
  for (std::size_t t = 0; t < wide.skin.triangles.size(); ++t) {
    if (wide.skin.materials[t] != face::Material::kLips) continue;
    for (unsigned v :
         {wide.skin.triangles[t].x, wide.skin.triangles[t].y, wide.skin.triangles[t].z}) {
      const glm::vec3 p = wide.skin.positions[v];
      if (p.y < -40.0f && std::abs(std::abs(p.x) - bundledX) < best) {
        best = std::abs(std::abs(p.x) - bundledX);
        nearest = v;
      }
    }
  }
  EXPECT_LT(best, 1.0f);
  EXPECT_LT(w.get(nearest, VertexAttribute::kLipCorner), 0.8f);
  {}
  EXPECT_GT(bundledX, 25.0f);
}

/// A skin sphere in the default scene, small.
Scene sphereScene() {
  Scene s = defaultScene();
  s.width = 32;
  s.height = 32;
  s.spp = 4;
  s.camera.position = {0, 0, 300};
  s.camera.target = {0, 0, 0};
  return s;
}

TEST(SkinDetail, TheSameRestPointShadesTheSameUnderAHeadTurn) {
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(50.0f), 64, 32, face::Material::kSkin);
  Renderer r(f, sphereScene());
  const glm::vec3 from(8, 11, 200), dir(0, 0, -1);
  const auto h0 = r.intersect(from, dir);
  ASSERT_TRUE(h0.has_value());
  ASSERT_TRUE(h0->hasRest);
  deform::Pose p = deform::restPose(f);
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(30.0f), glm::vec3(0, 1, 0));
  for (glm::vec3& v : p.skinPositions) v = glm::vec3(turn * glm::vec4(v, 1.0f));
  for (glm::vec3& v : p.skinNormals) v = glm::mat3(turn) * v;
  r.setPose(p);
  const auto h1 = r.intersect(glm::vec3(turn * glm::vec4(from, 1.0f)), glm::mat3(turn) * dir);
  ASSERT_TRUE(h1.has_value());
  EXPECT_LT(glm::length(h1->restPosition - h0->restPosition), 1e-3f);
  SkinLook look;
  const glm::vec3 eye = -dir;
  const SkinDetail d0 = skinDetail(look, h0->material, h0->restPosition, h0->normal, eye,
                                   h0->restGradientToWorld, h0->attributes, 0.05f);
  const SkinDetail d1 =
      skinDetail(look, h1->material, h1->restPosition, h1->normal, glm::mat3(turn) * eye,
                 h1->restGradientToWorld, h1->attributes, 0.05f);
  EXPECT_NEAR(glm::dot(d1.normal, glm::mat3(turn) * d0.normal), 1.0f, 1e-4f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(d1.albedoScale[c], d0.albedoScale[c], 1e-4f);
}

TEST(SkinRender, ASmallSpheresTerminatorIsLitByTheTable) {
  // A skin sphere of radius 5 mm lit from 90° to the side: its centre pixel sees
  // N·L = 0, black under Lambert; with scattering its radiance is albedo · E · D(0, κ·s),
  // κ the curvature of its vertices (1/5 mm⁻¹), s the scene's scatter scale.
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(5.0f), 96, 48, face::Material::kSkin);
  Scene s = defaultScene();
  s.skin.look = SkinLook::none();
  s.skin.look.scattering = true;
  s.skin.look.scatterScale = 2.0f;
  s.skin.subdivisionLevels = 0;
  s.camera.position = {0.0f, 0.0f, 60.0f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.fovDeg = 10.0f;
  s.width = s.height = 33;
  s.spp = 16;
  s.ambient = {};
  s.background.colour = glm::vec3(0.0f);
  MaterialParams& m = s.materials[static_cast<std::size_t>(face::Material::kSkin)];
  m.colour = glm::vec3(0.5f);
  m.specular = 0.0f;
  m.gloss = 0.0f;
  m.oilyGloss = -1.0f;
  m.flushColour = glm::vec3(1.0f);
  Light l;
  l.direction = {1.0f, 0.0f, 0.0f};
  l.shadows = false;
  s.lights = {l};
  Renderer r(f, s);
  Image img;
  r.render(img);
  const float* centre = img.at(16, 16);
  double k = 0.0;
  for (float v : vertexCurvature(f.skin)) k += static_cast<double>(v);
  k /= static_cast<double>(f.skin.positions.size());
  const glm::vec3 d = ScatteringTable::get().lookup(0.0f, 2.0f * static_cast<float>(k));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], 0.5f * d[c], 0.1f * 0.5f * d[c]) << c;
  EXPECT_GT(centre[0], centre[1]);
  EXPECT_GT(centre[1], centre[2]);
  // Without it: the Lambert terminator, black.
  s.skin.look.scattering = false;
  s.materials[static_cast<std::size_t>(face::Material::kSkin)].wrap = 0.0f;
  r.setScene(s);
  r.render(img);
  EXPECT_LT(img.at(16, 16)[0], 0.2f * 0.5f * d[0]);
}

/// The bundled face's cheek, nose and mouth, close.
Scene closeScene() {
  Scene s = fixtures::smallScene(48, 48, 4);
  s.camera.position = {0.0f, -40.0f, 200.0f};
  s.camera.target = {0.0f, -45.0f, 0.0f};
  s.camera.fovDeg = 18.0f;
  return s;
}

TEST(SkinRender, SameBitsOnOneAndTwoThreadsAndTheDetailShows) {
  const face::Face f = face::loadFace(face::defaultFacePath());
  Scene s = closeScene();
  s.threads = 1;
  const deform::Pose pose = deform::restPose(f);
  Renderer r1(f, s);
  const Image a = r1.render(pose);
  EXPECT_TRUE(fixtures::sameBits(a, fixtures::renderOnThreads(f, s, 2, pose)));
  // Each part of the model is in the picture: without it, it differs.
  auto differs = [&](auto change) {
    Scene changed = s;
    change(changed.skin.look);
    r1.setScene(changed);
    return !fixtures::sameBits(a, r1.render(pose));
  };
  EXPECT_TRUE(differs([](SkinLook& l) { l.scattering = false; }));
  EXPECT_TRUE(differs([](SkinLook& l) { l.pores = 0.0f; }));
  EXPECT_TRUE(differs([](SkinLook& l) { l.blotches = 0.0f; }));
  EXPECT_TRUE(differs([](SkinLook& l) { l.beard = 0.0f; }));
  EXPECT_TRUE(differs([](SkinLook& l) { l.lipLines = 0.0f; }));
}

using fixtures::sceneError;

TEST(SkinScene, KeysAreReadAndCheckedWithLocations) {
  const Scene s = parseScene(
      "[skin]\nscattering = false\nscatter_scale = 2\npores = 0.5\nblotches = 0\nbeard = 0.25\n"
      "lip_lines = 1.5\n",
      "s.toml");
  EXPECT_FALSE(s.skin.look.scattering);
  EXPECT_FLOAT_EQ(s.skin.look.scatterScale, 2.0f);
  EXPECT_FLOAT_EQ(s.skin.look.pores, 0.5f);
  EXPECT_FLOAT_EQ(s.skin.look.blotches, 0.0f);
  EXPECT_FLOAT_EQ(s.skin.look.beard, 0.25f);
  EXPECT_FLOAT_EQ(s.skin.look.lipLines, 1.5f);
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"[skin]\nscattering = 1\n", "s.toml:2:14: error: [skin] scattering must be"},
      {"[skin]\nscatter_scale = 9\n",
       "s.toml:2:17: error: [skin] scatter_scale = 9 is out of range"},
      {"[skin]\nscatter_scale = \"big\"\n", "s.toml:2:17: error: [skin] scatter_scale must be"},
      {"[skin]\npores = -1\n", "s.toml:2:9: error: [skin] pores = -1 is out of range"},
      {"[skin]\nblotches = 3\n", "s.toml:2:12: error: [skin] blotches = 3 is out of range"},
      {"[skin]\nbeard = 1.5\n", "s.toml:2:9: error: [skin] beard = 1.5 is out of range"},
      {"[skin]\nlip_lines = 2.5\n", "s.toml:2:13: error: [skin] lip_lines = 2.5 is out of range"},
      {"[skin]\nlip_line = 1\n",
       "s.toml:2:1: error: unknown key \"lip_line\" in [skin] (did you mean \"lip_lines\"?)"},
  };
  for (const auto& c : cases) {
    EXPECT_NE(sceneError(c.text).find(c.message), std::string::npos)
        << c.text << " gave: " << sceneError(c.text);
  }
}

TEST(SkinScene, PreviewLeavesOutTheFineDetail) {
  Scene s = defaultScene();
  Overrides o;
  o.preview = true;
  applyOverrides(s, o);
  EXPECT_EQ(s.skin.look.pores, 0.0f);
  EXPECT_EQ(s.skin.look.lipLines, 0.0f);
}

}  // namespace
}  // namespace faceanim::render
