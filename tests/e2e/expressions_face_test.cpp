// Measured checks of every bundled expression on the deformed default face, against the
// FACS prototypes' magnitudes (docs/face.md, "Expressions"; Ekman & Friesen's FACS, the
// smile figures of Am J Orthod Dentofacial Orthop 2005;128:8-15): mouth width and
// corner lift, brows, lids, lip red, nasal alae, jaw. Landmarks are found by material,
// jaw and lid weights on the rest face, never by vertex number. Also: no triangle
// turns over and no lid enters an eyeball at any degree, alone and with every letter
// shape, and a blink (upper lid -1, and every blink `say` adds) shuts the eye.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/speech.h"
#include "anim/speech_track.h"
#include "app/speech_common.h"
#include "core/paths.h"
#include "deform/deform.h"
#include "face/face_io.h"

namespace faceanim {
namespace {

using glm::vec3;

struct Landmarks {
  std::uint32_t cornerR = 0, cornerL = 0;  ///< cheilion: the lips' outermost vertices
  std::uint32_t lipTop = 0;                ///< labrale superius: top of the upper lip on the midline
  std::uint32_t lipBottom = 0;             ///< labrale inferius: bottom of the lower lip on the midline
  std::vector<std::uint32_t> brows;        ///< brow-material vertices (not the lash line)
  std::vector<std::uint32_t> innerBrows;   ///< the medial quarter of the brows
  std::vector<std::uint32_t> alae;         ///< the nostrils' discs
  std::uint32_t upperLidMid[2]{}, lowerLidMid[2]{};  ///< lid margins above / below each pupil
};

/// The bundled face with its rig limits and the bundled letter and expression databases
/// (as say loads them), and what the tests find on it.
struct Fixture : app::SpeechInputs {
  Landmarks lm;
  std::unique_ptr<deform::Deformer> deformer;
  deform::Pose rest;
};

std::set<std::uint32_t> verticesOf(const face::TriMesh& m, face::Material mat) {
  std::set<std::uint32_t> out;
  for (size_t t = 0; t < m.triangles.size(); ++t)
    if (m.materials[t] == mat)
      for (int k = 0; k < 3; ++k) out.insert(m.triangles[t][k]);
  return out;
}

Landmarks findLandmarks(const face::Face& f) {
  Landmarks lm;
  const auto& p = f.skin.positions;
  // The mouth: lips material below the nose (the lips material also lines the lids).
  float xMin = 1e9f, xMax = -1e9f, yTop = -1e9f, yBottom = 1e9f;
  for (std::uint32_t v : verticesOf(f.skin, face::Material::kLips)) {
    if (p[v].y > -45.0f || std::abs(p[v].x) > 35.0f) continue;
    if (p[v].x < xMin) xMin = p[v].x, lm.cornerR = v;
    if (p[v].x > xMax) xMax = p[v].x, lm.cornerL = v;
    if (std::abs(p[v].x) < 0.5f && p[v].y > yTop) yTop = p[v].y, lm.lipTop = v;
    if (std::abs(p[v].x) < 0.5f && p[v].y < yBottom) yBottom = p[v].y, lm.lipBottom = v;
  }
  for (std::uint32_t v : verticesOf(f.skin, face::Material::kBrow)) {
    if (p[v].y < 8.0f) continue;  // the lash line along the upper lid
    lm.brows.push_back(v);
  }
  float browInner = 1e9f, browOuter = 0.0f;
  for (std::uint32_t v : lm.brows) browInner = std::min(browInner, std::abs(p[v].x)), browOuter = std::max(browOuter, std::abs(p[v].x));
  for (std::uint32_t v : lm.brows)
    if (std::abs(p[v].x) < browInner + 0.25f * (browOuter - browInner)) lm.innerBrows.push_back(v);
  // The nostrils: the cavity-material discs under the nose tip (the mouth cavity lies
  // lower and further back).
  for (std::uint32_t v : verticesOf(f.skin, face::Material::kCavity))
    if (p[v].y > -55.0f && p[v].y < -35.0f && p[v].z > 12.0f) lm.alae.push_back(v);
  // Lid margins above / below the pupil, per eye: the lowest vertex of full upper lid
  // weight, the highest of full lower lid weight, in front of the eye centre.
  for (int e = 0; e < 2; ++e) {
    float bestU = 1e9f, bestL = -1e9f;
    for (std::uint32_t v = 0; v < p.size(); ++v) {
      if ((p[v].x < 0.0f) != (e == 0) || p[v].z < 6.0f) continue;
      if (std::abs(p[v].x - f.eyes[static_cast<size_t>(e)].centre.x) > 3.0f) continue;
      if (!f.upperLidWeights.empty() && f.upperLidWeights[v] > 0.999f && p[v].y < bestU) bestU = p[v].y, lm.upperLidMid[e] = v;
      if (!f.lowerLidWeights.empty() && f.lowerLidWeights[v] > 0.999f && p[v].y > bestL) bestL = p[v].y, lm.lowerLidMid[e] = v;
    }
  }
  return lm;
}

const Fixture& fixture() {
  static const Fixture* f = [] {
    auto* fx = new Fixture();
    static_cast<app::SpeechInputs&>(*fx) = app::loadSpeechInputs("", "", "");
    fx->lm = findLandmarks(fx->face);
    fx->deformer = std::make_unique<deform::Deformer>(fx->face);
    fx->rest = fx->deformer->deform(core::FaceState{});
    return fx;
  }();
  return *f;
}

/// The face state `say` shows for `shape` under the expressions at these degrees.
core::FaceState stateOf(const anim::MouthShape& shape, const std::vector<std::pair<std::string, double>>& degrees) {
  const Fixture& fx = fixture();
  return anim::combineKey(shape, anim::sumExpressions(fx.expressions, degrees, fx.rig), fx.rig);
}

core::FaceState fullDegree(std::string_view name) {
  const Fixture& fx = fixture();
  const anim::Expression* e = fx.expressions.find(name);
  EXPECT_NE(e, nullptr) << name;
  return stateOf(fx.letters.shape(fx.letters.restShape()), {{std::string(name), e ? e->degrees : 1}});
}

/// What a viewer reads off a face, in mm.
struct Measures {
  float mouthWidth, cornerLift;  ///< cheilion to cheilion; corners' mean rise
  float lipRed;                  ///< labrale superius to labrale inferius
  float lipTopRise;              ///< labrale superius's rise
  float browRise;                ///< the brows' mean rise
  float innerBrowRise, innerBrowIn;  ///< the medial brow ends: rise, and how much closer to the midline
  float aperture;                ///< upper to lower lid margin above / below the pupil, mean of both eyes
  float upperLidRise;            ///< upper margins' mean rise
  float alaRise;                 ///< the nostrils' mean rise
  float jawDropMm;               ///< lower incisors' travel
};

Measures measure(const deform::Pose& pose) {
  const Fixture& fx = fixture();
  const Landmarks& lm = fx.lm;
  const auto& p = pose.skinPositions;
  const auto& r = fx.face.skin.positions;
  auto meanRise = [&](const std::vector<std::uint32_t>& vs) {
    float s = 0.0f;
    for (std::uint32_t v : vs) s += p[v].y - r[v].y;
    return vs.empty() ? 0.0f : s / static_cast<float>(vs.size());
  };
  Measures m{};
  m.mouthWidth = glm::length(p[lm.cornerL] - p[lm.cornerR]);
  m.cornerLift = 0.5f * ((p[lm.cornerL].y - r[lm.cornerL].y) + (p[lm.cornerR].y - r[lm.cornerR].y));
  m.lipRed = p[lm.lipTop].y - p[lm.lipBottom].y;
  m.lipTopRise = p[lm.lipTop].y - r[lm.lipTop].y;
  m.browRise = meanRise(lm.brows);
  m.innerBrowRise = meanRise(lm.innerBrows);
  float in = 0.0f;
  for (std::uint32_t v : lm.innerBrows) in += std::abs(r[v].x) - std::abs(p[v].x);
  m.innerBrowIn = lm.innerBrows.empty() ? 0.0f : in / static_cast<float>(lm.innerBrows.size());
  for (int e = 0; e < 2; ++e) {
    m.aperture += 0.5f * (p[lm.upperLidMid[e]].y - p[lm.lowerLidMid[e]].y);
    m.upperLidRise += 0.5f * (p[lm.upperLidMid[e]].y - r[lm.upperLidMid[e]].y);
  }
  m.alaRise = meanRise(lm.alae);
  // The lower incisors' edge: the lower teeth's highest front point, moved by the jaw.
  vec3 tip{0.0f, -1e9f, 0.0f};
  for (const vec3& q : fx.face.lowerTeeth.positions)
    if (std::abs(q.x) < 3.0f && q.y > tip.y) tip = q;
  m.jawDropMm = glm::length(vec3(pose.lowerTeeth * glm::vec4(tip, 1.0f)) - tip);
  return m;
}

Measures measureExpression(std::string_view name) { return measure(fixture().deformer->deform(fullDegree(name))); }

std::string describe(const Measures& m) {
  return fmt::format("width {:.1f} corners {:+.1f} lipred {:.1f} liptop {:+.1f} brows {:+.1f} inner {:+.1f}/in {:+.1f} "
                     "aperture {:.1f} upperlid {:+.1f} alae {:+.1f} jaw {:.1f}",
                     m.mouthWidth, m.cornerLift, m.lipRed, m.lipTopRise, m.browRise, m.innerBrowRise, m.innerBrowIn,
                     m.aperture, m.upperLidRise, m.alaRise, m.jawDropMm);
}

const Measures& neutral() {
  static const Measures m = measure(fixture().rest);
  return m;
}

TEST(ExpressionsFace, LandmarksAreFound) {
  const Fixture& fx = fixture();
  const Measures& n = neutral();
  EXPECT_GT(n.mouthWidth, 48.0f);
  EXPECT_LT(n.mouthWidth, 60.0f);
  EXPECT_GT(fx.lm.brows.size(), 20u);
  EXPECT_GT(fx.lm.innerBrows.size(), 4u);
  EXPECT_GT(fx.lm.alae.size(), 4u);
  // The fissure's height (face-facts: 10-12 mm; the lids cover the iris's top).
  EXPECT_GT(n.aperture, 8.0f);
  EXPECT_LT(n.aperture, 12.5f);
  EXPECT_GT(n.lipRed, 12.0f);
  for (const auto& e : fx.expressions.expressions()) std::cout << e.name << ": " << describe(measureExpression(e.name)) << "\n";
  std::cout << "neutral: " << describe(n) << "\n";
}

TEST(ExpressionsFace, SmileWidensAndLiftsTheCorners) {
  for (const char* name : {"SMILE", "HAPPINESS"}) {
    const Measures m = measureExpression(name);
    EXPECT_GE(m.mouthWidth, 1.20f * neutral().mouthWidth) << name << ": " << describe(m);
    EXPECT_GE(m.cornerLift, 4.0f) << name << ": " << describe(m);
  }
}

TEST(ExpressionsFace, HappinessNarrowsTheEyes) {
  const Measures m = measureExpression("HAPPINESS");
  EXPECT_LE(m.aperture, 0.75f * neutral().aperture) << describe(m);
}

TEST(ExpressionsFace, EyebrowRaisesTheBrows) {
  const Measures m = measureExpression("EYEBROW");
  EXPECT_GE(m.browRise, 8.0f) << describe(m);
}

TEST(ExpressionsFace, SadnessRaisesAndDrawsTheInnerBrowsAndLowersTheCorners) {
  const Measures m = measureExpression("SADNESS");
  EXPECT_GE(m.innerBrowRise, 3.0f) << describe(m);
  EXPECT_GE(m.innerBrowIn, 2.0f) << describe(m);
  EXPECT_LE(m.cornerLift, -2.0f) << describe(m);
}

TEST(ExpressionsFace, AngerLowersAndDrawsTheBrowsAndThinsTheLips) {
  const Measures m = measureExpression("ANGER");
  EXPECT_LE(m.innerBrowRise, -3.0f) << describe(m);
  EXPECT_GE(m.innerBrowIn, 3.0f) << describe(m);
  EXPECT_LE(m.lipRed, 0.75f * neutral().lipRed) << describe(m);
  EXPECT_GE(m.upperLidRise, 0.5f) << "the stare of AU5: " << describe(m);
}

TEST(ExpressionsFace, FearRaisesTheLidsAndBrowsTogetherAndStretchesTheLips) {
  const Measures m = measureExpression("FEAR");
  EXPECT_GE(m.upperLidRise, 2.0f) << describe(m);
  EXPECT_GE(m.innerBrowRise, 2.0f) << describe(m);
  EXPECT_GE(m.innerBrowIn, 1.0f) << describe(m);
  EXPECT_GE(m.mouthWidth, 1.08f * neutral().mouthWidth) << describe(m);
}

TEST(ExpressionsFace, SurpriseRaisesBrowsAndLidsAndDropsTheJaw) {
  const Measures m = measureExpression("SURPRISE");
  EXPECT_GE(m.browRise, 8.0f) << describe(m);
  EXPECT_GE(m.upperLidRise, 2.0f) << describe(m);
  EXPECT_GE(m.jawDropMm, 10.0f) << describe(m);
}

TEST(ExpressionsFace, DisgustWrinklesTheNoseAndRaisesTheUpperLip) {
  const Measures m = measureExpression("DISGUST");
  EXPECT_GE(m.alaRise, 2.0f) << describe(m);
  EXPECT_GE(m.lipTopRise, 3.0f) << describe(m);
}

/// The worst turn of a visible skin triangle against the rest pose: the smallest cosine
/// between its rest and posed normals (≤ 0: turned over).
float worstTriangleTurn(const face::Face& f, const deform::Pose& pose, size_t* where = nullptr) {
  float worst = 1.0f;
  for (size_t t = 0; t < f.skin.triangles.size(); ++t) {
    if (f.skin.materials[t] == face::Material::kCavity || f.skin.materials[t] == face::Material::kTongue) continue;
    const auto& tr = f.skin.triangles[t];
    // The conjunctiva (the lips material round the eye: on the eyeball under the lids
    // and folded into the corners' recesses) is covered by the lids, which are checked.
    // Where a shut upper lid meets a raised lower one, its fold at the inner corner can
    // turn over, out of sight.
    if (f.skin.materials[t] == face::Material::kLips) {
      const vec3 q = f.skin.positions[tr.x];
      if (glm::length(q - f.eyes[q.x < 0.0f ? 0 : 1].centre) < 16.0f) continue;
    }
    const vec3 n0 = glm::cross(f.skin.positions[tr.y] - f.skin.positions[tr.x], f.skin.positions[tr.z] - f.skin.positions[tr.x]);
    const vec3 n1 = glm::cross(pose.skinPositions[tr.y] - pose.skinPositions[tr.x],
                               pose.skinPositions[tr.z] - pose.skinPositions[tr.x]);
    const float l0 = glm::length(n0), l1 = glm::length(n1);
    if (l0 < 1e-6f) continue;
    const float c = l1 < 1e-9f ? -1.0f : glm::dot(n0, n1) / (l0 * l1);
    if (c < worst && where) *where = t;
    worst = std::min(worst, c);
  }
  return worst;
}

/// How far the lids' vertices come inside their eyeball (mm; ≤ 0 is outside).
float deepestLidVertex(const face::Face& f, const deform::Pose& pose) {
  float deepest = -1e9f;
  for (size_t v = 0; v < pose.skinPositions.size(); ++v) {
    const bool lid = f.upperLidWeights[v] > 0.0f || f.lowerLidWeights[v] > 0.0f;
    if (!lid) continue;
    const face::Eye& eye = f.eyes[pose.skinPositions[v].x < 0.0f ? 0 : 1];
    deepest = std::max(deepest, eye.radiusMm - glm::length(pose.skinPositions[v] - eye.centre));
  }
  return deepest;
}

TEST(ExpressionsFace, NoTriangleTurnsOverAndNoLidEntersTheEyeAtAnyDegreeOrLetter) {
  const Fixture& fx = fixture();
  for (const auto& e : fx.expressions.expressions()) {
    for (int d = 1; d <= e.degrees; ++d) {
      for (size_t s = 0; s < fx.letters.shapes().size(); ++s) {
        const anim::MouthShape& shape = fx.letters.shapes()[s];
        const deform::Pose pose = fx.deformer->deform(stateOf(shape, {{e.name, d}}));
        // Cosine > 0: no skin triangle faces the other way than at rest.
        size_t t = 0;
        ASSERT_GT(worstTriangleTurn(fx.face, pose, &t), 0.0f)
            << e.name << " " << d << " on " << shape.name << ": triangle " << t << " ("
            << face::materialName(fx.face.skin.materials[t]) << ") at "
            << fx.face.skin.positions[fx.face.skin.triangles[t].x].x << ", "
            << fx.face.skin.positions[fx.face.skin.triangles[t].x].y << ", "
            << fx.face.skin.positions[fx.face.skin.triangles[t].x].z;
        ASSERT_LE(deepestLidVertex(fx.face, pose), 0.0f) << e.name << " " << d << " on " << shape.name;
      }
    }
  }
}

TEST(ExpressionsFace, ShutLidsCloseTheEyeWithoutEnteringIt) {
  const Fixture& fx = fixture();
  for (float lower : {0.0f, 0.6f, -1.0f}) {
    for (float pitch : {-20.0f, 0.0f, 20.0f}) {
      core::FaceState s;
      s.gazeDeg = {0.0f, pitch};
      for (auto& l : s.lids) l = {-1.0f, lower};
      const deform::Pose pose = fx.deformer->deform(s);
      const Measures m = measure(pose);
      EXPECT_LT(m.aperture, 0.5f) << "lower " << lower << " pitch " << pitch << ": " << describe(m);
      EXPECT_GT(m.aperture, -0.05f) << "the upper lid came through the lower: " << describe(m);
      EXPECT_LE(deepestLidVertex(fx.face, pose), 0.0f);
      size_t t = 0;
      EXPECT_GT(worstTriangleTurn(fx.face, pose, &t), 0.0f)
          << "triangle " << t << " (" << face::materialName(fx.face.skin.materials[t]) << ") at "
          << fx.face.skin.positions[fx.face.skin.triangles[t].x].x << ", "
          << fx.face.skin.positions[fx.face.skin.triangles[t].x].y << ", "
          << fx.face.skin.positions[fx.face.skin.triangles[t].x].z;
    }
  }
}

/// How far the lids' vertices come inside their eyeball, the eyes where the pose puts them
/// (mm; ≤ 0 is outside).
float deepestLidVertexInPose(const face::Face& f, const deform::Pose& pose) {
  float deepest = -1e9f;
  for (size_t v = 0; v < pose.skinPositions.size(); ++v) {
    if (f.upperLidWeights[v] <= 0.0f && f.lowerLidWeights[v] <= 0.0f) continue;
    const int e = pose.skinPositions[v].x < 0.0f ? 0 : 1;
    const vec3 centre(pose.eyes[static_cast<size_t>(e)][3]);
    deepest = std::max(deepest, f.eyes[static_cast<size_t>(e)].radiusMm - glm::length(pose.skinPositions[v] - centre));
  }
  return deepest;
}

TEST(ExpressionsFace, SaysBlinksShutTheEyeWithoutEnteringIt) {
  // The blinks `say` adds (anim/life.h) on tests/e2e/data/one_minute.txt at 25 fps: the most shut
  // frame closes the fissure, and no frame of any blink brings a lid into its eyeball.
  const Fixture& fx = fixture();
  core::Diagnostics diags;
  const text::Script script =
      text::loadScript(core::sourceDir() / "tests/e2e/data/one_minute.txt", fx.expressions.catalogue(), diags);
  ASSERT_FALSE(diags.hasErrors());
  const anim::SpeechTrack track = anim::buildSpeechTrack(script, fx.letters, fx.expressions, fx.rig, 25.0, 1.0, {},
                                                         anim::LifeOptions{true, anim::kDefaultLifeSeed});
  const anim::SpeechFrame* shut = nullptr;
  int frames = 0;
  for (const anim::SpeechFrame& f : track.frames) {
    if (f.blink <= 0.0f) continue;
    ++frames;
    if (!shut || f.blink > shut->blink) shut = &f;
    ASSERT_LE(deepestLidVertexInPose(fx.face, fx.deformer->deform(f.state)), 0.0f) << "at " << f.timeSec << " s";
  }
  ASSERT_NE(shut, nullptr);
  EXPECT_GT(frames, 40);
  EXPECT_EQ(shut->blink, 1.0f);
  const Measures m = measure(fx.deformer->deform(shut->state));
  EXPECT_LT(m.aperture, 0.5f) << "at " << shut->timeSec << " s: " << describe(m);
  EXPECT_GT(m.aperture, -0.05f) << describe(m);
}

TEST(ExpressionsFace, LidsFollowTheGaze) {
  const Fixture& fx = fixture();
  core::FaceState down;
  down.gazeDeg = {0.0f, -20.0f};
  const Measures m = measure(fx.deformer->deform(down));
  EXPECT_LT(m.upperLidRise, -2.0f) << describe(m);
}

TEST(ExpressionsFace, ASmileStaysVisibleThroughSpeech) {
  // The paper's example smiles at degree 3 of 5 while it speaks: on every letter that
  // does not hold the lips, the corners stay raised against the same letter unsmiling.
  const Fixture& fx = fixture();
  for (const anim::MouthShape& shape : fx.letters.shapes()) {
    const bool holds = std::find(shape.held.begin(), shape.held.end(), true) != shape.held.end();
    if (holds) continue;
    const Measures plain = measure(fx.deformer->deform(stateOf(shape, {})));
    const Measures smiling = measure(fx.deformer->deform(stateOf(shape, {{"SMILE", 3.0}})));
    EXPECT_GE(smiling.cornerLift - plain.cornerLift, 3.0f) << shape.name;
    EXPECT_GE(smiling.mouthWidth - plain.mouthWidth, 5.0f) << shape.name;
  }
}

}  // namespace
}  // namespace faceanim
