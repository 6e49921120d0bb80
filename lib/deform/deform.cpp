#include "deform/deform.h"

#include <algorithm>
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
  return out;
}

Deformer::Deformer(const face::Face& rest, const DeformOptions& opts) : rest_(rest) {
  const auto& positions = rest.skin.positions;
  const size_t n = positions.size();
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
  for (size_t v = 0; v < n; ++v) {
    const face::VertexTag tag =
        v < rest.vertexTags.size() ? rest.vertexTags[v] : face::VertexTag::kNone;
    if (!face::moves(face::MotionTag::kJawRot, tag)) continue;  // Table 1
    const float w = v < rest.jawWeights.size() ? finiteOr0(rest.jawWeights[v]) : 0.0f;
    if (w <= 0.0f) continue;
    jawVertices_.push_back({static_cast<std::uint32_t>(v), std::min(w, 1.0f)});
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

  // 2. Jaw: each vertex turns by its weight's share of the angle (paper section 4.3).
  const face::Jaw& jaw = rest_.jaw;
  const float jawRad = state.jawDeg * kDegToRad;
  if (jawRad != 0.0f) {
    const glm::vec3 axis = jawAxis(jaw);
    for (const JawVertex& jv : jawVertices_) {
      glm::vec3& p = out.skinPositions[jv.vertex];
      p = rotateAbout(p, jaw.jointRight, axis, jv.weight * jawRad);
    }
  }
  out.lowerTeeth = jawTransform(jaw, state.jawDeg);

  // 3. Eyes turn together; the upper teeth never move.
  for (size_t e = 0; e < 2; ++e) out.eyes[e] = eyeTransform(rest_.eyes[e], state.gazeDeg);

  // 4. Normals of the deformed skin.
  computeVertexNormals(out.skinPositions, rest_.skin.triangles, out.skinNormals);
}

Pose deform(const face::Face& rest, const core::FaceState& state, const DeformOptions& opts) {
  return Deformer(rest, opts).deform(state);
}

}  // namespace faceanim::deform
