#pragma once

#include <glm/vec3.hpp>

#include "render/scene.h"

namespace faceanim::render {

/// A camera ray: origin and unit direction.
struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
};

/// Turns image positions into rays for a pinhole camera (Camera, vertical field of view).
class CameraRays {
 public:
  CameraRays(const Camera& camera, int width, int height);

  /// The ray through image position (px, py) in pixels: (0, 0) is the top-left corner of
  /// the image, (width, height) the bottom-right one; a pixel's centre is at +0.5.
  Ray ray(float px, float py) const;

 private:
  glm::vec3 origin_{};
  glm::vec3 forward_{};
  glm::vec3 right_{};  ///< scaled by tan(fov/2)·aspect
  glm::vec3 up_{};     ///< scaled by tan(fov/2)
  float invWidth_ = 1.0f;
  float invHeight_ = 1.0f;
};

}  // namespace faceanim::render
