#include "half_mesh.h"

#include <glm/geometric.hpp>

#include "sculpt.h"

namespace faceanim::facegen {

using face::Material;
using glm::uvec3;
using glm::vec3;

std::uint32_t HalfMesh::add(vec3 p, bool mid, Part pt, int side, float cw) {
  if (mid) p.x = 0.0f;
  if (p.x > 0.0f) p.x = 0.0f;  // never cross the midline
  pos.push_back(p);
  midline.push_back(mid ? 1 : 0);
  lipSide.push_back(static_cast<std::int8_t>(side));
  part.push_back(pt);
  cavityWeight.push_back(cw);
  lipScale.push_back(1.0f);
  lipDepthMm.push_back(0.0f);
  upperLid.push_back(0.0f);
  lowerLid.push_back(0.0f);
  onHairline.push_back(0);
  return static_cast<std::uint32_t>(pos.size() - 1);
}

void HalfMesh::tri(std::uint32_t a, std::uint32_t b, std::uint32_t c, Material m) {
  if (a == b || b == c || a == c) return;
  tris.emplace_back(a, b, c);
  mats.push_back(m);
}

void HalfMesh::quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
                    Material m) {
  tri(a, b, c, m);
  tri(a, c, d, m);
}

float aboveHairline(const vec3& p) {
  return p.y - hairlineY(headAzimuth(p));
}

void skinTri(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  constexpr float kOnLineMm = -0.05f;
  const bool hair = aboveHairline(h.pos[a]) >= kOnLineMm && aboveHairline(h.pos[b]) >= kOnLineMm &&
                    aboveHairline(h.pos[c]) >= kOnLineMm;
  h.tri(a, b, c, hair ? Material::kHair : Material::kSkin);
}

void skinQuad(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  skinTri(h, a, b, c);
  skinTri(h, a, c, d);
}

void skinQuadSplit(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
                   bool alongAC) {
  if (alongAC) {
    skinTri(h, a, b, c);
    skinTri(h, a, c, d);
  } else {
    skinTri(h, a, b, d);
    skinTri(h, b, c, d);
  }
}

bool acIsShorter(const HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                 std::uint32_t d) {
  return glm::length(h.pos[a] - h.pos[c]) <= glm::length(h.pos[b] - h.pos[d]);
}

std::vector<std::uint32_t> mirrorSkin(const HalfMesh& h, face::Face& face) {
  // The vertices that triangles use, in order.
  std::vector<std::int64_t> remap(h.pos.size(), -1);
  for (const uvec3& t : h.tris)
    for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
  std::vector<std::uint32_t> keep;
  for (std::size_t v = 0; v < h.pos.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<std::int64_t>(keep.size());
      keep.push_back(static_cast<std::uint32_t>(v));
    }
  // The kept right half first, then the mirror images of its vertices off the midline.
  const std::size_t nRight = keep.size();
  std::vector<std::uint32_t> mirrorIdx(nRight);
  std::vector<std::uint32_t> src = keep;  // half-mesh vertex of every full vertex
  for (std::size_t i = 0; i < nRight; ++i) {
    if (h.midline[keep[i]]) {
      mirrorIdx[i] = static_cast<std::uint32_t>(i);
    } else {
      mirrorIdx[i] = static_cast<std::uint32_t>(src.size());
      src.push_back(keep[i]);
    }
  }
  face::TriMesh& skin = face.skin;
  skin = {};
  const std::size_t n = src.size();
  skin.positions.resize(n);
  std::vector<std::uint32_t> mirrorOf(n);
  for (std::size_t i = 0; i < nRight; ++i) {
    const vec3 p = h.pos[keep[i]];
    skin.positions[i] = p;
    mirrorOf[i] = mirrorIdx[i];
    if (mirrorIdx[i] != i) {
      skin.positions[mirrorIdx[i]] = {-p.x, p.y, p.z};
      mirrorOf[mirrorIdx[i]] = static_cast<std::uint32_t>(i);
    }
  }
  for (std::size_t t = 0; t < h.tris.size(); ++t) {
    const uvec3& tr = h.tris[t];
    const uvec3 r{static_cast<std::uint32_t>(remap[tr.x]), static_cast<std::uint32_t>(remap[tr.y]),
                  static_cast<std::uint32_t>(remap[tr.z])};
    skin.triangles.push_back(r);
    skin.materials.push_back(h.mats[t]);
  }
  for (std::size_t t = 0; t < h.tris.size(); ++t) {
    const uvec3 r = skin.triangles[t];
    const uvec3 m{mirrorIdx[r.x], mirrorIdx[r.z], mirrorIdx[r.y]};
    // A triangle with all three corners on the midline is its own mirror image.
    if (m.x == r.x && m.y == r.z && m.z == r.y) continue;
    skin.triangles.push_back(m);
    skin.materials.push_back(skin.materials[t]);
  }
  face.mirrorOf = mirrorOf;
  face.upperLidWeights.assign(n, 0.0f);
  face.lowerLidWeights.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    face.upperLidWeights[i] = h.upperLid[src[i]];
    face.lowerLidWeights[i] = h.lowerLid[src[i]];
  }
  return src;
}

}  // namespace faceanim::facegen
