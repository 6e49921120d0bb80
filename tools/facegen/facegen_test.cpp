#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>
#include <glm/geometric.hpp>

#include "face/face_io.h"
#include "facegen.h"
#include "sculpt.h"

namespace faceanim::facegen {
namespace {

// The committed data/face is what the generator makes now: rerun faceanim_facegen
// after changing tools/facegen. This also checks that the generator is deterministic
// across builds (release, debug, sanitizers): positions compare within a micrometre.
const face::Face& generated() {
  static const face::Face f = buildFace();
  return f;
}

// The tests of the sculpt do not need the fibres, whose placement is most of the
// generator's time; each test runs as its own process, so each would pay for it.
const face::Face& surfaces() {
  static const face::Face f = buildSurfaces();
  return f;
}

TEST(Facegen, CommittedFaceIsUpToDate) {
  const face::Face& made = generated();
  const face::Face stored = face::loadFace(face::defaultFacePath());
  ASSERT_EQ(made.skin.positions.size(), stored.skin.positions.size()) << "rerun faceanim_facegen";
  for (std::size_t i = 0; i < made.skin.positions.size(); ++i)
    ASSERT_LT(glm::length(made.skin.positions[i] - stored.skin.positions[i]), 1e-3f) << i;
  EXPECT_EQ(made.skin.triangles, stored.skin.triangles);
  EXPECT_EQ(made.skin.materials, stored.skin.materials);
  EXPECT_EQ(made.vertexTags, stored.vertexTags);
  EXPECT_EQ(made.regions, stored.regions);
  EXPECT_EQ(made.mirrorOf, stored.mirrorOf);
  for (std::size_t i = 0; i < made.jawWeights.size(); ++i)
    EXPECT_NEAR(made.jawWeights[i], stored.jawWeights[i], 1e-4f) << i;
  EXPECT_EQ(made.upperTeeth.triangles.size(), stored.upperTeeth.triangles.size());
  EXPECT_EQ(made.lowerTeeth.triangles.size(), stored.lowerTeeth.triangles.size());
  EXPECT_EQ(made.eyeball.triangles.size(), stored.eyeball.triangles.size());
  ASSERT_EQ(made.muscles.size(), stored.muscles.size());
  for (std::size_t i = 0; i < made.muscles.size(); ++i) {
    EXPECT_EQ(made.muscles[i].name, stored.muscles[i].name);
    EXPECT_LT(glm::length(made.muscles[i].v2 - stored.muscles[i].v2), 1e-3f) << made.muscles[i].name;
  }
  ASSERT_EQ(made.fibres.fibres.size(), stored.fibres.fibres.size()) << "rerun faceanim_facegen";
  for (std::size_t i = 0; i < made.fibres.fibres.size(); ++i) {
    const face::Fibre &a = made.fibres.fibres[i], &b = stored.fibres.fibres[i];
    ASSERT_EQ(a.kind, b.kind) << i;
    ASSERT_EQ(a.triangle, b.triangle) << i;
    ASSERT_NEAR(a.lengthMm, b.lengthMm, 0.01f) << i;
    ASSERT_NEAR(a.azimuthDeg, b.azimuthDeg, 0.1f) << i;
  }
}

/// The largest |x| of the skin's vertices inside a box.
float maxAbsX(const face::Face& f, float y0, float y1, float z0, float z1) {
  float m = 0.0f;
  for (const glm::vec3& p : f.skin.positions)
    if (p.y >= y0 && p.y <= y1 && p.z >= z0 && p.z <= z1) m = std::max(m, std::abs(p.x));
  return m;
}

/// The front (largest z) or back (smallest z) of the midline profile between two heights.
float midlineZ(const face::Face& f, float y0, float y1, bool front) {
  float z = front ? -1e9f : 1e9f;
  for (const glm::vec3& p : f.skin.positions)
    if (std::abs(p.x) < 0.5f && p.y >= y0 && p.y <= y1) z = front ? std::max(z, p.z) : std::min(z, p.z);
  return z;
}

// The neck is not a tube: slimmer than the jaw under it, leaning forward (the throat
// runs down and back), the nape well in front of the back of the skull, and the
// shoulders spreading out at the bottom of the portrait frame.
TEST(Facegen, NeckLeansForwardBelowTheJawAndEndsInShoulders) {
  const face::Face& f = surfaces();
  const float bigonial = 2.0f * maxAbsX(f, -92.0f, -84.0f, -70.0f, 10.0f);
  const float neck = 2.0f * maxAbsX(f, -150.0f, -130.0f, -300.0f, 100.0f);
  EXPECT_LT(neck, bigonial - 4.0f);  // the jaw line overhangs the neck
  EXPECT_GT(neck, 85.0f);            // a man's neck is ~100–120 mm across
  // The lean and the nape from the sculpt itself (the neck's mesh rows are ~40 mm apart).
  auto front = [](float y) { return castInward({0.0f, y, neckAxisZ(y)}, {0.0f, 0.0f, 1.0f}, 200.0f).z; };
  auto back = [](float y) { return castInward({0.0f, y, neckAxisZ(y)}, {0.0f, 0.0f, -1.0f}, 200.0f).z; };
  const float throat = front(-145.0f), sternum = front(-205.0f);
  EXPECT_GT(throat - sternum, 6.0f);
  EXPECT_LT(throat, -25.0f);  // behind the chin: the under-chin plane is ~40–50 mm long
  EXPECT_GT(back(-80.0f) - midlineZ(f, -10.0f, 40.0f, false), 20.0f);  // nape in front of the occiput
  // Shoulders (trapezius slopes) at the frame's bottom, ~230–260 mm below the eyes.
  EXPECT_GT(2.0f * maxAbsX(f, -265.0f, -200.0f, -300.0f, 100.0f), 300.0f);
}

/// The skin's connected pieces (by shared vertices), each as its vertex indices.
std::vector<std::vector<std::uint32_t>> pieces(const face::TriMesh& m) {
  std::vector<std::uint32_t> parent(m.positions.size());
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const glm::uvec3& t : m.triangles) {
    parent[find(t.y)] = find(t.x);
    parent[find(t.z)] = find(t.x);
  }
  std::map<std::uint32_t, std::vector<std::uint32_t>> byRoot;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) byRoot[find(t[k])].push_back(t[k]);
  std::vector<std::vector<std::uint32_t>> out;
  for (auto& [root, v] : byRoot) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    out.push_back(std::move(v));
  }
  return out;
}

// The ears are shells of their own on the sides of the head: ~62 mm long from about
// the brow's level down to the nose base's, ~35 wide, behind the jaw joints, standing
// out past the skull's breadth at the back of the rim (face-facts.md).
TEST(Facegen, EarsHaveTheSizeAndPlaceOfAnAuricle) {
  const face::Face& f = surfaces();
  int ears = 0;
  for (const auto& piece : pieces(f.skin)) {
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (std::uint32_t v : piece) {
      lo = glm::min(lo, f.skin.positions[v]);
      hi = glm::max(hi, f.skin.positions[v]);
    }
    const float cx = 0.5f * (lo.x + hi.x);
    if (std::abs(cx) < 50.0f || lo.y < -100.0f) continue;  // the head, the nostrils
    ++ears;
    EXPECT_NEAR(hi.y - lo.y, 62.0f, 5.0f);                 // ear length
    EXPECT_NEAR(hi.z - lo.z, 38.0f, 6.0f);                 // its width, tilted back
    EXPECT_NEAR(hi.y, 14.0f, 8.0f);                        // top: the brow's level
    EXPECT_NEAR(lo.y, -45.0f, 6.0f);                       // lobe: the nose base's
    const face::Jaw& jaw = f.jaw;
    const float jointZ = cx < 0.0f ? jaw.jointRight.z : jaw.jointLeft.z;
    EXPECT_LT(hi.z, jointZ + 10.0f);                       // behind the jaw joint
    const float skullHalf = std::max(std::abs(lo.x), std::abs(hi.x));
    EXPECT_GT(skullHalf, maxAbsX(f, 20.0f, 70.0f, -200.0f, 50.0f) + 2.0f);  // stands out
  }
  EXPECT_EQ(ears, 2);
}

/// The worst shape (longest edge² / area; 2.3 for an equilateral triangle) of the skin
/// triangles whose centroids lie in the box.
float worstSliver(const face::Face& f, float absXLo, float absXHi, float yLo, float yHi, float zLo) {
  float worst = 0.0f;
  for (const glm::uvec3& t : f.skin.triangles) {
    const glm::vec3 &a = f.skin.positions[t.x], &b = f.skin.positions[t.y], &c = f.skin.positions[t.z];
    const glm::vec3 m = (a + b + c) / 3.0f;
    if (std::abs(m.x) < absXLo || std::abs(m.x) > absXHi || m.y < yLo || m.y > yHi || m.z < zLo) continue;
    const float area = 0.5f * glm::length(glm::cross(b - a, c - a));
    const float longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    worst = std::max(worst, area > 0.0f ? longest * longest / area : 1e9f);
  }
  return worst;
}

// Slivers tilt the vertex normals round them and show as flat bright patches or stripes:
// the seam between the eye's loops and the grid beside and below the outer corner (it
// had fans up to 32) and the neck's rows (columns 3 mm apart on 40 mm rows, up to 54)
// stay well shaped; and the skin keeps within the 8,000 triangles.
TEST(Facegen, CheekSeamAndNeckHaveNoSlivers) {
  const face::Face& f = surfaces();
  EXPECT_LT(worstSliver(f, 40.0f, 62.0f, -24.0f, -4.0f, -20.0f), 14.0f);
  EXPECT_LT(worstSliver(f, 0.0f, 400.0f, -250.0f, -130.0f, -400.0f), 18.0f);
  EXPECT_LE(f.skin.triangles.size(), 8000u);
}

// The largest angle (degrees) between the normals of two skin or brow triangles that
// share an edge, both with centroids in the box |x| in [absXLo, absXHi], y in [yLo, yHi],
// z > zLo; `where` gets the shared edge's midpoint.
float worstDihedral(const face::Face& f, float absXLo, float absXHi, float yLo, float yHi,
                    float zLo, glm::vec3* where) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> byEdge;
  const auto& tris = f.skin.triangles;
  auto inBox = [&](std::size_t i) {
    const glm::uvec3 t = tris[i];
    const glm::vec3 m = (f.skin.positions[t.x] + f.skin.positions[t.y] + f.skin.positions[t.z]) / 3.0f;
    const face::Material mat = f.skin.materials[i];
    return (mat == face::Material::kSkin || mat == face::Material::kBrow) && std::abs(m.x) >= absXLo &&
           std::abs(m.x) <= absXHi && m.y >= yLo && m.y <= yHi && m.z > zLo;
  };
  for (std::size_t i = 0; i < tris.size(); ++i) {
    if (!inBox(i)) continue;
    const std::uint32_t v[3] = {tris[i].x, tris[i].y, tris[i].z};
    for (int e = 0; e < 3; ++e)
      byEdge[std::minmax(v[e], v[(e + 1) % 3])].push_back(i);
  }
  auto normal = [&](std::size_t i) {
    const glm::uvec3 t = tris[i];
    const glm::vec3 &a = f.skin.positions[t.x], &b = f.skin.positions[t.y], &c = f.skin.positions[t.z];
    return glm::normalize(glm::cross(b - a, c - a));
  };
  float worst = 0.0f;
  for (const auto& [edge, faces] : byEdge) {
    if (faces.size() != 2) continue;
    const float cosA = std::clamp(glm::dot(normal(faces[0]), normal(faces[1])), -1.0f, 1.0f);
    const float deg = std::acos(cosA) * 180.0f / 3.14159265f;
    if (deg > worst) {
      worst = deg;
      if (where) *where = 0.5f * (f.skin.positions[edge.first] + f.skin.positions[edge.second]);
    }
  }
  return worst;
}

// The skin round the eyes and over the brows folds smoothly: no torn patch under the
// lower lid (lid loops that fell back against the eyeball's side, 125-158 degrees between
// neighbours) and no crease at the brow's head (113 degrees). Kept clear of the lid
// margin itself, whose rim is a deliberate edge.
TEST(Facegen, EyeAndBrowSkinHasNoCreases) {
  const face::Face& f = surfaces();
  glm::vec3 at{0.0f};
  const float below = worstDihedral(f, 10.0f, 56.0f, -26.0f, -9.0f, -10.0f, &at);
  EXPECT_LT(below, 65.0f) << at.x << " " << at.y << " " << at.z;
  const float brow = worstDihedral(f, 10.0f, 56.0f, 9.0f, 30.0f, -10.0f, &at);
  EXPECT_LT(brow, 65.0f) << at.x << " " << at.y << " " << at.z;
}

// The lids meet in a soft lateral canthus that fades into the temple, and the upper
// lid's crease runs out before the corner: no two neighbouring triangles round the outer
// corner turn more than 60 degrees. The lid loops standing on the lid sphere's larger
// radii made a ridge in front of the margin there, and the crease ended in a valley
// beside the corner (74 degrees, a notch behind the canthus in three-quarter view).
TEST(Facegen, OuterEyeCornerIsRounded) {
  const face::Face& f = surfaces();
  glm::vec3 at{0.0f};
  EXPECT_LT(worstDihedral(f, 38.0f, 56.0f, -8.0f, 12.0f, -15.0f, &at), 60.0f)
      << at.x << " " << at.y << " " << at.z;
}

// The side of the head below the ear: behind the ramus the parotid fills the hollow up to
// the mastoid and the sternocleidomastoid, so a horizontal section there is nearly flat.
// Without it the sculpt had a trough up to 11 mm deep there (z ≈ −84, y −35 to −45),
// which the ambient occlusion's rays showed as a dark, speckled patch in profile.
TEST(Facegen, NoTroughBehindTheRamusBelowTheEar) {
  for (float y = -30.0f; y >= -80.0f; y -= 5.0f) {
    std::vector<glm::vec2> side;  // (z, |x|) of the side surface
    for (float z = -45.0f; z >= -105.0f; z -= 1.0f)
      side.push_back({z, castInward({0.0f, y, z}, {1.0f, 0.0f, 0.0f}, 200.0f).x});
    // The deepest point under the chord between any two points either side of it.
    float worst = 0.0f, worstZ = 0.0f;
    for (std::size_t i = 1; i + 1 < side.size(); ++i)
      for (std::size_t a = 0; a < i; ++a)
        for (std::size_t b = i + 1; b < side.size(); ++b) {
          const float t = (side[i].x - side[a].x) / (side[b].x - side[a].x);
          const float depth = side[a].y + t * (side[b].y - side[a].y) - side[i].y;
          if (depth > worst) {
            worst = depth;
            worstZ = side[i].x;
          }
        }
    EXPECT_LT(worst, 5.0f) << "y " << y << ": " << worst << " mm deep at z " << worstZ;
  }
}

// The side of the face from the cheekbone down to the jaw is one convex sweep in every
// horizontal section: no point lies more than 0.8 mm inside the chord between the points
// 8 degrees either side of it (seen from the head's axis). The sculpt had a groove there
// 1.4 mm deep between the cheek and the masseter (a fold in three-quarter view).
TEST(Facegen, NoFoldDownTheSideOfTheCheek) {
  auto at = [](float y, float azimuthDeg) {
    const float a = degToRad(azimuthDeg);
    return castInward({0.0f, y, -45.0f}, {std::sin(a), 0.0f, std::cos(a)}, 200.0f);
  };
  for (float y = -10.0f; y >= -60.0f; y -= 5.0f)
    for (float a = 56.0f; a <= 96.0f; a += 2.0f) {
      const glm::vec3 p = at(y, a), m = 0.5f * (at(y, a - 8.0f) + at(y, a + 8.0f));
      const auto fromAxis = [](const glm::vec3& v) { return std::hypot(v.x, v.z + 45.0f); };
      EXPECT_LT(fromAxis(m) - fromAxis(p), 0.8f) << "y " << y << ", azimuth " << a;
    }
}

// The wing of the nose meets the cheek in a fold the subdivided skin rounds: no two
// neighbouring triangles behind the wing turn more than 70° (the subdivision keeps folds
// over 75° sharp). A narrow alar groove, sampled by the grid's coarse spacing there,
// folded them by 87°.
TEST(Facegen, NoseWingMeetsTheCheekInARoundedFold) {
  const face::Face& f = surfaces();
  glm::vec3 at{0.0f};
  EXPECT_LT(worstDihedral(f, 13.0f, 22.0f, -42.0f, -28.0f, -40.0f, &at), 70.0f)
      << at.x << " " << at.y << " " << at.z;
}

// The lower half of the nose (the alar base, the nostril sill, the columella and the
// subnasale, the groove between the wing and the tip, with the top of the mouth's loops
// under them) is carried by cells split in four and evened out along the surface, and
// the sculpt blends the nose and its wings in widely enough, that no two neighbouring
// triangles there turn more than 70°: the subdivision (which keeps folds over 75° sharp)
// rounds it all. On the plain grid, whose rays graze the nose's floor, the subnasale
// folded by 100°, the groove above each wing by 97° and the alar base by 79°: dark
// pointed notches under the wings, dark dots above them.
TEST(Facegen, NoseUndersideHasNoSharpFolds) {
  const face::Face& f = surfaces();
  glm::vec3 at{0.0f};
  EXPECT_LT(worstDihedral(f, 0.0f, 24.0f, -52.0f, -20.0f, 3.0f, &at), 70.0f)
      << at.x << " " << at.y << " " << at.z;
}

// Short hair: a temple recession either side of the forehead's hairline, the line
// falling to the sideburns in front of the ears and rising again over them.
TEST(Facegen, HairlineRecedesAtTheTemplesAndHasSideburns) {
  EXPECT_GT(hairlineY(0.48f), hairlineY(0.0f) + 2.5f);
  EXPECT_LT(hairlineY(0.9f), hairlineY(0.0f) - 10.0f);
  EXPECT_LT(hairlineY(1.3f), 8.0f);   // the sideburn's bottom, ~the eyes' level
  EXPECT_GT(hairlineY(1.7f), 18.0f);  // over the ear
}

/// The largest of f over the mouth's half-width, sampled every 0.1 mm.
template <class F>
float largestOverTheMouth(F f) {
  float m = 0.0f;
  for (float x = 0.0f; x <= kMouthHalfWidth; x += 0.1f) m = std::max(m, f(x));
  return m;
}

// A man's lips stay full across the middle and taper late and quickly into the corners
// (an ellipse's heights, 52-56 % of the largest at 80 % of the half-width and 38-40 %
// at 90 %, end in a point), and are blunt at the corner itself.
TEST(Facegen, VermilionHeightsTaperLateIntoBluntCorners) {
  for (auto* height : {&upperVermilionHeight, &lowerVermilionHeight}) {
    const float largest = largestOverTheMouth(height);
    EXPECT_GE(height(0.8f * kMouthHalfWidth), 0.6f * largest);
    EXPECT_GE(height(0.9f * kMouthHalfWidth), 0.44f * largest);
    EXPECT_GE(height(kMouthHalfWidth), 1.0f);
    EXPECT_LT(height(kMouthHalfWidth), 0.25f * largest);
  }
  // face-facts: upper vermilion 8-10 mm, lower 9-11 at the middle.
  EXPECT_GE(largestOverTheMouth(&upperVermilionHeight), 8.0f);
  EXPECT_LE(largestOverTheMouth(&upperVermilionHeight), 10.0f);
  EXPECT_GE(lowerVermilionHeight(0.0f), 9.0f);
  EXPECT_LE(lowerVermilionHeight(0.0f), 11.0f);
  // A defined Cupid's bow: the peaks ~1.5 mm or more above the dip on the midline.
  EXPECT_GE(upperVermilionHeight(5.0f) - upperVermilionHeight(0.0f), 1.5f);
}

// The vermilion stands proud most at the middle of each lip and little towards the
// corners (not a pillow of one thickness), the upper lip's tubercle stands out on its
// middle, and the corners are tucked in behind the muzzle.
TEST(Facegen, LipProtrusionIsGradedAndTheCornersAreTuckedIn) {
  auto upper = [](float x) { return lipOffset(x, lipLineY(x) + 0.4f * upperVermilionHeight(x)); };
  auto lower = [](float x) { return lipOffset(x, lipLineY(x) - 0.45f * lowerVermilionHeight(x)); };
  for (auto* crest : {+upper, +lower}) {
    const float middle = crest(0.0f);
    EXPECT_GT(middle, 2.0f);
    EXPECT_LT(crest(0.5f * kMouthHalfWidth), 0.9f * middle);
    EXPECT_LT(crest(0.9f * kMouthHalfWidth), 0.35f * middle);
  }
  // The tubercle: the upper lip's middle stands ~0.5 mm in front of its sides at 8 mm.
  EXPECT_GT(upper(0.0f) - upper(8.0f), 0.4f);
  // The commissures: the skin just beyond each corner set back behind the muzzle (a
  // negative offset) above and below the lip line.
  const float xCorner = kMouthHalfWidth + 1.5f, yCorner = lipLineY(xCorner);
  EXPECT_LT(lipOffset(xCorner, yCorner + 0.3f), -0.5f);
  EXPECT_LT(lipOffset(xCorner, yCorner - 0.3f), -0.5f);
}

// Each mouth corner is a commissure, a pit where the lips meet with the skin standing up
// round it, not the rounded end of a capsule: on the sculpt, the skin 3 mm round the
// corner of the lip line stands on average 2.5 mm or more in front of it and nowhere
// more than 0.5 mm behind it, and the skin 4 mm beyond it along the lip line is 2 mm
// or more in front. (The capsule's end stood 0.7 mm behind its surround on average,
// with the skin below and beyond it up to 3.8 mm further back, and level with the skin
// beyond it.)
TEST(Facegen, MouthCornersArePitsWhereTheLipsMeet) {
  const float x0 = kMouthHalfWidth, y0 = lipLineY(x0);
  const float corner = projectFront(x0, y0).z;
  float sum = 0.0f, deepest = 1e9f;
  constexpr int kAround = 16;
  for (int i = 0; i < kAround; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i) / kAround;
    const float z = projectFront(x0 + 3.0f * std::cos(a), y0 + 3.0f * std::sin(a)).z;
    sum += z;
    deepest = std::min(deepest, z);
  }
  EXPECT_GE(sum / kAround - corner, 2.5f);
  EXPECT_GT(deepest - corner, -0.5f);
  EXPECT_GE(projectFront(x0 + 4.0f, lipLineY(x0 + 4.0f)).z - corner, 2.0f);
}

}  // namespace
}  // namespace faceanim::facegen
