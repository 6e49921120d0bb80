// The fibres in the renderer: hit as fibres, casting shadows, following the scene's
// switch, the same bits on one and two threads.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "deform/deform.h"
#include "deform/fibres.h"
#include "deform/normals.h"
#include "face/face_io.h"
#include "render/camera.h"
#include "render/device.h"
#include "render/geometry.h"
#include "render/integrator.h"
#include "render/renderer.h"
#include "render/skin.h"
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

/// Over the right eye's iris in `s` (the default portrait's camera), per image column:
/// the mean luminance of `img` in the two rows just above the upper lid's margin, where
/// the lashes' bases stand in front of the lid; and the mean luminance of the bare lid
/// (rendered without the fibres) 6 to 8 rows above the margin, 3.4-4.5 mm up. The
/// margin's row in a column is the lowest above the eye's centre whose centre ray hits
/// the skin.
struct LashLine {
  std::vector<float> band;  ///< per column
  float bareLid = 0.0f;
};
LashLine lashLine(const face::Face& f, const Scene& s, const Image& img) {
  Scene bare = s;
  bare.fibres.enabled = false;
  Renderer r(f, bare);
  const Image lid = r.render(deform::restPose(f));
  const CameraRays rays(s.camera, s.width, s.height);
  float cx = 0.0f, cy = 0.0f;
  EXPECT_TRUE(rays.project(f.eyes[0].centre, cx, cy));
  const auto luminance = [](const Image& im, int x, int y) {
    const float* p = im.at(x, y);
    return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
  };
  LashLine out;
  int n = 0;
  for (int x = static_cast<int>(cx) - 6; x <= static_cast<int>(cx) + 6; ++x) {
    int margin = -1;
    for (int y = static_cast<int>(cy); y > static_cast<int>(cy) - 30 && margin < 0; --y) {
      const Ray ray = rays.ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      const std::optional<Hit> h = r.intersect(ray.origin, ray.direction);
      if (h && isSkinMaterial(h->material)) margin = y;
    }
    EXPECT_GE(margin, 10) << x;
    if (margin < 10) continue;
    out.band.push_back(0.5f * (luminance(img, x, margin - 1) + luminance(img, x, margin - 2)));
    for (int d = 6; d <= 8; ++d) out.bareLid += luminance(lid, x, margin - d);
    n += 3;
  }
  if (n > 0) out.bareLid /= static_cast<float>(n);
  return out;
}

// At the default size and samples (640x480, 4 a pixel) the upper lid ends in a solid
// dark lash line, not a dotted fringe: the lashes' bases, drawn at least about a pixel
// across (kLashMinPixelRadius), overlap over the margin's darkened lash line (kLashLine)
// in every column. Drawn at their own width (0.15 mm at the root) over a margin of the
// skin's colour, the lashes let the lid show through between them: the band's lightest
// column was 0.75 of the bare lid and its mean 0.38 (now 0.21 and 0.11).
TEST(FibresRender, UpperLashLineIsSolidAtTheDefaultSize) {
  const face::Face f = face::loadFace(face::defaultFacePath());
  const Scene s = defaultScene();
  ASSERT_EQ(s.width, 640);
  ASSERT_EQ(s.spp, 4);
  Renderer r(f, s);
  const Image img = r.render(deform::restPose(f));
  const LashLine line = lashLine(f, s, img);
  ASSERT_GE(line.band.size(), 12u);
  ASSERT_GT(line.bareLid, 0.1f);
  float mean = 0.0f;
  for (float b : line.band) mean += b / static_cast<float>(line.band.size());
  EXPECT_LT(*std::max_element(line.band.begin(), line.band.end()), 0.3f * line.bareLid);
  EXPECT_LT(mean, 0.2f * line.bareLid);
}

// The lashes' footprint: far from the camera an upper lash is drawn thicker (its taper
// kept), a lower one is not; near it, or with no footprint, each keeps its own radius.
TEST(FibresRender, UpperLashesAreDrawnAtLeastTheirFootprintWide) {
  const face::Face f = face::loadFace(face::defaultFacePath());
  FaceGeometry g(f, 1, true);
  g.setPose(deform::restPose(f));
  const std::vector<glm::vec4> own = g.fibreControlPoints();
  const glm::vec3 camera(0.0f, 0.0f, 500.0f);
  const float perMm = 0.001f;  // 0.5 mm at 500 mm: well over a lash's radius
  EXPECT_TRUE(g.setLashFootprint(camera, perMm));
  EXPECT_FALSE(g.setLashFootprint(camera, perMm));
  const std::vector<glm::vec4>& wide = g.fibreControlPoints();
  int upper = 0, lower = 0;
  for (std::size_t i = 0; i < f.fibres.fibres.size(); ++i) {
    const std::size_t c = i * deform::kFibreControlPoints;
    if (f.fibres.fibres[i].kind != face::FibreKind::kLash) {
      EXPECT_EQ(wide[c].w, own[c].w) << i;
      continue;
    }
    if (own[c + 3].y > own[c].y) {
      ++upper;
      const float want = perMm * glm::length(glm::vec3(own[c]) - camera);
      EXPECT_NEAR(wide[c].w, want, 1e-4f) << i;
      EXPECT_NEAR(wide[c + 3].w / wide[c].w, own[c + 3].w / own[c].w, 1e-4f) << i;
    } else {
      ++lower;
      EXPECT_EQ(wide[c].w, own[c].w) << i;
    }
  }
  EXPECT_GT(upper, 180);
  EXPECT_GT(lower, 20);
  // Off again: every fibre its own radius.
  EXPECT_TRUE(g.setLashFootprint(camera, 0.0f));
  for (std::size_t i = 0; i < own.size(); ++i)
    EXPECT_EQ(g.fibreControlPoints()[i].w, own[i].w) << i;
}

/// One pixel's four shadow rays towards a soft light: each from `origins[k]` along
/// `dirs[k]` for 10 mm, each bringing one unit of light; traced by the Integrator's
/// shadow pass over the geometry of `f` at rest, as smallScene() builds it (fibreMiddle).
struct ShadowPixel {
  TileScratch s;
  ShadowPixel(const face::Face& f, const std::array<glm::vec3, 4>& origins,
              const std::array<glm::vec3, 4>& dirs) {
    Scene scene = smallScene();
    Light key;
    key.kind = LightKind::kDirectional;
    key.direction = glm::vec3(0.0f, 1.0f, 0.0f);
    key.angleDeg = 5.0f;  // soft: its penumbrae are refined
    scene.lights = {key};
    FaceGeometry g(f, scene.skin.subdivisionLevels, true);
    g.setPose(deform::restPose(f));
    g.commit();
    SamplePatterns patterns;
    patterns.prepare(scene.spp);
    EXPECT_GT(patterns.penumbraRays(), 1U);
    const Integrator integrator(scene, g, patterns);
    s.reset(4);
    s.pixelSeeds = {1U};
    s.pixelRotations = {0U};
    s.tileWidth = 1;
    for (std::uint32_t k = 0; k < 4; ++k) {
      s.shadowRays.push_back(makeRay(origins[k], dirs[k], 10.0f, k));
      s.pending.push_back(glm::vec3(1.0f));
      s.pendingSample.push_back(k);
      s.pendingLight.push_back(0);
      s.pendingNormal.push_back(glm::vec3(0.0f, 1.0f, 0.0f));
      s.pendingFacet.push_back(glm::vec3(0.0f));
      s.pendingScatter.push_back(0);
    }
    integrator.traceShadows(s);
  }
};

TEST(FibresRender, AShadowOnlyAFibreCastsIsNotRefinedAsAPenumbra) {
  // Two of the pixel's rays cross the fibre, two pass beside it; no solid is in the way.
  // The fibre's shadow stays one ray per sample (the hair's shadow is no penumbra to
  // refine), so the crossing samples get no light and the others all of it.
  const face::Face f = hairySphere();
  const glm::vec3 mid = fibreMiddle(f, deform::restPose(f));
  const glm::vec3 across(1.0f, 0.0f, 0.0f);
  const glm::vec3 a = mid - 5.0f * across, beside = a + glm::vec3(0.0f, 0.0f, 4.0f);
  ShadowPixel p(f, {a, beside, a, beside}, {across, across, across, across});
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(p.s.refined[k], 0) << k;
  EXPECT_EQ(p.s.colour[0], glm::vec3(0.0f));
  EXPECT_EQ(p.s.colour[1], glm::vec3(1.0f));
  EXPECT_EQ(p.s.colour[2], glm::vec3(0.0f));
  EXPECT_EQ(p.s.colour[3], glm::vec3(1.0f));
}

TEST(FibresRender, ARefinedSampleBehindAFibreStaysDark) {
  // Two rays run into the sphere (a solid penumbra: the pixel is refined); of the two
  // that miss it, one crosses the fibre. The refinement's rays towards the light miss
  // the fibre, but the sample's own ray found it in the way: that sample stays dark.
  const face::Face f = hairySphere();
  const glm::vec3 mid = fibreMiddle(f, deform::restPose(f));
  const glm::vec3 across(1.0f, 0.0f, 0.0f), down(0.0f, -1.0f, 0.0f);
  const glm::vec3 a = mid - 5.0f * across, beside = a + glm::vec3(0.0f, 0.0f, 4.0f);
  const glm::vec3 above(0.0f, 55.0f, 0.0f);  // 5 mm over the sphere's top, rays down into it
  ShadowPixel p(f, {a, beside, above, above}, {across, across, down, down});
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(p.s.refined[k], 1) << k;
  EXPECT_EQ(p.s.colour[0], glm::vec3(0.0f));
  EXPECT_GT(p.s.colour[1].x, 0.5f);
}

}  // namespace
}  // namespace faceanim::render
