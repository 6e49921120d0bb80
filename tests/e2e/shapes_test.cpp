// Measured checks of the letter shapes and the frame rule on the deformed default face
// (docs/anim.md, "The frame rule"): lip closure of b m p (also under a smile), jaw and lip
// opening of low vs high vowels, mouth width of round vs non-round vowels, raised
// eyebrows leaving the mouth alone, and the largest vertex step between two frames.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/speech.h"
#include "anim/speech_track.h"
#include "app/speech_common.h"
#include "core/paths.h"
#include "deform/deform.h"
#include "face/face_io.h"
#include "text/script.h"

namespace faceanim {
namespace {

/// Lip gap below which the lips count as closed (mm).
constexpr float kClosedGapMm = 1.0f;
/// The largest distance any vertex of the skin (lips, tongue and all) may travel between
/// two frames at 25 fps (mm). The lower lip is the fastest articulator: in a bilabial
/// release into an open vowel ("aba") it reaches peak speeds of about 200-250 mm/s, i.e.
/// up to 10 mm in one 40 ms frame. The articulators' speed limits of the letter database
/// ([speed]: the jaw, the tongue, the lip seal; docs/anim.md, "Articulator speed") keep
/// every release within it: a vowel after b m p opens only as far as the time allows,
/// and a tongue that must reach the ridge on the next t starts rising in the vowel before.
constexpr float kMaxStepMm = 10.0f;
/// Lips-material vertices below this height (mm, the origin is at the eyes) are the mouth.
constexpr float kBelowNoseMm = -45.0f;

/// The bundled face with its rig limits and the bundled letter and expression databases
/// (as say loads them), and what the tests find on it.
struct Fixture : app::SpeechInputs {
  std::vector<std::uint32_t> upperLip;  ///< lip vertices that the jaw does not carry
  std::vector<std::uint32_t> lowerLip;  ///< lip vertices that the jaw carries
  std::vector<std::uint32_t> mouth;     ///< every lips-material vertex
  std::unique_ptr<deform::Deformer> deformer;
};

const Fixture& fixture() {
  static const Fixture* f = [] {
    auto* fx = new Fixture();
    static_cast<app::SpeechInputs&>(*fx) = app::loadSpeechInputs("", "", "");
    std::set<std::uint32_t> lips;
    const face::TriMesh& skin = fx->face.skin;
    for (size_t t = 0; t < skin.triangles.size(); ++t) {
      if (skin.materials[t] != face::Material::kLips) continue;
      for (int k = 0; k < 3; ++k) lips.insert(skin.triangles[t][k]);
    }
    for (std::uint32_t v : lips) {
      // The lips material also lines the eyelids; the mouth is the part below the nose.
      const glm::vec3 p = skin.positions[v];
      if (p.y > kBelowNoseMm || std::abs(p.x) > 35.0f) continue;
      fx->mouth.push_back(v);
      (fx->face.jawWeights[v] > 0.5f ? fx->lowerLip : fx->upperLip).push_back(v);
    }
    fx->deformer = std::make_unique<deform::Deformer>(fx->face);
    return fx;
  }();
  return *f;
}

struct MouthMeasure {
  float gapMm = 0.0f;     ///< lowest upper-lip point minus highest lower-lip point, midline
  float widthMm = 0.0f;   ///< corner to corner
  float frontZMm = 0.0f;  ///< the most forward lip point (protrusion)
};

MouthMeasure measure(const deform::Pose& pose) {
  const Fixture& fx = fixture();
  MouthMeasure m;
  // The gap between the lips across the middle of the mouth: in 4 mm wide strips from
  // x = -12 to 12 mm, the upper lip's lowest point minus the lower lip's highest; the
  // widest strip counts, so a smile that parts the lips off the midline is caught.
  constexpr int kStrips = 6;
  constexpr float kStripMm = 4.0f;
  float upperMin[kStrips];
  float lowerMax[kStrips];
  for (int i = 0; i < kStrips; ++i) {
    upperMin[i] = std::numeric_limits<float>::max();
    lowerMax[i] = -std::numeric_limits<float>::max();
  }
  auto strip = [&](float x) {
    const int i = static_cast<int>(std::floor((x + kStrips * kStripMm / 2.0f) / kStripMm));
    return (i >= 0 && i < kStrips) ? i : -1;
  };
  for (std::uint32_t v : fx.upperLip) {
    const glm::vec3 p = pose.skinPositions[v];
    if (const int i = strip(p.x); i >= 0) upperMin[i] = std::min(upperMin[i], p.y);
  }
  for (std::uint32_t v : fx.lowerLip) {
    const glm::vec3 p = pose.skinPositions[v];
    if (const int i = strip(p.x); i >= 0) lowerMax[i] = std::max(lowerMax[i], p.y);
  }
  m.gapMm = -std::numeric_limits<float>::max();
  for (int i = 0; i < kStrips; ++i) m.gapMm = std::max(m.gapMm, upperMin[i] - lowerMax[i]);
  float xMin = std::numeric_limits<float>::max();
  float xMax = -xMin;
  float zMax = -std::numeric_limits<float>::max();
  for (std::uint32_t v : fx.mouth) {
    const glm::vec3 p = pose.skinPositions[v];
    xMin = std::min(xMin, p.x);
    xMax = std::max(xMax, p.x);
    zMax = std::max(zMax, p.z);
  }
  m.widthMm = xMax - xMin;
  m.frontZMm = zMax;
  return m;
}

anim::ExpressionSum smileAt(double degree) {
  const Fixture& fx = fixture();
  return anim::sumExpressions(fx.expressions, {{"SMILE", degree}}, fx.rig);
}

MouthMeasure letterMouth(char32_t letter, const anim::ExpressionSum& expressions = {}) {
  const Fixture& fx = fixture();
  const anim::MouthShape& s = fx.letters.shape(fx.letters.letter(letter)->shape);
  const core::FaceState state = anim::composeFrame(s, s, 1.0f, expressions, fx.rig);
  return measure(fx.deformer->deform(state));
}

TEST(Shapes, TheLipsAreFoundOnTheFace) {
  const Fixture& fx = fixture();
  EXPECT_GT(fx.upperLip.size(), 10u);
  EXPECT_GT(fx.lowerLip.size(), 10u);
}

TEST(Shapes, BmpCloseTheLips) {
  for (char32_t c : {U'b', U'm', U'p'}) {
    const MouthMeasure m = letterMouth(c);
    EXPECT_LT(m.gapMm, kClosedGapMm) << "letter " << static_cast<unsigned>(c);
  }
}

TEST(Shapes, BmpSealTheLipsWithTheJawOpen) {
  // face-facts: "p b m closed and pressed with the jaw at 2-5 mm". The incisal opening
  // is how far the lower incisors' edge has moved from the shut jaw; the lips stay
  // sealed (the lip seal takes them out of the jaw's turn, the chin takes the opening).
  const Fixture& fx = fixture();
  glm::vec3 edge{0.0f, -1e9f, 0.0f};
  for (const glm::vec3& p : fx.face.lowerTeeth.positions)
    if (std::abs(p.x) < 1.0f && p.y > edge.y) edge = p;
  for (char32_t c : {U'b', U'm', U'p'}) {
    const anim::MouthShape& s = fx.letters.shape(fx.letters.letter(c)->shape);
    const deform::Pose pose = fx.deformer->deform(anim::composeFrame(s, s, 1.0f, {}, fx.rig));
    const float incisalMm = glm::distance(glm::vec3(pose.lowerTeeth * glm::vec4(edge, 1.0f)), edge);
    EXPECT_GE(incisalMm, 2.0f) << static_cast<unsigned>(c);
    EXPECT_LE(incisalMm, 5.0f) << static_cast<unsigned>(c);
    const float gap = measure(pose).gapMm;
    EXPECT_NEAR(gap, 0.0f, 0.5f) << static_cast<unsigned>(c);
    RecordProperty(fmt::format("bmp_incisal_mm_{}", static_cast<unsigned>(c)), std::to_string(incisalMm));
    RecordProperty(fmt::format("bmp_lip_gap_mm_{}", static_cast<unsigned>(c)), std::to_string(gap));
  }
}

TEST(Shapes, BmpCloseTheLipsUnderAFullSmile) {
  const Fixture& fx = fixture();
  const anim::Expression* smile = fx.expressions.find("SMILE");
  ASSERT_NE(smile, nullptr);
  const anim::ExpressionSum full = smileAt(smile->degrees);
  EXPECT_LT(letterMouth(U'm', full).gapMm, kClosedGapMm);
  // ... while the smile alone, on an open vowel, does show in the mouth width.
  EXPECT_GT(letterMouth(U'a', full).widthMm, letterMouth(U'a').widthMm + 1.0f);
}

TEST(Shapes, LowVowelsOpenMoreThanHighOnes) {
  for (char32_t low : {U'a', U'e', U'o', U'ö'}) {
    for (char32_t high : {U'ı', U'i', U'u', U'ü'}) {
      EXPECT_GT(letterMouth(low).gapMm, letterMouth(high).gapMm)
          << static_cast<unsigned>(low) << " vs " << static_cast<unsigned>(high);
    }
  }
  EXPECT_GT(letterMouth(U'a').gapMm, 12.0f);  // face-facts: a opens the lips 12-20 mm
  EXPECT_GT(letterMouth(U'i').gapMm, 1.5f);
}

TEST(Shapes, RoundVowelsAreNarrowerAndForward) {
  for (char32_t round : {U'o', U'ö', U'u', U'ü'}) {
    for (char32_t flat : {U'a', U'e', U'ı', U'i'}) {
      const MouthMeasure r = letterMouth(round);
      const MouthMeasure f = letterMouth(flat);
      EXPECT_LT(r.widthMm, f.widthMm - 3.0f) << static_cast<unsigned>(round) << " vs " << static_cast<unsigned>(flat);
    }
  }
  EXPECT_GT(letterMouth(U'u').frontZMm, letterMouth(U'a').frontZMm + 1.0f);
}

TEST(Shapes, RoundVowelsMatchFaceFactsWidthAndProtrusion) {
  // reference/face-facts.md, "Mouth shapes": o and ö 35-40 mm wide, pushed 3-5 mm
  // forward; u and ü 25-32 mm wide, 5-8 mm forward (protrusion: the lips' most forward
  // point against the rest mouth's).
  const Fixture& fx = fixture();
  const anim::MouthShape& rest = fx.letters.shape(fx.letters.restShape());
  const float restZ = measure(fx.deformer->deform(anim::composeFrame(rest, rest, 1.0f, {}, fx.rig))).frontZMm;
  for (char32_t c : {U'o', U'ö'}) {
    const MouthMeasure m = letterMouth(c);
    EXPECT_GE(m.widthMm, 35.0f) << static_cast<unsigned>(c);
    EXPECT_LE(m.widthMm, 40.0f) << static_cast<unsigned>(c);
    EXPECT_GE(m.frontZMm - restZ, 3.0f) << static_cast<unsigned>(c);
    EXPECT_LE(m.frontZMm - restZ, 5.0f) << static_cast<unsigned>(c);
  }
  for (char32_t c : {U'u', U'ü'}) {
    const MouthMeasure m = letterMouth(c);
    EXPECT_GE(m.widthMm, 25.0f) << static_cast<unsigned>(c);
    EXPECT_LE(m.widthMm, 32.0f) << static_cast<unsigned>(c);
    EXPECT_GE(m.frontZMm - restZ, 5.0f) << static_cast<unsigned>(c);
    EXPECT_LE(m.frontZMm - restZ, 8.0f) << static_cast<unsigned>(c);
  }
}

TEST(Shapes, VowelLipOpeningsMatchFaceFacts) {
  // face-facts' lip opening (inner height) per vowel, mm.
  const std::map<char32_t, std::pair<float, float>> kOpening = {
      {U'a', {12.0f, 20.0f}}, {U'e', {8.0f, 12.0f}}, {U'i', {3.0f, 6.0f}}, {U'ı', {4.0f, 7.0f}},
      {U'o', {10.0f, 14.0f}}, {U'ö', {6.0f, 10.0f}}, {U'u', {3.0f, 6.0f}}, {U'ü', {3.0f, 6.0f}}};
  for (const auto& [c, range] : kOpening) {
    const float gap = letterMouth(c).gapMm;
    EXPECT_GE(gap, range.first) << static_cast<unsigned>(c);
    EXPECT_LE(gap, range.second) << static_cast<unsigned>(c);
  }
}

TEST(Shapes, FvTuckTheLowerLipUnderTheUpperTeeth) {
  // f and v: the lower lip goes back under the upper incisors (its front moves back by
  // several mm) and the upper lip lifts, so the incisors' edges rest on the lower lip.
  const Fixture& fx = fixture();
  auto midline = [&](const deform::Pose& p, const std::vector<std::uint32_t>& lip, bool lowest) {
    float front = -1e30f, y = lowest ? 1e30f : -1e30f;
    for (std::uint32_t v : lip) {
      if (std::abs(fx.face.skin.positions[v].x) > 3.0f) continue;
      front = std::max(front, p.skinPositions[v].z);
      y = lowest ? std::min(y, p.skinPositions[v].y) : std::max(y, p.skinPositions[v].y);
    }
    return std::pair<float, float>(front, y);
  };
  const anim::MouthShape& rest = fx.letters.shape(fx.letters.restShape());
  const deform::Pose r = fx.deformer->deform(anim::composeFrame(rest, rest, 1.0f, {}, fx.rig));
  for (char32_t c : {U'f', U'v'}) {
    const anim::MouthShape& s = fx.letters.shape(fx.letters.letter(c)->shape);
    const deform::Pose p = fx.deformer->deform(anim::composeFrame(s, s, 1.0f, {}, fx.rig));
    const auto [restLowerFront, restLowerTop] = midline(r, fx.lowerLip, false);
    const auto [lowerFront, lowerTop] = midline(p, fx.lowerLip, false);
    const auto [restUpperFront, restUpperBottom] = midline(r, fx.upperLip, true);
    const auto [upperFront, upperBottom] = midline(p, fx.upperLip, true);
    EXPECT_LT(lowerFront, restLowerFront - 4.0f) << "lower lip back";
    EXPECT_GT(lowerTop, restLowerTop - 2.0f) << "lower lip stays up at the teeth";
    EXPECT_GT(upperBottom, restUpperBottom + 1.5f) << "upper lip lifted";
    EXPECT_GT(upperFront, lowerFront + 4.0f) << "upper lip in front of the tucked lower lip";
  }
}

TEST(Shapes, SurpriseDropsTheJawButBmpStillClose) {
  // The frame rule's jaw (docs/anim.md, "The frame rule"): a surprised face opens its mouth
  // at rest and on free letters, and still closes the lips on b m p.
  const Fixture& fx = fixture();
  const anim::Expression* surprise = fx.expressions.find("SURPRISE");
  ASSERT_NE(surprise, nullptr);
  const std::vector<std::pair<std::string, double>> full = {{"SURPRISE", surprise->degrees}};
  const anim::ExpressionSum sum = anim::sumExpressions(fx.expressions, full, fx.rig);
  EXPECT_GT(sum.jawDeg, 8.0f);
  auto mouth = [&](const anim::MouthShape& s) {
    return measure(fx.deformer->deform(anim::composeFrame(s, s, 1.0f, sum, fx.rig)));
  };
  EXPECT_GT(mouth(fx.letters.shape(fx.letters.restShape())).gapMm, 10.0f);
  EXPECT_LT(mouth(fx.letters.shape(fx.letters.letter(U'm')->shape)).gapMm, kClosedGapMm);
}

TEST(Shapes, RaisedEyebrowsDoNotMoveTheMouth) {
  const Fixture& fx = fixture();
  const anim::Expression* brow = fx.expressions.find("EYEBROW");
  ASSERT_NE(brow, nullptr);
  const anim::ExpressionSum sum = anim::sumExpressions(fx.expressions, {{"EYEBROW", brow->degrees}}, fx.rig);
  for (char32_t c : {U'a', U'm', U'u'}) {
    const anim::MouthShape& s = fx.letters.shape(fx.letters.letter(c)->shape);
    const deform::Pose plain = fx.deformer->deform(anim::composeFrame(s, s, 1.0f, {}, fx.rig));
    const deform::Pose raised = fx.deformer->deform(anim::composeFrame(s, s, 1.0f, sum, fx.rig));
    float moved = 0.0f;
    for (std::uint32_t v : fx.mouth)
      moved = std::max(moved, glm::length(raised.skinPositions[v] - plain.skinPositions[v]));
    EXPECT_LT(moved, 1e-4f) << static_cast<unsigned>(c);
    // ... and they do move the brows.
    float browMoved = 0.0f;
    for (size_t v = 0; v < plain.skinPositions.size(); ++v)
      browMoved = std::max(browMoved, glm::length(raised.skinPositions[v] - plain.skinPositions[v]));
    EXPECT_GT(browMoved, 2.0f);
  }
}

TEST(Shapes, EveryBmpOfThePapersExampleShowsClosedLipsAtCommonFrameRates) {
  // The timeline holds a closure letter's shape for TimingModel::closureHoldSec (longer
  // than a frame at 24 fps), so every b m p has a frame with the lips shut, under the
  // example's smile too. Without the hold the b of "merhaba" fell between two 25 fps
  // frames and no frame showed it.
  const Fixture& fx = fixture();
  core::Diagnostics diags;
  const text::Script script =
      text::loadScript(core::sourceDir() / "examples" / "paper.txt", fx.expressions.catalogue(), diags);
  ASSERT_FALSE(diags.hasErrors());
  for (double fps : {24.0, 25.0, 30.0}) {
    const anim::SpeechTrack track = anim::buildSpeechTrack(script, fx.letters, fx.expressions, fx.rig, fps);
    std::map<std::string, float> closest;  // "letter line:column" -> smallest lip gap
    for (const anim::SpeechFrame& f : track.frames) {
      if (f.letter != "b" && f.letter != "m" && f.letter != "p") continue;
      const float gap = measure(fx.deformer->deform(f.state)).gapMm;
      const std::string key = f.letter + " " + f.source;
      closest[key] = closest.count(key) ? std::min(closest[key], gap) : gap;
    }
    EXPECT_EQ(closest.size(), 3u) << fps << " fps";  // m and b of merhaba, b of araban
    for (const auto& [key, gap] : closest) {
      EXPECT_LT(gap, kClosedGapMm) << key << " at " << fps << " fps";
      RecordProperty(fmt::format("gap_mm_{}fps_{}", fps, key), std::to_string(gap));
    }
  }
}

TEST(Shapes, NoVertexJumpsBetweenFramesOfAnyExample) {
  const Fixture& fx = fixture();
  std::vector<std::filesystem::path> texts;
  for (const auto& dir : {core::sourceDir() / "examples", core::sourceDir() / "examples" / "expressions"})
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".txt") texts.push_back(e.path());
  texts.push_back(core::sourceDir() / "tests" / "e2e" / "data" / "one_minute.txt");
  std::sort(texts.begin(), texts.end());
  ASSERT_GE(texts.size(), 12u);
  for (const auto& path : texts) {
    core::Diagnostics diags;
    const text::Script script = text::loadScript(path, fx.expressions.catalogue(), diags);
    ASSERT_FALSE(diags.hasErrors()) << path;
    const anim::SpeechTrack track = anim::buildSpeechTrack(script, fx.letters, fx.expressions, fx.rig, 25.0);
    ASSERT_GT(track.frames.size(), 20u);
    deform::Pose prev = fx.deformer->deform(track.frames[0].state);
    float worst = 0.0f;
    size_t worstFrame = 0, worstVertex = 0;
    for (size_t i = 1; i < track.frames.size(); ++i) {
      deform::Pose cur = fx.deformer->deform(track.frames[i].state);
      for (size_t v = 0; v < cur.skinPositions.size(); ++v) {
        const float d = glm::length(cur.skinPositions[v] - prev.skinPositions[v]);
        if (d > worst) std::tie(worst, worstFrame, worstVertex) = std::tuple{d, i + 1, v};
      }
      prev = std::move(cur);
    }
    const glm::vec3 at = fx.face.skin.positions[worstVertex];
    EXPECT_LE(worst, kMaxStepMm) << path.filename() << ": frame " << worstFrame << " ("
                                 << track.frames[worstFrame - 1].letter << "), vertex " << worstVertex << " at rest ("
                                 << at.x << ", " << at.y << ", " << at.z << ")";
    RecordProperty("max_vertex_step_mm_" + path.stem().string(), std::to_string(worst));
    std::printf("%s: largest vertex step %.2f mm (frame %zu, %s)\n", path.filename().c_str(), static_cast<double>(worst), worstFrame,
                track.frames[worstFrame - 1].letter.c_str());
  }
}

}  // namespace
}  // namespace faceanim
