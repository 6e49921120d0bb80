// The fibres in the renderer: hit as fibres, casting shadows, following the scene's
// switch, the same bits on one and two threads.

#include <gtest/gtest.h>

#include <cstring>
#include <glm/geometric.hpp>
#include <string>

#include "core/error.h"
#include "deform/deform.h"
#include "deform/fibres.h"
#include "deform/normals.h"
#include "face/face_io.h"
#include "render/geometry.h"
#include "render/renderer.h"
#include "render/subdivision.h"
#include "tests/fixtures/render_checks.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::render {
namespace {

/// A sphere of radius 50 with one straight fibre 20 mm long standing on its top.
face::Face hairySphere() {
  face::Face f;
  f.skin = fixtures::makeSphere(glm::vec3(0.0f), glm::vec3(50.0f), 64, 32, face::Material::kSkin);
  std::size_t top = 0;
  float best = -1e9f;
  for (std::size_t t = 0; t < f.skin.triangles.size(); ++t) {
    const glm::uvec3 tri = f.skin.triangles[t];
    const float y =
        f.skin.positions[tri.x].y + f.skin.positions[tri.y].y + f.skin.positions[tri.z].y;
    if (y > best) {
      best = y;
      top = t;
    }
  }
  face::Fibre fb;
  fb.kind = face::FibreKind::kBrow;
  fb.triangle = static_cast<std::uint32_t>(top);
  fb.bary = {1.0f / 3.0f, 1.0f / 3.0f};
  fb.lengthMm = 20.0f;
  fb.elevationDeg = 90.0f;
  f.fibres.fibres.push_back(fb);
  f.fibres.rootRadiusMm = {0.5f, 0.5f, 0.5f};
  f.fibres.tipRadiusMm = {0.5f, 0.5f, 0.5f};
  return f;
}

Scene smallScene() {
  Scene s = defaultScene();
  s.width = 24;
  s.height = 24;
  s.spp = 4;
  return s;
}

/// The middle of the face's first fibre in `pose`, as smallScene() renders it (rooted
/// on the subdivided skin).
glm::vec3 fibreMiddle(const face::Face& f, const deform::Pose& pose) {
  FaceGeometry g(f, smallScene().skin.subdivisionLevels, true);
  g.setPose(pose);
  return deform::bezierPoint(g.fibreControlPoints().data(), 0.5f);
}

TEST(FibresRender, AFibreIsHitAsAFibreAlongItsTangent) {
  const face::Face f = hairySphere();
  Renderer r(f, smallScene());
  const glm::vec3 mid = fibreMiddle(f, deform::restPose(f));
  EXPECT_GT(mid.y, 55.0f);
  const auto hit = r.intersect(mid + glm::vec3(0, 0, 100), glm::vec3(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->fibre);
  EXPECT_EQ(hit->fibreKind, face::FibreKind::kBrow);
  EXPECT_NEAR(std::abs(hit->tangent.y), 1.0f, 0.02f);
  EXPECT_NEAR(hit->distance, 100.0f, 1.0f);
  // Shadows: the fibre stands between two points on either side of it.
  const glm::vec3 a = mid - glm::vec3(5, 0, 0), b = mid + glm::vec3(5, 0, 0);
  EXPECT_TRUE(r.occluded(a, b));
  // Switched off, it is neither hit nor in the way.
  Scene off = smallScene();
  off.fibres.enabled = false;
  r.setScene(off);
  const auto miss = r.intersect(mid + glm::vec3(0, 0, 100), glm::vec3(0, 0, -1));
  EXPECT_FALSE(miss.has_value() && miss->fibre);
  EXPECT_FALSE(r.occluded(a, b));
  r.setScene(smallScene());
  EXPECT_TRUE(r.occluded(a, b));
}

TEST(FibresRender, AFibreFollowsItsSkin) {
  face::Face f = hairySphere();
  Renderer r(f, smallScene());
  deform::Pose p = deform::restPose(f);
  const glm::vec3 before = fibreMiddle(f, p);
  for (glm::vec3& v : p.skinPositions) v += glm::vec3(7, 0, 0);
  r.setPose(p);
  const glm::vec3 mid = fibreMiddle(f, p);
  EXPECT_NEAR(mid.x - before.x, 7.0f, 1e-4f);
  EXPECT_TRUE(r.occluded(mid - glm::vec3(0, 0, 5), mid + glm::vec3(0, 0, 5)));
  EXPECT_FALSE(r.occluded(before - glm::vec3(0, 0, 5), before + glm::vec3(0, 0, 5)));
}

/// The bundled face framed on its right brow and the hair above it.
Scene browScene() {
  Scene s = fixtures::smallScene(64, 64, 4);
  s.camera.position = {-30.0f, 40.0f, 250.0f};
  s.camera.target = {-30.0f, 30.0f, 0.0f};
  s.camera.fovDeg = 22.0f;
  return s;
}

TEST(FibresRender, SameBitsOnOneAndTwoThreads) {
  const face::Face f = face::loadFace(face::defaultFacePath());
  ASSERT_FALSE(f.fibres.empty());
  const Scene s = browScene();
  const deform::Pose pose = deform::deform(f, [&] {
    core::FaceState st;
    st.contractions.assign(f.muscles.size(), 0.0f);
    st.contractions[static_cast<std::size_t>(f.findMuscle("frontalis_inner_r"))] = 1.0f;
    return st;
  }());
  const Image a = fixtures::renderOnThreads(f, s, 1, pose);
  EXPECT_TRUE(fixtures::sameBits(a, fixtures::renderOnThreads(f, s, 2, pose)));
  // And the fibres are in the picture: without them it differs.
  Scene off = s;
  off.fibres.enabled = false;
  EXPECT_FALSE(fixtures::sameBits(a, fixtures::renderOnThreads(f, off, 1, pose)));
}

using fixtures::sceneError;

TEST(FibresRender, SceneKeysAreCheckedWithLocations) {
  EXPECT_FALSE(parseScene("[fibres]\nenabled = false\n", "s.toml").fibres.enabled);
  const Scene s = parseScene(
      "[fibres]\nhair_colour = [0.5, 0.25, 0.125]\nspecular = 0.5\nshift_deg = 3\n", "s.toml");
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kHair).colour.y, 0.25f);
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kLash).specular, 0.5f);
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kBrow).shiftDeg, 3.0f);
  EXPECT_NE(
      sceneError("[fibres]\nenabled = 1\n").find("s.toml:2:11: error: [fibres] enabled must be"),
      std::string::npos)
      << sceneError("[fibres]\nenabled = 1\n");
  EXPECT_NE(sceneError("[fibres]\nhair_colour = [2, 0, 0]\n").find("s.toml:2:"), std::string::npos);
  EXPECT_NE(sceneError("[fibres]\nhair_colour = [2, 0, 0]\n").find("out of range"),
            std::string::npos);
  EXPECT_NE(sceneError("[fibres]\nshift_deg = 30\n")
                .find("s.toml:2:13: error: [fibres] shift_deg = 30 is out of range"),
            std::string::npos)
      << sceneError("[fibres]\nshift_deg = 30\n");
  EXPECT_NE(sceneError("[fibres]\nspecular = -1\n").find("s.toml:2:12: error:"), std::string::npos);
  EXPECT_NE(sceneError("[fibres]\nbrow_color = [0, 0, 0]\n")
                .find("s.toml:2:1: error: unknown key \"brow_color\" in [fibres] (did you mean "
                      "\"brow_colour\"?)"),
            std::string::npos)
      << sceneError("[fibres]\nbrow_color = [0, 0, 0]\n");
}

/// Checks that, in `pose`, every fibre the renderer builds with the skin subdivided
/// `levels` times roots on the skin it traces (within `rootToleranceMm`) and that no
/// brow, lash or every 4th hair comes inside that skin past its first fifth.
void expectRootedOnTracedSkin(const face::Face& f, const deform::Pose& pose, int levels,
                              const std::string& what) {
  FaceGeometry g(f, levels, true);
  g.setPose(pose);
  const std::vector<glm::vec4>& cps = g.fibreControlPoints();
  ASSERT_EQ(cps.size(), f.fibres.fibres.size() * deform::kFibreControlPoints);
  // The traced skin, made here from the pose independently of FaceGeometry: the outer
  // surface only (not the mouth's lining).
  const LoopSubdivision sub = loopSubdivide(f.skin, levels, kSkinCreaseAngleDeg);
  std::vector<glm::vec3> traced(sub.vertexCount());
  sub.apply(pose.skinPositions, traced.data());
  std::vector<glm::uvec3> outer;
  for (std::size_t t = 0; t < sub.mesh.triangles.size(); ++t) {
    const face::Material m = sub.mesh.materials[t];
    if (m != face::Material::kCavity && m != face::Material::kTongue && m != face::Material::kGums)
      outer.push_back(sub.mesh.triangles[t]);
  }
  const deform::SurfaceDistance dist(traced, outer, 2.0f, 4.0f);
  constexpr float kRootToleranceMm = 0.01f;
  std::array<float, 3> worstRoot{};
  int off = 0, inside = 0;
  for (std::size_t i = 0; i < f.fibres.fibres.size(); ++i) {
    const face::FibreKind kind = f.fibres.fibres[i].kind;
    const glm::vec4* cp = &cps[i * deform::kFibreControlPoints];
    const float d = dist.signedDistance(glm::vec3(cp[0]));
    float& worst = worstRoot[static_cast<std::size_t>(kind)];
    worst = std::max(worst, std::abs(d));
    if (std::abs(d) > kRootToleranceMm && ++off <= 5)
      ADD_FAILURE() << what << ": " << face::fibreKindName(kind) << " fibre " << i << " roots " << d
                    << " mm off the traced skin";
    if (kind == face::FibreKind::kHair && i % 4 != 0) continue;
    for (int k = 2; k <= 10; ++k) {
      const float u = 0.1f * static_cast<float>(k);
      const float du = dist.signedDistance(deform::bezierPoint(cp, u));
      if (du < -0.05f) {
        if (++inside <= 5)
          ADD_FAILURE() << what << ": " << face::fibreKindName(kind) << " fibre " << i << " is "
                        << -du << " mm inside the traced skin at u = " << u;
        break;
      }
    }
  }
  EXPECT_EQ(off, 0) << what << ": worst root offsets (hair, brow, lash) " << worstRoot[0] << ", "
                    << worstRoot[1] << ", " << worstRoot[2] << " mm";
  EXPECT_EQ(inside, 0) << what;
}

TEST(FibresRender, FibresRootOnTheSkinAsTraced) {
  const face::Face f = face::loadFace(face::defaultFacePath());
  ASSERT_FALSE(f.fibres.empty());
  expectRootedOnTracedSkin(f, deform::restPose(f), 1, "rest, subdivided once");
  expectRootedOnTracedSkin(f, deform::restPose(f), 0, "rest, not subdivided");
  // The poses the generator clears the fibres in (tools/facegen/fibres.cpp): the lids at
  // a limit (with the jaw open), the brow muscles at full contraction.
  core::FaceState lids;
  lids.lids = {{{-1.0f, 1.0f}, {-1.0f, 1.0f}}};
  lids.jawDeg = f.jaw.maxOpenDeg;
  expectRootedOnTracedSkin(f, deform::deform(f, lids), 1, "lids shut, jaw open");
  for (const char* m : {"frontalis_inner_r", "corrugator_supercilii_l"}) {
    const int k = f.findMuscle(m);
    ASSERT_GE(k, 0) << m;
    core::FaceState st;
    st.contractions.assign(f.muscles.size(), 0.0f);
    st.contractions[static_cast<std::size_t>(k)] = f.muscles[static_cast<std::size_t>(k)].clampMax;
    expectRootedOnTracedSkin(f, deform::deform(f, st), 1, m);
  }
}

TEST(FibresRender, EachKindHasItsOwnColourAndSpecular) {
  // `specular` sets every kind; a kind's own key then wins, whichever comes first.
  const Scene s = parseScene(
      "[fibres]\nlash_specular = 0.02\nspecular = 0.3\nlash_colour = [0.01, 0.02, 0.03]\n"
      "brow_specular = 0.1\n",
      "s.toml");
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kHair).specular, 0.3f);
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kBrow).specular, 0.1f);
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kLash).specular, 0.02f);
  EXPECT_FLOAT_EQ(s.fibres.look(face::FibreKind::kLash).colour.z, 0.03f);
  // A file that sets one kind leaves the others as the base scene has them.
  const Scene base = defaultScene();
  const Scene one = parseScene("[fibres]\nhair_specular = 0.5\n", "s.toml");
  EXPECT_FLOAT_EQ(one.fibres.look(face::FibreKind::kHair).specular, 0.5f);
  EXPECT_FLOAT_EQ(one.fibres.look(face::FibreKind::kLash).specular,
                  base.fibres.look(face::FibreKind::kLash).specular);
  // The bundled scenes' lashes are darker and duller than the hair.
  EXPECT_LT(base.fibres.look(face::FibreKind::kLash).specular,
            base.fibres.look(face::FibreKind::kHair).specular);
  EXPECT_NE(sceneError("[fibres]\nlash_specular = 1.5\n")
                .find("s.toml:2:17: error: [fibres] lash_specular = 1.5 is out of range"),
            std::string::npos)
      << sceneError("[fibres]\nlash_specular = 1.5\n");
  EXPECT_NE(sceneError("[fibres]\nbrow_specular = \"shiny\"\n")
                .find("s.toml:2:17: error: [fibres] brow_specular must be"),
            std::string::npos)
      << sceneError("[fibres]\nbrow_specular = \"shiny\"\n");
  EXPECT_NE(sceneError("[fibres]\nlash_speculr = 0.1\n")
                .find("s.toml:2:1: error: unknown key \"lash_speculr\" in [fibres] (did you mean "
                      "\"lash_specular\"?)"),
            std::string::npos)
      << sceneError("[fibres]\nlash_speculr = 0.1\n");
}

}  // namespace
}  // namespace faceanim::render
