#include "deform/deform.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "core/error.h"
#include "deform/grid_face.h"
#include "deform/normals.h"

namespace faceanim::deform {
namespace {

using testing::makeGridFace;

core::FaceState only(const face::Face& f, const std::string& muscle, float c) {
  core::FaceState s;
  s.contractions.assign(f.muscles.size(), 0.0f);
  s.contractions[static_cast<size_t>(f.findMuscle(muscle))] = c;
  return s;
}

bool allFinite(const Pose& p) {
  for (const auto& v : p.skinPositions)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  for (const auto& n : p.skinNormals)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) return false;
  return true;
}

glm::vec3 apply(const glm::mat4& m, const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

TEST(Deform, NeutralStateIsTheRestPose) {
  const face::Face f = makeGridFace();
  const Pose p = deform(f, {});
  const Pose rest = restPose(f);
  EXPECT_EQ(p.skinPositions, f.skin.positions);
  EXPECT_EQ(p.skinNormals, rest.skinNormals);
  EXPECT_EQ(p.lowerTeeth, glm::mat4(1.0f));
  EXPECT_EQ(p.eyes[0], rest.eyes[0]);
  EXPECT_EQ(p.eyes[1], rest.eyes[1]);
}

TEST(Deform, MatchesTheFormulaPerVertex) {
  const face::Face f = makeGridFace();
  const Pose p = deform(f, only(f, "cheek_r", 0.7f));
  size_t moved = 0;
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    glm::vec3 expected = f.skin.positions[v];
    if (face::moves(f.muscles[0].tag, f.vertexTags[v]))
      expected += 0.7f * unitMuscleDisplacement(f.muscles[0], f.skin.positions[v]);
    EXPECT_EQ(p.skinPositions[v], expected) << v;
    if (p.skinPositions[v] != f.skin.positions[v]) ++moved;
  }
  EXPECT_GT(moved, 10u);
}

TEST(Deform, ContractionIsClamped) {
  const face::Face f = makeGridFace();
  EXPECT_EQ(deform(f, only(f, "cheek_r", 5.0f)).skinPositions,
            deform(f, only(f, "cheek_r", 1.0f)).skinPositions);
  EXPECT_EQ(deform(f, only(f, "brow", -3.0f)).skinPositions,
            deform(f, only(f, "brow", -0.5f)).skinPositions);
}

TEST(Deform, TooManyContractionsIsOurBug) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.contractions.assign(f.muscles.size() + 1, 0.0f);
  EXPECT_THROW(deform(f, s), core::InternalError);
}

TEST(Deform, MissingContractionsCountAsZero) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.contractions = {0.5f};
  EXPECT_EQ(deform(f, s).skinPositions, deform(f, only(f, "cheek_r", 0.5f)).skinPositions);
}

TEST(Deform, Table1UpperMuscleLeavesLowerVertices) {
  const face::Face f = makeGridFace();
  // The brow muscle is UPPER, the chin muscle LOWER; each zone reaches the other half.
  const Pose up = deform(f, only(f, "brow", 1.5f));
  const Pose down = deform(f, only(f, "chin", 1.0f));
  size_t upMoved = 0, downMoved = 0;
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    const face::VertexTag t = f.vertexTags[v];
    if (t == face::VertexTag::kLower || t == face::VertexTag::kNone) {
      EXPECT_EQ(up.skinPositions[v], f.skin.positions[v]) << v;
    }
    if (t == face::VertexTag::kUpper || t == face::VertexTag::kNone) {
      EXPECT_EQ(down.skinPositions[v], f.skin.positions[v]) << v;
    }
    upMoved += up.skinPositions[v] != f.skin.positions[v];
    downMoved += down.skinPositions[v] != f.skin.positions[v];
  }
  EXPECT_GT(upMoved, 5u);
  EXPECT_GT(downMoved, 5u);
  // The BOTH vertex on the midline at y = 5 is in the brow muscle's zone and moves.
  const size_t mid = 9 * 17 + 8;
  EXPECT_NE(up.skinPositions[mid], f.skin.positions[mid]);
}

TEST(Deform, NoneVerticesNeverMove) {
  face::Face f = makeGridFace();
  // Tag every vertex NONE: nothing moves, whatever the state.
  std::fill(f.vertexTags.begin(), f.vertexTags.end(), face::VertexTag::kNone);
  core::FaceState s;
  s.contractions = {1.0f, 1.0f, 1.5f, 1.0f};
  s.jawDeg = 20.0f;
  EXPECT_EQ(deform(f, s).skinPositions, f.skin.positions);
}

TEST(Deform, MusclesAddUpInAnyOrder) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.contractions = {0.8f, 0.3f, 1.2f, 0.6f};
  const Pose a = deform(f, s);
  face::Face g = f;
  std::reverse(g.muscles.begin(), g.muscles.end());
  core::FaceState t;
  t.contractions = {0.6f, 1.2f, 0.3f, 0.8f};
  const Pose b = deform(g, t);
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    EXPECT_NEAR(a.skinPositions[v].x, b.skinPositions[v].x, 1e-5f);
    EXPECT_NEAR(a.skinPositions[v].y, b.skinPositions[v].y, 1e-5f);
    EXPECT_NEAR(a.skinPositions[v].z, b.skinPositions[v].z, 1e-5f);
  }
}

TEST(Deform, PairedMusclesAreMirrorSymmetric) {
  const face::Face f = makeGridFace();
  const Pose r = deform(f, only(f, "cheek_r", 1.0f));
  const Pose l = deform(f, only(f, "cheek_l", 1.0f));
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    const size_t m = f.mirrorOf[v];
    const glm::vec3 dl = l.skinPositions[v] - f.skin.positions[v];
    const glm::vec3 dr = r.skinPositions[m] - f.skin.positions[m];
    EXPECT_NEAR(dl.x, -dr.x, 1e-5f) << v;
    EXPECT_NEAR(dl.y, dr.y, 1e-5f) << v;
    EXPECT_NEAR(dl.z, dr.z, 1e-5f) << v;
  }
}

TEST(Deform, NeverNaN) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.contractions = {std::nanf(""), INFINITY, -INFINITY, 1e30f};
  s.jawDeg = std::nanf("");
  s.gazeDeg = {std::nanf(""), INFINITY};
  const Pose p = deform(f, s);
  EXPECT_TRUE(allFinite(p));
  for (float c0 : {-1.0f, 0.0f, 1.0f})
    for (float c2 : {-0.5f, 1.5f})
      for (float jaw : {0.0f, 30.0f, 90.0f}) {
        core::FaceState t;
        t.contractions = {c0, -c0, c2, 1.0f};
        t.jawDeg = jaw;
        EXPECT_TRUE(allFinite(deform(f, t)));
      }
}

TEST(Deform, DeformerReusesBuffersWithTheSameResult) {
  const face::Face f = makeGridFace();
  const Deformer d(f);
  core::FaceState s;
  s.contractions = {0.8f, 0.3f, 1.2f, 0.6f};
  s.jawDeg = 12.0f;
  s.gazeDeg = {10.0f, -5.0f};
  Pose out;
  d.deform(only(f, "brow", 1.0f), out);
  d.deform(s, out);
  const Pose fresh = deform(f, s);
  EXPECT_EQ(out.skinPositions, fresh.skinPositions);
  EXPECT_EQ(out.skinNormals, fresh.skinNormals);
  EXPECT_EQ(out.lowerTeeth, fresh.lowerTeeth);
}

TEST(Deform, ClampStateLimitsJawAndGaze) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.jawDeg = 45.0f;
  s.gazeDeg = {-90.0f, 90.0f};
  const core::FaceState c = clampState(f, s);
  EXPECT_FLOAT_EQ(c.jawDeg, 30.0f);
  EXPECT_FLOAT_EQ(c.gazeDeg.x, -kMaxGazeYawDeg);
  EXPECT_FLOAT_EQ(c.gazeDeg.y, kMaxGazePitchDeg);
  s.jawDeg = -5.0f;
  EXPECT_FLOAT_EQ(clampState(f, s).jawDeg, 0.0f);
  EXPECT_EQ(clampState(f, s).contractions.size(), f.muscles.size());
}

TEST(Deform, ClampStateLimitsTheTongueAndTheSeal) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.tongue = {1.5f, -0.5f};
  s.lipSeal = std::nanf("");
  const core::FaceState c = clampState(f, s);
  EXPECT_FLOAT_EQ(c.tongue.tip, 1.0f);
  EXPECT_FLOAT_EQ(c.tongue.back, 0.0f);
  EXPECT_FLOAT_EQ(c.lipSeal, 0.0f);
  s.lipSeal = 2.0f;
  EXPECT_FLOAT_EQ(clampState(f, s).lipSeal, 1.0f);
}

/// The grid face with a "tongue": the vertex at (0, −20) is the tip anchor (tip weight
/// 1), its neighbour at (0, −25) has tip weight 0.5 and back weight 1 (the back anchor).
face::Face gridWithTongue() {
  face::Face f = makeGridFace();
  const size_t n = f.skin.positions.size();
  const auto at = [&](float x, float y) {
    for (size_t v = 0; v < n; ++v)
      if (f.skin.positions[v].x == x && f.skin.positions[v].y == y) return v;
    return n;
  };
  f.tongue.present = true;
  f.tongueTipWeights.assign(n, 0.0f);
  f.tongueBackWeights.assign(n, 0.0f);
  const size_t tip = at(0.0f, -20.0f), back = at(0.0f, -25.0f);
  f.tongueTipWeights[tip] = 1.0f;
  f.tongueTipWeights[back] = 0.5f;
  f.tongueBackWeights[back] = 1.0f;
  f.tongue.tipAnchor = f.skin.positions[tip];
  f.tongue.backAnchor = f.skin.positions[back];
  f.tongue.ridge = {0.0f, -5.0f, 12.0f};
  f.tongue.palate = {0.0f, -8.0f, 4.0f};
  return f;
}

TEST(Tongue, AtOneTheTipAnchorLandsOnTheRidgeWhateverTheJaw) {
  const face::Face f = gridWithTongue();
  const size_t tip = static_cast<size_t>(std::find(f.tongueTipWeights.begin(), f.tongueTipWeights.end(), 1.0f) -
                                         f.tongueTipWeights.begin());
  for (float jaw : {0.0f, 5.0f, 20.0f}) {
    core::FaceState s;
    s.jawDeg = jaw;
    s.tongue.tip = 1.0f;
    EXPECT_NEAR(glm::distance(deform(f, s).skinPositions[tip], f.tongue.ridge), 0.0f, 1e-3f) << jaw;
    // Half way: half way between where the jaw carries it and the ridge.
    s.tongue.tip = 0.5f;
    const glm::vec3 carried = apply(jawTransform(f.jaw, jaw), f.tongue.tipAnchor);
    EXPECT_NEAR(glm::distance(deform(f, s).skinPositions[tip], 0.5f * (carried + f.tongue.ridge)), 0.0f, 1e-3f);
  }
}

TEST(Tongue, WeightsShareTheMoveAndChannelsAdd) {
  const face::Face f = gridWithTongue();
  core::FaceState s;
  s.jawDeg = 8.0f;
  const Pose still = deform(f, s);
  s.tongue = {0.6f, 0.8f};
  const Pose p = deform(f, s);
  const glm::mat4 jaw = jawTransform(f.jaw, 8.0f);
  const glm::vec3 tipMove = 0.6f * (f.tongue.ridge - apply(jaw, f.tongue.tipAnchor));
  const glm::vec3 backMove = 0.8f * (f.tongue.palate - apply(jaw, f.tongue.backAnchor));
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    const glm::vec3 expected = still.skinPositions[v] + f.tongueTipWeights[v] * tipMove + f.tongueBackWeights[v] * backMove;
    EXPECT_NEAR(glm::distance(p.skinPositions[v], expected), 0.0f, 1e-3f) << v;
  }
  // Tongue at 0: the same face as one without a tongue rig.
  s.tongue = {};
  face::Face plain = f;
  plain.tongue = {};
  plain.tongueTipWeights.clear();
  plain.tongueBackWeights.clear();
  EXPECT_EQ(deform(f, s).skinPositions, deform(plain, s).skinPositions);
}

TEST(LipSeal, SealedVerticesGiveUpTheirShareOfTheJaw) {
  // jaw angle of a vertex = weight · (1 − seal · sealWeight) · jawDeg.
  face::Face f = makeGridFace();
  const size_t n = f.skin.positions.size();
  f.lipSealWeights.assign(n, 0.0f);
  for (size_t v = 0; v < n; ++v) f.lipSealWeights[v] = std::clamp((f.skin.positions[v].y + 30.0f) / 20.0f, 0.0f, 1.0f);
  for (float seal : {0.0f, 0.5f, 1.0f}) {
    core::FaceState s;
    s.jawDeg = 10.0f;
    s.lipSeal = seal;
    const Pose p = deform(f, s);
    for (size_t v = 0; v < n; ++v) {
      if (f.vertexTags[v] == face::VertexTag::kUpper || f.vertexTags[v] == face::VertexTag::kNone) continue;
      const float deg = f.jawWeights[v] * (1.0f - seal * f.lipSealWeights[v]) * 10.0f;
      EXPECT_NEAR(glm::distance(p.skinPositions[v], apply(jawTransform(f.jaw, deg), f.skin.positions[v])), 0.0f, 1e-3f)
          << v << " seal " << seal;
    }
    // The lower teeth turn by the full angle whatever the seal.
    EXPECT_EQ(p.lowerTeeth, jawTransform(f.jaw, 10.0f));
  }
}

TEST(Jaw, LowerTeethMoveRigidlyAndAxisPointsStay) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.jawDeg = 20.0f;
  const Pose p = deform(f, s);
  const auto& t = f.lowerTeeth.positions;
  for (size_t i = 0; i < t.size(); ++i)
    for (size_t j = i + 1; j < t.size(); ++j)
      EXPECT_NEAR(glm::distance(apply(p.lowerTeeth, t[i]), apply(p.lowerTeeth, t[j])),
                  glm::distance(t[i], t[j]), 1e-4f);
  for (const glm::vec3& joint : {f.jaw.jointRight, f.jaw.jointLeft, 0.5f * (f.jaw.jointRight + f.jaw.jointLeft)}) {
    const glm::vec3 q = apply(p.lowerTeeth, joint);
    EXPECT_NEAR(glm::distance(q, joint), 0.0f, 1e-4f);
  }
  // The teeth in front of and below the joints go down and back by the full angle.
  const glm::vec3 front = apply(p.lowerTeeth, t[0]);
  EXPECT_LT(front.y, t[0].y);
  EXPECT_LT(front.z, t[0].z);
  const glm::vec3 r0 = t[0] - f.jaw.jointRight, r1 = front - f.jaw.jointRight;
  const glm::vec2 a(r0.y, r0.z), b(r1.y, r1.z);
  EXPECT_NEAR(std::acos(glm::dot(a, b) / (glm::length(a) * glm::length(b))) * 180.0f / 3.14159265f,
              20.0f, 1e-2f);
}

TEST(Jaw, WeightsShareTheAngleAndUpperFaceStays) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.jawDeg = 20.0f;
  const Pose p = deform(f, s);
  const glm::mat4 full = jawTransform(f.jaw, 20.0f);
  for (size_t v = 0; v < f.skin.positions.size(); ++v) {
    const float w = f.jawWeights[v];
    const glm::vec3& rest = f.skin.positions[v];
    if (w == 0.0f || f.vertexTags[v] == face::VertexTag::kUpper ||
        f.vertexTags[v] == face::VertexTag::kNone) {
      EXPECT_EQ(p.skinPositions[v], rest) << v;
    } else if (w == 1.0f) {
      const glm::vec3 q = apply(full, rest);
      EXPECT_NEAR(glm::distance(p.skinPositions[v], q), 0.0f, 1e-3f) << v;
    } else {
      const glm::vec3 q = apply(jawTransform(f.jaw, w * 20.0f), rest);
      EXPECT_NEAR(glm::distance(p.skinPositions[v], q), 0.0f, 1e-3f) << v;
    }
  }
}

TEST(Jaw, ClosedJawLeavesTheTeethAtRest) {
  // The pose carries no transform for the upper teeth (the renderer draws them at
  // rest); the lower teeth are at identity while the jaw is closed.
  const face::Face f = makeGridFace();
  EXPECT_EQ(deform(f, {}).lowerTeeth, glm::mat4(1.0f));
}

TEST(Eyes, RotateTogetherWithoutRoll) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.gazeDeg = {20.0f, 10.0f};
  const Pose p = deform(f, s);
  for (int e = 0; e < 2; ++e) {
    const glm::mat4& m = p.eyes[static_cast<size_t>(e)];
    // Centre stays.
    EXPECT_NEAR(glm::distance(apply(m, glm::vec3(0.0f)), f.eyes[static_cast<size_t>(e)].centre), 0.0f, 1e-5f);
    // Line of sight: towards +x (viewer's right) and up.
    const glm::vec3 sight = glm::vec3(m * glm::vec4(0, 0, 1, 0));
    EXPECT_NEAR(sight.x, std::sin(glm::radians(20.0f)) * std::cos(glm::radians(10.0f)), 1e-5f);
    EXPECT_NEAR(sight.y, std::sin(glm::radians(10.0f)), 1e-5f);
    EXPECT_GT(sight.z, 0.0f);
    // No roll: the eye's horizontal axis stays horizontal.
    const glm::vec3 side = glm::vec3(m * glm::vec4(1, 0, 0, 0));
    EXPECT_NEAR(side.y, 0.0f, 1e-6f);
  }
  // Both eyes share the same rotation.
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_FLOAT_EQ(p.eyes[0][c][r], p.eyes[1][c][r]);
}

TEST(Eyes, GazeIsClamped) {
  const face::Face f = makeGridFace();
  core::FaceState s;
  s.gazeDeg = {80.0f, 0.0f};
  core::FaceState t;
  t.gazeDeg = {kMaxGazeYawDeg, 0.0f};
  EXPECT_EQ(deform(f, s).eyes[0], deform(f, t).eyes[0]);
}

}  // namespace
}  // namespace faceanim::deform
