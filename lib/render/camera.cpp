#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace faceanim::render {

float pixelAngle(const Camera& camera, int height) {
  return 2.0f * std::tan(0.5f * glm::radians(camera.fovDeg)) / static_cast<float>(std::max(1, height));
}

CameraRays::CameraRays(const Camera& camera, int width, int height)
    : origin_(camera.position),
      invWidth_(1.0f / static_cast<float>(width)),
      invHeight_(1.0f / static_cast<float>(height)) {
  forward_ = glm::normalize(camera.target - camera.position);
  const glm::vec3 right = glm::normalize(glm::cross(forward_, camera.up));
  const glm::vec3 up = glm::cross(right, forward_);
  const float tanHalf = std::tan(glm::radians(camera.fovDeg) * 0.5f);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  right_ = right * (tanHalf * aspect);
  up_ = up * tanHalf;
}

bool CameraRays::project(glm::vec3 p, float& px, float& py) const {
  // p − origin = s·(forward + x·right + y·up) with right, up and forward orthogonal.
  const glm::vec3 d = p - origin_;
  const float depth = glm::dot(d, forward_);
  if (depth <= 0.0f) return false;
  const float x = glm::dot(d, right_) / (depth * glm::dot(right_, right_));
  const float y = glm::dot(d, up_) / (depth * glm::dot(up_, up_));
  px = 0.5f * (x + 1.0f) / invWidth_;
  py = 0.5f * (1.0f - y) / invHeight_;
  return true;
}

}  // namespace faceanim::render
