#include "render/occlusion.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "render/device.h"

namespace faceanim::render {

AmbientOcclusion::AmbientOcclusion() {
  for (std::uint32_t k = 0; k < kRays; ++k) {
    const glm::vec2 d = concentricDisc(cmj(k, kRays, hash32(kSceneSeed ^ 0xa0U)));
    directions_[k] = {d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d)))};
  }
}

void AmbientOcclusion::update(FaceGeometry& geometry, const SamplePatterns& patterns,
                              float distanceMm) {
  if (distanceMm <= 0.0f) {
    for (Part& p : geometry.parts()) p.ao.clear();
    distanceMm_ = distanceMm;
    return;
  }
  if (!dirty_ && distanceMm_ == distanceMm) return;
  constexpr std::size_t kBlock = 128;
  RTCScene scene = geometry.scene();
  for (Part& part : geometry.parts()) {
    if (!part.occludable) continue;
    const std::size_t n = part.mesh->positions.size();
    part.ao.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kBlock), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<RTCRay>& rays = rays_.local();
      rays.clear();
      for (std::size_t v = r.begin(); v != r.end(); ++v) {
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
        const glm::vec2 rot = patterns.rotation(hash32(static_cast<std::uint32_t>(v)));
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
      for (std::size_t v = r.begin(); v != r.end(); ++v) {
        std::uint32_t open = 0;
        for (std::uint32_t k = 0; k < kRays; ++k) {
          if (rays[(v - r.begin()) * kRays + k].tfar >= 0.0f) ++open;
        }
        part.ao[v] = static_cast<float>(open) * (1.0f / static_cast<float>(kRays));
      }
    });
  }
  dirty_ = false;
  distanceMm_ = distanceMm;
}

}  // namespace faceanim::render
