#include "render/renderer.h"

#include <tbb/task_arena.h>

#include <glm/geometric.hpp>
#include <limits>

#include "deform/normals.h"
#include "render/camera.h"
#include "render/device.h"
#include "render/geometry.h"
#include "render/hair.h"
#include "render/integrator.h"
#include "render/occlusion.h"
#include "render/sampling.h"
#include "render/tiles.h"

namespace faceanim::render {

struct Renderer::Impl {
  const face::Face& face;
  std::unique_ptr<tbb::task_arena> arena;
  int arenaThreads = -1;
  std::unique_ptr<FaceGeometry> geometry;
  AmbientOcclusion occlusion;
  SamplePatterns patterns;
  SamplePatterns centrePatterns;  ///< adaptive sampling's first pass: one sample
  TileRenderer tiles;
  int subdivisionLevels = 0;  ///< the geometry's skin subdivision
  deform::Pose pose;          ///< the current pose, for a geometry rebuilt by setScene
  deform::Pose rest;          ///< the face's rest pose, which the occlusion starts from

  explicit Impl(const face::Face& f) : face(f), rest(deform::restPose(f)) {}

  /// (Re)builds the Embree scene at the current pose; in the arena that traces it.
  void build(int levels, bool fibres) {
    geometry.reset();
    geometry = std::make_unique<FaceGeometry>(face, levels, fibres);
    subdivisionLevels = levels;
    geometry->setPose(pose);
    occlusion.invalidateRest();
    geometry->commit();
  }

  /// The task arena of `threads` threads (0 = all cores) that builds and traces.
  tbb::task_arena& arenaFor(int threads) {
    if (!arena || arenaThreads != threads) {
      // Copied first: task_arena::automatic has no out-of-line definition to bind to.
      const int automatic = tbb::task_arena::automatic;
      arena = std::make_unique<tbb::task_arena>(threads > 0 ? threads : automatic);
      arenaThreads = threads;
    }
    return *arena;
  }

  void setPose(const deform::Pose& p) {
    geometry->setPose(p);
    pose = p;
    occlusion.invalidate();
  }
};

namespace {

/// The lashes' least root radius per millimetre from the camera (hair.h).
float lashRadiusPerMm(const Scene& s) {
  return kLashMinPixelRadius * pixelAngle(s.camera, s.height);
}

/// Gives `g` the scene's lash footprint; commits when that changed the fibres.
void setLashFootprint(FaceGeometry& g, const Scene& s) {
  if (g.setLashFootprint(s.camera.position, lashRadiusPerMm(s))) g.commit();
}

}  // namespace

Renderer::Renderer(const face::Face& face, const Scene& scene)
    : scene_(scene), impl_(std::make_unique<Impl>(face)) {
  impl_->pose = impl_->rest;
  impl_->arenaFor(scene_.threads).execute([&] {
    impl_->build(scene_.skin.subdivisionLevels, scene_.fibres.enabled);
    setLashFootprint(*impl_->geometry, scene_);
  });
}

Renderer::~Renderer() = default;

void Renderer::setScene(const Scene& scene) {
  scene_ = scene;
  if (scene_.skin.subdivisionLevels != impl_->subdivisionLevels) {
    impl_->arenaFor(scene_.threads).execute([&] { impl_->build(scene_.skin.subdivisionLevels, scene_.fibres.enabled); });
  } else if (impl_->geometry->fibresEnabled() != scene_.fibres.enabled) {
    impl_->arenaFor(scene_.threads).execute([&] {
      impl_->geometry->setFibresEnabled(scene_.fibres.enabled);
      impl_->geometry->commit();
    });
    impl_->occlusion.invalidateRest();
  }
  impl_->arenaFor(scene_.threads).execute([&] { setLashFootprint(*impl_->geometry, scene_); });
}

void Renderer::setPose(const deform::Pose& pose) {
  impl_->setPose(pose);
  impl_->arenaFor(scene_.threads).execute([&] { impl_->geometry->commit(); });
}

void Renderer::render(Image& out) {
  render(out, {});
}

bool Renderer::render(Image& out, const std::function<bool()>& cancelled) {
  if (out.width != scene_.width || out.height != scene_.height) {
    out.resize(scene_.width, scene_.height);
  }
  impl_->patterns.prepare(scene_.spp);
  const Integrator integrator(scene_, *impl_->geometry, impl_->patterns);
  // Adaptive: one centred sample per pixel first, the full pattern where needed.
  const bool adaptive = scene_.adaptive && scene_.spp > 1;
  if (adaptive) impl_->centrePatterns.prepare(1);
  std::optional<Integrator> centre;
  if (adaptive) centre.emplace(scene_, *impl_->geometry, impl_->centrePatterns, true);
  bool complete = false;
  impl_->arenaFor(scene_.threads).execute([&] {
    impl_->occlusion.update(*impl_->geometry, impl_->patterns, scene_.ambient.occlusionMm,
                            impl_->rest, impl_->pose);
    complete = impl_->tiles.render(scene_, impl_->patterns, integrator, out, cancelled,
                                   centre ? &*centre : nullptr, impl_->geometry.get());
  });
  Device::get().check("tracing rays");
  return complete;
}

double Renderer::oneSampleShare() const {
  const double pixels = static_cast<double>(scene_.width) * static_cast<double>(scene_.height);
  return pixels > 0.0 ? static_cast<double>(impl_->tiles.oneSamplePixels()) / pixels : 0.0;
}

Image Renderer::render(const deform::Pose& pose) {
  setPose(pose);
  Image img;
  render(img);
  return img;
}

std::optional<Hit> Renderer::intersect(glm::vec3 origin, glm::vec3 direction) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = makeRayHit(origin, direction, std::numeric_limits<float>::infinity(), 0);
  rtcIntersect1(impl_->geometry->scene(), &ctx, &rh);
  if (rh.hit.geomID == kInvalidId) return std::nullopt;
  return impl_->geometry->surface(rh);
}

bool Renderer::occluded(glm::vec3 from, glm::vec3 to) const {
  const glm::vec3 d = to - from;
  const float dist = glm::length(d);
  if (dist <= 0.0f) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r = makeRay(from, d / dist, dist, 0);
  rtcOccluded1(impl_->geometry->scene(), &ctx, &r);
  return r.tfar < 0.0f;
}

}  // namespace faceanim::render
