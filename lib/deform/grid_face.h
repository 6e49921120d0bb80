#pragma once

// A small synthetic face for tests and benchmarks: a gently domed grid, symmetric about
// x = 0, with tags, jaw weights, a mirror map, two paired muscles, one midline UPPER
// muscle and a lower-teeth block. It does not look like a face; it has every
// property the deformation relies on, with numbers a test can compute by hand.

#include <algorithm>
#include <cmath>

#include "face/face.h"

namespace faceanim::deform::testing {

/// `half` columns on each side of the midline (x = −half·step … +half·step) and as many
/// rows above and below y = 0; step in mm. Vertex (i, j) has index j·(2·half+1) + i.
inline face::Face makeGridFace(int half = 8, float stepMm = 5.0f) {
  using face::VertexTag;
  face::Face f;
  f.name = "grid";
  f.source = "synthetic";
  const int cols = 2 * half + 1;
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < cols; ++i) {
      const float x = static_cast<float>(i - half) * stepMm;
      const float y = static_cast<float>(j - half) * stepMm;
      const float z = 20.0f - (x * x + y * y) / 200.0f;
      f.skin.positions.emplace_back(x, y, z);
      f.mirrorOf.push_back(static_cast<std::uint32_t>(j * cols + (cols - 1 - i)));
      VertexTag tag = y > 5.0f ? VertexTag::kUpper : (y < -5.0f ? VertexTag::kLower : VertexTag::kBoth);
      f.vertexTags.push_back(tag);
      // 0 at and above y = 0, 1 at and below y = −15, smoothstep between.
      const float t = std::clamp(-y / 15.0f, 0.0f, 1.0f);
      f.jawWeights.push_back(t * t * (3.0f - 2.0f * t));
      f.regions.push_back(t <= 0.0f ? face::Region::kUpper
                                    : (t >= 1.0f ? face::Region::kLower : face::Region::kIntermediate));
    }
  }
  // The two top corners are NONE (like upper teeth would be).
  f.vertexTags[static_cast<size_t>((cols - 1) * cols)] = VertexTag::kNone;
  f.vertexTags[static_cast<size_t>(cols * cols - 1)] = VertexTag::kNone;
  for (int j = 0; j + 1 < cols; ++j) {
    for (int i = 0; i + 1 < cols; ++i) {
      const auto a = static_cast<unsigned>(j * cols + i);
      const auto b = a + 1;
      const auto c = a + static_cast<unsigned>(cols);
      const auto d = c + 1;
      // Diagonals chosen so that the triangulation is mirror-symmetric.
      if ((i < half) == (j < half)) {
        f.skin.triangles.emplace_back(a, b, d);
        f.skin.triangles.emplace_back(a, d, c);
      } else {
        f.skin.triangles.emplace_back(a, b, c);
        f.skin.triangles.emplace_back(b, d, c);
      }
    }
  }
  f.skin.materials.assign(f.skin.triangles.size(), face::Material::kSkin);

  face::Muscle zr;
  zr.name = "cheek_r";
  zr.v1 = {-30.0f, 20.0f, 10.0f};
  zr.v2 = {-10.0f, -10.0f, 20.0f};
  zr.zoneDeg = 40.0f;
  zr.fallStart = 20.0f;
  zr.fallFinish = 45.0f;
  zr.springK = 6.0f;
  zr.clampMin = 0.0f;
  zr.clampMax = 1.0f;
  zr.tag = face::MotionTag::kBoth;
  zr.mirror = 1;
  face::Muscle zl = zr;
  zl.name = "cheek_l";
  zl.v1.x = -zr.v1.x;
  zl.v2.x = -zr.v2.x;
  zl.mirror = 0;
  face::Muscle brow;
  brow.name = "brow";
  brow.v1 = {0.0f, 45.0f, 5.0f};
  brow.v2 = {0.0f, 20.0f, 18.0f};
  brow.zoneDeg = 60.0f;
  brow.fallStart = 10.0f;
  brow.fallFinish = 45.0f;
  brow.springK = 4.0f;
  brow.clampMin = -0.5f;
  brow.clampMax = 1.5f;
  brow.tag = face::MotionTag::kUpper;
  face::Muscle chin = brow;
  chin.name = "chin";
  chin.v1 = {0.0f, -45.0f, 5.0f};
  chin.v2 = {0.0f, -20.0f, 18.0f};
  chin.tag = face::MotionTag::kLower;
  chin.clampMin = 0.0f;
  chin.clampMax = 1.0f;
  f.muscles = {zr, zl, brow, chin};

  f.jaw.jointRight = {-50.0f, 10.0f, -40.0f};
  f.jaw.jointLeft = {50.0f, 10.0f, -40.0f};
  f.jaw.maxOpenDeg = 30.0f;

  // A lower-teeth block below and behind the lips.
  f.lowerTeeth.positions = {{-10, -12, 10}, {10, -12, 10}, {10, -4, 12}, {-10, -4, 12},
                            {-10, -12, 2},  {10, -12, 2},  {10, -4, 2},  {-10, -4, 2}};
  f.lowerTeeth.triangles = {{0, 1, 2}, {0, 2, 3}, {5, 4, 7}, {5, 7, 6}};
  f.lowerTeeth.materials.assign(4, face::Material::kTeeth);
  f.upperTeeth = f.lowerTeeth;
  for (auto& p : f.upperTeeth.positions) p.y += 10.0f;

  f.eyes[0].centre = {-32.0f, 30.0f, 0.0f};
  f.eyes[1].centre = {32.0f, 30.0f, 0.0f};
  return f;
}

}  // namespace faceanim::deform::testing
