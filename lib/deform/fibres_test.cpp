#include "deform/fibres.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "core/face_state.h"
#include "deform/deform.h"
#include "face/face_io.h"

namespace faceanim::deform {
namespace {

using face::FibreKind;

const face::Face& bundled() {
  static const face::Face f = face::loadFace(face::defaultFacePath());
  return f;
}

/// The skin's outer surface (not the mouth's lining), as the generator checks it.
std::vector<glm::uvec3> outerTriangles(const face::Face& f) {
  std::vector<glm::uvec3> out;
  for (std::size_t t = 0; t < f.skin.triangles.size(); ++t) {
    const face::Material m = f.skin.materials[t];
    if (m != face::Material::kCavity && m != face::Material::kTongue && m != face::Material::kGums)
      out.push_back(f.skin.triangles[t]);
  }
  return out;
}

/// The fibres checked: every brow and lash, every 4th hair.
bool checked(const face::Face& f, std::size_t i) {
  return f.fibres.fibres[i].kind != FibreKind::kHair || i % 4 == 0;
}

/// Checks, for `pose`, that every fibre's root is its triangle's point and its frame is
/// orthonormal, and that no checked fibre, as traced (straight segments), comes inside
/// the skin past its first fifth.
void expectAttachedAndOutside(const face::Face& f, const Pose& pose, const std::string& what) {
  std::vector<glm::vec4> cps;
  fibreCurves(f, pose.skinPositions, pose.skinNormals, cps);
  ASSERT_EQ(cps.size(), f.fibres.fibres.size() * kFibreControlPoints);
  const std::vector<glm::uvec3> outer = outerTriangles(f);
  const SurfaceDistance dist(pose.skinPositions, outer);
  int inside = 0;
  for (std::size_t i = 0; i < f.fibres.fibres.size(); ++i) {
    const face::Fibre& fb = f.fibres.fibres[i];
    const glm::uvec3 t = f.skin.triangles[fb.triangle];
    const glm::vec3 root = (1.0f - fb.bary.x - fb.bary.y) * pose.skinPositions[t.x] +
                           fb.bary.x * pose.skinPositions[t.y] +
                           fb.bary.y * pose.skinPositions[t.z];
    const glm::vec4* cp = &cps[i * kFibreControlPoints];
    ASSERT_LT(glm::length(glm::vec3(cp[0]) - root), 1e-4f)
        << what << ": fibre " << i << " left its root";
    const FibreFrame fr = fibreFrame(f, fb, pose.skinPositions, pose.skinNormals);
    ASSERT_NEAR(glm::dot(fr.normal, fr.tangent), 0.0f, 1e-4f);
    ASSERT_NEAR(glm::length(fr.bitangent), 1.0f, 1e-4f);
    if (!checked(f, i)) continue;
    for (int k = 2; k <= 10; ++k) {
      const float u = 0.1f * static_cast<float>(k);
      const float d = dist.signedDistance(tracedFibrePoint(cp, u));
      if (d < -0.05f) {
        if (++inside <= 5)
          ADD_FAILURE() << what << ": " << face::fibreKindName(fb.kind) << " fibre " << i << " is "
                        << -d << " mm inside the skin at u = " << u;
        break;
      }
    }
  }
  EXPECT_EQ(inside, 0) << what;
}

TEST(Fibres, BundledFaceHasHairBrowsAndLashes) {
  const face::Face& f = bundled();
  std::array<int, 3> count{};
  for (const face::Fibre& fb : f.fibres.fibres) ++count[static_cast<std::size_t>(fb.kind)];
  EXPECT_GT(count[0], 15000);
  EXPECT_GT(count[1], 1000);
  EXPECT_GT(count[2], 300);
}

TEST(Fibres, AttachedAndOutsideAtRest) {
  const face::Face& f = bundled();
  expectAttachedAndOutside(f, deform(f, core::FaceState{}), "rest");
}

TEST(Fibres, AttachedAndOutsideUnderEveryMuscleAtFullContraction) {
  const face::Face& f = bundled();
  for (std::size_t m = 0; m < f.muscles.size(); ++m) {
    core::FaceState s;
    s.contractions.assign(f.muscles.size(), 0.0f);
    s.contractions[m] = f.muscles[m].clampMax;
    expectAttachedAndOutside(f, deform(f, s), f.muscles[m].name);
  }
}

TEST(Fibres, AttachedAndOutsideWithLidsAndJawAtTheirLimits) {
  const face::Face& f = bundled();
  for (float upper : {-1.0f, 1.0f})
    for (float lower : {-1.0f, 1.0f}) {
      core::FaceState s;
      s.lids = {{{upper, lower}, {upper, lower}}};
      s.jawDeg = f.jaw.maxOpenDeg;
      expectAttachedAndOutside(f, deform(f, s),
                               "lids " + std::to_string(upper) + " " + std::to_string(lower));
    }
}

/// The mean root and tip of the fibres of `kind` on the face's side `side` (−1 right, +1 left).
std::pair<glm::vec3, glm::vec3> meanRootAndTip(const face::Face& f, const Pose& p, FibreKind kind,
                                               float side) {
  std::vector<glm::vec4> cps;
  fibreCurves(f, p.skinPositions, p.skinNormals, cps);
  glm::vec3 root(0.0f), tip(0.0f);
  int n = 0;
  for (std::size_t i = 0; i < f.fibres.fibres.size(); ++i) {
    if (f.fibres.fibres[i].kind != kind || cps[i * kFibreControlPoints].x * side <= 0.0f) continue;
    root += glm::vec3(cps[i * kFibreControlPoints]);
    tip += glm::vec3(cps[i * kFibreControlPoints + 3]);
    ++n;
  }
  return {root / static_cast<float>(n), tip / static_cast<float>(n)};
}

core::FaceState contract(const face::Face& f, std::initializer_list<const char*> names) {
  core::FaceState s;
  s.contractions.assign(f.muscles.size(), 0.0f);
  for (const char* name : names) {
    const int m = f.findMuscle(name);
    EXPECT_GE(m, 0) << name;
    if (m >= 0) s.contractions[static_cast<std::size_t>(m)] = 1.0f;
  }
  return s;
}

TEST(Fibres, BrowsRiseWithFrontalis) {
  const face::Face& f = bundled();
  const Pose rest = deform(f, core::FaceState{});
  const Pose raised = deform(f, contract(f, {"frontalis_inner_l", "frontalis_inner_r",
                                             "frontalis_outer_l", "frontalis_outer_r"}));
  for (float side : {-1.0f, 1.0f}) {
    const auto [r0, t0] = meanRootAndTip(f, rest, FibreKind::kBrow, side);
    const auto [r1, t1] = meanRootAndTip(f, raised, FibreKind::kBrow, side);
    EXPECT_GT(r1.y - r0.y, 1.5f) << "side " << side;
    EXPECT_GT(t1.y - t0.y, 1.5f) << "side " << side;
    // The hair moves with its skin, not the scalp's: the scalp hair barely moves.
    const auto [h0, ht0] = meanRootAndTip(f, rest, FibreKind::kHair, side);
    const auto [h1, ht1] = meanRootAndTip(f, raised, FibreKind::kHair, side);
    EXPECT_LT(h1.y - h0.y, r1.y - r0.y);
  }
}

TEST(Fibres, BrowsDrawTogetherWithCorrugator) {
  const face::Face& f = bundled();
  const Pose rest = deform(f, core::FaceState{});
  const Pose frown = deform(f, contract(f, {"corrugator_supercilii_l", "corrugator_supercilii_r"}));
  for (float side : {-1.0f, 1.0f}) {
    const auto [r0, t0] = meanRootAndTip(f, rest, FibreKind::kBrow, side);
    const auto [r1, t1] = meanRootAndTip(f, frown, FibreKind::kBrow, side);
    EXPECT_LT(std::abs(r1.x), std::abs(r0.x) - 0.3f) << "side " << side;
  }
}

TEST(Fibres, LashesFollowTheLids) {
  const face::Face& f = bundled();
  const Pose rest = deform(f, core::FaceState{});
  core::FaceState shut;
  shut.lids = {{{-1.0f, 0.0f}, {-1.0f, 0.0f}}};
  const Pose closed = deform(f, shut);
  for (float side : {-1.0f, 1.0f}) {
    const auto [r0, t0] = meanRootAndTip(f, rest, FibreKind::kLash, side);
    const auto [r1, t1] = meanRootAndTip(f, closed, FibreKind::kLash, side);
    EXPECT_LT(r1.y, r0.y - 1.5f) << "side " << side;
    EXPECT_LT(t1.y, t0.y - 1.5f) << "side " << side;
  }
}

/// The shape of one eye's upper or lower lashes in a pose.
struct LashFringe {
  int count = 0;
  float medianLengthMm = 0.0f;
  float standing = 0.0f;  ///< share leaving the lid within 45° of its outward normal
  float curling = 0.0f;   ///< share whose tip points more up (upper) or down (lower) than the root
  float meanRiseMm = 0.0f;  ///< tip above root, mean
  float meanForwardMm = 0.0f;
};

/// The lashes of eye `eye` (0 right, 1 left) on its upper or lower lid in `pose`. The lid's
/// outward normal at a root is the direction from the eyeball's centre (the lids slide
/// on spheres round it, face::Lids).
LashFringe lashFringe(const face::Face& f, const Pose& pose, int eye, bool upper) {
  std::vector<glm::vec4> cps;
  fibreCurves(f, pose.skinPositions, pose.skinNormals, cps);
  const glm::vec3 c = f.eyes[static_cast<std::size_t>(eye)].centre;
  LashFringe out;
  std::vector<float> lengths;
  int standing = 0, curling = 0;
  for (std::size_t i = 0; i < f.fibres.fibres.size(); ++i) {
    const face::Fibre& fb = f.fibres.fibres[i];
    if (fb.kind != FibreKind::kLash) continue;
    const glm::uvec3 t = f.skin.triangles[fb.triangle];
    const glm::vec3 rest = f.skin.positions[t.x];
    if ((rest.x > 0.0f) != (eye == 1) || (rest.y > c.y) != upper) continue;
    const glm::vec4* cp = &cps[i * kFibreControlPoints];
    const glm::vec3 root(cp[0]);
    const glm::vec3 d0 = glm::normalize(glm::vec3(cp[1] - cp[0]));
    const glm::vec3 d1 = glm::normalize(glm::vec3(cp[3] - cp[2]));
    standing += glm::dot(d0, glm::normalize(root - c)) > std::cos(0.25f * 3.14159265f);
    curling += upper ? d1.y > d0.y : d1.y < d0.y;
    out.meanRiseMm += cp[3].y - root.y;
    out.meanForwardMm += cp[3].z - root.z;
    lengths.push_back(fb.lengthMm);
    ++out.count;
  }
  if (out.count == 0) return out;
  std::sort(lengths.begin(), lengths.end());
  const float n = static_cast<float>(out.count);
  out.medianLengthMm = lengths[lengths.size() / 2];
  out.standing = static_cast<float>(standing) / n;
  out.curling = static_cast<float>(curling) / n;
  out.meanRiseMm /= n;
  out.meanForwardMm /= n;
  return out;
}

// Real upper lashes (90–160 a lid, 8–12 mm) leave the anterior lid margin forwards,
// standing off the lid, and curl up; the lower ones are fewer and shorter and point
// down. Under every lid pose they stay standing off the lid and curling.
TEST(Fibres, UpperLashesStandOffTheLidAndCurlUpTheLowerPointDown) {
  const face::Face& f = bundled();
  for (float lid : {0.0f, -1.0f, -0.5f, 1.0f}) {
    core::FaceState s;
    s.lids = {{{lid, 0.0f}, {lid, 0.0f}}};
    const Pose pose = deform(f, s);
    for (int eye = 0; eye < 2; ++eye) {
      const std::string what = "eye " + std::to_string(eye) + " upper lid " + std::to_string(lid);
      const LashFringe up = lashFringe(f, pose, eye, true);
      const LashFringe down = lashFringe(f, pose, eye, false);
      EXPECT_GE(up.count, 90) << what;
      EXPECT_LE(up.count, 160) << what;
      EXPECT_GE(up.medianLengthMm, 8.0f) << what;
      EXPECT_LE(up.medianLengthMm, 12.0f) << what;
      // Raised (AU 5) the lid turns up and back, so its lashes lean back onto it a little.
      if (lid <= 0.0f) {
        EXPECT_GE(up.standing, 0.9f) << what;
      }
      EXPECT_GE(up.curling, 0.95f) << what;
      EXPECT_GT(up.meanForwardMm, 5.0f) << what;
      if (lid == 0.0f) {
        EXPECT_GT(up.meanRiseMm, 2.0f) << what;
      }
      EXPECT_GT(down.count, 30) << what;
      EXPECT_LT(down.count, up.count / 2 + 5) << what;
      EXPECT_LT(down.medianLengthMm, 0.7f * up.medianLengthMm) << what;
      EXPECT_GE(down.curling, 0.9f) << what;
      EXPECT_LT(down.meanRiseMm, -1.0f) << what;
    }
  }
}

TEST(Fibres, ArcMatchesItsParameters) {
  // A fibre on a flat skin: its Bézier ends where the arc of its length and curvature
  // ends, and a straight one is a segment of its length.
  FibreFrame fr;
  face::Fibre fb;
  fb.lengthMm = 10.0f;
  fb.elevationDeg = 90.0f;
  glm::vec4 cp[kFibreControlPoints];
  fibreCurve(fb, 0.1f, 0.05f, fr, cp);
  EXPECT_NEAR(glm::length(glm::vec3(cp[3]) - glm::vec3(0, 0, 10)), 0.0f, 1e-4f);
  EXPECT_FLOAT_EQ(cp[0].w, 0.1f);
  EXPECT_FLOAT_EQ(cp[3].w, 0.05f);
  // A half turn of radius 5 along +t: up from the root, back down 10 mm along +t.
  fb.elevationDeg = 90.0f;
  fb.curvaturePerMm = 0.2f;
  fb.lengthMm = 3.14159265f * 5.0f;
  fibreCurve(fb, 0.1f, 0.05f, fr, cp);
  EXPECT_NEAR(glm::length(glm::vec3(cp[3]) - glm::vec3(10, 0, 0)), 0.0f, 1e-3f);
  // The curve's middle lies on the circle (the cubic's error is small).
  EXPECT_NEAR(glm::length(bezierPoint(cp, 0.5f) - glm::vec3(5, 0, 0)), 5.0f, 0.03f);
}

TEST(Fibres, TracedFibreRunsStraightThroughPointsOfItsCurve) {
  // A half turn of radius 5: the traced vertices lie on the Bézier at u = j / segments,
  // with its radius; between them the traced fibre is straight.
  FibreFrame fr;
  face::Fibre fb;
  fb.elevationDeg = 90.0f;
  fb.curvaturePerMm = 0.2f;
  fb.lengthMm = 3.14159265f * 5.0f;
  glm::vec4 cp[kFibreControlPoints];
  fibreCurve(fb, 0.1f, 0.05f, fr, cp);
  for (std::size_t j = 0; j <= kFibreSegments; ++j) {
    const float u = static_cast<float>(j) / static_cast<float>(kFibreSegments);
    const glm::vec4 v = tracedFibreVertex(cp, j);
    EXPECT_LT(glm::length(glm::vec3(v) - bezierPoint(cp, u)), 1e-5f) << j;
    EXPECT_LT(glm::length(tracedFibrePoint(cp, u) - bezierPoint(cp, u)), 1e-4f) << j;
    EXPECT_GE(v.w, 0.05f - 1e-6f);
    EXPECT_LE(v.w, 0.1f + 1e-6f);
  }
  EXPECT_FLOAT_EQ(tracedFibreVertex(cp, 0).w, 0.1f);
  EXPECT_FLOAT_EQ(tracedFibreVertex(cp, kFibreSegments).w, 0.05f);
  // Half-way along the first segment: the chord's midpoint, inside the circle.
  const float h = 0.5f / static_cast<float>(kFibreSegments);
  const glm::vec3 mid =
      0.5f * (glm::vec3(tracedFibreVertex(cp, 0)) + glm::vec3(tracedFibreVertex(cp, 1)));
  EXPECT_LT(glm::length(tracedFibrePoint(cp, h) - mid), 1e-4f);
  EXPECT_LT(glm::length(mid - glm::vec3(5, 0, 0)), 5.0f);
}

/// The distance from p to the segment ab.
float distanceToSegment(glm::vec3 p, glm::vec3 a, glm::vec3 b) {
  const glm::vec3 ab = b - a;
  const float t = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-12f), 0.0f, 1.0f);
  return glm::length(p - (a + t * ab));
}

/// The largest distance, over the bundled face's fibres of `kind` at rest, from a point
/// of a fibre's Bézier to its traced segments, as a fraction of the fibre's length.
float largestTracingError(FibreKind kind) {
  const face::Face& f = bundled();
  const Pose pose = deform(f, core::FaceState{});
  std::vector<glm::vec4> cps;
  fibreCurves(f, pose.skinPositions, pose.skinNormals, cps);
  float worst = 0.0f;
  for (std::size_t i = 0; i < f.fibres.fibres.size(); ++i) {
    if (f.fibres.fibres[i].kind != kind) continue;
    const glm::vec4* cp = &cps[i * kFibreControlPoints];
    for (int k = 0; k <= 60; ++k) {
      const glm::vec3 p = bezierPoint(cp, static_cast<float>(k) / 60.0f);
      float d = std::numeric_limits<float>::max();
      for (std::size_t j = 0; j < kFibreSegments; ++j)
        d = std::min(d, distanceToSegment(p, glm::vec3(tracedFibreVertex(cp, j)),
                                          glm::vec3(tracedFibreVertex(cp, j + 1))));
      worst = std::max(worst, d / f.fibres.fibres[i].lengthMm);
    }
  }
  return worst;
}

TEST(Fibres, TracedSegmentsStayNearTheCurve) {
  // A chord across a third of a bend of θ radians stands off the arc by θ/24 of its
  // length, θ/72 of the fibre's: 1.9 % for the lashes' curl of up to 80°, the tightest
  // (a 10 mm lash: 0.2 mm). Held to 2 %.
  for (const FibreKind kind : {FibreKind::kHair, FibreKind::kBrow, FibreKind::kLash}) {
    const float e = largestTracingError(kind);
    std::printf("%s: largest tracing error %.2f %% of the length\n",
                std::string(face::fibreKindName(kind)).c_str(), static_cast<double>(100.0f * e));
    EXPECT_LT(e, 0.02f) << face::fibreKindName(kind);
  }
}

TEST(Fibres, SurfaceDistanceIsSigned) {
  const std::vector<glm::vec3> p{{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}};
  const std::vector<glm::uvec3> t{{0, 1, 2}, {0, 2, 3}};
  const SurfaceDistance d(p, t, 4.0f, 8.0f);
  EXPECT_NEAR(d.signedDistance({1, 2, 3}), 3.0f, 1e-5f);
  EXPECT_NEAR(d.signedDistance({1, 2, -2}), -2.0f, 1e-5f);
  EXPECT_NEAR(d.signedDistance({0, 0, 50}), 8.0f, 1e-5f);
}

}  // namespace
}  // namespace faceanim::deform
