#pragma once

#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>

#include "core/image.h"
#include "deform/pose.h"
#include "face/face.h"
#include "render/camera.h"
#include "render/hit.h"
#include "render/scene.h"

namespace faceanim::render {

using core::Image;  ///< the frame the renderer fills

/// Ray-traces a face with Embree 3. One Embree device serves the whole process (its
/// errors become core::InternalError). The skin is a triangle geometry whose vertex
/// buffer is replaced every frame; the upper teeth are static; the lower teeth and the
/// two eyes are instances of their own scenes, moved by Pose transforms.
///
/// Output is deterministic: the same face, pose and scene give the same bits whatever
/// scene.threads is (per-pixel sample seeds; tiles are independent).
///
/// The pieces, one file each: device.h (the Embree device), geometry.h (the face's
/// Embree scene and its hits), vertex_attributes.h (what the face gives each vertex
/// for shading), occlusion.h (per-vertex ambient occlusion), sampling.h (sample
/// patterns), lights.h (light sampling), brdf.h (the shading model), integrator.h
/// (direct lighting and shadow rays), tiles.h (the tile loop and the box filter).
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

  /// The same, asking `cancelled` before each tile (from the render threads, so it must
  /// be thread-safe, e.g. read an atomic flag): once it returns true the remaining tiles
  /// are skipped and render returns false, leaving `out` incomplete. True when every
  /// tile was rendered, with the same bits as render(out).
  bool render(Image& out, const std::function<bool()>& cancelled);

  /// The share of the last frame's pixels that kept one sample ([image] adaptive), 0
  /// when it was not rendered adaptively.
  double oneSampleShare() const;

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

}  // namespace faceanim::render
