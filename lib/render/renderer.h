#pragma once

#include <memory>
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/image.h"
#include "deform/pose.h"
#include "face/face.h"
#include "render/camera.h"
#include "render/scene.h"

namespace faceanim::render {

using core::Image;  ///< the frame the renderer fills

/// What a ray hit, in world space.
struct Hit {
  float distance = 0.0f;
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};  ///< interpolated shading normal, unit, facing the ray
  glm::vec3 geometricNormal{0.0f};  ///< the triangle's normal, unit, facing the ray
  face::Material material = face::Material::kSkin;
  bool backFacing = false;  ///< the ray sees the side the vertex normals point away from
  float oil = 0.0f;    ///< skin: how much of the T-zone's oily gloss applies, 0..1
  float flush = 0.0f;  ///< skin: how much of the flush colour applies, 0..1
  float ao = 1.0f;     ///< ambient occlusion (scene.ambient.occlusionMm), 1 = open
};

/// Ray-traces a face with Embree 3. One Embree device serves the whole process (its
/// errors become core::InternalError). The skin is a triangle geometry whose vertex
/// buffer is replaced every frame; the upper teeth are static; the lower teeth and the
/// two eyes are instances of their own scenes, moved by Pose transforms.
///
/// Output is deterministic: the same face, pose and scene give the same bits whatever
/// scene.threads is (per-pixel sample seeds; tiles are independent).
class Renderer {
 public:
  /// Builds the Embree scene for `face` at its rest pose. `face` must outlive the
  /// renderer; the scene is copied.
  Renderer(const face::Face& face, const Scene& scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Moves the skin, the lower teeth and the eyes to `pose` (sizes must match the face:
  /// otherwise core::InternalError).
  void setPose(const deform::Pose& pose);

  /// Renders the current pose into `out` (resized to scene.width × scene.height).
  void render(Image& out);

  /// setPose(pose), then render into a new image.
  Image render(const deform::Pose& pose);

  const Scene& scene() const { return scene_; }
  /// Changes the image size, samples, lights or materials (not the face).
  void setScene(const Scene& scene);

  /// The closest surface along a ray from `origin` in unit direction `direction`,
  /// for tests and tools.
  std::optional<Hit> intersect(glm::vec3 origin, glm::vec3 direction) const;
  /// Whether anything lies between `from` and `to` (shadow rays), for tests and tools.
  bool occluded(glm::vec3 from, glm::vec3 to) const;

  struct Impl;

 private:
  Scene scene_;
  std::unique_ptr<Impl> impl_;
};

/// Linear-light shading of one surface point by one light, without visibility: the
/// diffuse part with Green's wrap lighting (GPU Gems 1, ch. 16: (N·L + w) / (1 + w),
/// the extra over Lambert tinted by wrapColour) on the albedo colour · (1 + flush ·
/// (flushColour − 1)), and two normalised Blinn-Phong lobes ((n + 8) / 8 · (N·H)^n · N·L,
/// n = 2/r² − 2 for roughness r): the broad sheen (specular, roughness) and the sharper
/// gloss (gloss → oilyGloss by `oil`, glossRoughness), sharing Schlick's Fresnel of
/// their summed F0. `irradiance` is the light's colour · intensity; `toLight` and
/// `toEye` are unit; `oil` and `flush` in 0..1 (see skinZones).
glm::vec3 shadeLight(const MaterialParams& m, glm::vec3 normal, glm::vec3 toLight, glm::vec3 toEye,
                     glm::vec3 irradiance, float oil = 0.0f, float flush = 0.0f);

/// Where on `face` a skin point `p` (rest pose) lies in the skin's zones, as (oil,
/// flush), each 0..1 with smooth edges: oil on the forehead and the nose (the "T-zone"),
/// flush on the cheeks, the nose tip and the ears. Measured in eye separations from the
/// point between the eyeball centres, so any face's proportions carry it.
glm::vec2 skinZones(const face::Face& face, glm::vec3 p);

}  // namespace faceanim::render
