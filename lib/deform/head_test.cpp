// The head's turn about the neck pivot (face::Head, deform step 4): the transform's
// axes and order, the clamp, a face without weights turning rigidly, and on the bundled
// face: weights over the head and down the neck, weight-1 vertices moving rigidly, the
// shoulders staying, the neck band keeping its triangles the right way round, and the
// teeth, eyes and tongue keeping their places in the skull.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <memory>
#include <numbers>

#include "deform/deform.h"
#include "deform/grid_face.h"
#include "face/face_io.h"

namespace faceanim::deform {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

glm::vec3 apply(const glm::mat4& m, const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

float maxAbsDiff(const glm::mat4& a, const glm::mat4& b) {
  float d = 0.0f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

core::FaceState headState(glm::vec3 headDeg) {
  core::FaceState s;
  s.headDeg = headDeg;
  return s;
}

TEST(HeadTransform, AxesSignsAndOrder) {
  face::Head head;
  head.pivot = {0.0f, -100.0f, -88.0f};
  const glm::vec3 front = head.pivot + glm::vec3(0.0f, 0.0f, 100.0f);
  const glm::vec3 top = head.pivot + glm::vec3(0.0f, 100.0f, 0.0f);
  // The pivot stays.
  EXPECT_LT(glm::length(apply(headTransform(head, {10.0f, 7.0f, -5.0f}), head.pivot) - head.pivot), 1e-4f);
  // Yaw turns the face towards +x, pitch lifts it (chin up), roll tilts the top to +x.
  const float s = 100.0f * std::sin(10.0f * kDegToRad);
  EXPECT_NEAR(apply(headTransform(head, {10.0f, 0.0f, 0.0f}), front).x, s, 1e-3f);
  EXPECT_NEAR(apply(headTransform(head, {0.0f, 10.0f, 0.0f}), front).y, head.pivot.y + s, 1e-3f);
  EXPECT_NEAR(apply(headTransform(head, {0.0f, 0.0f, 10.0f}), top).x, s, 1e-3f);
  // Roll, then pitch, then yaw: a turned head nods about its own ear-to-ear axis.
  const auto about = [&](float deg, glm::vec3 axis) { return glm::rotate(glm::mat4(1.0f), deg * kDegToRad, axis); };
  const glm::mat4 expected = glm::translate(glm::mat4(1.0f), head.pivot) * about(20.0f, {0, 1, 0}) *
                             about(-10.0f, {1, 0, 0}) * about(-5.0f, {0, 0, 1}) *
                             glm::translate(glm::mat4(1.0f), -head.pivot);
  EXPECT_LT(maxAbsDiff(headTransform(head, {20.0f, 10.0f, 5.0f}), expected), 1e-4f);
}

TEST(HeadTransform, ClampStateLimitsTheHeadAndZeroesNonFinite) {
  const face::Face f = testing::makeGridFace();
  const core::FaceState c = clampState(f, headState({30.0f, -25.0f, std::nanf("")}));
  EXPECT_EQ(c.headDeg, glm::vec3(kMaxHeadDeg, -kMaxHeadDeg, 0.0f));
  EXPECT_EQ(clampState(f, headState({INFINITY, 5.0f, -3.0f})).headDeg, glm::vec3(0.0f, 5.0f, -3.0f));
}

TEST(HeadTransform, AFaceWithoutWeightsTurnsRigidly) {
  face::Face f = testing::makeGridFace();
  f.head.pivot = {0.0f, -60.0f, -40.0f};
  core::FaceState s = headState({9.0f, -6.0f, 4.0f});
  s.jawDeg = 12.0f;
  s.gazeDeg = {10.0f, 5.0f};
  s.contractions = {0.5f, 0.5f, 1.0f, 0.3f};
  const Pose turned = deform(f, s);
  s.headDeg = {};
  const Pose still = deform(f, s);
  const glm::mat4 h = headTransform(f.head, {9.0f, -6.0f, 4.0f});
  EXPECT_LT(maxAbsDiff(turned.head, h), 1e-6f);
  EXPECT_EQ(still.head, glm::mat4(1.0f));
  for (size_t v = 0; v < f.skin.positions.size(); ++v)
    EXPECT_LT(glm::length(turned.skinPositions[v] - apply(h, still.skinPositions[v])), 1e-4f) << v;
  EXPECT_LT(maxAbsDiff(turned.lowerTeeth, h * jawTransform(f.jaw, 12.0f)), 1e-4f);
  for (int e = 0; e < 2; ++e)
    EXPECT_LT(maxAbsDiff(turned.eyes[e], h * eyeTransform(f.eyes[e], {10.0f, 5.0f})), 1e-4f);
  // The normals turn with the skin.
  for (size_t v = 0; v < f.skin.positions.size(); ++v)
    EXPECT_GT(glm::dot(turned.skinNormals[v], glm::mat3(h) * still.skinNormals[v]), 0.9999f) << v;
}

TEST(HeadTransform, EachVertexTurnsByItsWeightsShare) {
  face::Face f = testing::makeGridFace();
  f.head.pivot = {0.0f, -60.0f, -40.0f};
  f.headWeights.resize(f.skin.positions.size());
  for (size_t v = 0; v < f.skin.positions.size(); ++v)
    f.headWeights[v] = std::clamp((f.skin.positions[v].y + 30.0f) / 40.0f, 0.0f, 1.0f);
  const glm::vec3 deg{8.0f, -6.0f, 3.0f};
  const Pose p = deform(f, headState(deg));
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    const float w = f.headWeights[v];
    const glm::vec3& rest = f.skin.positions[v];
    if (w == 0.0f) {
      EXPECT_EQ(p.skinPositions[v], rest) << v;  // untouched, bit for bit
    } else {
      EXPECT_LT(glm::length(p.skinPositions[v] - apply(headTransform(f.head, w * deg), rest)), 1e-4f) << v;
    }
  }
}

// --- the bundled face -------------------------------------------------------------------

const face::Face* defaultFace() {
  static const std::unique_ptr<face::Face> f = []() -> std::unique_ptr<face::Face> {
    if (!std::filesystem::exists(face::defaultFacePath())) return nullptr;
    return std::make_unique<face::Face>(face::loadFace(face::defaultFacePath()));
  }();
  return f.get();
}

/// Which skin vertices belong to a triangle of material `m`.
std::vector<bool> verticesOf(const face::Face& f, face::Material m) {
  std::vector<bool> out(f.skin.positions.size(), false);
  for (size_t t = 0; t < f.skin.triangles.size(); ++t)
    if (f.skin.materials[t] == m)
      for (int k = 0; k < 3; ++k) out[f.skin.triangles[t][k]] = true;
  return out;
}

/// The turns every neck test runs: ±10° about each axis, the look of the render check,
/// and the clamp's ends.
std::vector<glm::vec3> headTurns() {
  std::vector<glm::vec3> turns;
  for (int a = 0; a < 3; ++a)
    for (float deg : {-10.0f, 10.0f, -kMaxHeadDeg, kMaxHeadDeg}) {
      glm::vec3 t(0.0f);
      t[a] = deg;
      turns.push_back(t);
    }
  turns.push_back({8.0f, -6.0f, 0.0f});
  turns.push_back({10.0f, 10.0f, 10.0f});
  turns.push_back({-10.0f, -10.0f, -10.0f});
  return turns;
}

TEST(DefaultFaceHead, WeightsCoverTheHeadAndFadeDownTheNeck) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const size_t n = f->skin.positions.size();
  ASSERT_EQ(f->headWeights.size(), n);
  // The pivot: on the midline, inside the neck at the height of the jaw's angle.
  EXPECT_EQ(f->head.pivot.x, 0.0f);
  EXPECT_NEAR(f->head.pivot.y, -100.0f, 15.0f);
  EXPECT_LT(f->head.pivot.z, -60.0f);
  EXPECT_GT(f->head.pivot.z, -120.0f);
  // Everything but the skin proper (lips, brows, hair, mouth, tongue, the eyes'
  // conjunctiva) and everything the jaw carries fully turns with the skull.
  for (face::Material m : {face::Material::kLips, face::Material::kBrow, face::Material::kHair,
                           face::Material::kCavity, face::Material::kTongue}) {
    const std::vector<bool> of = verticesOf(*f, m);
    for (size_t v = 0; v < n; ++v)
      if (of[v]) {
        EXPECT_EQ(f->headWeights[v], 1.0f) << "vertex " << v << " of " << face::materialName(m);
      }
  }
  size_t partial = 0;
  for (size_t v = 0; v < n; ++v) {
    const glm::vec3& p = f->skin.positions[v];
    const float w = f->headWeights[v];
    if (f->jawWeights[v] >= 1.0f || p.y > -60.0f || (p.z > -70.0f && p.y > -118.0f)) {
      EXPECT_EQ(w, 1.0f) << "head vertex " << v << " at y " << p.y << " z " << p.z;
    }
    if (p.y < -230.0f) {
      EXPECT_EQ(w, 0.0f) << "shoulder vertex " << v << " at y " << p.y;
    }
    EXPECT_EQ(w, f->headWeights[f->mirrorOf[v]]) << v;
    if (w > 0.0f && w < 1.0f) ++partial;
  }
  EXPECT_GT(partial, 60u);  // a band, not a cut
  // Smooth: along no edge does the weight jump by more than 0.6 (the neck's rows are
  // ~27 mm apart).
  float jump = 0.0f;
  for (const glm::uvec3& t : f->skin.triangles)
    for (int k = 0; k < 3; ++k) jump = std::max(jump, std::abs(f->headWeights[t[k]] - f->headWeights[t[(k + 1) % 3]]));
  EXPECT_LT(jump, 0.6f);
}

TEST(DefaultFaceHead, WeightOneMovesRigidlyAndTheShouldersStay) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const Deformer deformer(*f);
  core::FaceState s;
  s.jawDeg = 14.0f;
  s.gazeDeg = {-8.0f, 4.0f};
  s.contractions.assign(f->muscles.size(), 0.0f);
  s.contractions[static_cast<size_t>(f->findMuscle("zygomatic_major_l"))] = 0.8f;
  const Pose still = deformer.deform(s);
  for (const glm::vec3& deg : headTurns()) {
    SCOPED_TRACE(::testing::PrintToString(std::vector<float>{deg.x, deg.y, deg.z}));
    s.headDeg = deg;
    const Pose p = deformer.deform(s);
    for (size_t v = 0; v < f->skin.positions.size(); ++v) {
      const float w = f->headWeights[v];
      if (w == 1.0f) {
        ASSERT_LT(glm::length(p.skinPositions[v] - apply(p.head, still.skinPositions[v])), 1e-4f) << v;
      } else if (w == 0.0f) {
        ASSERT_EQ(p.skinPositions[v], still.skinPositions[v]) << v;
      }
    }
  }
}

TEST(DefaultFaceHead, TheNeckBandKeepsItsTrianglesTheRightWayRound) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const Deformer deformer(*f);
  const auto& tris = f->skin.triangles;
  const auto normal = [](const std::vector<glm::vec3>& p, const glm::uvec3& t) {
    return glm::normalize(glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]));
  };
  const auto angleDeg = [](glm::vec3 a, glm::vec3 b) {
    return std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)) / kDegToRad;
  };
  // The band: triangles with a vertex that turns only in part, or both turning and
  // still vertices; and its edges between two such triangles.
  std::vector<size_t> band;
  for (size_t t = 0; t < tris.size(); ++t) {
    const glm::uvec3& v = tris[t];
    const float lo = std::min({f->headWeights[v.x], f->headWeights[v.y], f->headWeights[v.z]});
    const float hi = std::max({f->headWeights[v.x], f->headWeights[v.y], f->headWeights[v.z]});
    if (lo < 1.0f && hi > 0.0f) band.push_back(t);
  }
  ASSERT_GT(band.size(), 100u);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<size_t>> edges;
  for (size_t t : band)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  for (const glm::vec3& deg : headTurns()) {
    SCOPED_TRACE(::testing::PrintToString(std::vector<float>{deg.x, deg.y, deg.z}));
    // The angle of the head's whole turn.
    const glm::mat3 r(headTransform(f->head, deg));
    const float turnDeg = std::acos(std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0f) / 2.0f, -1.0f, 1.0f)) / kDegToRad;
    const float bound = 1.2f * turnDeg + 3.0f;
    const Pose p = deformer.deform(headState(deg));
    // No facet turns over: each stays within about the head's turn of its rest
    // orientation turned by its mean share (the worst are the slivers where the neck's
    // sparse rows meet the jaw's dense ones).
    float tilt = 0.0f;
    for (size_t t : band) {
      const glm::uvec3& v = tris[t];
      const float w = (f->headWeights[v.x] + f->headWeights[v.y] + f->headWeights[v.z]) / 3.0f;
      const glm::vec3 expected = glm::normalize(glm::mat3(headTransform(f->head, w * deg)) * normal(f->skin.positions, v));
      tilt = std::max(tilt, angleDeg(normal(p.skinPositions, v), expected));
    }
    EXPECT_LT(tilt, bound);
    // No crease: the fold between two neighbouring facets changes by about the turn at
    // most (a crease would fold them by many times that).
    float fold = 0.0f;
    for (const auto& [edge, ts] : edges) {
      if (ts.size() != 2) continue;
      const float rest = angleDeg(normal(f->skin.positions, tris[ts[0]]), normal(f->skin.positions, tris[ts[1]]));
      const float now = angleDeg(normal(p.skinPositions, tris[ts[0]]), normal(p.skinPositions, tris[ts[1]]));
      fold = std::max(fold, std::abs(now - rest));
    }
    EXPECT_LT(fold, bound);
  }
}

TEST(DefaultFaceHead, TeethEyesAndTongueKeepTheirPlaceInTheSkull) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const Deformer deformer(*f);
  const std::vector<bool> tongue = verticesOf(*f, face::Material::kTongue);
  for (float jaw : {0.0f, 20.0f}) {
    core::FaceState s;
    s.jawDeg = jaw;
    s.gazeDeg = {12.0f, -6.0f};
    const Pose still = deformer.deform(s);
    for (const glm::vec3& deg : headTurns()) {
      SCOPED_TRACE(::testing::PrintToString(std::vector<float>{jaw, deg.x, deg.y, deg.z}));
      s.headDeg = deg;
      const Pose p = deformer.deform(s);
      EXPECT_LT(maxAbsDiff(p.head, headTransform(f->head, deg)), 1e-5f);
      // The lower teeth, the eyes (and the upper teeth, Pose::head) are the skull's.
      EXPECT_LT(maxAbsDiff(p.lowerTeeth, p.head * still.lowerTeeth), 1e-4f);
      for (int e = 0; e < 2; ++e) EXPECT_LT(maxAbsDiff(p.eyes[e], p.head * still.eyes[e]), 1e-4f);
      // Back in the skull's frame, the tongue is where it was: inside the mouth, in
      // the same place against the teeth.
      const glm::mat4 toSkull = glm::inverse(p.head);
      float off = 0.0f;
      for (size_t v = 0; v < tongue.size(); ++v)
        if (tongue[v]) off = std::max(off, glm::length(apply(toSkull, p.skinPositions[v]) - still.skinPositions[v]));
      EXPECT_LT(off, 1e-3f);
      // And the eyes in their sockets: the lid margin as far from the eye's centre.
      for (int e = 0; e < 2; ++e) {
        const glm::vec3 c = glm::vec3(p.eyes[e][3]), c0 = glm::vec3(still.eyes[e][3]);
        for (size_t v = 0; v < f->upperLidWeights.size(); ++v)
          if (f->upperLidWeights[v] >= 1.0f && (f->skin.positions[v].x < 0.0f) == (e == 0)) {
            ASSERT_NEAR(glm::length(p.skinPositions[v] - c), glm::length(still.skinPositions[v] - c0), 1e-3f) << v;
          }
      }
    }
  }
}

}  // namespace
}  // namespace faceanim::deform
