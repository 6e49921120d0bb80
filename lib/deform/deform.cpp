#include "deform/deform.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

#include "core/error.h"
#include "deform/normals.h"

namespace faceanim::deform {

namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

/// How far the lids stay off the eyeball's surface, mm (the default face's margin sits
/// 0.35 mm off it).
constexpr float kLidClearanceMm = 0.25f;

float finiteOr0(float v) { return std::isfinite(v) ? v : 0.0f; }

/// Rodrigues' rotation of `p` about the line through `origin` along the unit vector
/// `axis` by `angleRad`.
glm::vec3 rotateAbout(const glm::vec3& p, const glm::vec3& origin, const glm::vec3& axis,
                      float angleRad) {
  const glm::vec3 v = p - origin;
  const float c = std::cos(angleRad);
  const float s = std::sin(angleRad);
  return origin + v * c + glm::cross(axis, v) * s + axis * (glm::dot(axis, v) * (1.0f - c));
}

glm::vec3 jawAxis(const face::Jaw& jaw) {
  const glm::vec3 a = jaw.jointLeft - jaw.jointRight;
  const float len = glm::length(a);
  // A face loader rejects coincident joints; fall back to +x rather than NaN.
  return len > 0.0f ? a / len : glm::vec3(1.0f, 0.0f, 0.0f);
}

}  // namespace

glm::mat4 jawTransform(const face::Jaw& jaw, float jawDeg) {
  // Turning about +x (right joint → left joint) by a positive angle takes a point in
  // front of and below the joints down and back: the mouth opens.
  const glm::mat4 toJoint = glm::translate(glm::mat4(1.0f), jaw.jointRight);
  const glm::mat4 rot = glm::rotate(glm::mat4(1.0f), jawDeg * kDegToRad, jawAxis(jaw));
  return toJoint * rot * glm::translate(glm::mat4(1.0f), -jaw.jointRight);
}

glm::mat4 headTransform(const face::Head& head, glm::vec3 headDeg) {
  const glm::mat4 yaw = glm::rotate(glm::mat4(1.0f), headDeg.x * kDegToRad, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::mat4 pitch = glm::rotate(glm::mat4(1.0f), -headDeg.y * kDegToRad, glm::vec3(1.0f, 0.0f, 0.0f));
  const glm::mat4 roll = glm::rotate(glm::mat4(1.0f), -headDeg.z * kDegToRad, glm::vec3(0.0f, 0.0f, 1.0f));
  return glm::translate(glm::mat4(1.0f), head.pivot) * yaw * pitch * roll *
         glm::translate(glm::mat4(1.0f), -head.pivot);
}

glm::mat4 eyeTransform(const face::Eye& eye, glm::vec2 gazeDeg) {
  // Yaw about +y turns +z towards +x (the viewer's right); pitch up turns +z towards
  // +y, which is a rotation about +x by −pitch. Yaw after pitch: no roll.
  const glm::mat4 yaw =
      glm::rotate(glm::mat4(1.0f), gazeDeg.x * kDegToRad, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::mat4 pitch =
      glm::rotate(glm::mat4(1.0f), -gazeDeg.y * kDegToRad, glm::vec3(1.0f, 0.0f, 0.0f));
  return glm::translate(glm::mat4(1.0f), eye.centre) * yaw * pitch;
}

core::FaceState clampState(const face::Face& face, const core::FaceState& state) {
  if (state.contractions.size() > face.muscles.size()) {
    throw core::InternalError(fmt::format(
        "face state has {} muscle contractions but face '{}' has {} muscles",
        state.contractions.size(), face.name, face.muscles.size()));
  }
  core::FaceState out;
  out.contractions.assign(face.muscles.size(), 0.0f);
  for (size_t i = 0; i < state.contractions.size(); ++i)
    out.contractions[i] = clampContraction(face.muscles[i], state.contractions[i]);
  out.jawDeg = std::clamp(finiteOr0(state.jawDeg), 0.0f, std::max(face.jaw.maxOpenDeg, 0.0f));
  out.gazeDeg.x = std::clamp(finiteOr0(state.gazeDeg.x), -kMaxGazeYawDeg, kMaxGazeYawDeg);
  out.gazeDeg.y = std::clamp(finiteOr0(state.gazeDeg.y), -kMaxGazePitchDeg, kMaxGazePitchDeg);
  for (int a = 0; a < 3; ++a) out.headDeg[a] = std::clamp(finiteOr0(state.headDeg[a]), -kMaxHeadDeg, kMaxHeadDeg);
  for (size_t e = 0; e < 2; ++e) {
    out.lids[e].upper = std::clamp(finiteOr0(state.lids[e].upper), -1.0f, 1.0f);
    out.lids[e].lower = std::clamp(finiteOr0(state.lids[e].lower), -1.0f, 1.0f);
  }
  out.tongue.tip = std::clamp(finiteOr0(state.tongue.tip), 0.0f, 1.0f);
  out.tongue.back = std::clamp(finiteOr0(state.tongue.back), 0.0f, 1.0f);
  out.lipSeal = std::clamp(finiteOr0(state.lipSeal), 0.0f, 1.0f);
  return out;
}

LidAngles lidAngles(const face::Face& face, const core::FaceState& clamped, int eye) {
  const face::Lids& rig = face.lids;
  if (!rig.present()) return {};
  const core::FaceState::Lids& lid = clamped.lids[static_cast<size_t>(eye)];
  const float pitch = clamped.gazeDeg.y;
  LidAngles a;
  // The lower lid, then where the upper lid rests for this gaze; the lower lid never
  // rises past that.
  a.lowerDeg = (lid.lower < 0.0f ? lid.lower * rig.lowerDropDeg : lid.lower * rig.lowerRaiseDeg) +
               rig.followGazeLower * pitch;
  const float upperRest = rig.followGazeUpper * pitch;
  a.lowerDeg = std::min(a.lowerDeg, upperRest + rig.closeDeg);
  // The opening left between the two in the middle of the eye; the upper lid shuts
  // onto the lower one from there whatever the gaze, or rises.
  const float opening = rig.closeDeg + upperRest - a.lowerDeg;
  a.upperDeg = lid.upper < 0.0f ? upperRest + lid.upper * opening : upperRest + lid.upper * rig.upperRaiseDeg;
  return a;
}

Deformer::Deformer(const face::Face& rest, const DeformOptions& opts) : rest_(rest) {
  const auto& positions = rest.skin.positions;
  const size_t n = positions.size();
  // The head's weights: none means the whole face turns rigidly.
  for (size_t v = 0; v < n; ++v) {
    const float w = rest.headWeights.empty() ? 1.0f
                    : v < rest.headWeights.size() ? std::clamp(finiteOr0(rest.headWeights[v]), 0.0f, 1.0f)
                                                  : 0.0f;
    if (w >= 1.0f)
      headRigid_.push_back(static_cast<std::uint32_t>(v));
    else if (w > 0.0f)
      headPartial_.push_back({static_cast<std::uint32_t>(v), w});
  }
  muscles_.resize(rest.muscles.size());
  for (size_t m = 0; m < rest.muscles.size(); ++m) {
    const face::Muscle& muscle = rest.muscles[m];
    MuscleInfluence& inf = muscles_[m];
    for (size_t v = 0; v < n; ++v) {
      const face::VertexTag tag =
          v < rest.vertexTags.size() ? rest.vertexTags[v] : face::VertexTag::kNone;
      if (!face::moves(muscle.tag, tag)) continue;  // Table 1
      const glm::vec3 d = unitMuscleDisplacement(muscle, positions[v], opts.angular);
      if (d.x == 0.0f && d.y == 0.0f && d.z == 0.0f) continue;
      inf.vertices.push_back(static_cast<std::uint32_t>(v));
      inf.unitDisplacements.push_back(d);
    }
  }
  addFolds(rest);
  for (const face::Wrinkle& w : rest.wrinkles) {
    std::vector<DriverIndex> drivers;
    for (const face::Driver& d : w.drivers)
      if (const int m = rest.findMuscle(d.muscle); m >= 0) drivers.push_back({static_cast<std::uint32_t>(m), d.weight});
    wrinkleDrivers_.push_back(std::move(drivers));
  }
  for (size_t v = 0; v < n; ++v) {
    const face::VertexTag tag =
        v < rest.vertexTags.size() ? rest.vertexTags[v] : face::VertexTag::kNone;
    if (!face::moves(face::MotionTag::kJawRot, tag)) continue;  // Table 1
    const float w = v < rest.jawWeights.size() ? finiteOr0(rest.jawWeights[v]) : 0.0f;
    if (w <= 0.0f) continue;
    const float seal = v < rest.lipSealWeights.size() ? std::clamp(finiteOr0(rest.lipSealWeights[v]), 0.0f, 1.0f) : 0.0f;
    jawVertices_.push_back({static_cast<std::uint32_t>(v), std::min(w, 1.0f), seal});
  }
  if (rest.tongue.present) {
    for (size_t v = 0; v < n; ++v) {
      const float wt = v < rest.tongueTipWeights.size() ? std::clamp(finiteOr0(rest.tongueTipWeights[v]), 0.0f, 1.0f) : 0.0f;
      const float wb = v < rest.tongueBackWeights.size() ? std::clamp(finiteOr0(rest.tongueBackWeights[v]), 0.0f, 1.0f) : 0.0f;
      if (wt == 0.0f && wb == 0.0f) continue;
      tongueVertices_.push_back({static_cast<std::uint32_t>(v), wt, wb});
    }
  }
  if (rest.lids.present()) {
    for (size_t v = 0; v < n; ++v) {
      const float wu = v < rest.upperLidWeights.size() ? std::clamp(finiteOr0(rest.upperLidWeights[v]), 0.0f, 1.0f) : 0.0f;
      const float wl = v < rest.lowerLidWeights.size() ? std::clamp(finiteOr0(rest.lowerLidWeights[v]), 0.0f, 1.0f) : 0.0f;
      if (wu == 0.0f && wl == 0.0f) continue;
      lidVertices_.push_back({static_cast<std::uint32_t>(v), static_cast<std::uint8_t>(positions[v].x < 0.0f ? 0 : 1), wu, wl});
    }
  }
}

void Deformer::addFolds(const face::Face& rest) {
  if (rest.folds.empty()) return;
  const auto& positions = rest.skin.positions;
  std::vector<glm::vec3> normals;
  computeVertexNormals(positions, rest.skin.triangles, normals);
  // Folds are the skin's: the lips (whose corners the same muscles pull) keep out of them.
  std::vector<bool> lips(positions.size(), false);
  for (size_t t = 0; t < rest.skin.triangles.size(); ++t)
    if (t < rest.skin.materials.size() && rest.skin.materials[t] == face::Material::kLips)
      for (int k = 0; k < 3; ++k) lips[rest.skin.triangles[t][k]] = true;
  for (const face::Fold& fold : rest.folds) {
    const glm::vec3 seg = fold.to - fold.from;
    const float segLen2 = glm::dot(seg, seg);
    for (const face::Driver& d : fold.drivers) {
      const int m = rest.findMuscle(d.muscle);
      if (m < 0) continue;  // the loader refuses unknown drivers
      const face::Muscle& muscle = rest.muscles[static_cast<size_t>(m)];
      MuscleInfluence& inf = muscles_[static_cast<size_t>(m)];
      for (size_t v = 0; v < positions.size(); ++v) {
        const face::VertexTag tag = v < rest.vertexTags.size() ? rest.vertexTags[v] : face::VertexTag::kNone;
        if (!face::moves(muscle.tag, tag) || lips[v]) continue;  // Table 1, as for the muscle itself
        const float t = segLen2 > 0.0f ? std::clamp(glm::dot(positions[v] - fold.from, seg) / segLen2, 0.0f, 1.0f) : 0.0f;
        const float dist = glm::length(positions[v] - (fold.from + t * seg));
        if (dist >= fold.radiusMm) continue;
        const float u = dist / fold.radiusMm;
        const float bump = (1.0f - u * u) * (1.0f - u * u);  // b(t) = (1 − t²)²
        inf.vertices.push_back(static_cast<std::uint32_t>(v));
        inf.unitDisplacements.push_back(d.weight * fold.depthMm * bump * normals[v]);
      }
    }
  }
}

Pose Deformer::deform(const core::FaceState& state) const {
  Pose pose;
  deform(state, pose);
  return pose;
}

void Deformer::deform(const core::FaceState& rawState, Pose& out) const {
  const core::FaceState state = clampState(rest_, rawState);
  out.skinPositions.assign(rest_.skin.positions.begin(), rest_.skin.positions.end());

  // 1. Muscles on the rest pose, summed: P' = P + Σ c·k·a·r·(P→V1)/|P→V1|.
  for (size_t m = 0; m < muscles_.size(); ++m) {
    const float c = state.contractions[m];
    if (c == 0.0f) continue;
    const MuscleInfluence& inf = muscles_[m];
    for (size_t i = 0; i < inf.vertices.size(); ++i)
      out.skinPositions[inf.vertices[i]] += c * inf.unitDisplacements[i];
  }

  // 2. Lids: about their axis through the eye centre (face::Lids); a positive angle
  //    lifts the lid, which is a turn about the axis by minus that angle.
  if (!lidVertices_.empty()) {
    const std::array<LidAngles, 2> lids{lidAngles(rest_, state, 0), lidAngles(rest_, state, 1)};
    const glm::vec3 ar = glm::normalize(rest_.lids.axisRight);
    const std::array<glm::vec3, 2> axes{ar, glm::vec3(ar.x, -ar.y, -ar.z)};
    for (const LidVertex& lv : lidVertices_) {
      const LidAngles& a = lids[lv.eye];
      const face::Eye& eye = rest_.eyes[lv.eye];
      const float deg = lv.upperWeight * a.upperDeg + lv.lowerWeight * a.lowerDeg;
      glm::vec3& p = out.skinPositions[lv.vertex];
      if (deg != 0.0f) p = rotateAbout(p, eye.centre, axes[lv.eye], -deg * kDegToRad);
      // A muscle that moves the lid region (orbicularis oculi lifting the cheek and the
      // lower lid) could push it into the eye: the lid stays outside the eyeball.
      const glm::vec3 d = p - eye.centre;
      const float r = glm::length(d);
      const float minR = eye.radiusMm + kLidClearanceMm;
      if (r < minR && r > 0.0f) p = eye.centre + d * (minR / r);
    }
  }

  // 3. Jaw: each vertex turns by its weight's share of the angle (paper section 4.3).
  const face::Jaw& jaw = rest_.jaw;
  const float jawRad = state.jawDeg * kDegToRad;
  if (jawRad != 0.0f) {
    const glm::vec3 axis = jawAxis(jaw);
    for (const JawVertex& jv : jawVertices_) {
      glm::vec3& p = out.skinPositions[jv.vertex];
      p = rotateAbout(p, jaw.jointRight, axis, jv.weight * (1.0f - state.lipSeal * jv.sealWeight) * jawRad);
    }
  }
  out.lowerTeeth = jawTransform(jaw, state.jawDeg);

  // 3b. Tongue: its tip and back towards their targets, from where the jaw put them.
  if (!tongueVertices_.empty() && (state.tongue.tip > 0.0f || state.tongue.back > 0.0f)) {
    const face::Tongue& g = rest_.tongue;
    const glm::vec3 axis = jawAxis(jaw);
    const glm::vec3 tipMove = state.tongue.tip * (g.ridge - rotateAbout(g.tipAnchor, jaw.jointRight, axis, jawRad));
    const glm::vec3 backMove = state.tongue.back * (g.palate - rotateAbout(g.backAnchor, jaw.jointRight, axis, jawRad));
    for (const TongueVertex& tv : tongueVertices_)
      out.skinPositions[tv.vertex] += tv.tipWeight * tipMove + tv.backWeight * backMove;
  }

  // 4. Head: the rigid part by one matrix, the neck by its weights' share of the turn.
  const bool headTurns = state.headDeg != glm::vec3(0.0f);
  out.head = headTurns ? headTransform(rest_.head, state.headDeg) : glm::mat4(1.0f);
  if (headTurns) {
    for (std::uint32_t v : headRigid_) {
      glm::vec3& p = out.skinPositions[v];
      p = glm::vec3(out.head * glm::vec4(p, 1.0f));
    }
    for (const HeadVertex& hv : headPartial_) {
      glm::vec3& p = out.skinPositions[hv.vertex];
      p = glm::vec3(headTransform(rest_.head, hv.weight * state.headDeg) * glm::vec4(p, 1.0f));
    }
    out.lowerTeeth = out.head * out.lowerTeeth;
  }

  // 5. Eyes turn together, within the head.
  for (size_t e = 0; e < 2; ++e) {
    out.eyes[e] = eyeTransform(rest_.eyes[e], state.gazeDeg);
    if (headTurns) out.eyes[e] = out.head * out.eyes[e];
  }

  // 6. Normals of the deformed skin; the wrinkles' strengths.
  computeVertexNormals(out.skinPositions, rest_.skin.triangles, out.skinNormals);
  out.wrinkles.assign(wrinkleDrivers_.size(), 0.0f);
  for (size_t w = 0; w < wrinkleDrivers_.size(); ++w) {
    float drive = 0.0f;
    for (const DriverIndex& d : wrinkleDrivers_[w]) drive += d.weight * state.contractions[d.muscle];
    out.wrinkles[w] = std::clamp(drive, 0.0f, 1.0f);
  }
}

Pose deform(const face::Face& rest, const core::FaceState& state, const DeformOptions& opts) {
  return Deformer(rest, opts).deform(state);
}

}  // namespace faceanim::deform
