#include "render/camera.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace faceanim::render {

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

}  // namespace faceanim::render
