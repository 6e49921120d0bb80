#pragma once

// Ambient occlusion, traced per vertex: how open the space above each vertex of the
// skin and the teeth is, which dims the ambient light and the unshadowed lights in the
// mouth, the nostrils and creases.

#include <embree3/rtcore.h>
#include <tbb/enumerable_thread_specific.h>

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "render/geometry.h"
#include "render/sampling.h"

namespace faceanim::render {

/// Per-vertex ambient occlusion: the fraction of kRays cosine-distributed rays that
/// travel a distance unblocked. Each vertex's rays are fixed (a hash of its index turns
/// the pattern), so the result does not depend on threads.
class AmbientOcclusion {
 public:
  static constexpr std::uint32_t kRays = 8;

  AmbientOcclusion();

  /// The pose changed: the next update traces again.
  void invalidate() { dirty_ = true; }

  /// Fills Part::ao of every occludable part of `geometry` at its current (committed)
  /// pose within `distanceMm`; clears them all when distanceMm ≤ 0. Nothing to do when
  /// neither the pose nor the distance changed. Runs in the caller's task arena.
  void update(FaceGeometry& geometry, const SamplePatterns& patterns, float distanceMm);

 private:
  std::array<glm::vec3, kRays> directions_{};  ///< around +z, cosine-distributed
  bool dirty_ = true;
  float distanceMm_ = -1.0f;
  tbb::enumerable_thread_specific<std::vector<RTCRay>> rays_;
};

}  // namespace faceanim::render
