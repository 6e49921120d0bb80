#pragma once

// Ambient occlusion, traced per vertex: how open the space above each vertex of the
// skin and the teeth is, which dims the ambient light and the unshadowed lights in the
// mouth, the nostrils and creases.
//
// Two terms multiply (docs/render.md, "Ambient occlusion"): the skin, teeth and eyes
// (FaceGeometry::occlusionScene, no fibres), and the fibres (hair, brows, lashes),
// traced once at the rest pose and carried by each vertex, since the fibres stand on the
// skin they shade and follow it. The first term is traced at the rest pose once too and
// retraced per frame only where it can have changed: at vertices within reach of a part
// of the face that has moved, in the head's frame, from where it is at rest. So a frame's
// occlusion depends only on its pose, never on the frames rendered before it.

#include <embree3/rtcore.h>
#include <tbb/enumerable_thread_specific.h>

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "deform/pose.h"
#include "render/geometry.h"
#include "render/sampling.h"

namespace faceanim::render {

/// Each vertex's neighbours over its mesh's edges: those of vertex v are
/// neighbours[start[v]] … neighbours[start[v + 1] - 1], ascending and without repeats.
struct VertexRings {
  std::vector<std::uint32_t> start;       ///< vertexCount + 1 offsets
  std::vector<std::uint32_t> neighbours;  ///< every edge twice, once from each end
};

/// The one-rings of `vertexCount` vertices joined by `triangles`.
VertexRings vertexRings(std::size_t vertexCount, std::span<const glm::uvec3> triangles);

/// How many times smoothOverRings averages: a value spreads at most this many edges.
inline constexpr int kOcclusionSmoothingPasses = 2;

/// Smooths the per-vertex occlusion `open` over the one-rings `rings` of vertices at
/// `positions` with unit-or-zero `normals`, kOcclusionSmoothingPasses times: each pass sets a
/// vertex to the weighted mean of itself and its neighbours, a neighbour j of i weighing
/// max(0, n_i·n_j) / max(|p_i − p_j|, ¼ of i's mean edge length) (nearer and facing the
/// same way counts more; across a fold of 90° or more, nothing) and i itself the mean of
/// its neighbours' weights. Removes the vertex-to-vertex noise of kRays rays; a contact
/// shadow keeps its place and spreads by at most kOcclusionSmoothingPasses edges. The
/// result depends only on the inputs (a fixed order per vertex), not on the threads.
void smoothOverRings(const VertexRings& rings, const glm::vec3* positions,
                     std::span<const glm::vec3> normals, std::vector<float>& open);

/// Per-vertex ambient occlusion: the fraction of kRays cosine-distributed rays that
/// travel a distance unblocked, smoothed over each vertex's one-ring (smoothOverRings).
/// Each vertex's rays are fixed (a hash of its index turns the pattern), so the result
/// does not depend on threads.
class AmbientOcclusion {
 public:
  static constexpr std::uint32_t kRays = 8;
  /// A vertex that has moved less than this from its place at rest, in the head's frame,
  /// counts as unmoved.
  static constexpr float kMovedToleranceMm = 0.05f;

  AmbientOcclusion();

  /// The pose changed: the next update traces again where it has to.
  void invalidate() { dirty_ = true; }
  /// The geometry was rebuilt or its fibres shown or hidden: the next update traces the
  /// rest pose again as well.
  void invalidateRest() {
    restDistanceMm_ = -1.0f;
    dirty_ = true;
  }

  /// Fills Part::ao of every occludable part of `geometry` at its current (committed)
  /// pose `current` within `distanceMm`; clears them all when distanceMm ≤ 0. `rest` is
  /// the face's rest pose (deform::restPose), traced once per distance: the geometry is
  /// posed at it for that and posed back at `current`. Nothing to do when neither the
  /// pose nor the distance changed. Runs in the caller's task arena.
  void update(FaceGeometry& geometry, const SamplePatterns& patterns, float distanceMm,
              const deform::Pose& rest, const deform::Pose& current);

  /// How many vertices the last update that did anything traced against the skin,
  /// teeth and eyes (the rest pose's own tracing not counted).
  std::size_t tracedVertices() const { return traced_; }

 private:
  struct RestPart {
    std::vector<glm::vec3> headPositions;  ///< every vertex in the head's frame
    std::vector<float> open;               ///< occludable: the skin, teeth and eyes' term, raw
    std::vector<float> fibresOpen;         ///< occludable, with fibres: the fibres' term, smoothed
    VertexRings rings;                     ///< occludable: each vertex's one-ring
  };

  void traceRest(FaceGeometry& geometry, const SamplePatterns& patterns, float distanceMm,
                 const deform::Pose& rest, const deform::Pose& current);
  /// The open fraction of vertices `vertices` of `part` in `scene`, into out[v].
  void trace(RTCScene scene, const Part& part, std::span<const std::uint32_t> vertices,
             const SamplePatterns& patterns, float distanceMm, std::vector<float>& out);

  std::array<glm::vec3, kRays> directions_{};  ///< around +z, cosine-distributed
  bool dirty_ = true;
  float distanceMm_ = -1.0f;
  float restDistanceMm_ = -1.0f;  ///< the distance rest_ was traced at; < 0: none
  std::vector<RestPart> rest_;    ///< one per FaceGeometry part
  std::size_t traced_ = 0;
  tbb::enumerable_thread_specific<std::vector<RTCRay>> rays_;
};

/// Every vertex of `part` in the frame of the head transform whose inverse is
/// `worldToHead`.
std::vector<glm::vec3> headFramePositions(const Part& part, const glm::mat4& worldToHead);

/// Which of `current` (vertex positions in the head's frame, all parts) lie within
/// `reachMm` of a point that moved: a vertex of `current` more than `toleranceMm` from
/// its counterpart in `rest`, or a point of one of `triangles` (per part) with such a
/// vertex, taken where it is and where it was. Per part, one flag per vertex; a moved
/// vertex is flagged itself. Conservative (boxes, not balls) and independent of the
/// order of the parts, vertices and triangles.
std::vector<std::vector<std::uint8_t>> nearMovement(
    std::span<const std::vector<glm::vec3>> rest, std::span<const std::vector<glm::vec3>> current,
    std::span<const std::span<const glm::uvec3>> triangles, float toleranceMm, float reachMm);

}  // namespace faceanim::render
