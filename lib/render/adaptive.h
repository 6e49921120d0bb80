#pragma once

// Adaptive sampling ([image] adaptive): one pixel-centred sample where the image is
// smooth, the scene's full pattern of spp samples where it is not (silhouettes, part
// and material edges, fibres, depth jumps, shadow edges, colour contrasts).

#include <tbb/enumerable_thread_specific.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <vector>

#include "core/image.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "render/sampling.h"
#include "render/scene.h"

namespace faceanim::render {

/// Two neighbouring first-pass samples are a colour edge when a channel's square root
/// (about the sRGB encoding's steps) differs by more than this.
constexpr float kAdaptiveContrast = 0.02f;

/// Two neighbouring first-pass samples on the same part and material are a depth edge
/// (a fold of the surface over itself: the nose over the cheek) when their distances
/// differ by more than this fraction of the nearer.
constexpr float kAdaptiveDepthJump = 0.01f;

/// Renders frames adaptively, in three passes over the frame's tiles (each in parallel,
/// each reading only what the passes before it wrote, so the bits do not depend on the
/// threads):
///
/// 1. one camera ray through the centre of every pixel: what it hit and how far;
/// 2. a pixel is *edged* when a pixel of its 3×3 neighbourhood (across tile borders)
///    hit a fibre, another part or material, or nothing where it hit something, or lies
///    more than kAdaptiveDepthJump further; every pixel that a pixel without such an
///    edge compares with is shaded at that one sample by `centre` (an Integrator made
///    with centreShaded over one-sample patterns), with its shadow rays;
/// 3. a pixel is rendered with the scene's full pattern by `full` (with the penumbra
///    refinement among such pixels) when it is edged, or a neighbour's shadow rays
///    disagree with its own, or a neighbour's colour differs by more than
///    kAdaptiveContrast; the rest keep their one sample.
class AdaptiveRenderer {
 public:
  /// Renders `out` (already sized); returns false when `cancelled` stopped it between
  /// tiles (`out` is then incomplete).
  bool render(const Scene& scene, const SamplePatterns& patterns, const Integrator& full,
              const Integrator& centre, const FaceGeometry& geometry, core::Image& out,
              const std::function<bool()>& cancelled);

  /// The pixels of the last frame that kept one sample.
  std::size_t oneSamplePixels() const { return oneSample_; }

 private:
  /// One thread's buffers: the TileScratch the integrators fill, and the tile's pixels
  /// that get the full pattern.
  struct Scratch {
    TileScratch tile;
    std::vector<std::uint32_t> fullPixels;
    std::vector<glm::vec3> perceived;
  };

  void firstRays(const CameraRays& cam, const FaceGeometry& geometry, int x0, int y0, int x1,
                 int y1);
  void firstShading(const CameraRays& cam, const Integrator& centre, int x0, int y0, int x1,
                    int y1);
  std::size_t finish(const Scene& scene, const CameraRays& cam, const SamplePatterns& patterns,
                     const Integrator& full, int x0, int y0, int x1, int y1, core::Image& out);

  // Per pixel of the frame (width × height).
  int width_ = 0, height_ = 0;
  std::vector<std::uint32_t> key_;     ///< what the centred ray hit (nothing, fibre, part)
  std::vector<float> depth_;           ///< how far
  std::vector<std::uint8_t> edged_;    ///< pass 2: a geometric edge in its neighbourhood
  std::vector<std::uint8_t> shaded_;   ///< pass 2: shaded at its one sample
  std::vector<glm::vec3> colour_;      ///< that sample's linear colour
  std::vector<std::uint32_t> shadow_;  ///< its shadow rays: count << 16 | the lit ones' bits
  tbb::enumerable_thread_specific<Scratch> scratch_;
  std::size_t oneSample_ = 0;
};

}  // namespace faceanim::render
