// Teeth, gums and the eyeball of the default face.

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "facegen.h"
#include "sculpt.h"

namespace faceanim::facegen {
namespace {

using face::Material;
using face::TriMesh;
using glm::uvec3;
using glm::vec3;

constexpr float kPi = 3.14159265358979f;

float spow(float v, float e) { return (v < 0.0f ? -1.0f : 1.0f) * std::pow(std::abs(v), e); }

/// A rounded box (superellipsoid) in the frame (tangent, up, normal) at `c`, with half
/// sizes `h`; `taper` thins it along `normal` towards the −up end (1 = no taper).
void superellipsoid(TriMesh& mesh, const vec3& c, const vec3& tangent, const vec3& up,
                    const vec3& normal, const vec3& h, float exponent, float taper, Material mat) {
  constexpr int kLat = 6, kLon = 12;
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  auto point = [&](float u, float v) {
    const float cu = std::cos(u), su = std::sin(u);
    float lx = h.x * spow(cu, exponent) * spow(std::cos(v), exponent);
    float ly = h.y * spow(su, exponent);
    float lz = h.z * spow(cu, exponent) * spow(std::sin(v), exponent);
    const float along = (ly / h.y + 1.0f) * 0.5f;  // 0 at the −up end
    lz *= taper + (1.0f - taper) * along;
    return c + lx * tangent + ly * up + lz * normal;
  };
  mesh.positions.push_back(point(-kPi / 2.0f, 0.0f));
  for (int la = 1; la < kLat; ++la)
    for (int lo = 0; lo < kLon; ++lo)
      mesh.positions.push_back(point(-kPi / 2.0f + kPi * static_cast<float>(la) / kLat,
                                     2.0f * kPi * static_cast<float>(lo) / kLon));
  mesh.positions.push_back(point(kPi / 2.0f, 0.0f));
  const std::uint32_t south = base, north = base + 1 + (kLat - 1) * kLon;
  auto id = [&](int la, int lo) {
    return base + 1 + static_cast<std::uint32_t>((la - 1) * kLon + (lo % kLon));
  };
  std::vector<uvec3> tris;
  for (int lo = 0; lo < kLon; ++lo) {
    tris.emplace_back(south, id(1, lo + 1), id(1, lo));
    tris.emplace_back(north, id(kLat - 1, lo), id(kLat - 1, lo + 1));
  }
  for (int la = 1; la + 1 < kLat; ++la)
    for (int lo = 0; lo < kLon; ++lo) {
      tris.emplace_back(id(la, lo), id(la, lo + 1), id(la + 1, lo + 1));
      tris.emplace_back(id(la, lo), id(la + 1, lo + 1), id(la + 1, lo));
    }
  // Orient outwards: the frame may be left-handed.
  vec3 sum(0.0f);
  for (const uvec3& t : tris) {
    const vec3 &a = mesh.positions[t.x], &b = mesh.positions[t.y], &cc = mesh.positions[t.z];
    sum += glm::dot(glm::cross(b - a, cc - a), (a + b + cc) / 3.0f - c) > 0.0f ? vec3(1.0f) : vec3(-1.0f);
  }
  const bool flip = sum.x < 0.0f;
  for (const uvec3& t : tris) {
    mesh.triangles.push_back(flip ? uvec3(t.x, t.z, t.y) : t);
    mesh.materials.push_back(mat);
  }
}

/// Mirrors every vertex and triangle of `mesh` into x > 0 (the meshes are built for the
/// face's right side).
void mirrorInto(TriMesh& mesh) {
  const auto n = static_cast<std::uint32_t>(mesh.positions.size());
  const std::size_t nt = mesh.triangles.size();
  for (std::uint32_t i = 0; i < n; ++i) {
    const vec3 p = mesh.positions[i];
    mesh.positions.emplace_back(-p.x, p.y, p.z);
  }
  for (std::size_t t = 0; t < nt; ++t) {
    const uvec3 tr = mesh.triangles[t];
    mesh.triangles.emplace_back(tr.x + n, tr.z + n, tr.y + n);
    mesh.materials.push_back(mesh.materials[t]);
  }
}

struct Tooth {
  float widthMm, lengthMm, thicknessMm, exponent, edgeTaper;
};

/// One side's teeth (incisors, lateral incisor, canine, two premolars, first molar)
/// along a parabolic arch z = frontZ − curve·x², labial faces on the arch.
void buildArch(TriMesh& mesh, const Tooth* teeth, int count, float frontZ, float curve, float edgeY,
               float direction /* +1: crowns grow up (upper), −1: down (lower) */) {
  // Arc length along the arch from the midline, sampled finely.
  std::vector<float> xs, ss;
  float s = 0.0f;
  for (int i = 0; i <= 600; ++i) {
    const float x = static_cast<float>(i) * 0.06f;
    if (i > 0) {
      const float dx = 0.06f, dz = curve * (x * x - (x - dx) * (x - dx));
      s += std::sqrt(dx * dx + dz * dz);
    }
    xs.push_back(x);
    ss.push_back(s);
  }
  auto xAt = [&](float arc) {
    const auto it = std::lower_bound(ss.begin(), ss.end(), arc);
    return xs[static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - ss.begin(), 600))];
  };
  float arc = 0.15f;
  for (int t = 0; t < count; ++t) {
    const Tooth& tooth = teeth[t];
    const float mid = arc + tooth.widthMm * 0.5f;
    arc += tooth.widthMm + 0.3f;
    const float x = xAt(mid);
    const vec3 onArch{-x, 0.0f, frontZ - curve * x * x};
    const vec3 tangent = glm::normalize(vec3(-1.0f, 0.0f, 2.0f * curve * x));  // along the arch, outwards
    const vec3 normal = glm::normalize(vec3(-2.0f * curve * x, 0.0f, -1.0f) * -1.0f);  // labial
    // Occlusal level rises a little towards the back (curve of Spee).
    const float edge = edgeY + direction * 0.04f * mid;
    const vec3 centre = onArch - normal * (tooth.thicknessMm * 0.5f) +
                        vec3(0.0f, edge + direction * tooth.lengthMm * 0.5f, 0.0f);
    const vec3 up = vec3(0.0f, direction, 0.0f);
    superellipsoid(mesh, centre, tangent, up, normal,
                   {tooth.widthMm * 0.5f, tooth.lengthMm * 0.5f, tooth.thicknessMm * 0.5f},
                   tooth.exponent, tooth.edgeTaper, Material::kTeeth);
    // The gum over the tooth's neck.
    const vec3 gum = onArch - normal * (tooth.thicknessMm * 0.5f - 0.3f) +
                     vec3(0.0f, edge + direction * (tooth.lengthMm + 1.6f), 0.0f);
    superellipsoid(mesh, gum, tangent, up, normal,
                   {tooth.widthMm * 0.5f + 0.9f, 3.8f, tooth.thicknessMm * 0.5f + 1.2f}, 0.6f, 1.0f,
                   Material::kGums);
  }
}

}  // namespace

void buildParts(face::Face& face) {
  // Upper central incisor 8.6 × 10.2 mm (face-facts.md); overjet and overbite 2.5 mm.
  constexpr Tooth kUpper[] = {{8.6f, 10.2f, 6.8f, 0.45f, 0.3f}, {6.6f, 8.8f, 6.0f, 0.5f, 0.35f},
                              {7.6f, 10.0f, 7.8f, 0.6f, 0.45f}, {7.0f, 8.0f, 8.8f, 0.55f, 0.8f},
                              {6.6f, 7.5f, 9.0f, 0.55f, 0.8f},  {10.0f, 7.0f, 10.5f, 0.5f, 0.85f}};
  constexpr Tooth kLower[] = {{5.4f, 9.0f, 5.8f, 0.45f, 0.35f}, {5.9f, 9.5f, 6.0f, 0.5f, 0.35f},
                              {6.9f, 11.0f, 7.2f, 0.6f, 0.45f}, {7.0f, 8.0f, 7.8f, 0.55f, 0.8f},
                              {7.1f, 8.0f, 8.4f, 0.55f, 0.8f},  {11.0f, 7.5f, 10.0f, 0.5f, 0.85f}};
  constexpr float kUpperFrontZ = 12.0f;
  constexpr float kUpperEdgeY = kStomionY - 2.3f;  // ~2 mm of incisor shows below the upper lip
  constexpr float kOverjet = 2.5f, kOverbite = 2.5f;
  face.upperTeeth = {};
  face.lowerTeeth = {};
  buildArch(face.upperTeeth, kUpper, 6, kUpperFrontZ, 0.045f, kUpperEdgeY, 1.0f);
  // The lower incisors' labial faces sit behind the upper incisal edge (whose middle is
  // ~0.9 mm behind the upper labial face) by the overjet, their edges above it by the
  // overbite.
  buildArch(face.lowerTeeth, kLower, 6, kUpperFrontZ - 0.9f - kOverjet, 0.050f,
            kUpperEdgeY + kOverbite, -1.0f);
  mirrorInto(face.upperTeeth);
  mirrorInto(face.lowerTeeth);

  // The eyeball: a sphere of radius 12 looking down +z; the iris (11.7 mm) a flat disc
  // set just inside the sphere, the pupil 4 mm.
  TriMesh& e = face.eyeball;
  e = {};
  constexpr int kLon = 32;
  const float irisPolar = std::asin(kIrisRadius / kEyeRadius);
  const float irisZ = kEyeRadius * std::cos(irisPolar);
  // Rings from the front: pupil centre, pupil and iris rings on the disc, then the sclera.
  std::vector<float> radius, zs;
  std::vector<Material> bandMat;  // material of the band inside ring r
  for (float r : {1.0f, kPupilRadius}) {
    radius.push_back(r);
    zs.push_back(irisZ - 0.05f);
    bandMat.push_back(Material::kPupil);
  }
  for (float r : {3.2f, 4.5f, kIrisRadius}) {
    radius.push_back(r);
    zs.push_back(irisZ - 0.25f * (kIrisRadius - r) / kIrisRadius);
    bandMat.push_back(Material::kIris);
  }
  constexpr int kScleraRings = 12;
  for (int k = 1; k <= kScleraRings; ++k) {
    const float polar = irisPolar + (3.0f - irisPolar) * static_cast<float>(k) / kScleraRings;
    radius.push_back(kEyeRadius * std::sin(polar));
    zs.push_back(kEyeRadius * std::cos(polar));
    bandMat.push_back(Material::kSclera);
  }
  e.positions.emplace_back(0.0f, 0.0f, irisZ - 0.05f);
  for (std::size_t r = 0; r < radius.size(); ++r)
    for (int lo = 0; lo < kLon; ++lo) {
      const float a = 2.0f * kPi * static_cast<float>(lo) / kLon;
      e.positions.emplace_back(radius[r] * std::cos(a), radius[r] * std::sin(a), zs[r]);
    }
  e.positions.emplace_back(0.0f, 0.0f, -kEyeRadius);
  auto id = [&](std::size_t r, int lo) {
    return static_cast<std::uint32_t>(1 + r * kLon + static_cast<std::size_t>(lo % kLon));
  };
  for (int lo = 0; lo < kLon; ++lo) {
    e.triangles.emplace_back(0u, id(0, lo), id(0, lo + 1));
    e.materials.push_back(Material::kPupil);
  }
  for (std::size_t r = 0; r + 1 < radius.size(); ++r)
    for (int lo = 0; lo < kLon; ++lo) {
      e.triangles.emplace_back(id(r, lo), id(r + 1, lo), id(r + 1, lo + 1));
      e.triangles.emplace_back(id(r, lo), id(r + 1, lo + 1), id(r, lo + 1));
      e.materials.push_back(bandMat[r + 1]);
      e.materials.push_back(bandMat[r + 1]);
    }
  const auto back = static_cast<std::uint32_t>(e.positions.size() - 1);
  for (int lo = 0; lo < kLon; ++lo) {
    e.triangles.emplace_back(back, id(radius.size() - 1, lo + 1), id(radius.size() - 1, lo));
    e.materials.push_back(Material::kSclera);
  }
}

}  // namespace faceanim::facegen
