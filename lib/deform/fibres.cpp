#include "deform/fibres.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <limits>

namespace faceanim::deform {

namespace {

/// The frame at `root` with the interpolated normal `n` (unnormalised; the plane of
/// e1, e2 when it vanishes) and the tangent e1 (or e2) made perpendicular to it.
FibreFrame frameAt(glm::vec3 root, glm::vec3 n, glm::vec3 e1, glm::vec3 e2) {
  FibreFrame f;
  f.root = root;
  const float nl = glm::length(n);
  if (nl > 1e-12f) {
    n /= nl;
  } else {
    const glm::vec3 g = glm::cross(e1, e2);
    n = glm::length(g) > 0.0f ? glm::normalize(g) : glm::vec3(0.0f, 0.0f, 1.0f);
  }
  glm::vec3 tan = e1 - glm::dot(e1, n) * n;
  if (glm::length(tan) < 1e-9f) tan = e2 - glm::dot(e2, n) * n;
  if (glm::length(tan) < 1e-9f)
    tan = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  tan = glm::normalize(tan - glm::dot(tan, n) * n);
  f.normal = n;
  f.tangent = tan;
  f.bitangent = glm::cross(n, tan);
  return f;
}

}  // namespace

FibreFrame fibreFrame(const face::Face& face, const face::Fibre& fibre,
                      std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
  const glm::uvec3 t = face.skin.triangles[fibre.triangle];
  const float b1 = fibre.bary.x, b2 = fibre.bary.y, b0 = 1.0f - b1 - b2;
  return frameAt(b0 * positions[t.x] + b1 * positions[t.y] + b2 * positions[t.z],
                 b0 * normals[t.x] + b1 * normals[t.y] + b2 * normals[t.z],
                 positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
}

FibreFrame fibreFrameOn(const face::Face& face, const face::Fibre& fibre, const FibreAnchor& anchor,
                        std::span<const glm::vec3> cagePositions,
                        std::span<const glm::vec3> surfacePositions,
                        std::span<const glm::vec3> surfaceNormals) {
  const glm::uvec3 t = face.skin.triangles[fibre.triangle];
  const glm::uvec3 c = anchor.corners;
  const glm::vec3 w = anchor.weights;
  return frameAt(
      w.x * surfacePositions[c.x] + w.y * surfacePositions[c.y] + w.z * surfacePositions[c.z],
      w.x * surfaceNormals[c.x] + w.y * surfaceNormals[c.y] + w.z * surfaceNormals[c.z],
      cagePositions[t.y] - cagePositions[t.x], cagePositions[t.z] - cagePositions[t.x]);
}

void fibreCurve(const face::Fibre& fibre, float rootRadiusMm, float tipRadiusMm,
                const FibreFrame& frame, glm::vec4 out[kFibreControlPoints]) {
  constexpr float kDegToRad = 3.14159265358979f / 180.0f;
  const float az = fibre.azimuthDeg * kDegToRad;
  const glm::vec3 flow = std::cos(az) * frame.tangent + std::sin(az) * frame.bitangent;
  const glm::vec3 n = frame.normal;
  const float L = fibre.lengthMm;
  const float k = fibre.curvaturePerMm;
  const float th0 = fibre.elevationDeg * kDegToRad;
  const float delta = k * L;  // the arc's turn towards the skin
  const float th1 = th0 - delta;
  auto dir = [&](float th) { return std::cos(th) * flow + std::sin(th) * n; };
  glm::vec3 end;
  float handle;
  if (std::abs(delta) < 1e-4f) {
    end = L * dir(th0);
    handle = L / 3.0f;
  } else {
    // x(s) = (sin θ₀ − sin θ(s))/κ along the flow, y(s) = (cos θ(s) − cos θ₀)/κ along n,
    // with θ(s) = θ₀ − κ·s.
    end = ((std::sin(th0) - std::sin(th1)) / k) * flow + ((std::cos(th1) - std::cos(th0)) / k) * n;
    handle = (4.0f / 3.0f) * std::tan(delta / 4.0f) / k;
  }
  const glm::vec3 p0 = frame.root;
  const glm::vec3 p1 = p0 + handle * dir(th0);
  const glm::vec3 p3 = p0 + end;
  const glm::vec3 p2 = p3 - handle * dir(th1);
  const float r0 = rootRadiusMm, r3 = tipRadiusMm;
  out[0] = glm::vec4(p0, r0);
  out[1] = glm::vec4(p1, r0 + (r3 - r0) / 3.0f);
  out[2] = glm::vec4(p2, r0 + 2.0f * (r3 - r0) / 3.0f);
  out[3] = glm::vec4(p3, r3);
}

void fibreCurves(const face::Face& face, std::span<const glm::vec3> positions,
                 std::span<const glm::vec3> normals, std::vector<glm::vec4>& out) {
  const std::vector<face::Fibre>& fibres = face.fibres.fibres;
  out.resize(fibres.size() * kFibreControlPoints);
  for (std::size_t i = 0; i < fibres.size(); ++i) {
    const face::Fibre& f = fibres[i];
    fibreCurve(f, face.fibres.rootRadius(f.kind), face.fibres.tipRadius(f.kind),
               fibreFrame(face, f, positions, normals), &out[i * kFibreControlPoints]);
  }
}

void fibreCurvesOn(const face::Face& face, std::span<const FibreAnchor> anchors,
                   std::span<const glm::vec3> cagePositions,
                   std::span<const glm::vec3> surfacePositions,
                   std::span<const glm::vec3> surfaceNormals, std::vector<glm::vec4>& out) {
  const std::vector<face::Fibre>& fibres = face.fibres.fibres;
  out.resize(fibres.size() * kFibreControlPoints);
  for (std::size_t i = 0; i < fibres.size(); ++i) {
    const face::Fibre& f = fibres[i];
    fibreCurve(f, face.fibres.rootRadius(f.kind), face.fibres.tipRadius(f.kind),
               fibreFrameOn(face, f, anchors[i], cagePositions, surfacePositions, surfaceNormals),
               &out[i * kFibreControlPoints]);
  }
}

glm::vec3 bezierPoint(const glm::vec4 cp[kFibreControlPoints], float u) {
  const float v = 1.0f - u;
  return v * v * v * glm::vec3(cp[0]) + 3.0f * v * v * u * glm::vec3(cp[1]) +
         3.0f * v * u * u * glm::vec3(cp[2]) + u * u * u * glm::vec3(cp[3]);
}

glm::vec4 tracedFibreVertex(const glm::vec4 cp[kFibreControlPoints], std::size_t j) {
  const float u = static_cast<float>(j) / static_cast<float>(kFibreSegments);
  const float v = 1.0f - u;
  return v * v * v * cp[0] + 3.0f * v * v * u * cp[1] + 3.0f * v * u * u * cp[2] +
         u * u * u * cp[3];
}

glm::vec3 tracedFibrePoint(const glm::vec4 cp[kFibreControlPoints], float u) {
  const float x = std::clamp(u, 0.0f, 1.0f) * static_cast<float>(kFibreSegments);
  const std::size_t j = std::min(static_cast<std::size_t>(x), kFibreSegments - 1);
  const float t = x - static_cast<float>(j);
  return glm::vec3((1.0f - t) * tracedFibreVertex(cp, j) + t * tracedFibreVertex(cp, j + 1));
}

glm::vec3 bezierTangent(const glm::vec4 cp[kFibreControlPoints], float u) {
  const float v = 1.0f - u;
  return 3.0f * (v * v * glm::vec3(cp[1] - cp[0]) + 2.0f * v * u * glm::vec3(cp[2] - cp[1]) +
                 u * u * glm::vec3(cp[3] - cp[2]));
}

namespace {

/// The closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
glm::vec3 closestOnTriangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return a;
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + (d1 / (d1 - d3)) * ab;
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

SurfaceDistance::SurfaceDistance(const std::vector<glm::vec3>& positions,
                                 const std::vector<glm::uvec3>& triangles, float cellMm,
                                 float reachMm)
    : positions_(positions), triangles_(triangles), cell_(cellMm), reach_(reachMm) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  if (positions.empty()) lo = hi = glm::vec3(0.0f);
  origin_ = lo - glm::vec3(reach_);
  dims_ = glm::ivec3(glm::floor((hi - lo + 2.0f * reach_) / cell_)) + 1;
  const std::size_t cells = static_cast<std::size_t>(dims_.x) * dims_.y * dims_.z;
  std::vector<std::uint32_t> count(cells + 1, 0);
  auto forCells = [&](const glm::uvec3& t, auto&& fn) {
    const glm::vec3 a = positions[t.x], b = positions[t.y], c = positions[t.z];
    const glm::ivec3 c0 = glm::ivec3(glm::floor((glm::min(a, glm::min(b, c)) - origin_) / cell_));
    const glm::ivec3 c1 = glm::ivec3(glm::floor((glm::max(a, glm::max(b, c)) - origin_) / cell_));
    for (int z = std::max(0, c0.z); z <= std::min(dims_.z - 1, c1.z); ++z)
      for (int y = std::max(0, c0.y); y <= std::min(dims_.y - 1, c1.y); ++y)
        for (int x = std::max(0, c0.x); x <= std::min(dims_.x - 1, c1.x); ++x)
          fn((static_cast<std::size_t>(z) * dims_.y + y) * dims_.x + x);
  };
  bounds_.reserve(triangles.size());
  for (const glm::uvec3& t : triangles) {
    const glm::vec3 a = positions[t.x], b = positions[t.y], c = positions[t.z];
    const glm::vec3 m = (a + b + c) / 3.0f;
    bounds_.emplace_back(m, std::sqrt(std::max({glm::dot(a - m, a - m), glm::dot(b - m, b - m), glm::dot(c - m, c - m)})));
  }
  for (const glm::uvec3& t : triangles) forCells(t, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cellStart_ = count;
  cellTris_.resize(count[cells]);
  for (std::uint32_t i = 0; i < triangles.size(); ++i)
    forCells(triangles[i], [&](std::size_t c) { cellTris_[count[c]++] = i; });
}

float SurfaceDistance::signedDistance(glm::vec3 p) const {
  const glm::ivec3 c = glm::ivec3(glm::floor((p - origin_) / cell_));
  const int r = static_cast<int>(std::ceil(reach_ / cell_));
  float best = reach_ * reach_;
  float sign = 1.0f;
  // The closest triangle decides the sign; among triangles that share the closest point
  // (an edge or a corner), the one whose plane p is farthest from decides it.
  float bestPlane = -1.0f;
  for (int z = std::max(0, c.z - r); z <= std::min(dims_.z - 1, c.z + r); ++z)
    for (int y = std::max(0, c.y - r); y <= std::min(dims_.y - 1, c.y + r); ++y)
      for (int x = std::max(0, c.x - r); x <= std::min(dims_.x - 1, c.x + r); ++x) {
        const std::size_t cell = (static_cast<std::size_t>(z) * dims_.y + y) * dims_.x + x;
        for (std::uint32_t k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
          const glm::vec4 sphere = bounds_[cellTris_[k]];
          const float toSphere = glm::length(p - glm::vec3(sphere)) - sphere.w;
          if (toSphere > 0.0f && toSphere * toSphere > best * 1.0001f + 1e-10f) continue;
          const glm::uvec3 t = triangles_[cellTris_[k]];
          const glm::vec3 a = positions_[t.x], b = positions_[t.y], cc = positions_[t.z];
          const glm::vec3 q = closestOnTriangle(p, a, b, cc);
          const float d2 = glm::dot(p - q, p - q);
          if (d2 > best * 1.0001f + 1e-10f) continue;
          glm::vec3 n = glm::cross(b - a, cc - a);
          const float nl = glm::length(n);
          if (nl <= 0.0f) continue;
          n /= nl;
          const float plane = std::abs(glm::dot(p - a, n));
          if (d2 < best * 0.9999f - 1e-10f || plane > bestPlane) {
            best = std::min(best, d2);
            bestPlane = plane;
            sign = glm::dot(p - q, n) >= 0.0f ? 1.0f : -1.0f;
          }
        }
      }
  return sign * std::sqrt(best);
}

}  // namespace faceanim::deform
