// Checks of the bundled default face (data/face, made by tools/facegen) against the
// anatomy targets of ../shared/reference/face-facts.md and the rig's invariants.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <map>
#include <set>

#include "face/face_io.h"

namespace faceanim::face {
namespace {

const Face& defaultFace() {
  static const Face f = loadFace(defaultFacePath());
  return f;
}

std::vector<bool> verticesWith(const Face& f, Material m) {
  std::vector<bool> out(f.skin.positions.size(), false);
  for (std::size_t t = 0; t < f.skin.triangles.size(); ++t)
    if (f.skin.materials[t] == m)
      for (int k = 0; k < 3; ++k) out[f.skin.triangles[t][k]] = true;
  return out;
}

TEST(DefaultFace, CountsAreInRange) {
  const Face& f = defaultFace();
  // "Between about 900 and 8,000 triangles for the skin" (the issue): the skin proper,
  // not the mouth cavity, the tongue and the nostrils' dark linings.
  const auto skinTris = static_cast<std::size_t>(std::count_if(
      f.skin.materials.begin(), f.skin.materials.end(),
      [](Material m) { return m != Material::kCavity && m != Material::kTongue; }));
  EXPECT_GE(skinTris, 900u);
  EXPECT_LE(skinTris, 8000u);
  EXPECT_FALSE(f.upperTeeth.triangles.empty());
  EXPECT_FALSE(f.lowerTeeth.triangles.empty());
  EXPECT_FALSE(f.eyeball.triangles.empty());
  // The paper's 34 and the procerus (docs/face.md, "The rig").
  EXPECT_EQ(f.muscles.size(), 35u);
  EXPECT_GE(f.findMuscle("procerus"), 0);
  EXPECT_TRUE(f.lids.present());
  EXPECT_FALSE(f.folds.empty());
  EXPECT_FALSE(f.wrinkles.empty());
  std::set<Material> used(f.skin.materials.begin(), f.skin.materials.end());
  for (Material m : {Material::kSkin, Material::kLips, Material::kBrow, Material::kHair, Material::kCavity,
                     Material::kTongue})
    EXPECT_TRUE(used.count(m)) << materialName(m);
}

TEST(DefaultFace, MirrorSymmetryIsExact) {
  const Face& f = defaultFace();
  const auto& p = f.skin.positions;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint32_t m = f.mirrorOf[i];
    ASSERT_EQ(f.mirrorOf[m], i);
    EXPECT_EQ(p[m].x, -p[i].x) << i;
    EXPECT_EQ(p[m].y, p[i].y) << i;
    EXPECT_EQ(p[m].z, p[i].z) << i;
    EXPECT_EQ(f.vertexTags[m], f.vertexTags[i]);
    EXPECT_EQ(f.jawWeights[m], f.jawWeights[i]);
    if (m == i) {
      EXPECT_EQ(p[i].x, 0.0f);
    }
  }
  // The triangles too: the mirror image of every triangle (reversed) is a triangle.
  auto key = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    // Rotate so the smallest index is first; keeps the winding.
    if (b < a && b < c) return std::array<std::uint32_t, 3>{b, c, a};
    if (c < a && c < b) return std::array<std::uint32_t, 3>{c, a, b};
    return std::array<std::uint32_t, 3>{a, b, c};
  };
  std::set<std::array<std::uint32_t, 3>> tris;
  for (const auto& t : f.skin.triangles) tris.insert(key(t.x, t.y, t.z));
  for (const auto& t : f.skin.triangles)
    EXPECT_TRUE(tris.count(key(f.mirrorOf[t.x], f.mirrorOf[t.z], f.mirrorOf[t.y])));
}

TEST(DefaultFace, SkinIsAClosedConsistentlyOrientedSurface) {
  // Every directed edge appears once and its reverse once: no holes, no flipped
  // triangles, no non-manifold edges (the lip line is two coincident edge chains, one
  // closing the upper lip's surface and one the lower's).
  const Face& f = defaultFace();
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : f.skin.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [e, n] : directed)
    if (n != 1 || !directed.count({e.second, e.first})) ++bad;
  EXPECT_EQ(bad, 0);
  // Outward: a positive enclosed volume.
  double volume = 0.0;
  for (const auto& t : f.skin.triangles) {
    const glm::dvec3 a(f.skin.positions[t.x]), b(f.skin.positions[t.y]), c(f.skin.positions[t.z]);
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  EXPECT_GT(volume, 2.0e6);  // mm³: a head and neck is ~4–5 litres
}

TEST(DefaultFace, EveryVertexIsTaggedConsistently) {
  const Face& f = defaultFace();
  for (std::size_t i = 0; i < f.skin.positions.size(); ++i) {
    const float w = f.jawWeights[i];
    ASSERT_TRUE(w >= 0.0f && w <= 1.0f);
    switch (f.regions[i]) {
      case Region::kUpper: EXPECT_EQ(w, 0.0f); break;
      case Region::kLower: EXPECT_EQ(w, 1.0f); break;
      case Region::kIntermediate: EXPECT_TRUE(w > 0.0f && w < 1.0f); break;
    }
    if (w > 0.0f) {
      EXPECT_TRUE(moves(MotionTag::kJawRot, f.vertexTags[i])) << i;
    }
  }
  // The chin follows the jaw; the forehead and eyes do not.
  for (std::size_t i = 0; i < f.skin.positions.size(); ++i) {
    const glm::vec3& p = f.skin.positions[i];
    if (p.z > 0.0f && p.y > -30.0f) {
      EXPECT_EQ(f.jawWeights[i], 0.0f) << i;
    }
    if (p.z > 0.0f && std::abs(p.x) < 15.0f && p.y < -90.0f && p.y > -112.0f) {
      EXPECT_EQ(f.jawWeights[i], 1.0f) << i;
    }
  }
}

TEST(DefaultFace, LipsPartAlongADuplicatedLipLine) {
  const Face& f = defaultFace();
  // Coincident vertex pairs = the lip line; one of each pair stays with the upper jaw
  // (weight 0 near the middle), the other turns with the jaw (weight 1).
  std::map<std::array<float, 3>, std::vector<std::uint32_t>> at;
  for (std::uint32_t i = 0; i < f.skin.positions.size(); ++i) {
    const auto& p = f.skin.positions[i];
    at[{p.x, p.y, p.z}].push_back(i);
  }
  int pairs = 0;
  float maxX = 0.0f;
  for (const auto& [p, ids] : at) {
    if (ids.size() < 2) continue;
    ASSERT_EQ(ids.size(), 2u);
    ++pairs;
    maxX = std::max(maxX, std::abs(p[0]));
    const float w0 = f.jawWeights[ids[0]], w1 = f.jawWeights[ids[1]];
    if (std::abs(p[0]) < 10.0f) {
      EXPECT_EQ(std::min(w0, w1), 0.0f);
      EXPECT_EQ(std::max(w0, w1), 1.0f);
    }
  }
  EXPECT_GE(pairs, 15);
  // Mouth width (cheilion–cheilion) 54–56 mm in men, 52 in women: the last pair sits
  // one lip-line segment inside the corner.
  EXPECT_GT(2.0f * maxX, 46.0f);
  EXPECT_LT(2.0f * maxX, 56.0f);
}

TEST(DefaultFace, JawWeightsAreSmooth) {
  const Face& f = defaultFace();
  // The weight changes by less than 0.2 per mm along any edge, and by less than half
  // across any edge shorter than 10 mm (the grid's edges under the chin are longer):
  // the jaw stretches the skin over the intermediate band instead of tearing it.
  float worst = 0.0f, worstPerMm = 0.0f;
  for (const auto& t : f.skin.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      const float dw = std::abs(f.jawWeights[a] - f.jawWeights[b]);
      const float len = glm::length(f.skin.positions[a] - f.skin.positions[b]);
      if (len < 10.0f) worst = std::max(worst, dw);
      worstPerMm = std::max(worstPerMm, dw / len);
    }
  EXPECT_LT(worst, 0.5f);
  EXPECT_LT(worstPerMm, 0.2f);
}

/// The midline profile (x = 0, z > 0), sorted from the top down.
std::vector<glm::vec3> profile(const Face& f) {
  std::vector<glm::vec3> out;
  const auto lips = verticesWith(f, Material::kCavity);
  for (std::size_t i = 0; i < f.skin.positions.size(); ++i) {
    const glm::vec3& p = f.skin.positions[i];
    if (p.x == 0.0f && p.z > -5.0f && p.y > -125.0f && p.y < 70.0f && f.vertexTags[i] != VertexTag::kJawRot)
      out.push_back(p);
  }
  (void)lips;
  std::sort(out.begin(), out.end(), [](const glm::vec3& a, const glm::vec3& b) { return a.y > b.y; });
  // Keep the frontmost point per 1 mm of height (drops the inner lips).
  std::vector<glm::vec3> front;
  for (const glm::vec3& p : out)
    if (front.empty() || front.back().y - p.y > 0.5f) front.push_back(p);
    else if (p.z > front.back().z) front.back() = p;
  return front;
}

TEST(DefaultFace, ProportionsFollowFaceFacts) {
  const Face& f = defaultFace();
  const std::vector<glm::vec3> prof = profile(f);
  auto frontmost = [&](float y0, float y1) {
    glm::vec3 best(0.0f, 0.0f, -1e9f);
    for (const glm::vec3& p : prof)
      if (p.y >= y0 && p.y <= y1 && p.z > best.z) best = p;
    return best;
  };
  auto backmost = [&](float y0, float y1) {
    glm::vec3 best(0.0f, 0.0f, 1e9f);
    for (const glm::vec3& p : prof)
      if (p.y >= y0 && p.y <= y1 && p.z < best.z) best = p;
    return best;
  };
  const glm::vec3 tip = frontmost(-50.0f, 0.0f);          // pronasale
  const glm::vec3 nasion = backmost(tip.y + 10.0f, 20.0f);
  const glm::vec3 glabella = frontmost(nasion.y, 40.0f);
  const glm::vec3 subnasale = backmost(tip.y - 14.0f, tip.y - 4.0f);
  const glm::vec3 upperLip = frontmost(-66.0f, subnasale.y - 3.0f);
  const glm::vec3 lowerLip = frontmost(-85.0f, -69.0f);
  const glm::vec3 pogonion = frontmost(-112.0f, -88.0f);
  // Nose tip in front of the eye centres' plane (eyeball radius 12 + 20–25 mm).
  EXPECT_GT(tip.z, 30.0f);
  EXPECT_LT(tip.z, 40.0f);
  // Eyes ~20 mm behind the glabella.
  EXPECT_NEAR(glabella.z, 22.0f, 5.0f);
  // Nose height nasion–subnasale 48–55; protrusion subnasale–pronasale 17–21.
  EXPECT_NEAR(nasion.y - subnasale.y, 52.0f, 5.0f);
  EXPECT_NEAR(tip.z - subnasale.z, 19.0f, 3.5f);
  // Upper lip height subnasale–stomion 22–25 (the lip line is at the duplicated pairs).
  EXPECT_NEAR(subnasale.y - (-68.0f), 23.0f, 3.0f);
  // Ricketts' E-line from the nose tip to the chin: upper lip ~4 mm behind, lower ~2.
  auto behindELine = [&](const glm::vec3& p) {
    const glm::vec2 a(tip.y, tip.z), b(pogonion.y, pogonion.z), q(p.y, p.z);
    const glm::vec2 d = glm::normalize(b - a);
    const glm::vec2 n(-d.y, d.x);  // points forward (+z) for a line going down
    return -glm::dot(q - a, n) * (n.y > 0.0f ? 1.0f : -1.0f);
  };
  EXPECT_NEAR(behindELine(upperLip), 4.0f, 3.0f);
  EXPECT_NEAR(behindELine(lowerLip), 2.0f, 3.0f);
  // Face height nasion–gnathion ~123 (men) / 112 (women): the lowest front point of the chin.
  float menton = 0.0f;
  for (const glm::vec3& p : prof)
    if (p.z > pogonion.z - 12.0f && p.y < pogonion.y) menton = std::min(menton, p.y);
  EXPECT_NEAR(nasion.y - menton, 118.0f, 9.0f);

  // Widths from the whole skin.
  auto maxAbsX = [&](float y0, float y1, float z0, float z1) {
    float m = 0.0f;
    for (const glm::vec3& p : f.skin.positions)
      if (p.y >= y0 && p.y <= y1 && p.z >= z0 && p.z <= z1) m = std::max(m, std::abs(p.x));
    return m;
  };
  float zMin = 1e9f, zMax = -1e9f;
  for (const glm::vec3& p : f.skin.positions)
    if (p.y > 0.0f && p.y < 50.0f && std::abs(p.x) < 5.0f) {
      zMin = std::min(zMin, p.z);
      zMax = std::max(zMax, p.z);
    }
  EXPECT_NEAR(zMax - zMin, 195.0f, 10.0f);                                // head length
  EXPECT_NEAR(2.0f * maxAbsX(20.0f, 70.0f, -200.0f, 50.0f), 155.0f, 10.0f);  // head breadth
  EXPECT_NEAR(2.0f * maxAbsX(-22.0f, 0.0f, -60.0f, 10.0f), 136.0f, 8.0f);    // bizygomatic
  EXPECT_NEAR(2.0f * maxAbsX(-92.0f, -84.0f, -70.0f, 10.0f), 107.0f, 10.0f); // gonion–gonion
  // Ears: the lobe ends about level with the base of the nose (ear length ~62 mm).
  float earBottom = 1e9f;
  for (const glm::vec3& p : f.skin.positions)
    if (std::abs(p.x) > 70.0f && p.z < -68.0f && p.z > -115.0f && p.y < 0.0f && p.y > -90.0f)  // not the shoulders
      earBottom = std::min(earBottom, p.y);
  EXPECT_NEAR(earBottom, -45.0f, 6.0f);
  // The jaw joints sit in front of the ears, inside the head.
  EXPECT_LT(f.jaw.jointLeft.z, -60.0f);
  EXPECT_GT(f.jaw.jointLeft.z, -95.0f);
}

TEST(DefaultFace, EyesSitInTheirSockets) {
  const Face& f = defaultFace();
  EXPECT_NEAR(f.eyes[1].centre.x - f.eyes[0].centre.x, 63.0f, 2.0f);  // IPD 63–67
  EXPECT_EQ(f.eyes[0].radiusMm, 12.0f);
  float rMax = 0.0f, irisR = 0.0f;
  for (std::size_t t = 0; t < f.eyeball.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = f.eyeball.positions[f.eyeball.triangles[t][k]];
      rMax = std::max(rMax, glm::length(p));
      if (f.eyeball.materials[t] == Material::kIris) irisR = std::max(irisR, glm::length(glm::vec2(p)));
    }
  EXPECT_NEAR(rMax, 12.0f, 0.01f);
  EXPECT_NEAR(2.0f * irisR, 11.7f, 0.1f);
  // No skin vertex inside an eyeball; the lids lie close over it.
  for (const glm::vec3& p : f.skin.positions)
    for (const Eye& e : f.eyes) EXPECT_GT(glm::length(p - e.centre), e.radiusMm + 0.2f);
  // The lid margin (where the conjunctiva, material lips, meets the lid skin) spans
  // the eye fissure: 28–31 mm long, 10–12 mm high, inner corners 31.4 mm apart.
  const auto conj = verticesWith(f, Material::kLips);
  // (The upper lid's margin is drawn as its lash line, in the brow's material.)
  auto skin = verticesWith(f, Material::kSkin);
  const auto lashes = verticesWith(f, Material::kBrow);
  for (std::size_t i = 0; i < skin.size(); ++i) skin[i] = skin[i] || lashes[i];
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (std::size_t i = 0; i < f.skin.positions.size(); ++i) {
    const glm::vec3& p = f.skin.positions[i];
    if (conj[i] && skin[i] && p.x > 0.0f && p.y > -20.0f) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
  EXPECT_NEAR(x1 - x0, 29.5f, 2.5f);
  EXPECT_NEAR(y1 - y0, 11.0f, 2.0f);
  EXPECT_NEAR(2.0f * x0, 31.4f, 3.0f);
  // Over the pupil the upper lid covers the top 1–2.5 mm of the iris (radius 5.85) and
  // the lower lid meets its lower edge: the eye does not stare.
  float upperLid = -1e9f, lowerLid = 1e9f;
  for (std::size_t i = 0; i < f.skin.positions.size(); ++i) {
    const glm::vec3& p = f.skin.positions[i];
    if (conj[i] && skin[i] && std::abs(p.x - f.eyes[1].centre.x) < 3.0f && std::abs(p.y) < 12.0f) {
      if (p.y > 0.0f) upperLid = std::max(upperLid, p.y);
      else lowerLid = std::min(lowerLid, p.y);
    }
  }
  EXPECT_GT(5.85f - upperLid, 0.8f);
  EXPECT_LT(5.85f - upperLid, 2.5f);
  EXPECT_NEAR(lowerLid, -5.85f, 0.6f);
}

TEST(DefaultFace, BrowsAreThickerAtTheHeadAndTaperToTheTail) {
  // face-facts.md, "Profile": the brow's lower edge at the orbital rim over the pupil,
  // a few mm above it at the tail; it tapers from the head to the tail.
  const Face& f = defaultFace();
  const auto brow = verticesWith(f, Material::kBrow);
  auto extent = [&](float x0, float x1) {
    float lo = 1e9f, hi = -1e9f;
    for (std::size_t i = 0; i < brow.size(); ++i) {
      const glm::vec3& p = f.skin.positions[i];
      if (brow[i] && p.y > 9.0f && p.x >= x0 && p.x <= x1) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
      }
    }
    return std::pair{lo, hi};
  };
  const auto [innerLo, innerHi] = extent(17.0f, 24.0f);
  const auto [midLo, midHi] = extent(28.0f, 35.0f);
  const auto [tailLo, tailHi] = extent(45.0f, 52.0f);
  EXPECT_GT(innerHi - innerLo, 6.0f);
  EXPECT_LT(innerHi - innerLo, 12.0f);
  EXPECT_GT(midLo, 11.0f);  // the eye's top (radius 12) and the rim above it
  EXPECT_LT(midLo, 17.0f);
  EXPECT_LT(tailHi - tailLo, innerHi - innerLo);
  EXPECT_GT(tailLo, midLo);
}

TEST(DefaultFace, TeethFollowTheNorms) {
  const Face& f = defaultFace();
  float upperEdge = 1e9f, upperFront = -1e9f, lowerTop = -1e9f, lowerFront = -1e9f;
  for (std::size_t t = 0; t < f.upperTeeth.triangles.size(); ++t)
    if (f.upperTeeth.materials[t] == Material::kTeeth)
      for (int k = 0; k < 3; ++k) {
        const glm::vec3& p = f.upperTeeth.positions[f.upperTeeth.triangles[t][k]];
        upperEdge = std::min(upperEdge, p.y);
        upperFront = std::max(upperFront, p.z);
      }
  for (std::size_t t = 0; t < f.lowerTeeth.triangles.size(); ++t)
    if (f.lowerTeeth.materials[t] == Material::kTeeth)
      for (int k = 0; k < 3; ++k) {
        const glm::vec3& p = f.lowerTeeth.positions[f.lowerTeeth.triangles[t][k]];
        lowerTop = std::max(lowerTop, p.y);
        lowerFront = std::max(lowerFront, p.z);
      }
  EXPECT_NEAR(lowerTop - upperEdge, 2.5f, 0.6f);  // overbite 2–3
  EXPECT_GT(upperFront - lowerFront, 2.0f);       // overjet 2–3 from the (thin) upper edge
  EXPECT_LT(upperFront - lowerFront, 4.5f);
  // The teeth sit behind the lips: no tooth vertex in front of the skin's lip line.
  EXPECT_LT(upperFront, 20.0f);
  // The upper incisal edge lies 1–2.5 mm below the lip line (y −68): it shows as soon
  // as the lips part.
  EXPECT_GT(-68.0f - upperEdge, 1.0f);
  EXPECT_LT(-68.0f - upperEdge, 2.5f);
}

struct Crown {
  glm::vec3 lo, hi;               ///< bounding box
  std::vector<glm::vec3> points;  ///< its vertices
};

/// The crowns of a teeth mesh: connected groups of tooth-material triangles (each a
/// closed surface).
std::vector<Crown> crowns(const TriMesh& m) {
  std::vector<std::uint32_t> parent(m.positions.size());
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (m.materials[t] == Material::kTeeth)
      for (int k = 1; k < 3; ++k) parent[find(m.triangles[t][k])] = find(m.triangles[t][0]);
  std::map<std::uint32_t, Crown> byRoot;
  std::set<std::uint32_t> seen;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (m.materials[t] == Material::kTeeth)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = m.triangles[t][k];
        if (!seen.insert(v).second) continue;
        const glm::vec3& p = m.positions[v];
        auto [it, fresh] = byRoot.try_emplace(find(v), Crown{p, p, {}});
        it->second.lo = glm::min(it->second.lo, p);
        it->second.hi = glm::max(it->second.hi, p);
        it->second.points.push_back(p);
      }
  std::vector<Crown> out;
  for (auto& [root, c] : byRoot) out.push_back(std::move(c));
  return out;
}

TEST(DefaultFace, TeethAreFullRowsOfTouchingCrowns) {
  const Face& f = defaultFace();
  for (const TriMesh* m : {&f.upperTeeth, &f.lowerTeeth}) {
    auto c = crowns(*m);
    // Incisors, canines, premolars and molars on both sides: 14 crowns a jaw.
    ASSERT_EQ(c.size(), 14u);
    std::sort(c.begin(), c.end(), [](const Crown& a, const Crown& b) { return a.lo.x + a.hi.x < b.lo.x + b.hi.x; });
    // Front teeth (the six with a labial face towards +z): neighbours touch or overlap,
    // so no dark gap shows between them.
    for (std::size_t i = 4; i + 1 < 10; ++i) EXPECT_GE(c[i].hi.x, c[i + 1].lo.x - 0.05f) << i;
    // The left central incisor: upper 8.6 mm wide × ~10 tall (face-facts.md), lower ~5.4;
    // the width across its thin incisal third (the arch turns the crown a little).
    const Crown& central = c[7];
    const bool upper = m == &f.upperTeeth;
    float x0 = 1e9f, x1 = -1e9f;
    for (const glm::vec3& p : central.points)
      if (upper ? p.y < central.lo.y + 3.0f : p.y > central.hi.y - 3.0f) {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
      }
    const float width = x1 - x0;
    const float height = central.hi.y - central.lo.y;
    if (upper) {
      EXPECT_NEAR(width, 8.6f, 0.6f);
      EXPECT_NEAR(height, 10.2f, 1.0f);
    } else {
      EXPECT_NEAR(width, 5.4f, 0.6f);
      EXPECT_NEAR(height, 9.0f, 1.0f);
    }
  }
  // Gums on both jaws.
  for (const TriMesh* m : {&f.upperTeeth, &f.lowerTeeth})
    EXPECT_TRUE(std::count(m->materials.begin(), m->materials.end(), Material::kGums) > 0);
}

float muscleDisplacementMm(const Muscle& m, const glm::vec3& p) {
  // design.md: P' = P + k·a·r·(P→V1)/|P→V1|, a = cos((α/θ)·π/2), r from Rs/Rf.
  const glm::vec3 toP = p - m.v1;
  const float d = glm::length(toP);
  const float alpha = std::acos(std::clamp(glm::dot(toP / d, glm::normalize(m.v2 - m.v1)), -1.0f, 1.0f));
  const float theta = m.zoneDeg * 3.14159265f / 180.0f;
  if (alpha > theta || d >= m.fallFinish) return 0.0f;
  const float a = std::cos(alpha / theta * 1.5707963f);
  const float r = d <= m.fallStart ? std::cos((1.0f - d / m.fallStart) * 1.5707963f)
                                   : std::cos((d - m.fallStart) / (m.fallFinish - m.fallStart) * 1.5707963f);
  return m.springK * a * r;
}

TEST(DefaultFace, MusclesAreThePapersAndSitOnTheFace) {
  const Face& f = defaultFace();
  const char* pairs[] = {"zygomatic_major", "zygomatic_minor", "risorius", "levator_labii_superioris",
                         "levator_labii_superioris_alaeque_nasi", "levator_anguli_oris",
                         "depressor_anguli_oris", "depressor_labii_inferioris", "mentalis", "buccinator",
                         "platysma", "frontalis_inner", "frontalis_outer", "corrugator_supercilii",
                         "orbicularis_oculi"};
  for (const char* n : pairs)
    for (const char* side : {"_l", "_r"}) EXPECT_GE(f.findMuscle(std::string(n) + side), 0) << n << side;
  for (const char* n : {"orbicularis_oris_upper", "orbicularis_oris_lower", "orbicularis_oris_l", "orbicularis_oris_r"})
    EXPECT_GE(f.findMuscle(n), 0) << n;
  EXPECT_EQ(f.muscles[static_cast<std::size_t>(f.findMuscle("orbicularis_oris_upper"))].zoneDeg, 140.0f);
  EXPECT_EQ(f.muscles[static_cast<std::size_t>(f.findMuscle("orbicularis_oris_l"))].zoneDeg, 40.0f);
  for (const Muscle& m : f.muscles) {
    if (m.name.ends_with("_l")) {
      EXPECT_GT(m.v2.x, 0.0f) << m.name;
    }
    // V2 lies just under the skin: within a few mm of a skin vertex.
    float nearest = 1e9f;
    for (const glm::vec3& p : f.skin.positions) nearest = std::min(nearest, glm::length(p - m.v2));
    EXPECT_LT(nearest, 6.0f) << m.name;
  }
  // Zygomatic major at full contraction lifts the mouth corner ~8–12 mm up and out.
  const Muscle& zyg = f.muscles[static_cast<std::size_t>(f.findMuscle("zygomatic_major_l"))];
  glm::vec3 corner(0.0f);
  for (const glm::vec3& p : f.skin.positions)
    if (std::abs(p.y + 68.0f) < 2.0f && p.x > corner.x && p.x < 30.0f && p.z > 0.0f) corner = p;
  const float move = muscleDisplacementMm(zyg, corner);
  EXPECT_GT(move, 7.0f);
  EXPECT_LT(move, 13.0f);
}

}  // namespace
}  // namespace faceanim::face
