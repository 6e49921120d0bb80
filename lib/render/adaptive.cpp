#include "render/adaptive.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "render/device.h"
#include "render/tiles.h"

namespace faceanim::render {

namespace {

constexpr std::uint32_t kNothing = 0;
constexpr std::uint32_t kFibre = 0xffffffffU;

/// A fibre counts as in front of the surface a first-pass ray hits when it is nearer
/// by at least this.
constexpr float kFibreInFrontMm = 0.01f;

/// What a camera ray hit, as neighbours are compared: nothing, a fibre, or a part and
/// its material.
std::uint32_t hitKey(const FaceGeometry& geometry, const RTCRayHit& rh) {
  if (rh.hit.geomID == kInvalidId) return kNothing;
  if (geometry.hitFibre(rh)) return kFibre;
  const int part = geometry.partIndex(rh);
  if (part < 0) return kFibre;
  const Part& p = geometry.parts()[static_cast<std::size_t>(part)];
  const std::uint32_t material = rh.hit.primID < p.mesh->materials.size()
                                     ? static_cast<std::uint32_t>(p.mesh->materials[rh.hit.primID])
                                     : 0U;
  return 1U + static_cast<std::uint32_t>(part) * 256U + material;
}

/// A colour as the contrast test compares it: each channel's square root.
glm::vec3 perceived(glm::vec3 c) {
  return {std::sqrt(std::max(c.x, 0.0f)), std::sqrt(std::max(c.y, 0.0f)),
          std::sqrt(std::max(c.z, 0.0f))};
}

bool contrasts(glm::vec3 a, glm::vec3 b) {
  const glm::vec3 d = a - b;
  return std::max(std::max(std::abs(d.x), std::abs(d.y)), std::abs(d.z)) > kAdaptiveContrast;
}

}  // namespace

bool AdaptiveRenderer::render(const Scene& scene, const SamplePatterns& patterns,
                              const Integrator& full, const Integrator& centre,
                              const FaceGeometry& geometry, core::Image& out,
                              const std::function<bool()>& cancelled) {
  const CameraRays cam(scene.camera, scene.width, scene.height);
  width_ = scene.width;
  height_ = scene.height;
  const auto pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  key_.resize(pixels);
  depth_.resize(pixels);
  edged_.resize(pixels);
  shaded_.resize(pixels);
  colour_.resize(pixels);
  shadow_.resize(pixels);
  oneSample_ = 0;
  const int tilesX = (width_ + kTileSize - 1) / kTileSize;
  const int tilesY = (height_ + kTileSize - 1) / kTileSize;
  std::atomic<bool> stopped{false};
  std::atomic<std::size_t> oneSample{0};
  auto pass = [&](int which) {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tilesX * tilesY, 1), [&](const tbb::blocked_range<int>& r) {
          for (int t = r.begin(); t != r.end(); ++t) {
            if (stopped.load(std::memory_order_relaxed)) return;
            if (cancelled && cancelled()) {
              stopped.store(true, std::memory_order_relaxed);
              return;
            }
            const int x0 = (t % tilesX) * kTileSize;
            const int y0 = (t / tilesX) * kTileSize;
            const int x1 = std::min(x0 + kTileSize, width_);
            const int y1 = std::min(y0 + kTileSize, height_);
            if (which == 0) {
              firstRays(cam, geometry, x0, y0, x1, y1);
            } else if (which == 1) {
              firstShading(cam, centre, x0, y0, x1, y1);
            } else {
              oneSample.fetch_add(finish(scene, cam, patterns, full, x0, y0, x1, y1, out),
                                  std::memory_order_relaxed);
            }
          }
        });
  };
  for (int which = 0; which < 3 && !stopped.load(); ++which) pass(which);
  oneSample_ = oneSample.load();
  return !stopped.load();
}

/// Pass 1: the centred ray of each of the tile's pixels, what it hit and how far. The
/// closest hit is found without the fibres (the occlusion's scene: the same parts under
/// the same ids), and one any-hit ray with the fibres up to it tells whether a fibre
/// lies in front: far cheaper than the closest hit among the hair's overlapping fibres.
void AdaptiveRenderer::firstRays(const CameraRays& cam, const FaceGeometry& geometry, int x0,
                                 int y0, int x1, int y1) {
  Scratch& sc = scratch_.local();
  TileScratch& s = sc.tile;
  const auto n = static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0);
  s.reset(n);
  std::size_t i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++i) {
      const Ray r = cam.ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      s.rays[i] = makeRayHit(r.origin, r.direction, std::numeric_limits<float>::infinity(),
                             static_cast<unsigned>(i));
    }
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(geometry.occlusionScene(), &ctx, s.rays.data(), static_cast<unsigned>(n),
                 sizeof(RTCRayHit));
  const bool fibres = !geometry.fibreControlPoints().empty();
  if (fibres) {
    s.shadowRays.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const RTCRay& r = s.rays[j].ray;
      const bool hit = s.rays[j].hit.geomID != kInvalidId;
      s.shadowRays[j] = makeRay(
          glm::vec3(r.org_x, r.org_y, r.org_z), glm::vec3(r.dir_x, r.dir_y, r.dir_z),
          hit ? std::max(r.tfar - kFibreInFrontMm, 0.0f) : r.tfar, static_cast<unsigned>(j));
    }
    RTCIntersectContext octx;
    rtcInitIntersectContext(&octx);
    rtcOccluded1M(geometry.scene(), &octx, s.shadowRays.data(), static_cast<unsigned>(n),
                  sizeof(RTCRay));
  }
  i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++i) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                            static_cast<std::size_t>(x);
      key_[p] = fibres && s.shadowRays[i].tfar < 0.0f ? kFibre : hitKey(geometry, s.rays[i]);
      depth_[p] = key_[p] == kNothing ? 0.0f : s.rays[i].ray.tfar;
    }
  }
  s.shadowRays.clear();
}

/// Pass 2: which of the tile's pixels are edged, and the one sample of each that a pixel
/// without an edge compares with, shaded.
void AdaptiveRenderer::firstShading(const CameraRays& cam, const Integrator& centre, int x0, int y0,
                                    int x1, int y1) {
  // Pass 1's results only: the same for every tile that asks.
  auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  };
  auto edged = [&](int x, int y) {
    const std::size_t g = at(x, y);
    const std::uint32_t k = key_[g];
    if (k == kFibre) return true;
    for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, height_ - 1); ++ny) {
      for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, width_ - 1); ++nx) {
        const std::size_t n = at(nx, ny);
        if (key_[n] != k) return true;
        if (k != kNothing &&
            std::abs(depth_[n] - depth_[g]) > kAdaptiveDepthJump * std::min(depth_[n], depth_[g]))
          return true;
      }
    }
    return false;
  };
  TileScratch& s = scratch_.local().tile;
  s.reset(static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0));
  s.pixelSeeds.clear();
  s.pixelRotations.clear();
  s.tileWidth = x1 - x0;
  std::size_t i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++i) {
      const std::size_t p = at(x, y);
      edged_[p] = edged(x, y) ? 1 : 0;
      // Shaded when it or a neighbour has no edge.
      bool needed = !edged_[p];
      for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, height_ - 1) && !needed; ++ny) {
        for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, width_ - 1) && !needed; ++nx) {
          needed = !edged(nx, ny);
        }
      }
      shaded_[p] = needed ? 1 : 0;
      s.pixelSeeds.push_back(pixelSeed(x, y, kSceneSeed));
      s.pixelRotations.push_back(SamplePatterns::pixelRotation(x, y));
      // Traced again (cheaper than keeping every pixel's hit): the same ray, the same hit.
      const Ray r = cam.ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      s.rays[i] =
          makeRayHit(r.origin, r.direction, needed ? std::numeric_limits<float>::infinity() : 0.0f,
                     static_cast<unsigned>(i));
      if (!needed) s.rays[i].ray.tnear = 1.0f;  // tnear > tfar: Embree skips it
    }
  }
  centre.intersectCamera(s);
  i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++i) {
      if (shaded_[at(x, y)]) centre.shadePixel(s, i, s.pixelSeeds[i], s.pixelRotations[i]);
    }
  }
  centre.traceShadows(s);
  i = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++i) {
      colour_[at(x, y)] = s.colour[i];
      shadow_[at(x, y)] = 0;
    }
  }
  // Each sample's shadow rays, in the order it queued them: how many, which arrived.
  const std::size_t tw = static_cast<std::size_t>(x1 - x0);
  for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
    const std::uint32_t j = s.pendingSample[r];
    std::uint32_t& sh = shadow_[at(x0 + static_cast<int>(j % tw), y0 + static_cast<int>(j / tw))];
    const std::uint32_t count = sh >> 16;
    if (count >= 16) continue;
    const std::uint32_t lit = s.shadowRays[r].tfar >= 0.0f ? 1U : 0U;
    sh = ((count + 1) << 16) | (sh & 0xffffU) | (lit << count);
  }
}

/// Pass 3: the tile's pixels that get the full pattern, rendered; the rest written from
/// their one sample.
std::size_t AdaptiveRenderer::finish(const Scene& scene, const CameraRays& cam,
                                     const SamplePatterns& patterns, const Integrator& full, int x0,
                                     int y0, int x1, int y1, core::Image& out) {
  Scratch& sc = scratch_.local();
  TileScratch& s = sc.tile;
  auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  };
  // The tile's and its apron's colours as the contrast test compares them.
  const int gx0 = std::max(x0 - 1, 0), gx1 = std::min(x1 + 1, width_);
  const int gy0 = std::max(y0 - 1, 0), gy1 = std::min(y1 + 1, height_);
  const auto gw = static_cast<std::size_t>(gx1 - gx0);
  auto cell = [&](int x, int y) {
    return static_cast<std::size_t>(y - gy0) * gw + static_cast<std::size_t>(x - gx0);
  };
  sc.perceived.resize(gw * static_cast<std::size_t>(gy1 - gy0));
  for (int y = gy0; y < gy1; ++y) {
    for (int x = gx0; x < gx1; ++x) {
      if (shaded_[at(x, y)]) sc.perceived[cell(x, y)] = perceived(colour_[at(x, y)]);
    }
  }
  const int tw = x1 - x0;
  sc.fullPixels.clear();
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t p = at(x, y);
      bool edge = edged_[p] != 0;
      for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, height_ - 1) && !edge; ++ny) {
        for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, width_ - 1) && !edge; ++nx) {
          edge = shadow_[at(nx, ny)] != shadow_[p] ||
                 contrasts(sc.perceived[cell(nx, ny)], sc.perceived[cell(x, y)]);
        }
      }
      if (edge) sc.fullPixels.push_back(static_cast<std::uint32_t>((y - y0) * tw + (x - x0)));
    }
  }

  // The scene's full pattern where the image is not smooth.
  const std::uint32_t spp = patterns.spp();
  if (!sc.fullPixels.empty()) {
    s.reset(sc.fullPixels.size() * spp);
    s.pixelSeeds.clear();
    s.pixelRotations.clear();
    s.tileWidth = tw;
    s.tileHeight = y1 - y0;
    std::size_t i = 0;
    for (const std::uint32_t t : sc.fullPixels) {
      const int x = x0 + static_cast<int>(t) % tw;
      const int y = y0 + static_cast<int>(t) / tw;
      s.pixelCell.push_back(t);
      s.pixelSeeds.push_back(pixelSeed(x, y, kSceneSeed));
      s.pixelRotations.push_back(SamplePatterns::pixelRotation(x, y));
      const glm::vec2* pattern = patterns.pixel(s.pixelSeeds.back());
      for (std::uint32_t k = 0; k < spp; ++k, ++i) {
        const Ray r =
            cam.ray(static_cast<float>(x) + pattern[k].x, static_cast<float>(y) + pattern[k].y);
        s.rays[i] = makeRayHit(r.origin, r.direction, std::numeric_limits<float>::infinity(),
                               static_cast<unsigned>(i));
      }
    }
    full.intersectCamera(s);
    for (std::size_t p = 0; p < sc.fullPixels.size(); ++p)
      full.shadePixel(s, p * spp, s.pixelSeeds[p], s.pixelRotations[p]);
    full.traceShadows(s);
  }

  // Box-filter the full pixels' samples; alpha is coverage. The rest keep their one.
  const float inv = 1.0f / static_cast<float>(spp);
  std::size_t next = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const auto t = static_cast<std::uint32_t>((y - y0) * tw + (x - x0));
      if (next >= sc.fullPixels.size() || sc.fullPixels[next] != t) {
        const bool hit = key_[at(x, y)] != kNothing;
        writePixel(scene, out, x, y, hit ? colour_[at(x, y)] : glm::vec3(0.0f), hit ? 1.0f : 0.0f);
        continue;
      }
      glm::vec3 sum(0.0f);
      std::uint32_t hits = 0;
      for (std::uint32_t k = 0; k < spp; ++k) {
        const std::size_t j = next * spp + k;
        if (s.rays[j].hit.geomID == kInvalidId) continue;
        sum += s.colour[j];
        ++hits;
      }
      ++next;
      writePixel(scene, out, x, y, sum * inv, static_cast<float>(hits) * inv);
    }
  }
  return static_cast<std::size_t>(tw) * static_cast<std::size_t>(y1 - y0) - sc.fullPixels.size();
}

}  // namespace faceanim::render
