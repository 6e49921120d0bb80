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

float spow(float v, float e) { return (v < 0.0f ? -1.0f : 1.0f) * std::pow(std::abs(v), e); }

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
  float widthMm;      ///< mesiodistal crown width (along the arch)
  float lengthMm;     ///< crown height, incisal edge (or cusp tip) to the gum margin
  float thickMm;      ///< labio-lingual thickness at the neck
  float edgeThickMm;  ///< thickness at the incisal edge / occlusal table
  float cuspMm;       ///< how far the edge's corners sit above a pointed cusp (canines)
  float edgeRiseMm;   ///< the edge's height above the central incisors' (smile arc)
  float tilt;         ///< crown inclination: the neck lies this much lingual per mm of height
};

/// The dental arch of one side: a parabola z = frontZ − curve·x² in the occlusal plane,
/// with x(arc) tabulated by arc length from the midline.
struct Arch {
  float frontZ, curve;
  std::vector<float> xs, ss;
  Arch(float fz, float c) : frontZ(fz), curve(c) {
    float s = 0.0f;
    for (int i = 0; i <= 1000; ++i) {
      const float x = static_cast<float>(i) * 0.05f;
      if (i > 0) {
        const float dx = 0.05f, dz = curve * (x * x - (x - dx) * (x - dx));
        s += std::sqrt(dx * dx + dz * dz);
      }
      xs.push_back(x);
      ss.push_back(s);
    }
  }
  float xAt(float arc) const {
    const auto it = std::lower_bound(ss.begin(), ss.end(), arc);
    const auto i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - ss.begin(), 1, 1000));
    const float t = (arc - ss[i - 1]) / (ss[i] - ss[i - 1]);
    return xs[i - 1] + std::clamp(t, 0.0f, 1.0f) * (xs[i] - xs[i - 1]);
  }
  /// The point on the arch (right side, x ≤ 0), its tangent (outwards along the arch) and
  /// its labial normal, at arc length `arc` from the midline.
  void frame(float arc, vec3& p, vec3& tangent, vec3& normal) const {
    const float x = xAt(arc);
    p = {-x, 0.0f, frontZ - curve * x * x};
    tangent = glm::normalize(vec3(-1.0f, 0.0f, -2.0f * curve * x));
    normal = glm::normalize(vec3(-2.0f * curve * x, 0.0f, 1.0f));
  }
};

/// Fans a closed ring of vertices to a centre vertex; `flip` reverses the winding.
void capRing(TriMesh& mesh, std::uint32_t centre, const std::vector<std::uint32_t>& ring, bool flip,
             Material mat) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const std::uint32_t a = ring[i], b = ring[(i + 1) % ring.size()];
    mesh.triangles.push_back(flip ? uvec3(centre, b, a) : uvec3(centre, a, b));
    mesh.materials.push_back(mat);
  }
}

/// Stitches consecutive closed rings (each the same size) into a tube.
void tube(TriMesh& mesh, const std::vector<std::vector<std::uint32_t>>& rings, bool flip, Material mat) {
  for (std::size_t r = 0; r + 1 < rings.size(); ++r)
    for (std::size_t i = 0; i < rings[r].size(); ++i) {
      const std::size_t j = (i + 1) % rings[r].size();
      const std::uint32_t a = rings[r][i], b = rings[r][j], c = rings[r + 1][j], d = rings[r + 1][i];
      mesh.triangles.push_back(flip ? uvec3(a, c, b) : uvec3(a, b, c));
      mesh.triangles.push_back(flip ? uvec3(a, d, c) : uvec3(a, c, d));
      mesh.materials.push_back(mat);
      mesh.materials.push_back(mat);
    }
}

/// Makes the triangles added since `firstTri` face away from `inside` (a point inside
/// the closed part just built).
void orientOutwards(TriMesh& mesh, std::size_t firstTri, const vec3& inside) {
  float vote = 0.0f;
  for (std::size_t t = firstTri; t < mesh.triangles.size(); ++t) {
    const uvec3 tr = mesh.triangles[t];
    const vec3 &a = mesh.positions[tr.x], &b = mesh.positions[tr.y], &c = mesh.positions[tr.z];
    vote += glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - inside);
  }
  if (vote < 0.0f)
    for (std::size_t t = firstTri; t < mesh.triangles.size(); ++t)
      std::swap(mesh.triangles[t].y, mesh.triangles[t].z);
}

/// One crown: rings of a rounded-rectangle cross-section (width along the arch, thickness
/// labio-lingually) from the incisal edge (v = 0) up to the neck (v = 1), the labial face
/// on the arch and a little convex, narrower at the neck than at the contact points, thin
/// at an incisor's edge; a canine's edge rises from its cusp to its corners.
void crown(TriMesh& mesh, const vec3& edgePoint, const vec3& tangent, const vec3& up, const vec3& normal,
           const Tooth& t) {
  constexpr int kAround = 24, kRings = 9;
  const std::size_t firstTri = mesh.triangles.size();
  std::vector<std::vector<std::uint32_t>> rings;
  for (int r = 0; r < kRings; ++r) {
    const float v = static_cast<float>(r) / (kRings - 1);
    // Rounded at the incisal corners, widest at the contact points (incisal third),
    // narrower at the neck (cemento-enamel junction).
    const float corner = r == 0 ? 0.8f : (r == 1 ? 0.95f : 1.0f);
    const float hw = 0.5f * t.widthMm * corner * (1.0f - 0.22f * smoothstep(0.3f, 1.0f, v));
    const float th = t.edgeThickMm + (t.thickMm - t.edgeThickMm) * std::pow(v, 0.8f);
    const float bulge = 0.45f * std::sin(kPi * std::min(v * 1.3f, 1.0f));
    std::vector<std::uint32_t> ring;
    for (int i = 0; i < kAround; ++i) {
      const float a = 2.0f * kPi * (static_cast<float>(i) + 0.5f) / kAround;
      const float ct = spow(std::cos(a), 0.55f), st = spow(std::sin(a), 0.55f);
      // The labial half (st > 0) is flatter than the lingual half (cingulum).
      const float lab = st > 0.0f ? bulge : 0.0f;
      const float nOff = -0.5f * th + st * (0.5f * th) + lab * st;
      const float edgeLift = t.cuspMm * std::pow(std::abs(ct), 1.5f) * (1.0f - v);
      const float h = v * t.lengthMm + edgeLift + (r == 0 ? 0.15f * (1.0f - std::abs(st)) : 0.0f);
      const vec3 p = edgePoint + ct * hw * tangent + nOff * normal + h * up;
      mesh.positions.push_back(p);
      ring.push_back(static_cast<std::uint32_t>(mesh.positions.size() - 1));
    }
    rings.push_back(ring);
  }
  const vec3 centre0 = edgePoint - 0.5f * t.edgeThickMm * normal - 0.1f * up;
  const vec3 centre1 = edgePoint - 0.5f * t.thickMm * normal + (t.lengthMm + 0.4f) * up;
  const vec3 inside = edgePoint - 0.5f * t.thickMm * normal + 0.5f * t.lengthMm * up;
  mesh.positions.push_back(centre0);
  const auto c0 = static_cast<std::uint32_t>(mesh.positions.size() - 1);
  mesh.positions.push_back(centre1);
  const auto c1 = static_cast<std::uint32_t>(mesh.positions.size() - 1);
  tube(mesh, rings, false, Material::kTeeth);
  capRing(mesh, c0, rings.front(), true, Material::kTeeth);
  capRing(mesh, c1, rings.back(), false, Material::kTeeth);
  orientOutwards(mesh, firstTri, inside);
}

/// One side's teeth (central and lateral incisors, canine, two premolars, two molars)
/// touching along the arch, and the gum: one continuous band over the alveolar ridge whose
/// margin scallops up over each crown and down between them (the papillae).
/// `direction` +1: crowns grow up from the edge (upper), −1: down (lower).
void buildArch(TriMesh& mesh, const Tooth* teeth, int count, const Arch& arch, float edgeY, float direction) {
  constexpr float kContactOverlapMm = 0.25f;  // neighbours touch (no slit of mouth showing between)
  std::vector<float> centres, starts;
  float arc = 0.0f;
  for (int i = 0; i < count; ++i) {
    starts.push_back(arc);
    centres.push_back(arc + 0.5f * teeth[i].widthMm);
    arc += teeth[i].widthMm - kContactOverlapMm;
  }
  const float archEnd = arc + kContactOverlapMm;
  auto upAt = [&](const vec3& normal, float tilt) {
    return glm::normalize(vec3(0.0f, direction, 0.0f) - tilt * normal);
  };
  for (int i = 0; i < count; ++i) {
    const Tooth& t = teeth[i];
    vec3 p, tangent, normal;
    arch.frame(centres[static_cast<std::size_t>(i)], p, tangent, normal);
    // The curve of Spee: the occlusal level rises a little towards the back.
    const float edge = edgeY + direction * (t.edgeRiseMm + 0.03f * centres[static_cast<std::size_t>(i)]);
    crown(mesh, p + vec3(0.0f, edge, 0.0f), tangent, upAt(normal, t.tilt), normal, t);
  }
  // The gum band, sampled along the arch.
  auto toothAt = [&](float s) {
    int i = 0;
    while (i + 1 < count && s > starts[static_cast<std::size_t>(i + 1)] + 0.5f * kContactOverlapMm) ++i;
    return i;
  };
  auto smoothAt = [&](float s, auto field) {  // a tooth property interpolated between centres
    if (s <= centres.front()) return field(teeth[0]);
    for (int i = 0; i + 1 < count; ++i)
      if (s <= centres[static_cast<std::size_t>(i + 1)]) {
        const float u = (s - centres[static_cast<std::size_t>(i)]) /
                        (centres[static_cast<std::size_t>(i + 1)] - centres[static_cast<std::size_t>(i)]);
        return field(teeth[i]) + u * (field(teeth[i + 1]) - field(teeth[i]));
      }
    return field(teeth[count - 1]);
  };
  const std::size_t firstTri = mesh.triangles.size();
  std::vector<std::vector<std::uint32_t>> rings;
  const int samples = static_cast<int>(std::ceil(archEnd / 0.45f));
  for (int k = 0; k <= samples; ++k) {
    const float s = archEnd * static_cast<float>(k) / static_cast<float>(samples);
    vec3 p, tangent, normal;
    arch.frame(s, p, tangent, normal);
    const int ti = toothAt(s);
    const Tooth& t = teeth[ti];
    const float len = smoothAt(s, [](const Tooth& x) { return x.lengthMm; });
    const float thick = smoothAt(s, [](const Tooth& x) { return x.thickMm; });
    const float tilt = smoothAt(s, [](const Tooth& x) { return x.tilt; });
    const float rise = smoothAt(s, [](const Tooth& x) { return x.edgeRiseMm; });
    const vec3 up = upAt(normal, tilt);
    const float edge = edgeY + direction * (rise + 0.03f * s);
    // Scallop: the margin is highest over the crown's middle, lowest at the contacts.
    const float tau = (s - starts[static_cast<std::size_t>(ti)]) / t.widthMm;  // 0..1 across the tooth
    const float papilla = (ti < 3 ? 3.2f : 2.0f) * std::pow(std::abs(2.0f * tau - 1.0f), 2.2f);
    const float margin = len - 0.3f - (s < 0.3f ? 0.0f : papilla) * (k == 0 ? 0.0f : 1.0f);
    // Cross-section (labial offset, height) from the labial margin round over the ridge.
    const float prof[][2] = {
        {0.35f, margin},          {1.2f, margin + 1.2f},        {1.9f, margin + 3.5f},
        {1.8f, len + 8.0f},       {-thick - 2.2f, len + 8.0f},  {-thick - 1.6f, len + 3.0f},
        {-thick - 0.3f, margin + 0.6f}, {-0.5f * thick, margin + 0.3f},
    };
    std::vector<std::uint32_t> ring;
    const vec3 base = p + vec3(0.0f, edge, 0.0f);
    for (const auto& pr : prof) {
      mesh.positions.push_back(base + pr[0] * normal + pr[1] * up);
      ring.push_back(static_cast<std::uint32_t>(mesh.positions.size() - 1));
    }
    rings.push_back(ring);
  }
  tube(mesh, rings, false, Material::kGums);
  // Close the band behind the last molar.
  {
    vec3 c(0.0f);
    for (std::uint32_t v : rings.back()) c += mesh.positions[v];
    mesh.positions.push_back(c / static_cast<float>(rings.back().size()));
    capRing(mesh, static_cast<std::uint32_t>(mesh.positions.size() - 1), rings.back(), false, Material::kGums);
  }
  // Orient the band: its outside faces away from the ridge's core line.
  float vote = 0.0f;
  for (std::size_t t = firstTri; t < mesh.triangles.size(); ++t) {
    const uvec3 tr = mesh.triangles[t];
    const vec3 &a = mesh.positions[tr.x], &b = mesh.positions[tr.y], &c = mesh.positions[tr.z];
    const vec3 centroid = (a + b + c) / 3.0f;
    // The nearest core point: the arch point at this x, lifted into the ridge.
    const float x = std::abs(centroid.x);
    const vec3 core{-x, centroid.y, arch.frontZ - arch.curve * x * x - 3.5f};
    vote += glm::dot(glm::cross(b - a, c - a), centroid - core);
  }
  if (vote < 0.0f)
    for (std::size_t t = firstTri; t < mesh.triangles.size(); ++t)
      std::swap(mesh.triangles[t].y, mesh.triangles[t].z);
}

}  // namespace

void buildParts(face::Face& face) {
  // Crown sizes (mm): upper central incisor 8.6 × 10.2 (face-facts.md, Orozco-Varo
  // 2015); the others from textbook mean crown dimensions (est.).
  //                        width length thick edge  cusp rise  tilt
  constexpr Tooth kUpper[] = {{8.6f, 10.2f, 7.0f, 1.3f, 0.0f, 0.0f, 0.26f},   // central incisor
                              {6.6f, 8.8f, 6.2f, 1.2f, 0.0f, 0.7f, 0.24f},    // lateral incisor
                              {7.6f, 10.0f, 8.0f, 2.2f, 1.4f, 0.1f, 0.16f},   // canine
                              {7.0f, 8.2f, 9.0f, 6.5f, 0.9f, 0.6f, 0.08f},    // first premolar
                              {6.6f, 7.6f, 9.0f, 6.8f, 0.7f, 0.9f, 0.06f},    // second premolar
                              {10.0f, 7.2f, 11.0f, 9.0f, 0.5f, 1.2f, 0.04f},  // first molar
                              {9.0f, 6.8f, 10.5f, 8.6f, 0.5f, 1.6f, 0.04f}};  // second molar
  constexpr Tooth kLower[] = {{5.4f, 9.0f, 5.8f, 1.2f, 0.0f, 0.0f, 0.20f},    // central incisor
                              {5.9f, 9.4f, 6.1f, 1.2f, 0.0f, 0.0f, 0.20f},    // lateral incisor
                              {6.9f, 10.8f, 7.4f, 2.0f, 1.2f, 0.2f, 0.14f},   // canine
                              {7.0f, 8.2f, 7.8f, 5.8f, 0.9f, 0.5f, 0.06f},    // first premolar
                              {7.1f, 8.0f, 8.3f, 6.4f, 0.7f, 0.8f, 0.05f},    // second premolar
                              {11.0f, 7.6f, 10.3f, 8.6f, 0.5f, 1.1f, 0.04f},  // first molar
                              {10.5f, 7.2f, 10.0f, 8.4f, 0.5f, 1.5f, 0.04f}}; // second molar
  constexpr float kUpperFrontZ = 12.0f;
  // The upper incisal edge 1.8 mm below the lip line: that much of the incisors shows
  // as soon as the lips part.
  constexpr float kUpperEdgeY = kStomionY - 1.8f;
  constexpr float kOverbite = 2.5f;  // overjet and overbite 2–3 mm (face-facts.md)
  face.upperTeeth = {};
  face.lowerTeeth = {};
  buildArch(face.upperTeeth, kUpper, 7, Arch(kUpperFrontZ, 0.043f), kUpperEdgeY, 1.0f);
  // The lower incisors' labial faces touch the upper incisors' lingual faces: behind the
  // upper labial face at the edge by the upper crown's thickness at the overbite height
  // and its tilt, plus a little play (overjet ~3 mm).
  const float upperThickAtOverlap =
      kUpper[0].edgeThickMm + (kUpper[0].thickMm - kUpper[0].edgeThickMm) * std::pow(kOverbite / kUpper[0].lengthMm, 0.8f);
  const float lowerFrontZ = kUpperFrontZ - upperThickAtOverlap - kUpper[0].tilt * kOverbite - 0.25f;
  buildArch(face.lowerTeeth, kLower, 7, Arch(lowerFrontZ, 0.046f), kUpperEdgeY + kOverbite, -1.0f);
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
