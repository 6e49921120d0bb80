#include "render/eye.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <vector>

#include "deform/normals.h"
#include "face/face_io.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "tests/fixtures/render_checks.h"

namespace faceanim::render {
namespace {

const face::Face& defaultFace() {
  static const face::Face f = face::loadFace(face::defaultFacePath());
  return f;
}

const EyeShape& defaultShape() {
  static const EyeShape s = measureEye(defaultFace().eyeball, defaultFace().eyes[0].radiusMm);
  return s;
}

TEST(Eye, MeasuresTheDefaultEyeball) {
  const EyeShape& s = defaultShape();
  ASSERT_TRUE(s.valid);
  // docs/face.md: iris 11.7 mm, pupil ~4 mm across.
  EXPECT_NEAR(s.irisRadiusMm, 5.85f, 0.05f);
  EXPECT_NEAR(s.pupilRadiusMm, 2.0f, 0.05f);
  // The cornea's sphere passes through the limbus and bulges in front of the eyeball.
  EXPECT_NEAR(std::hypot(s.irisRadiusMm, s.limbusZMm - s.corneaCentreZMm), s.corneaRadiusMm, 1e-3f);
  const float apex = s.corneaCentreZMm + s.corneaRadiusMm;
  EXPECT_GT(apex, s.radiusMm + 0.5f);
  // Anterior chamber depth (cornea apex to iris) 2.5-3.5 mm in adults.
  EXPECT_GT(apex - s.irisZMm, 2.0f);
  EXPECT_LT(apex - s.irisZMm, 3.8f);
}

TEST(Eye, NoIrisNoCornea) {
  face::TriMesh plain;
  plain.positions = {{0, 0, 12}, {1, 0, 11.9f}, {0, 1, 11.9f}};
  plain.triangles = {{0, 1, 2}};
  plain.materials = {face::Material::kSclera};
  EXPECT_FALSE(measureEye(plain, 12.0f).valid);
  const EyeLook look =
      eyeLook(measureEye(plain, 12.0f), {0, 0, 100}, {0, 0, -1}, {0, 0, 12}, {0, 0, 1});
  EXPECT_FALSE(look.cornea);
  EXPECT_EQ(look.albedoScale, glm::vec3(1.0f));
}

TEST(Eye, AxialRaySeesThePupilThroughTheCornea) {
  const EyeShape& s = defaultShape();
  const EyeLook look = eyeLook(s, {0, 0, 300}, {0, 0, -1}, {0, 0, s.irisZMm}, {0, 0, 1});
  EXPECT_TRUE(look.cornea);
  EXPECT_EQ(look.material, face::Material::kPupil);
  EXPECT_NEAR(look.corneaNormal.z, 1.0f, 1e-4f);
}

/// A ray parallel to the axis at height h is refracted by Snell's law at the cornea's
/// sphere (sin θt = sin θi / n) and lands on the iris nearer the axis than h: the
/// cornea magnifies the iris. The iris pattern seen is the one at that point.
TEST(Eye, CorneaRefractsByTheSnellLaw) {
  const EyeShape& s = defaultShape();
  for (float h : {2.5f, 3.5f, 4.5f}) {
    SCOPED_TRACE(h);
    const float sinI = h / s.corneaRadiusMm;
    const float thetaI = std::asin(sinI), thetaT = std::asin(sinI / kCorneaIor);
    const float zEntry = s.corneaCentreZMm + std::sqrt(s.corneaRadiusMm * s.corneaRadiusMm - h * h);
    const float r = h - (zEntry - s.irisZMm) * std::tan(thetaI - thetaT);
    EXPECT_LT(r, h);
    const EyeLook look = eyeLook(s, {h, 0, 300}, {0, 0, -1}, {h, 0, 10.0f}, {0, 0, 1});
    ASSERT_TRUE(look.cornea);
    ASSERT_EQ(look.material, face::Material::kIris);
    const glm::vec3 expected = irisPattern(s, r, 0.0f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(look.albedoScale[c], expected[c], 2e-3f);
    EXPECT_NEAR(look.corneaNormal.x, sinI, 1e-4f);
  }
}

TEST(Eye, ScleraOffTheCornea) {
  const EyeShape& s = defaultShape();
  const glm::vec3 hit = glm::normalize(glm::vec3(9.0f, 0.0f, 7.0f)) * s.radiusMm;
  const EyeLook look =
      eyeLook(s, hit + 200.0f * glm::vec3(0, 0, 1), {0, 0, -1}, hit, glm::normalize(hit));
  EXPECT_FALSE(look.cornea);
  EXPECT_EQ(look.material, face::Material::kSclera);
  EXPECT_GT(look.albedoScale.x, 0.5f);
}

/// Radial structure: round the iris (across the fibres) the pattern varies more than
/// along a fibre; a dark limbal ring at the rim; the same values every call.
TEST(Eye, IrisHasRadialFibresAndALimbalRing) {
  const EyeShape& s = defaultShape();
  auto lum = [&](float r, float theta) {
    const glm::vec3 c = irisPattern(s, r, theta);
    return (c.x + c.y + c.z) / 3.0f;
  };
  float across = 0.0f, along = 0.0f;
  for (int i = 0; i < 360; ++i) {
    const float theta = 6.2831853f * static_cast<float>(i) / 360.0f;
    across += std::abs(lum(4.0f, theta + 0.0175f) - lum(4.0f, theta));
    along += std::abs(lum(4.02f, theta) - lum(4.0f, theta));
  }
  EXPECT_GT(across, 2.0f * along);
  float mid = 0.0f, rim = 0.0f;
  for (int i = 0; i < 360; ++i) {
    const float theta = 6.2831853f * static_cast<float>(i) / 360.0f;
    mid += lum(4.2f, theta);
    rim += lum(s.irisRadiusMm - 0.1f, theta);
  }
  EXPECT_LT(rim, 0.5f * mid);
  EXPECT_EQ(irisPattern(s, 3.3f, 1.0f), irisPattern(s, 3.3f, 1.0f));
  // Periodic: θ and θ + 2π are the same point.
  const glm::vec3 a = irisPattern(s, 3.7f, -3.14159265f), b = irisPattern(s, 3.7f, 3.14159265f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-3f);
}

TEST(Eye, CorneaReflectsALightAroundTheMirrorDirection) {
  MaterialParams m;
  m.gloss = 0.1f;
  m.glossRoughness = 0.06f;
  const ShadeConstants k = shadeConstants(m);
  const glm::vec3 n(0, 0, 1), v(0, 0, 1);
  const glm::vec3 peak = corneaReflection(m, k, n, n, v, glm::vec3(1.0f));
  const glm::vec3 off =
      corneaReflection(m, k, n, glm::normalize(glm::vec3(0.3f, 0, 1)), v, glm::vec3(1.0f));
  EXPECT_GT(peak.x, 1.0f);  // a catchlight brighter than a white diffuse surface
  EXPECT_LT(off.x, 0.2f * peak.x);
  EXPECT_EQ(corneaReflection(m, k, n, {0, 0, -1}, v, glm::vec3(1.0f)), glm::vec3(0.0f));
}

/// Calls fn(v, p, s) for every skin vertex v of `f` on `eye`'s side of the face, at p,
/// with its attributes s (from `a`).
template <class Fn>
void forEachSkinVertexBeside(const face::Face& f, const VertexAttributes& a, const face::Eye& eye,
                             Fn fn) {
  for (std::uint32_t v = 0; v < f.skin.positions.size(); ++v) {
    const glm::vec3& p = f.skin.positions[v];
    if ((p.x < 0.0f) != (eye.centre.x < 0.0f)) continue;
    fn(v, p, a.interpolate({v, v, v}, {1.0f, 0.0f, 0.0f}));
  }
}

TEST(Eye, TearLineOnTheLowerLidsAndCarunclesAtTheInnerCorners) {
  const face::Face& f = defaultFace();
  const VertexAttributes a = skinAttributes(f);
  ASSERT_FALSE(a.empty());
  for (std::size_t e = 0; e < 2; ++e) {
    SCOPED_TRACE(e);
    const face::Eye& eye = f.eyes[e];
    int tears = 0, caruncles = 0, margins = 0;
    forEachSkinVertexBeside(f, a, eye, [&](std::uint32_t v, const glm::vec3& p, const SurfaceAttributes& s) {
      if (s[VertexAttribute::kTear] > 0.5f) {
        ++tears;
        EXPECT_LT(p.y, eye.centre.y) << v;  // the lower lid
        EXPECT_LT(glm::length(p - eye.centre), eye.radiusMm + 1.1f) << v;
      }
      if (s[VertexAttribute::kLidMargin] > 0.5f) {
        ++margins;
        EXPECT_LT(p.y, eye.centre.y) << v;  // the lower lid
        EXPECT_LT(glm::length(p - eye.centre), eye.radiusMm + 2.6f) << v;
      }
      // Every tear vertex lies on the wet margin.
      if (s[VertexAttribute::kTear] > 0.0f) {
        EXPECT_GE(s[VertexAttribute::kLidMargin], s[VertexAttribute::kTear]) << v;
      }
      if (s[VertexAttribute::kCaruncle] > 0.5f) {
        ++caruncles;
        EXPECT_LT(std::abs(p.x), std::abs(eye.centre.x) - 10.0f) << v;  // the inner corner
      }
    });
    EXPECT_GT(tears, 10);
    EXPECT_GT(margins, tears);
    EXPECT_GT(caruncles, 0);
  }
}

// The lash line: on the upper lids only, along the margin from near the inner corner to
// near the outer one, a band a millimetre or two high in front of the eyeball.
TEST(Eye, LashLineRunsAlongTheUpperLidsMargin) {
  const face::Face& f = defaultFace();
  const VertexAttributes a = skinAttributes(f);
  ASSERT_FALSE(a.empty());
  for (std::size_t e = 0; e < 2; ++e) {
    SCOPED_TRACE(e);
    const face::Eye& eye = f.eyes[e];
    int full = 0;
    float lo = 1e9f, hi = -1e9f;  // its extent across, |x|
    forEachSkinVertexBeside(f, a, eye, [&](std::uint32_t v, const glm::vec3& p, const SurfaceAttributes& s) {
      const float line = s[VertexAttribute::kLashLine];
      if (line <= 0.0f) return;
      EXPECT_GT(p.y, eye.centre.y - 1.0f) << v;  // the upper lid
      EXPECT_GT(p.z, eye.centre.z) << v;
      EXPECT_LT(glm::length(p - eye.centre), eye.radiusMm + kLashLineMm + kLashLineFadeMm + 2.0f)
          << v;
      if (line > 0.5f) {
        ++full;
        lo = std::min(lo, std::abs(p.x));
        hi = std::max(hi, std::abs(p.x));
      }
    });
    EXPECT_GT(full, 20);
    EXPECT_GT(hi - lo, 20.0f);  // most of the fissure's ~28 mm
  }
}

/// The lids shadow the eyeball: a shadow ray from the sclera just under the upper lid
/// towards a light above meets the lid; from the middle of the eye towards the viewer
/// it does not.
TEST(Eye, ShadowRaysFromTheEyeballSeeTheLids) {
  const face::Face& f = defaultFace();
  Scene s = defaultScene();
  const Renderer r(f, s);
  const glm::vec3 c = f.eyes[0].centre;
  // Down the eye's front from above: the first ray that reaches the eyeball hits just
  // under the upper lid's margin.
  std::optional<Hit> top;
  for (float y = c.y + 8.0f; y > c.y - 2.0f && !top; y -= 0.1f) {
    const std::optional<Hit> h = r.intersect({c.x - 2.5f, y, c.z + 300.0f}, {0, 0, -1});
    if (h && (h->material == face::Material::kSclera || h->material == face::Material::kIris))
      top = h;
  }
  ASSERT_TRUE(top.has_value());
  const glm::vec3 from = top->position + 0.05f * top->normal;
  EXPECT_TRUE(r.occluded(from, from + 200.0f * glm::normalize(glm::vec3(0.0f, 1.0f, 0.35f))));
  const std::optional<Hit> mid = r.intersect({c.x, c.y - 1.0f, c.z + 300.0f}, {0, 0, -1});
  ASSERT_TRUE(mid.has_value());
  EXPECT_FALSE(
      r.occluded(mid->position + 0.05f * mid->normal, mid->position + glm::vec3(0, 0, 200)));
}

/// A close-up of the right eye: the same bits on 1 and 2 threads, and the iris is not
/// one flat colour.
TEST(Eye, CloseUpSameBitsWhateverTheThreadCountAndTheIrisVaries) {
  const face::Face& f = defaultFace();
  Scene s = fixtures::smallScene(48, 32, 4);
  s.camera.position = f.eyes[0].centre + glm::vec3(0.0f, 0.0f, 200.0f);
  s.camera.target = f.eyes[0].centre;
  s.camera.fovDeg = 4.0f;
  const deform::Pose rest = deform::restPose(f);
  const Image a = fixtures::renderOnThreads(f, s, 1, rest);
  EXPECT_TRUE(fixtures::sameBits(a, fixtures::renderOnThreads(f, s, 2, rest)));
  // A ring of pixels round the pupil, on the iris (7 mm wide at 14 mm across the frame).
  std::vector<float> ring;
  for (int i = 0; i < 24; ++i) {
    const float t = 6.2831853f * static_cast<float>(i) / 24.0f;
    const int x = 24 + static_cast<int>(std::lround(8.5f * std::cos(t)));
    const int y = 16 + static_cast<int>(std::lround(8.5f * std::sin(t)));
    ring.push_back(a.at(x, y)[2]);
  }
  float lo = ring[0], hi = ring[0];
  for (float v : ring) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GT(hi - lo, 0.15f * hi);
}

/// The lower lid's margin in a close-up under the default scene's lights (the lashes
/// left out: they are dark and thin and only hide it): a thin wet line, no warmer or
/// brighter than the skin under it. The skin model alone reddens the lid's sharp edge
/// (its curvature in the scattering lookup) into an orange band; the wet margin keeps
/// little of that scattering and is a little pinker and darker than the skin.
TEST(Eye, LowerLidMarginIsAWetLineNoWarmerThanTheSkin) {
  const face::Face& f = defaultFace();
  const face::Eye& eye = f.eyes[0];
  Scene s = fixtures::smallScene(48, 48, 16);
  s.fibres.enabled = false;
  s.camera.position = eye.centre + glm::vec3(0.0f, -5.0f, 200.0f);
  s.camera.target = eye.centre + glm::vec3(0.0f, -5.0f, 0.0f);
  s.camera.fovDeg = 4.0f;  // 14 mm across: 0.29 mm a pixel
  Renderer r(f, s);
  const Image img = r.render(deform::restPose(f));
  const CameraRays rays(s.camera, 48, 48);
  glm::vec3 margin(0.0f), skin(0.0f);
  int margins = 0, skins = 0;
  // The columns under the iris; down each, the margin's pixels (their centre ray on the
  // skin within 1.6 mm of the eyeball's sphere: the margin from the eye to the lid's
  // front) and the skin's 2.5–4 mm below the last of them.
  for (int x = 18; x < 30; ++x) {
    int last = -1;
    for (int y = 0; y < 48; ++y) {
      const Ray ray = rays.ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      const std::optional<Hit> h = r.intersect(ray.origin, ray.direction);
      if (!h || !isEyeZoneMaterial(h->material)) continue;
      const float* px = img.at(x, y);
      const float offEye = glm::length(h->position - eye.centre) - eye.radiusMm;
      if (h->material == face::Material::kSkin && offEye < 1.6f) {
        margin += glm::vec3(px[0], px[1], px[2]);
        ++margins;
        last = y;
      } else if (last >= 0 && y > last + 8 && y <= last + 14) {
        skin += glm::vec3(px[0], px[1], px[2]);
        ++skins;
      }
    }
  }
  ASSERT_GE(margins, 12);  // a line at least a pixel high under the iris
  ASSERT_GE(skins, 12);
  margin /= static_cast<float>(margins);
  skin /= static_cast<float>(skins);
  const auto luminance = [](glm::vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; };
  // No oranger than the skin: its hue (0° red, 60° yellow) no nearer yellow.
  const auto hueDeg = [](glm::vec3 c) {
    const float lo = std::min({c.x, c.y, c.z}), hi = std::max({c.x, c.y, c.z});
    return 60.0f * (c.y - c.z) / (hi - lo);  // red the largest: skin's hues
  };
  ASSERT_GT(skin.x, std::max(skin.y, skin.z));
  ASSERT_GT(margin.x, std::max(margin.y, margin.z));
  EXPECT_LE(hueDeg(margin), hueDeg(skin))
      << "margin " << margin.x << " " << margin.y << " " << margin.z << ", skin " << skin.x << " "
      << skin.y << " " << skin.z;
  // A wet membrane, darker than the skin; not a bright band.
  EXPECT_LE(luminance(margin), luminance(skin));
  EXPECT_GE(luminance(margin), 0.4f * luminance(skin));
}

}  // namespace
}  // namespace faceanim::render
