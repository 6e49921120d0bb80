#pragma once

// The image plane: 16×16-pixel tiles rendered in parallel, each tile's camera samples
// drawn from the sample patterns, and the box filter that turns them into pixels.

#include <tbb/enumerable_thread_specific.h>

#include <cstddef>
#include <functional>
#include <memory>

#include "core/image.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "render/sampling.h"
#include "render/scene.h"

namespace faceanim::render {

constexpr int kTileSize = 16;

class AdaptiveRenderer;

/// Renders frames tile by tile; keeps each thread's scratch buffers between frames.
/// Stores a pixel's colour and coverage at (x, y) of `out`: over the scene's background
/// colour (alpha 1) unless the background is transparent (premultiplied rgb, alpha kept).
void writePixel(const Scene& scene, core::Image& out, int x, int y, glm::vec3 rgb, float alpha);

class TileRenderer {
 public:
  TileRenderer();
  ~TileRenderer();

  /// Renders every tile of `out` (scene.width × scene.height, already sized) with
  /// `integrator`, in parallel in the caller's task arena. Each pixel's samples depend
  /// only on the pixel, so the bits do not depend on the threads. When `cancelled` is
  /// given and returns true before a tile starts, the remaining tiles are skipped and
  /// render returns false (`out` is then incomplete); otherwise it returns true.
  ///
  /// With `centre` (and the `geometry` both integrators trace), each tile is rendered
  /// adaptively (renderTileAdaptive): one centred sample by `centre` where the image is
  /// smooth, `integrator`'s full pattern elsewhere.
  bool render(const Scene& scene, const SamplePatterns& patterns, const Integrator& integrator,
              core::Image& out, const std::function<bool()>& cancelled = {},
              const Integrator* centre = nullptr, const FaceGeometry* geometry = nullptr);

  /// The pixels of the last render that kept one sample (adaptive), or 0.
  std::size_t oneSamplePixels() const { return oneSample_; }

 private:
  void renderTile(const Scene& scene, const CameraRays& cam, const SamplePatterns& patterns,
                  const Integrator& integrator, int tile, int tilesX, core::Image& out);

  tbb::enumerable_thread_specific<TileScratch> scratch_;
  std::size_t oneSample_ = 0;
  std::unique_ptr<AdaptiveRenderer> adaptive_;
};

}  // namespace faceanim::render
