#pragma once

#include <cmath>
#include <glm/vec3.hpp>

#include "render/scene.h"

namespace faceanim::render {

/// A camera ray: origin and unit direction.
struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
};

/// The angle a pixel of an image `height` pixels tall subtends at `camera` (radians, near the
/// image's centre): the pixel's width in millimetres at 1 mm from the camera.
float pixelAngle(const Camera& camera, int height);

/// Turns image positions into rays for a pinhole camera (Camera, vertical field of view).
class CameraRays {
 public:
  CameraRays(const Camera& camera, int width, int height);

  /// The ray through image position (px, py) in pixels: (0, 0) is the top-left corner of
  /// the image, (width, height) the bottom-right one; a pixel's centre is at +0.5.
  Ray ray(float px, float py) const {
    // Normalised device coordinates in [-1, 1], y up.
    const float x = 2.0f * px * invWidth_ - 1.0f;
    const float y = 1.0f - 2.0f * py * invHeight_;
    const glm::vec3 d = forward_ + x * right_ + y * up_;
    return {origin_, d * (1.0f / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z))};
  }

  /// The image position (pixels, as ray() takes them) that world point `p` projects
  /// to; false when `p` is not in front of the camera. The inverse of ray(): ray(px, py)
  /// passes through p.
  bool project(glm::vec3 p, float& px, float& py) const;

 private:
  glm::vec3 origin_{};
  glm::vec3 forward_{};
  glm::vec3 right_{};  ///< scaled by tan(fov/2)·aspect
  glm::vec3 up_{};     ///< scaled by tan(fov/2)
  float invWidth_ = 1.0f;
  float invHeight_ = 1.0f;
};

}  // namespace faceanim::render
