#include "render/occlusion.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <limits>
#include <numeric>

#include "render/device.h"

namespace faceanim::render {

std::vector<glm::vec3> headFramePositions(const Part& part, const glm::mat4& worldToHead) {
  const std::size_t n = part.mesh->positions.size();
  std::vector<glm::vec3> out(n);
  const glm::mat4 m = part.instanced ? worldToHead * part.toWorld : worldToHead;
  for (std::size_t v = 0; v < n; ++v) out[v] = glm::vec3(m * glm::vec4(part.positions[v], 1.0f));
  return out;
}

std::vector<std::vector<std::uint8_t>> nearMovement(
    std::span<const std::vector<glm::vec3>> rest, std::span<const std::vector<glm::vec3>> current,
    std::span<const std::span<const glm::uvec3>> triangles, float toleranceMm, float reachMm) {
  std::vector<std::vector<std::uint8_t>> near(current.size());
  for (std::size_t p = 0; p < current.size(); ++p) near[p].assign(current[p].size(), 0);
  // Which points moved; the box that holds every point, rest and current.
  glm::vec3 lo(std::numeric_limits<float>::infinity());
  glm::vec3 hi(-std::numeric_limits<float>::infinity());
  bool anyMoved = false;
  const float tol2 = toleranceMm * toleranceMm;
  for (std::size_t p = 0; p < current.size(); ++p) {
    for (std::size_t v = 0; v < current[p].size(); ++v) {
      const glm::vec3 d = current[p][v] - rest[p][v];
      if (glm::dot(d, d) > tol2) {
        near[p][v] = 1;
        anyMoved = true;
      }
      lo = glm::min(lo, glm::min(current[p][v], rest[p][v]));
      hi = glm::max(hi, glm::max(current[p][v], rest[p][v]));
    }
  }
  if (!anyMoved) return near;
  // A grid of cells a quarter of the reach across: a point within reach of another lies
  // at most four cells from it along each axis.
  constexpr int kSteps = 4;
  const float cell = std::max(reachMm, 1e-3f) / static_cast<float>(kSteps);
  const glm::vec3 extent = (hi - lo) / cell;
  constexpr float kMaxCells = 1u << 24;
  if (!((extent.x + 1.0f) * (extent.y + 1.0f) * (extent.z + 1.0f) < kMaxCells)) {
    // Too fine a grid for the face's size (or a point at infinity): every vertex counts.
    for (auto& n : near) std::fill(n.begin(), n.end(), std::uint8_t{1});
    return near;
  }
  const int nx = static_cast<int>(extent.x) + 1;
  const int ny = static_cast<int>(extent.y) + 1;
  const int nz = static_cast<int>(extent.z) + 1;
  auto cellOf = [&](glm::vec3 q) {
    const glm::vec3 c = (q - lo) / cell;
    const int x = std::clamp(static_cast<int>(c.x), 0, nx - 1);
    const int y = std::clamp(static_cast<int>(c.y), 0, ny - 1);
    const int z = std::clamp(static_cast<int>(c.z), 0, nz - 1);
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny) +
            static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(x);
  };
  std::vector<std::uint8_t> marked(
      static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz),
      0);
  auto markBox = [&](glm::vec3 a, glm::vec3 b) {
    const std::size_t c0 = cellOf(a);
    const std::size_t c1 = cellOf(b);
    const std::size_t sxy = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    const std::size_t sx = static_cast<std::size_t>(nx);
    for (std::size_t z = c0 / sxy; z <= c1 / sxy; ++z)
      for (std::size_t y = c0 % sxy / sx; y <= c1 % sxy / sx; ++y)
        for (std::size_t x = c0 % sx; x <= c1 % sx; ++x) marked[(z * sxy) + (y * sx) + x] = 1;
  };
  for (std::size_t p = 0; p < current.size(); ++p) {
    for (std::size_t v = 0; v < current[p].size(); ++v) {
      if (near[p][v] == 0) continue;
      marked[cellOf(current[p][v])] = 1;
      marked[cellOf(rest[p][v])] = 1;
    }
    // A moved triangle reaches as far as its points, not only its corners: the cells of
    // its bounds, where it is and where it was.
    for (const glm::uvec3& t : triangles[p]) {
      if (near[p][t.x] == 0 && near[p][t.y] == 0 && near[p][t.z] == 0) continue;
      for (const std::vector<glm::vec3>* q : {&current[p], &rest[p]}) {
        const glm::vec3 a = (*q)[t.x];
        const glm::vec3 b = (*q)[t.y];
        const glm::vec3 c = (*q)[t.z];
        markBox(glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c)));
      }
    }
  }
  // Grown by kSteps cells along each axis in turn: the box of half-width kSteps cells.
  std::vector<std::uint8_t> grown(marked.size());
  const std::array<std::size_t, 3> stride{
      1, static_cast<std::size_t>(nx), static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)};
  const std::array<int, 3> size{nx, ny, nz};
  for (int axis = 0; axis < 3; ++axis) {
    std::fill(grown.begin(), grown.end(), std::uint8_t{0});
    for (std::size_t i = 0; i < marked.size(); ++i) {
      if (marked[i] == 0) continue;
      const int c = static_cast<int>((i / stride[axis]) % static_cast<std::size_t>(size[axis]));
      const int from = std::max(0, c - kSteps);
      const int to = std::min(size[axis] - 1, c + kSteps);
      const std::size_t base = i - static_cast<std::size_t>(c) * stride[axis];
      for (int k = from; k <= to; ++k) grown[base + static_cast<std::size_t>(k) * stride[axis]] = 1;
    }
    marked.swap(grown);
  }
  for (std::size_t p = 0; p < current.size(); ++p) {
    for (std::size_t v = 0; v < current[p].size(); ++v) {
      if (marked[cellOf(current[p][v])] != 0) near[p][v] = 1;
    }
  }
  return near;
}

namespace {

/// The part's vertex normals, of unit length (zero where a normal is zero).
std::vector<glm::vec3> unitNormals(const Part& part) {
  std::vector<glm::vec3> out(part.normals.size());
  for (std::size_t v = 0; v < out.size(); ++v) {
    const float len = glm::length(part.normals[v]);
    out[v] = len > 0.0f ? part.normals[v] / len : glm::vec3(0.0f);
  }
  return out;
}

}  // namespace

VertexRings vertexRings(std::size_t vertexCount, std::span<const glm::uvec3> triangles) {
  // Every directed edge, sorted and deduplicated: the rows in order.
  std::vector<std::uint64_t> edges;
  edges.reserve(triangles.size() * 6);
  auto add = [&](std::uint32_t a, std::uint32_t b) {
    if (a == b || a >= vertexCount || b >= vertexCount) return;
    edges.push_back((static_cast<std::uint64_t>(a) << 32U) | b);
    edges.push_back((static_cast<std::uint64_t>(b) << 32U) | a);
  };
  for (const glm::uvec3& t : triangles) {
    add(t.x, t.y);
    add(t.y, t.z);
    add(t.z, t.x);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  VertexRings r;
  r.start.assign(vertexCount + 1, 0);
  r.neighbours.reserve(edges.size());
  for (const std::uint64_t e : edges) {
    ++r.start[(e >> 32U) + 1];
    r.neighbours.push_back(static_cast<std::uint32_t>(e & 0xffffffffU));
  }
  for (std::size_t v = 0; v < vertexCount; ++v) r.start[v + 1] += r.start[v];
  return r;
}

void smoothOverRings(const VertexRings& rings, const glm::vec3* positions,
                     std::span<const glm::vec3> normals, std::vector<float>& open) {
  const std::size_t n = open.size();
  if (rings.start.size() != n + 1 || normals.size() != n) return;
  // The weights depend on the geometry only: once for every pass.
  std::vector<float> weights(rings.neighbours.size());
  std::vector<float> self(n, 0.0f);
  // Each vertex reads only its inputs and writes only its own entries: the same bits on
  // any number of threads.
  constexpr std::size_t kGrain = 2048;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const std::uint32_t b = rings.start[v];
      const std::uint32_t e = rings.start[v + 1];
      if (b == e) continue;
      float meanLen = 0.0f;
      for (std::uint32_t k = b; k < e; ++k) {
        meanLen += glm::length(positions[rings.neighbours[k]] - positions[v]);
      }
      meanLen /= static_cast<float>(e - b);
      const float minLen = std::max(0.25f * meanLen, 1e-6f);
      float sum = 0.0f;
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t j = rings.neighbours[k];
        const float facing = std::max(0.0f, glm::dot(normals[v], normals[j]));
        const float len = std::max(glm::length(positions[j] - positions[v]), minLen);
        weights[k] = facing / len;
        sum += weights[k];
      }
      self[v] = sum / static_cast<float>(e - b);
    }
  });
  std::vector<float> next(n);
  for (int pass = 0; pass < kOcclusionSmoothingPasses; ++pass) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& range) {
      for (std::size_t v = range.begin(); v != range.end(); ++v) {
        float total = self[v];
        float acc = self[v] * open[v];
        for (std::uint32_t k = rings.start[v]; k < rings.start[v + 1]; ++k) {
          acc += weights[k] * open[rings.neighbours[k]];
          total += weights[k];
        }
        next[v] = total > 0.0f ? acc / total : open[v];
      }
    });
    open.swap(next);
  }
}

AmbientOcclusion::AmbientOcclusion() {
  for (std::uint32_t k = 0; k < kRays; ++k) {
    const glm::vec2 d = concentricDisc(cmj(k, kRays, hash32(kSceneSeed ^ 0xa0U)));
    directions_[k] = {d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d)))};
  }
}

void AmbientOcclusion::trace(RTCScene scene, const Part& part,
                             std::span<const std::uint32_t> vertices,
                             const SamplePatterns& patterns, float distanceMm,
                             std::vector<float>& out) {
  constexpr std::size_t kBlock = 128;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, vertices.size(), kBlock),
      [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<RTCRay>& rays = rays_.local();
        rays.clear();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const std::uint32_t v = vertices[i];
          glm::vec3 p = part.positions[v];
          glm::vec3 nv = part.normals[v];
          if (part.instanced) {
            p = glm::vec3(part.toWorld * glm::vec4(p, 1.0f));
            nv = part.normalToWorld * nv;
          }
          const float len = glm::length(nv);
          nv = len > 0.0f ? nv / len : glm::vec3(0.0f, 0.0f, 1.0f);
          glm::vec3 t, b;
          orthonormalBasis(nv, t, b);
          const glm::vec2 rot = patterns.rotation(hash32(v));
          const glm::vec3 o = p + nv * (4.0f * kShadowOffsetMm);
          for (const glm::vec3& d : directions_) {
            const glm::vec2 xy = rotate(rot, {d.x, d.y});
            const glm::vec3 dir = xy.x * t + xy.y * b + d.z * nv;
            rays.push_back(makeRay(o, dir, distanceMm, 0));
          }
        }
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rtcOccluded1M(scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          std::uint32_t open = 0;
          for (std::uint32_t k = 0; k < kRays; ++k) {
            if (rays[(i - r.begin()) * kRays + k].tfar >= 0.0f) ++open;
          }
          out[vertices[i]] = static_cast<float>(open) * (1.0f / static_cast<float>(kRays));
        }
      });
}

void AmbientOcclusion::traceRest(FaceGeometry& geometry, const SamplePatterns& patterns,
                                 float distanceMm, const deform::Pose& rest,
                                 const deform::Pose& current) {
  geometry.setPose(rest);
  geometry.commit();
  RTCScene fibres = geometry.fibreScene();
  const glm::mat4 worldToHead = glm::inverse(rest.head);
  rest_.assign(geometry.parts().size(), {});
  for (std::size_t i = 0; i < geometry.parts().size(); ++i) {
    const Part& part = geometry.parts()[i];
    RestPart& r = rest_[i];
    r.headPositions = headFramePositions(part, worldToHead);
    if (!part.occludable) continue;
    std::vector<std::uint32_t> all(part.mesh->positions.size());
    std::iota(all.begin(), all.end(), 0U);
    r.rings = vertexRings(all.size(), part.mesh->triangles);
    r.open.resize(all.size());
    trace(geometry.occlusionScene(), part, all, patterns, distanceMm, r.open);
    if (fibres != nullptr) {
      r.fibresOpen.resize(all.size());
      trace(fibres, part, all, patterns, distanceMm, r.fibresOpen);
      smoothOverRings(r.rings, part.positions, unitNormals(part), r.fibresOpen);
    }
  }
  geometry.setPose(current);
  geometry.commit();
  restDistanceMm_ = distanceMm;
}

void AmbientOcclusion::update(FaceGeometry& geometry, const SamplePatterns& patterns,
                              float distanceMm, const deform::Pose& rest,
                              const deform::Pose& current) {
  if (distanceMm <= 0.0f) {
    for (Part& p : geometry.parts()) p.ao.clear();
    distanceMm_ = distanceMm;
    return;
  }
  if (!dirty_ && distanceMm_ == distanceMm) return;
  if (restDistanceMm_ != distanceMm || rest_.size() != geometry.parts().size()) {
    traceRest(geometry, patterns, distanceMm, rest, current);
  }
  std::vector<Part>& parts = geometry.parts();
  // Where the skin, teeth and eyes have moved in the head's frame, and how far a moved
  // triangle reaches: the rays' length, a triangle's size and the rays' lift.
  const glm::mat4 worldToHead = glm::inverse(current.head);
  std::vector<std::vector<glm::vec3>> now(parts.size());
  std::vector<std::vector<glm::vec3>> then(parts.size());
  std::vector<std::span<const glm::uvec3>> triangles(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    now[i] = headFramePositions(parts[i], worldToHead);
    then[i] = rest_[i].headPositions;
    triangles[i] = parts[i].mesh->triangles;
  }
  const float reach = distanceMm + 4.0f * kShadowOffsetMm + kMovedToleranceMm;
  const auto near = nearMovement(then, now, triangles, kMovedToleranceMm, reach);
  traced_ = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Part& part = parts[i];
    if (!part.occludable) continue;
    const RestPart& r = rest_[i];
    std::vector<float> open = r.open;
    std::vector<std::uint32_t> retrace;
    for (std::size_t v = 0; v < near[i].size(); ++v) {
      if (near[i][v] != 0) retrace.push_back(static_cast<std::uint32_t>(v));
    }
    trace(geometry.occlusionScene(), part, retrace, patterns, distanceMm, open);
    traced_ += retrace.size();
    smoothOverRings(r.rings, part.positions, unitNormals(part), open);
    if (!r.fibresOpen.empty()) {
      for (std::size_t v = 0; v < open.size(); ++v) open[v] *= r.fibresOpen[v];
    }
    part.ao = std::move(open);
  }
  dirty_ = false;
  distanceMm_ = distanceMm;
}

}  // namespace faceanim::render
