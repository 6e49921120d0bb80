// The tongue on the deformed default face (docs/face.md, "The tongue"): its tip reaches
// the alveolar ridge on t d n l, its back the palate on k g, it lies low on a, and no
// tongue vertex ever goes into the teeth or out of the mouth cavity, for every letter
// shape at its own jaw opening and at others.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <set>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/speech.h"
#include "anim/speech_track.h"
#include "app/speech_common.h"
#include "core/diagnostics.h"
#include "deform/deform.h"
#include "face/face_io.h"
#include "text/script.h"

namespace faceanim {
namespace {

/// How close the tongue must come to its target, mm (the figure for the tip).
constexpr float kReachMm = 3.0f;

/// The bundled face with its rig limits and the bundled letter and expression databases
/// (as say loads them), and what the tests find on it.
struct Fixture : app::SpeechInputs {
  std::vector<std::uint32_t> tongue;               ///< the tongue's vertices
  std::vector<glm::uvec3> walls;                   ///< every skin triangle but the tongue's
  std::unique_ptr<deform::Deformer> deformer;
};

const Fixture& fixture() {
  static const Fixture* f = [] {
    auto* fx = new Fixture();
    static_cast<app::SpeechInputs&>(*fx) = app::loadSpeechInputs("", "", "");
    std::set<std::uint32_t> tongue;
    const face::TriMesh& skin = fx->face.skin;
    for (size_t t = 0; t < skin.triangles.size(); ++t) {
      if (skin.materials[t] == face::Material::kTongue) {
        for (int k = 0; k < 3; ++k) tongue.insert(skin.triangles[t][k]);
      } else {
        fx->walls.push_back(skin.triangles[t]);
      }
    }
    fx->tongue.assign(tongue.begin(), tongue.end());
    fx->deformer = std::make_unique<deform::Deformer>(fx->face);
    return fx;
  }();
  return *f;
}

/// Whether p lies inside the closed triangle surface (positions, triangles): the parity of
/// the crossings of a ray from p straight down (started a hair off p so that it never
/// runs along the midline's edges).
bool inside(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles, const glm::vec3& p) {
  const glm::vec2 o(p.x + 1.37e-3f, p.z + 0.91e-3f);
  int crossings = 0;
  for (const glm::uvec3& t : triangles) {
    const glm::vec3 &a = positions[t.x], &b = positions[t.y], &c = positions[t.z];
    if (o.x < std::min({a.x, b.x, c.x}) || o.x > std::max({a.x, b.x, c.x}) || o.y < std::min({a.z, b.z, c.z}) ||
        o.y > std::max({a.z, b.z, c.z}))
      continue;
    // Barycentric coordinates of o in the triangle seen from above (x, z).
    const glm::vec2 ab(b.x - a.x, b.z - a.z), ac(c.x - a.x, c.z - a.z), ao(o.x - a.x, o.y - a.z);
    const float det = ab.x * ac.y - ab.y * ac.x;
    if (det == 0.0f) continue;
    const float u = (ao.x * ac.y - ao.y * ac.x) / det;
    const float v = (ab.x * ao.y - ab.y * ao.x) / det;
    if (u < 0.0f || v < 0.0f || u + v > 1.0f) continue;
    if (a.y + u * (b.y - a.y) + v * (c.y - a.y) < p.y) ++crossings;
  }
  return crossings % 2 == 1;
}

glm::vec3 apply(const glm::mat4& m, const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

float nearestTongueMm(const deform::Pose& pose, const glm::vec3& target) {
  float best = std::numeric_limits<float>::max();
  for (std::uint32_t v : fixture().tongue) best = std::min(best, glm::distance(pose.skinPositions[v], target));
  return best;
}

core::FaceState keyOf(const anim::MouthShape& s) { return anim::composeFrame(s, s, 1.0f, {}, fixture().rig); }

const anim::MouthShape& shapeOf(char32_t letter) {
  const Fixture& fx = fixture();
  return fx.letters.shape(fx.letters.letter(letter)->shape);
}

TEST(Tongue, TheTargetsLieOnTheMouthsWalls) {
  // The ridge is on the upper gum just behind the incisors, the palate point under the
  // cavity's roof: within 2 mm of the nearest vertex of each.
  const Fixture& fx = fixture();
  const face::Tongue& g = fx.face.tongue;
  ASSERT_TRUE(g.present);
  float ridge = std::numeric_limits<float>::max();
  for (const glm::vec3& p : fx.face.upperTeeth.positions) ridge = std::min(ridge, glm::distance(p, g.ridge));
  EXPECT_LT(ridge, 2.0f);
  // The roof straight above the palate point: the nearest cavity triangle a ray up
  // from it meets (Möller and Trumbore).
  float roof = std::numeric_limits<float>::max();
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  for (size_t t = 0; t < fx.face.skin.triangles.size(); ++t) {
    if (fx.face.skin.materials[t] != face::Material::kCavity) continue;
    const glm::uvec3 tr = fx.face.skin.triangles[t];
    const glm::vec3 a = fx.face.skin.positions[tr.x], e1 = fx.face.skin.positions[tr.y] - a,
                    e2 = fx.face.skin.positions[tr.z] - a;
    const glm::vec3 pv = glm::cross(up, e2);
    const float det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-9f) continue;
    const glm::vec3 tv = g.palate - a;
    const float u = glm::dot(tv, pv) / det;
    const glm::vec3 qv = glm::cross(tv, e1);
    const float v = glm::dot(up, qv) / det;
    const float dist = glm::dot(e2, qv) / det;
    if (u >= 0.0f && v >= 0.0f && u + v <= 1.0f && dist > 0.0f) roof = std::min(roof, dist);
  }
  EXPECT_LT(roof, 2.0f);
  // The ridge is behind the upper incisors and above their edges.
  EXPECT_LT(g.ridge.z, 5.0f);
  EXPECT_GT(g.ridge.y, -66.0f);
}

TEST(Tongue, TheTipReachesTheRidgeAtEveryTdnlKeyframe) {
  const Fixture& fx = fixture();
  core::Diagnostics diags;
  const text::Script script = text::parseScript("test", "tatlı dana, nal; ada.", {}, diags);
  ASSERT_FALSE(diags.hasErrors());
  const anim::ExpressionDatabase none;
  const anim::SpeechTrack track = anim::buildSpeechTrack(script, fx.letters, none, fx.rig, 200.0);
  int keyframes = 0;
  for (const anim::SpeechFrame& f : track.frames) {
    if (!f.keyframe || (f.letter != "t" && f.letter != "d" && f.letter != "n" && f.letter != "l")) continue;
    ++keyframes;
    const float d = nearestTongueMm(fx.deformer->deform(f.state), fx.face.tongue.ridge);
    EXPECT_LT(d, kReachMm) << f.letter << " at " << f.source << ", jaw " << f.state.jawDeg;
    RecordProperty(fmt::format("tip_to_ridge_mm_{}_{}", f.letter, f.source), std::to_string(d));
  }
  EXPECT_GE(keyframes, 5);
}

TEST(Tongue, TheTipReachesTheRidgeWhateverTheJaw) {
  const Fixture& fx = fixture();
  for (float jaw : {0.0f, 2.8f, 6.0f, 10.0f, 15.0f}) {
    core::FaceState s = keyOf(shapeOf(U't'));
    s.jawDeg = jaw;
    EXPECT_LT(nearestTongueMm(fx.deformer->deform(s), fx.face.tongue.ridge), 0.5f) << jaw;
  }
}

TEST(Tongue, TheBackRisesToThePalateOnKg) {
  const Fixture& fx = fixture();
  for (char32_t c : {U'k', U'g'}) {
    const deform::Pose p = fx.deformer->deform(keyOf(shapeOf(c)));
    EXPECT_LT(nearestTongueMm(p, fx.face.tongue.palate), kReachMm) << static_cast<unsigned>(c);
    // ... while the tip stays down, behind the lower incisors.
    EXPECT_GT(nearestTongueMm(p, fx.face.tongue.ridge), 10.0f) << static_cast<unsigned>(c);
  }
}

TEST(Tongue, ItLiesLowForOpenVowels) {
  // On a the tongue only rides the jaw: well below the ridge and the palate, and its
  // highest point no higher than at rest.
  const Fixture& fx = fixture();
  const deform::Pose a = fx.deformer->deform(keyOf(shapeOf(U'a')));
  EXPECT_GT(nearestTongueMm(a, fx.face.tongue.ridge), 15.0f);
  EXPECT_GT(nearestTongueMm(a, fx.face.tongue.palate), 15.0f);
  float top = -1e9f, restTop = -1e9f;
  for (std::uint32_t v : fx.tongue) {
    top = std::max(top, a.skinPositions[v].y);
    restTop = std::max(restTop, fx.face.skin.positions[v].y);
  }
  EXPECT_LE(top, restTop + 1e-3f);
  // The t raises the tip and the k the back above where a leaves them.
  const deform::Pose t = fx.deformer->deform(keyOf(shapeOf(U't')));
  EXPECT_LT(nearestTongueMm(t, fx.face.tongue.ridge) + 10.0f, nearestTongueMm(a, fx.face.tongue.ridge));
}

TEST(Tongue, NeverThroughTheTeethNorOutOfTheMouth) {
  // Every letter shape, at its own jaw opening and at others (an expression's,
  // coarticulation's): each tongue vertex lies outside the teeth and gums (the upper and
  // the jaw-carried lower teeth), outside the flesh (the skin without the tongue: the
  // mouth's air is outside the skin surface, which rolls in over the lips into the
  // cavity) and behind the front teeth.
  const Fixture& fx = fixture();
  const face::Face& face = fx.face;
  float upperFrontZ = -1e9f;
  for (const glm::vec3& p : face.upperTeeth.positions) upperFrontZ = std::max(upperFrontZ, p.z);
  int checked = 0;
  for (const anim::MouthShape& shape : fx.letters.shapes()) {
    // Shut, the shape's own, wider by 4°, and SURPRISE's 13° and beyond: more than the
    // letters and the expressions ever ask for.
    for (float jaw : {0.0f, shape.jawDeg, shape.jawDeg + 4.0f, 13.0f, 16.0f}) {
      core::FaceState s = keyOf(shape);
      s.jawDeg = jaw;
      const deform::Pose p = fx.deformer->deform(s);
      std::vector<glm::vec3> lower;
      lower.reserve(face.lowerTeeth.positions.size());
      for (const glm::vec3& q : face.lowerTeeth.positions) lower.push_back(apply(p.lowerTeeth, q));
      for (std::uint32_t v : fx.tongue) {
        const glm::vec3 q = p.skinPositions[v];
        const std::string what = fmt::format("shape {} jaw {} vertex {} at ({:.2f}, {:.2f}, {:.2f})", shape.name,
                                             s.jawDeg, v, q.x, q.y, q.z);
        ASSERT_FALSE(inside(face.upperTeeth.positions, face.upperTeeth.triangles, q)) << "in the upper teeth: " << what;
        ASSERT_FALSE(inside(lower, face.lowerTeeth.triangles, q)) << "in the lower teeth: " << what;
        ASSERT_FALSE(inside(p.skinPositions, fx.walls, q)) << "out of the mouth: " << what;
        ASSERT_LT(q.z, upperFrontZ) << "in front of the teeth: " << what;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace faceanim
