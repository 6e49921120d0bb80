#include "render/tiles.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <limits>

#include "render/adaptive.h"
#include "render/device.h"

namespace faceanim::render {

void writePixel(const Scene& scene, core::Image& out, int x, int y, glm::vec3 rgb, float alpha) {
  if (!scene.background.transparent) {
    rgb += scene.background.colour * (1.0f - alpha);
    alpha = 1.0f;
  }
  float* px = out.at(x, y);
  px[0] = rgb.x;
  px[1] = rgb.y;
  px[2] = rgb.z;
  px[3] = alpha;
}

TileRenderer::TileRenderer() = default;
TileRenderer::~TileRenderer() = default;

bool TileRenderer::render(const Scene& scene, const SamplePatterns& patterns,
                          const Integrator& integrator, core::Image& out,
                          const std::function<bool()>& cancelled, const Integrator* centre,
                          const FaceGeometry* geometry) {
  const CameraRays cam(scene.camera, scene.width, scene.height);
  const int tilesX = (scene.width + kTileSize - 1) / kTileSize;
  const int tilesY = (scene.height + kTileSize - 1) / kTileSize;
  oneSample_ = 0;
  if (centre && geometry) {
    if (!adaptive_) adaptive_ = std::make_unique<AdaptiveRenderer>();
    const bool complete =
        adaptive_->render(scene, patterns, integrator, *centre, *geometry, out, cancelled);
    oneSample_ = adaptive_->oneSamplePixels();
    return complete;
  }
  std::atomic<bool> stopped{false};
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY, 1),
                    [&](const tbb::blocked_range<int>& r) {
                      for (int t = r.begin(); t != r.end(); ++t) {
                        // Between tiles: a tile takes milliseconds, a large frame many seconds.
                        if (stopped.load(std::memory_order_relaxed)) return;
                        if (cancelled && cancelled()) {
                          stopped.store(true, std::memory_order_relaxed);
                          return;
                        }
                        renderTile(scene, cam, patterns, integrator, t, tilesX, out);
                      }
                    });
  return !stopped.load();
}

void TileRenderer::renderTile(const Scene& scene, const CameraRays& cam, const SamplePatterns& patterns,
                              const Integrator& integrator, int tile, int tilesX, core::Image& out) {
  TileScratch& s = scratch_.local();
  const int x0 = (tile % tilesX) * kTileSize;
  const int y0 = (tile / tilesX) * kTileSize;
  const int x1 = std::min(x0 + kTileSize, scene.width);
  const int y1 = std::min(y0 + kTileSize, scene.height);
  const auto spp = static_cast<std::uint32_t>(scene.spp);
  const std::size_t count = static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0) * spp;
  s.reset(count);

  // Camera samples: each pixel's pattern of sub-pixel positions, chosen by its seed.
  std::size_t i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const glm::vec2* pattern = patterns.pixel(pixelSeed(x, y, kSceneSeed));
      for (std::uint32_t k = 0; k < spp; ++k, ++i) {
        const Ray r = cam.ray(static_cast<float>(x) + pattern[k].x, static_cast<float>(y) + pattern[k].y);
        s.rays[i] = makeRayHit(r.origin, r.direction, std::numeric_limits<float>::infinity(),
                               static_cast<unsigned>(i));
      }
    }
  }
  integrator.intersectCamera(s);

  // Shade every hit; lights with shadows queue a shadow ray instead of adding directly.
  i = 0;
  s.pixelSeeds.clear();
  s.pixelRotations.clear();
  s.tileWidth = x1 - x0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      s.pixelSeeds.push_back(pixelSeed(x, y, kSceneSeed));
      s.pixelRotations.push_back(SamplePatterns::pixelRotation(x, y));
      integrator.shadePixel(s, i, s.pixelSeeds.back(), s.pixelRotations.back());
      i += spp;
    }
  }
  integrator.traceShadows(s);

  // Box-filter the samples into pixels; alpha is coverage.
  const float inv = 1.0f / static_cast<float>(spp);
  i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      glm::vec3 sum(0.0f);
      std::uint32_t hits = 0;
      for (std::uint32_t k = 0; k < spp; ++k, ++i) {
        if (s.rays[i].hit.geomID == kInvalidId) continue;
        sum += s.colour[i];
        ++hits;
      }
      writePixel(scene, out, x, y, sum * inv, static_cast<float>(hits) * inv);
    }
  }
}

}  // namespace faceanim::render
