#include "render/subdivision.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"

namespace faceanim::render {

namespace {

/// A sparse matrix in compressed rows.
struct Rows {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> sources;
  std::vector<float> weights;

  void add(std::uint32_t src, float w) {
    sources.push_back(src);
    weights.push_back(w);
  }
  void endRow() { offsets.push_back(static_cast<std::uint32_t>(sources.size())); }
  std::size_t rowCount() const { return offsets.size() - 1; }
};

/// What subdivision needs of a triangle mesh's connectivity.
struct Topology {
  std::vector<std::array<std::uint32_t, 2>> edgeEnds;
  std::vector<std::array<std::uint32_t, 2>>
      edgeOpposite;                      ///< the first two triangles' third vertices
  std::vector<std::uint32_t> edgeFaces;  ///< triangles on the edge
  std::vector<bool> edgeCrease;
  std::vector<std::array<std::uint32_t, 3>> triEdges;  ///< edges (v0v1, v1v2, v2v0)
  std::vector<std::vector<std::uint32_t>> neighbours;  ///< per vertex, in edge order
  std::vector<std::vector<std::uint32_t>> creaseNeighbours;

  bool crease(std::uint32_t e) const { return edgeCrease[e]; }
};

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

/// The topology of `triangles`; an edge is a crease when it does not have exactly two
/// triangles or its key is in `creases`.
Topology topologyOf(std::size_t vertexCount, const std::vector<glm::uvec3>& triangles,
                    const std::unordered_set<std::uint64_t>& creases) {
  Topology t;
  std::unordered_map<std::uint64_t, std::uint32_t> edgeOf;
  edgeOf.reserve(triangles.size() * 2);
  t.triEdges.resize(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const std::array<std::uint32_t, 3> v{triangles[i].x, triangles[i].y, triangles[i].z};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = v[k];
      const std::uint32_t b = v[(k + 1) % 3];
      const std::uint32_t c = v[(k + 2) % 3];
      if (a >= vertexCount || b >= vertexCount || c >= vertexCount) {
        throw core::InternalError(fmt::format("triangle {} indexes a vertex out of range", i));
      }
      const std::uint64_t key = edgeKey(a, b);
      auto [it, inserted] = edgeOf.try_emplace(key, static_cast<std::uint32_t>(t.edgeEnds.size()));
      if (inserted) {
        t.edgeEnds.push_back({std::min(a, b), std::max(a, b)});
        t.edgeOpposite.push_back({c, c});
        t.edgeFaces.push_back(0);
      }
      const std::uint32_t e = it->second;
      if (t.edgeFaces[e] == 1) t.edgeOpposite[e][1] = c;
      ++t.edgeFaces[e];
      t.triEdges[i][static_cast<std::size_t>(k)] = e;
    }
  }
  t.edgeCrease.resize(t.edgeEnds.size());
  for (std::uint32_t e = 0; e < t.edgeEnds.size(); ++e) {
    t.edgeCrease[e] =
        t.edgeFaces[e] != 2 || creases.contains(edgeKey(t.edgeEnds[e][0], t.edgeEnds[e][1]));
  }
  t.neighbours.resize(vertexCount);
  t.creaseNeighbours.resize(vertexCount);
  for (std::uint32_t e = 0; e < t.edgeEnds.size(); ++e) {
    const auto [a, b] = t.edgeEnds[e];
    t.neighbours[a].push_back(b);
    t.neighbours[b].push_back(a);
    if (t.crease(e)) {
      t.creaseNeighbours[a].push_back(b);
      t.creaseNeighbours[b].push_back(a);
    }
  }
  return t;
}

/// Loop's β(n) (Loop 1987, §3.2).
double loopBeta(std::size_t n) {
  const double c = 0.375 + 0.25 * std::cos(2.0 * std::numbers::pi / static_cast<double>(n));
  return (0.625 - c * c) / static_cast<double>(n);
}

enum class VertexKind { kSmooth, kCrease, kCorner };

VertexKind kindOf(const Topology& t, std::uint32_t v) {
  const std::size_t creases = t.creaseNeighbours[v].size();
  if (creases == 0) return t.neighbours[v].size() >= 3 ? VertexKind::kSmooth : VertexKind::kCorner;
  return creases == 2 ? VertexKind::kCrease : VertexKind::kCorner;
}

/// The old vertex's new position (even rule) or, with `limit`, its limit point.
void vertexRow(const Topology& t, std::uint32_t v, bool limit, Rows& rows) {
  switch (kindOf(t, v)) {
    case VertexKind::kSmooth: {
      const std::size_t n = t.neighbours[v].size();
      const double beta = loopBeta(n);
      if (limit) {
        const double omega = 3.0 / (8.0 * beta);
        const double inv = 1.0 / (omega + static_cast<double>(n));
        rows.add(v, static_cast<float>(omega * inv));
        for (std::uint32_t p : t.neighbours[v]) rows.add(p, static_cast<float>(inv));
      } else {
        rows.add(v, static_cast<float>(1.0 - static_cast<double>(n) * beta));
        for (std::uint32_t p : t.neighbours[v]) rows.add(p, static_cast<float>(beta));
      }
      break;
    }
    case VertexKind::kCrease:
      rows.add(v, limit ? 2.0f / 3.0f : 0.75f);
      for (std::uint32_t p : t.creaseNeighbours[v]) rows.add(p, limit ? 1.0f / 6.0f : 0.125f);
      break;
    case VertexKind::kCorner:
      rows.add(v, 1.0f);
      break;
  }
  rows.endRow();
}

/// A × B: rows of A over B's rows, giving rows over B's sources. Each row's sources in
/// ascending order.
Rows compose(const Rows& a, const Rows& b, std::size_t sourceCount) {
  Rows out;
  out.offsets.reserve(a.rowCount() + 1);
  std::vector<double> acc(sourceCount, 0.0);
  std::vector<std::uint32_t> touched;
  for (std::size_t r = 0; r < a.rowCount(); ++r) {
    touched.clear();
    for (std::uint32_t k = a.offsets[r]; k < a.offsets[r + 1]; ++k) {
      const std::uint32_t mid = a.sources[k];
      for (std::uint32_t j = b.offsets[mid]; j < b.offsets[mid + 1]; ++j) {
        const std::uint32_t src = b.sources[j];
        if (acc[src] == 0.0) touched.push_back(src);
        acc[src] += static_cast<double>(a.weights[k]) * static_cast<double>(b.weights[j]);
      }
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (std::uint32_t src : touched) {
      if (acc[src] != 0.0) out.add(src, static_cast<float>(acc[src]));
      acc[src] = 0.0;
    }
    out.endRow();
  }
  return out;
}

/// The edges of `m` where its two triangles' planes meet at more than `angleDeg`, and
/// those between two materials.
std::unordered_set<std::uint64_t> sharpEdges(const face::TriMesh& m, float angleDeg) {
  std::unordered_map<std::uint64_t, std::pair<glm::vec3, face::Material>> first;
  std::unordered_set<std::uint64_t> sharp;
  const float cosMax = std::cos(glm::radians(angleDeg));
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const glm::uvec3 t = m.triangles[i];
    const face::Material material = i < m.materials.size() ? m.materials[i] : face::Material::kSkin;
    const glm::vec3 n =
        glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    const float len = glm::length(n);
    const glm::vec3 u = len > 0.0f ? n / len : glm::vec3(0.0f);
    const std::array<std::uint32_t, 3> v{t.x, t.y, t.z};
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = edgeKey(v[k], v[(k + 1) % 3]);
      auto [it, inserted] = first.try_emplace(key, u, material);
      if (!inserted && (glm::dot(it->second.first, u) < cosMax || it->second.second != material))
        sharp.insert(key);
    }
  }
  return sharp;
}

}  // namespace

LoopSubdivision loopSubdivide(const face::TriMesh& cage, int levels, float creaseAngleDeg) {
  if (levels < 0 || levels > kMaxSubdivisionLevels) {
    throw core::InternalError(
        fmt::format("{} subdivision levels (0 to {})", levels, kMaxSubdivisionLevels));
  }
  const std::size_t cageVertices = cage.positions.size();
  Rows total;
  for (std::uint32_t v = 0; v < cageVertices; ++v) {
    total.add(v, 1.0f);
    total.endRow();
  }
  std::vector<glm::uvec3> triangles = cage.triangles;
  std::vector<face::Material> materials = cage.materials;
  materials.resize(triangles.size(), face::Material::kSkin);
  std::vector<std::uint32_t> parent(triangles.size());
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  std::size_t vertices = cageVertices;

  std::unordered_set<std::uint64_t> creases;
  if (levels > 0) creases = sharpEdges(cage, creaseAngleDeg);
  for (int level = 0; level < levels; ++level) {
    const Topology t = topologyOf(vertices, triangles, creases);
    Rows step;
    for (std::uint32_t v = 0; v < vertices; ++v) vertexRow(t, v, false, step);
    for (std::uint32_t e = 0; e < t.edgeEnds.size(); ++e) {
      const auto [a, b] = t.edgeEnds[e];
      if (t.crease(e)) {
        step.add(a, 0.5f);
        step.add(b, 0.5f);
      } else {
        step.add(a, 0.375f);
        step.add(b, 0.375f);
        step.add(t.edgeOpposite[e][0], 0.125f);
        step.add(t.edgeOpposite[e][1], 0.125f);
      }
      step.endRow();
    }
    std::vector<glm::uvec3> refined;
    std::vector<face::Material> refinedMaterials;
    std::vector<std::uint32_t> refinedParent;
    refined.reserve(4 * triangles.size());
    const auto mid = [&](std::size_t tri, int k) {
      return static_cast<std::uint32_t>(vertices + t.triEdges[tri][static_cast<std::size_t>(k)]);
    };
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const glm::uvec3 v = triangles[i];
      const std::uint32_t m01 = mid(i, 0), m12 = mid(i, 1), m20 = mid(i, 2);
      refined.insert(refined.end(), {glm::uvec3(v.x, m01, m20), glm::uvec3(m01, v.y, m12),
                                     glm::uvec3(m20, m12, v.z), glm::uvec3(m01, m12, m20)});
      for (int k = 0; k < 4; ++k) {
        refinedMaterials.push_back(materials[i]);
        refinedParent.push_back(parent[i]);
      }
    }
    // A crease's halves stay creases.
    std::unordered_set<std::uint64_t> refinedCreases;
    for (std::uint32_t e = 0; e < t.edgeEnds.size(); ++e) {
      if (!t.crease(e) || t.edgeFaces[e] != 2) continue;
      const auto m = static_cast<std::uint32_t>(vertices + e);
      refinedCreases.insert(edgeKey(t.edgeEnds[e][0], m));
      refinedCreases.insert(edgeKey(m, t.edgeEnds[e][1]));
    }
    creases = std::move(refinedCreases);
    total = compose(step, total, cageVertices);
    vertices += t.edgeEnds.size();
    triangles = std::move(refined);
    materials = std::move(refinedMaterials);
    parent = std::move(refinedParent);
  }
  if (levels > 0) {
    const Topology t = topologyOf(vertices, triangles, creases);
    Rows limit;
    for (std::uint32_t v = 0; v < vertices; ++v) vertexRow(t, v, true, limit);
    total = compose(limit, total, cageVertices);
  }

  LoopSubdivision s;
  s.levels = levels;
  s.offsets = std::move(total.offsets);
  s.sources = std::move(total.sources);
  s.weights = std::move(total.weights);
  s.mesh.triangles = std::move(triangles);
  s.mesh.materials = std::move(materials);
  s.parentTriangle = std::move(parent);
  s.mesh.positions.resize(s.vertexCount());
  s.apply(cage.positions, s.mesh.positions.data());
  return s;
}

LoopSubdivision::SurfacePoint LoopSubdivision::locate(std::uint32_t cageTriangle,
                                                      glm::vec2 bary) const {
  glm::vec3 b(1.0f - bary.x - bary.y, bary.x, bary.y);
  std::uint32_t tri = cageTriangle;
  // loopSubdivide's children of (v0, v1, v2): (v0, m01, m20), (m01, v1, m12),
  // (m20, m12, v2), (m01, m12, m20), at 4·parent + k.
  for (int level = 0; level < levels; ++level) {
    std::uint32_t k = 3;
    if (b.x >= 0.5f) {
      k = 0;
      b = {2.0f * b.x - 1.0f, 2.0f * b.y, 2.0f * b.z};
    } else if (b.y >= 0.5f) {
      k = 1;
      b = {2.0f * b.x, 2.0f * b.y - 1.0f, 2.0f * b.z};
    } else if (b.z >= 0.5f) {
      k = 2;
      b = {2.0f * b.x, 2.0f * b.y, 2.0f * b.z - 1.0f};
    } else {
      b = {1.0f - 2.0f * b.z, 1.0f - 2.0f * b.x, 1.0f - 2.0f * b.y};
    }
    tri = 4 * tri + k;
  }
  return {tri, b};
}

void LoopSubdivision::apply(std::span<const glm::vec3> cage, glm::vec3* out) const {
  const std::size_t rows = vertexCount();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 2048),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                        glm::vec3 p(0.0f);
                        for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
                          p += weights[k] * cage[sources[k]];
                        out[i] = p;
                      }
                    });
}

VertexAttributes subdivideAttributes(const VertexAttributes& cage, const LoopSubdivision& s) {
  VertexAttributes out;
  if (cage.empty()) return out;
  out.resize(s.vertexCount());
  for (std::size_t r = 0; r < s.vertexCount(); ++r) {
    for (std::size_t a = 0; a < kVertexAttributeCount; ++a) {
      const auto attribute = static_cast<VertexAttribute>(a);
      float v = 0.0f;
      for (std::uint32_t k = s.offsets[r]; k < s.offsets[r + 1]; ++k)
        v += s.weights[k] * cage.get(s.sources[k], attribute);
      out.set(r, attribute, v);
    }
  }
  return out;
}

}  // namespace faceanim::render
