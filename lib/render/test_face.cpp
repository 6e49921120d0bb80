#include "render/test_face.h"

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>

#include "face/skin_zones.h"

namespace faceanim::render {

namespace {

using face::Material;
using face::TriMesh;

constexpr float kPi = 3.14159265f;

/// Makes every triangle wind counter-clockwise seen from outside `inside`.
void orientOutwards(TriMesh& m, std::size_t firstTriangle, glm::vec3 inside,
                    bool radialXZ = false) {
  for (std::size_t i = firstTriangle; i < m.triangles.size(); ++i) {
    glm::uvec3& t = m.triangles[i];
    const glm::vec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
    glm::vec3 out = (a + b + c) / 3.0f - inside;
    if (radialXZ) out.y = 0.0f;
    if (glm::dot(glm::cross(b - a, c - a), out) < 0.0f) std::swap(t.y, t.z);
  }
}

/// Appends a UV sphere; `pole` chooses the axis through the poles (1 = y, 2 = z).
void appendSphere(TriMesh& m, glm::vec3 centre, glm::vec3 radii, int slices, int stacks, int pole,
                  const std::function<Material(glm::vec3)>& material) {
  const auto base = static_cast<unsigned>(m.positions.size());
  const std::size_t firstTriangle = m.triangles.size();
  auto place = [&](float theta, float phi) {
    // Unit sphere with its poles on the chosen axis.
    const float s = std::sin(theta);
    glm::vec3 u;
    if (pole == 1) {
      u = {s * std::sin(phi), std::cos(theta), s * std::cos(phi)};
    } else {
      u = {s * std::sin(phi), s * std::cos(phi), std::cos(theta)};
    }
    return centre + radii * u;
  };
  m.positions.push_back(place(0.0f, 0.0f));
  for (int j = 1; j < stacks; ++j) {
    const float theta = kPi * static_cast<float>(j) / static_cast<float>(stacks);
    for (int i = 0; i < slices; ++i) {
      m.positions.push_back(place(theta, 2.0f * kPi * static_cast<float>(i) / static_cast<float>(slices)));
    }
  }
  m.positions.push_back(place(kPi, 0.0f));
  const auto ns = static_cast<unsigned>(slices);
  const auto ring = [&](int j, int i) {
    return base + 1U + static_cast<unsigned>(j - 1) * ns + static_cast<unsigned>(i % slices);
  };
  const unsigned bottom = static_cast<unsigned>(m.positions.size()) - 1U;
  for (int i = 0; i < slices; ++i) {
    m.triangles.push_back({base, ring(1, i), ring(1, i + 1)});
    for (int j = 1; j + 1 < stacks; ++j) {
      m.triangles.push_back({ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)});
      m.triangles.push_back({ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)});
    }
    m.triangles.push_back({ring(stacks - 1, i), bottom, ring(stacks - 1, i + 1)});
  }
  orientOutwards(m, firstTriangle, centre);
  for (std::size_t t = firstTriangle; t < m.triangles.size(); ++t) {
    const glm::uvec3 tri = m.triangles[t];
    m.materials.push_back(
        material((m.positions[tri.x] + m.positions[tri.y] + m.positions[tri.z]) / 3.0f));
  }
}

/// A box with its own vertices per side, so that smooth normals stay flat.
void appendBox(TriMesh& m, glm::vec3 lo, glm::vec3 hi, Material material) {
  const glm::vec3 centre = (lo + hi) * 0.5f;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const auto base = static_cast<unsigned>(m.positions.size());
      const int a1 = (axis + 1) % 3;
      const int a2 = (axis + 2) % 3;
      for (int k = 0; k < 4; ++k) {
        glm::vec3 p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        p[a1] = (k == 1 || k == 2) ? hi[a1] : lo[a1];
        p[a2] = (k >= 2) ? hi[a2] : lo[a2];
        m.positions.push_back(p);
      }
      const std::size_t first = m.triangles.size();
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
      orientOutwards(m, first, centre);
      m.materials.push_back(material);
      m.materials.push_back(material);
    }
  }
}

Material headMaterial(glm::vec3 c) {
  const float ax = std::abs(c.x);
  if (c.y > 52.0f - 0.25f * c.z || (c.z < -95.0f && c.y > -25.0f)) return Material::kHair;
  if (c.y > 17.0f && c.y < 26.0f && ax > 10.0f && ax < 48.0f && c.z > -10.0f) {
    return Material::kBrow;
  }
  if (c.z > -30.0f) {
    const float dy = std::abs(c.y + 75.0f);
    if (ax < 20.0f && dy < 3.2f) return Material::kCavity;
    if (ax < 28.0f && dy < 10.0f - 5.0f * (ax / 28.0f) * (ax / 28.0f)) return Material::kLips;
  }
  return Material::kSkin;
}

Material eyeMaterial(glm::vec3 c) {
  const float angle = std::acos(std::clamp(glm::normalize(c).z, -1.0f, 1.0f));
  if (angle < 0.21f) return Material::kPupil;
  if (angle < 0.55f) return Material::kIris;
  return Material::kSclera;
}

}  // namespace

TriMesh makeSphere(glm::vec3 centre, glm::vec3 radii, int slices, int stacks, Material material) {
  TriMesh m;
  appendSphere(m, centre, radii, slices, stacks, 1, [material](glm::vec3) { return material; });
  return m;
}

face::Face makeTestFace() {
  face::Face f;
  f.name = "test face";
  f.source = "render::makeTestFace()";

  // Head: the front of the ellipsoid lies about 17 mm in front of the eye centres.
  appendSphere(f.skin, {0.0f, -15.0f, -67.0f}, {75.0f, 108.0f, 85.0f}, 80, 48, 1, headMaterial);
  // Neck: an open elliptic cylinder whose top is hidden inside the head.
  {
    TriMesh& m = f.skin;
    const auto base = static_cast<unsigned>(m.positions.size());
    const std::size_t first = m.triangles.size();
    constexpr int kSlices = 40;
    constexpr int kRings = 6;
    for (int j = 0; j <= kRings; ++j) {
      const float y = -95.0f - 100.0f * static_cast<float>(j) / static_cast<float>(kRings);
      for (int i = 0; i < kSlices; ++i) {
        const float phi = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(kSlices);
        m.positions.push_back({48.0f * std::sin(phi), y, -60.0f + 44.0f * std::cos(phi)});
      }
    }
    for (int j = 0; j < kRings; ++j) {
      for (int i = 0; i < kSlices; ++i) {
        const auto a = base + static_cast<unsigned>(j * kSlices + i);
        const auto b = base + static_cast<unsigned>(j * kSlices + (i + 1) % kSlices);
        const auto c = a + static_cast<unsigned>(kSlices);
        const auto d = b + static_cast<unsigned>(kSlices);
        m.triangles.push_back({a, c, d});
        m.triangles.push_back({a, d, b});
        m.materials.push_back(Material::kSkin);
        m.materials.push_back(Material::kSkin);
      }
    }
    orientOutwards(m, first, {0.0f, 0.0f, -60.0f}, true);
  }

  const std::size_t n = f.skin.positions.size();
  f.vertexTags.assign(n, face::VertexTag::kNone);
  f.regions.assign(n, face::Region::kUpper);
  f.jawWeights.assign(n, 0.0f);
  f.mirrorOf.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.mirrorOf[i] = static_cast<std::uint32_t>(i);

  // Teeth: boxes showing through the cavity slit (which lies at z ≈ 3.6 on the head).
  appendBox(f.upperTeeth, {-15.0f, -75.0f, -8.0f}, {15.0f, -71.0f, 5.5f}, Material::kTeeth);
  appendBox(f.lowerTeeth, {-14.0f, -79.0f, -9.0f}, {14.0f, -75.2f, 4.8f}, Material::kTeeth);

  // One eyeball at the origin looking down +z, placed at each eye centre by the pose.
  appendSphere(f.eyeball, glm::vec3(0.0f), glm::vec3(12.0f), 36, 24, 2, eyeMaterial);
  f.eyes[0].centre = {-32.0f, 0.0f, 0.0f};
  f.eyes[1].centre = {32.0f, 0.0f, 0.0f};
  f.eyes[0].radiusMm = 12.0f;
  f.eyes[1].radiusMm = 12.0f;

  f.jaw.jointRight = {-50.0f, -35.0f, -85.0f};
  f.jaw.jointLeft = {50.0f, -35.0f, -85.0f};
  f.skinZones = face::skinZonesFromLandmarks(f);
  return f;
}

}  // namespace faceanim::render
