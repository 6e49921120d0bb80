// The deformation on real faces: the bundled face (data/face) and Waters' classic face
// when its reference data are present. Every muscle alone at both ends of its clamp,
// the jaw across its range, and every mouth shape of the letter database combined with
// every expression of the expression database at full degree (the frame rule of
// anim/speech.h) must give finite positions, lip triangles that do not flip, and an
// upper lip that stays above the lower lip on the midline.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <glm/geometric.hpp>
#include <memory>
#include <string>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/speech.h"
#include "core/paths.h"
#include "deform/deform.h"
#include "face/face_io.h"
#include "face/waters.h"

namespace faceanim::deform {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string what;
  core::FaceState state;
};

/// What must hold for any pose of a face.
class PoseChecker {
 public:
  explicit PoseChecker(const face::Face& f) : face_(f), deformer_(f) {
    const auto& tris = f.skin.triangles;
    for (size_t t = 0; t < tris.size(); ++t) {
      if (f.skin.materials[t] != face::Material::kLips) continue;
      lipTriangles_.push_back(t);
      restNormals_.push_back(normal(f.skin.positions, tris[t]));
    }
    std::vector<bool> onLip(f.skin.positions.size(), false);
    for (size_t t : lipTriangles_)
      for (int k = 0; k < 3; ++k) onLip[tris[t][k]] = true;
    for (size_t v = 0; v < onLip.size(); ++v) {
      if (!onLip[v] || std::abs(f.skin.positions[v].x) > 1e-4f) continue;
      (f.jawWeights[v] < 0.5f ? upperMid_ : lowerMid_).push_back(v);
    }
  }

  bool hasLips() const { return !lipTriangles_.empty() && !upperMid_.empty() && !lowerMid_.empty(); }

  void check(const Case& c) const {
    SCOPED_TRACE(c.what);
    const Pose p = deformer_.deform(c.state);
    size_t bad = 0;
    for (const auto& v : p.skinPositions) bad += !(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    for (const auto& n : p.skinNormals) bad += !(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    EXPECT_EQ(bad, 0u) << "non-finite positions or normals";
    size_t flipped = 0;
    for (size_t i = 0; i < lipTriangles_.size(); ++i) {
      const glm::vec3 n = normal(p.skinPositions, face_.skin.triangles[lipTriangles_[i]]);
      flipped += !(glm::dot(n, restNormals_[i]) > 0.0f);
    }
    EXPECT_EQ(flipped, 0u) << "lip triangles flipped";
    if (upperMid_.empty() || lowerMid_.empty()) return;
    // The lowest point of the upper lip on the midline stays above the highest point
    // of the lower lip: lips may touch (b, m, p), not pass through each other.
    float upperMin = 1e30f, lowerMax = -1e30f;
    for (size_t v : upperMid_) upperMin = std::min(upperMin, p.skinPositions[v].y);
    for (size_t v : lowerMid_) lowerMax = std::max(lowerMax, p.skinPositions[v].y);
    const float tolerance = clampState(face_, c.state).jawDeg >= 5.0f ? 0.0f : 0.5f;
    EXPECT_GE(upperMin, lowerMax - tolerance) << "lips cross on the midline";
  }

 private:
  static glm::vec3 normal(const std::vector<glm::vec3>& p, const glm::uvec3& t) {
    return glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]);
  }
  const face::Face& face_;
  Deformer deformer_;
  std::vector<size_t> lipTriangles_;
  std::vector<glm::vec3> restNormals_;
  std::vector<size_t> upperMid_, lowerMid_;
};

std::vector<Case> singleMuscleCases(const face::Face& f) {
  std::vector<Case> cases;
  for (size_t m = 0; m < f.muscles.size(); ++m) {
    for (float c : {f.muscles[m].clampMin, f.muscles[m].clampMax}) {
      if (c == 0.0f) continue;
      for (float jaw : {0.0f, f.jaw.maxOpenDeg}) {
        Case k;
        k.what = fmt::format("{}={} jaw {}", f.muscles[m].name, c, jaw);
        k.state.contractions.assign(f.muscles.size(), 0.0f);
        k.state.contractions[m] = c;
        k.state.jawDeg = jaw;
        cases.push_back(std::move(k));
      }
    }
  }
  for (float jaw = 0.0f; jaw <= f.jaw.maxOpenDeg; jaw += 5.0f) {
    Case k;
    k.what = fmt::format("jaw {}", jaw);
    k.state.jawDeg = jaw;
    cases.push_back(std::move(k));
  }
  return cases;
}

anim::RigLimits rigOf(const face::Face& f) {
  anim::RigLimits rig;
  for (const face::Muscle& m : f.muscles) rig.muscles.push_back({m.name, m.clampMin, m.clampMax});
  rig.maxJawDeg = f.jaw.maxOpenDeg;
  return rig;
}

/// Every letter shape with no expression and with each expression at full degree.
std::vector<Case> databaseCases(const face::Face& f) {
  const anim::RigLimits rig = rigOf(f);
  const anim::LetterDatabase letters = anim::LetterDatabase::load(core::dataDir() / "letters.toml", rig);
  const anim::ExpressionDatabase exprs = anim::ExpressionDatabase::load(anim::ExpressionDatabase::defaultPath());
  std::vector<std::pair<std::string, std::vector<float>>> sums = {{"none", std::vector<float>(rig.muscles.size(), 0.0f)}};
  for (const anim::Expression& e : exprs.expressions()) {
    std::vector<float> sum(rig.muscles.size(), 0.0f);
    for (const auto& [name, c] : e.musclesAt(e.degrees)) {
      const int m = rig.find(name);
      if (m >= 0) sum[static_cast<size_t>(m)] += c;
    }
    sums.emplace_back(e.name, std::move(sum));
  }
  std::vector<Case> cases;
  for (const anim::MouthShape& s : letters.shapes()) {
    for (const auto& [name, sum] : sums) {
      Case k;
      k.what = fmt::format("shape {} + {}", s.name, name);
      k.state.contractions = anim::combineShape(s, sum, rig);
      k.state.jawDeg = s.jawDeg;
      cases.push_back(std::move(k));
    }
  }
  return cases;
}

const face::Face* defaultFace() {
  static const std::unique_ptr<face::Face> f = []() -> std::unique_ptr<face::Face> {
    if (!fs::exists(face::defaultFacePath())) return nullptr;
    return std::make_unique<face::Face>(face::loadFace(face::defaultFacePath()));
  }();
  return f.get();
}

const face::Face* watersFace() {
  static const std::unique_ptr<face::Face> f = []() -> std::unique_ptr<face::Face> {
    const char* env = std::getenv("FACEANIM_WATERS_DIR");
    const fs::path dir = env != nullptr ? fs::path(env) : core::sourceDir() / ".." / "shared" / "reference" / "waters-geoface";
    if (!fs::exists(dir / "faceline.dat")) return nullptr;
    return std::make_unique<face::Face>(face::loadWatersFace(dir));
  }();
  return f.get();
}

TEST(DefaultFaceDeform, EveryMuscleAndTheJawStayClean) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const PoseChecker checker(*f);
  EXPECT_TRUE(checker.hasLips());
  for (const Case& c : singleMuscleCases(*f)) checker.check(c);
}

TEST(DefaultFaceDeform, EveryLetterShapeWithEveryExpressionStaysClean) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const PoseChecker checker(*f);
  for (const Case& c : databaseCases(*f)) checker.check(c);
}

TEST(DefaultFaceDeform, PairedMusclesAreMirrorSymmetric) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  const Deformer d(*f);
  for (size_t m = 0; m < f->muscles.size(); ++m) {
    const int mirror = f->muscles[m].mirror;
    if (mirror < 0) continue;
    core::FaceState a, b;
    a.contractions.assign(f->muscles.size(), 0.0f);
    b.contractions = a.contractions;
    a.contractions[m] = f->muscles[m].clampMax;
    b.contractions[static_cast<size_t>(mirror)] = f->muscles[m].clampMax;
    const Pose pa = d.deform(a), pb = d.deform(b);
    float worst = 0.0f;
    for (size_t v = 0; v < f->skin.positions.size(); ++v) {
      const size_t w = f->mirrorOf[v];
      const glm::vec3 da = pa.skinPositions[v] - f->skin.positions[v];
      const glm::vec3 db = pb.skinPositions[w] - f->skin.positions[w];
      worst = std::max(worst, glm::length(da - glm::vec3(-db.x, db.y, db.z)));
    }
    EXPECT_LT(worst, 1e-3f) << f->muscles[m].name;
  }
}

TEST(DefaultFaceDeform, JawOpensTheMouthAndLeavesTheForehead) {
  const face::Face* f = defaultFace();
  if (f == nullptr) GTEST_SKIP() << "no default face at " << face::defaultFacePath();
  core::FaceState s;
  s.jawDeg = 20.0f;
  const Pose p = deform(*f, s);
  // The chin (the front-most fully jaw-weighted vertex on the midline) drops; the top
  // of the head stays.
  size_t chin = 0, top = 0;
  bool haveChin = false;
  for (size_t v = 0; v < f->skin.positions.size(); ++v) {
    const glm::vec3& q = f->skin.positions[v];
    if (q.y > f->skin.positions[top].y) top = v;
    if (f->jawWeights[v] == 1.0f && std::abs(q.x) < 1e-4f &&
        (!haveChin || q.z > f->skin.positions[chin].z)) {
      chin = v;
      haveChin = true;
    }
  }
  ASSERT_TRUE(haveChin);
  EXPECT_LT(p.skinPositions[chin].y, f->skin.positions[chin].y - 5.0f);
  EXPECT_EQ(p.skinPositions[top], f->skin.positions[top]);
}

TEST(WatersFaceDeform, EveryMuscleAndTheJawStayClean) {
  const face::Face* f = watersFace();
  if (f == nullptr) GTEST_SKIP() << "Waters' data not present";
  const PoseChecker checker(*f);
  for (const Case& c : singleMuscleCases(*f)) checker.check(c);
}

TEST(WatersFaceDeform, ZygomaticMajorPullsTheMouthCornerUpAndOut) {
  const face::Face* f = watersFace();
  if (f == nullptr) GTEST_SKIP() << "Waters' data not present";
  const int m = f->findMuscle("zygomatic_major_r");
  ASSERT_GE(m, 0);
  // The vertex nearest the insertion (the right mouth corner).
  const glm::vec3 v2 = f->muscles[static_cast<size_t>(m)].v2;
  size_t corner = 0;
  for (size_t v = 0; v < f->skin.positions.size(); ++v)
    if (glm::distance(f->skin.positions[v], v2) < glm::distance(f->skin.positions[corner], v2)) corner = v;
  core::FaceState s;
  s.contractions.assign(f->muscles.size(), 0.0f);
  s.contractions[static_cast<size_t>(m)] = 1.0f;
  const glm::vec3 d = deform(*f, s).skinPositions[corner] - f->skin.positions[corner];
  EXPECT_GT(d.y, 1.0f);   // up
  EXPECT_LT(d.x, -0.5f);  // out, towards the face's right cheekbone
}

TEST(WatersFaceDeform, JawDropsTheChinNotTheUpperLip) {
  const face::Face* f = watersFace();
  if (f == nullptr) GTEST_SKIP() << "Waters' data not present";
  core::FaceState s;
  s.jawDeg = 15.0f;
  const Pose p = deform(*f, s);
  // His vertex 1 is the lower lip on the midline, 78 the upper lip above it.
  EXPECT_LT(p.skinPositions[0].y, f->skin.positions[0].y - 5.0f);
  EXPECT_EQ(p.skinPositions[77], f->skin.positions[77]);
}

}  // namespace
}  // namespace faceanim::deform
