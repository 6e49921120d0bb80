// The bundled scenes frame the default face: brow and chin projected through each
// scene's camera (issue #14, "Framing").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/paths.h"
#include "deform/fibres.h"
#include "deform/normals.h"
#include "face/face.h"
#include "face/face_io.h"
#include "render/camera.h"
#include "render/scene.h"

namespace faceanim::render {
namespace {

const face::Face& defaultFace() {
  static const face::Face f = face::loadFace(face::defaultFacePath());
  return f;
}

/// The highest point of the brows: the top of the brow-material triangles above the
/// eyes (the lash lines, also brow material, lie lower).
glm::vec3 browTop(const face::Face& f) {
  glm::vec3 top(0.0f, -1e9f, 0.0f);
  for (std::size_t t = 0; t < f.skin.triangles.size(); ++t) {
    if (f.skin.materials[t] != face::Material::kBrow) continue;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = f.skin.positions[f.skin.triangles[t][k]];
      if (p.y > top.y) top = p;
    }
  }
  return top;
}

/// The menton, the chin's lowest point: the lowest vertex on the midline in front of the
/// throat (the neck below the chin lies further back).
glm::vec3 chinBottom(const face::Face& f) {
  glm::vec3 chin(0.0f, 1e9f, 0.0f);
  float frontZ = -1e9f;
  for (const glm::vec3& p : f.skin.positions)
    if (std::abs(p.x) < 1.0f && p.y < -60.0f && p.y > -80.0f) frontZ = std::max(frontZ, p.z);
  for (const glm::vec3& p : f.skin.positions)
    if (std::abs(p.x) < 1.0f && p.y < -60.0f && p.z > frontZ - 30.0f && p.y < chin.y) chin = p;
  return chin;
}

/// The top of the head (the hair) and its lowest point on the face's front.
float headTopY(const face::Face& f) {
  float top = -1e9f;
  for (const glm::vec3& p : f.skin.positions) top = std::max(top, p.y);
  return top;
}

struct Projected {
  float x = 0.0f, y = 0.0f;
};

Projected projectOrFail(const CameraRays& rays, glm::vec3 p) {
  Projected q;
  EXPECT_TRUE(rays.project(p, q.x, q.y)) << p.x << " " << p.y << " " << p.z;
  return q;
}

TEST(Framing, ChinIsTheMentonBelowTheLips) {
  const face::Face& f = defaultFace();
  const glm::vec3 chin = chinBottom(f);
  const glm::vec3 brow = browTop(f);
  // The landmarks of docs/face.md: menton ~115 mm, brow top ~23 mm from the eyes' line.
  EXPECT_NEAR(chin.y, -115.0f, 6.0f);
  EXPECT_NEAR(brow.y, 23.0f, 4.0f);
}

TEST(Framing, DefaultPortraitFaceFillsHalfTheHeightWithTheHeadInside) {
  const face::Face& f = defaultFace();
  const Scene scene = defaultScene();
  const CameraRays rays(scene.camera, scene.width, scene.height);
  const glm::vec3 brow = browTop(f), chin = chinBottom(f);
  const Projected b = projectOrFail(rays, brow), c = projectOrFail(rays, chin);
  const float fraction = (c.y - b.y) / static_cast<float>(scene.height);
  EXPECT_GE(fraction, 0.5f) << "brow at row " << b.y << ", chin at row " << c.y;
  // The whole head inside: the chin above the bottom edge and the top of the hair (right
  // above the head's axis, where it is highest) below the top edge, with a margin.
  const float top = headTopY(f);
  const Projected t = projectOrFail(rays, {0.0f, top, -72.0f});
  EXPECT_GT(t.y, 0.02f * static_cast<float>(scene.height)) << "hair top at row " << t.y;
  EXPECT_LT(c.y, 0.98f * static_cast<float>(scene.height)) << "chin at row " << c.y;
  // And the face's sides (the cheeks and the ears) inside the width.
  for (float x : {-75.0f, 75.0f}) {
    const Projected e = projectOrFail(rays, {x, -19.0f, -88.0f});
    EXPECT_GT(e.x, 0.0f);
    EXPECT_LT(e.x, static_cast<float>(scene.width));
  }
}

/// The other bundled scenes: the head inside their frame (the mouth close-up: the
/// mouth), the face at least as large as in the portrait's frame.
TEST(Framing, BundledScenesKeepTheirSubjectInside) {
  const face::Face& f = defaultFace();
  const glm::vec3 brow = browTop(f), chin = chinBottom(f);
  const float top = headTopY(f);
  for (const char* name : {"three_quarter.toml", "profile.toml"}) {
    SCOPED_TRACE(name);
    const Scene scene = loadScene(core::scenesDir() / name);
    const CameraRays rays(scene.camera, scene.width, scene.height);
    const Projected b = projectOrFail(rays, brow), c = projectOrFail(rays, chin);
    EXPECT_GE((c.y - b.y) / static_cast<float>(scene.height), 0.5f)
        << "brow at row " << b.y << ", chin at row " << c.y;
    const Projected t = projectOrFail(rays, {0.0f, top, -72.0f});
    EXPECT_GT(t.y, 0.0f) << "hair top at row " << t.y;
    EXPECT_LT(c.y, static_cast<float>(scene.height)) << "chin at row " << c.y;
    for (const glm::vec3 p : {glm::vec3(0.0f, top, -72.0f), brow, chin}) {
      const Projected q = projectOrFail(rays, p);
      EXPECT_GT(q.x, 0.0f);
      EXPECT_LT(q.x, static_cast<float>(scene.width));
    }
  }
  // The mouth close-up: both mouth corners and the chin's top inside.
  const Scene mouth = loadScene(core::scenesDir() / "mouth.toml");
  const CameraRays rays(mouth.camera, mouth.width, mouth.height);
  for (const glm::vec3 p : {glm::vec3(-27.0f, -68.0f, 10.0f), glm::vec3(27.0f, -68.0f, 10.0f),
                            glm::vec3(0.0f, -45.0f, 20.0f), glm::vec3(0.0f, -95.0f, 10.0f)}) {
    const Projected q = projectOrFail(rays, p);
    EXPECT_GT(q.x, 0.0f);
    EXPECT_LT(q.x, static_cast<float>(mouth.width));
    EXPECT_GT(q.y, 0.0f);
    EXPECT_LT(q.y, static_cast<float>(mouth.height));
  }
}

// The profile shows the whole head, from the nose tip to the back of the hair (its
// fibres included) and up to the top of the hair, with a margin on every side, both at
// the scene's own size and in the contact sheet's square frame (scripts/contact-sheet).
TEST(Framing, ProfileFramesTheWholeHeadWithAMargin) {
  const face::Face& f = defaultFace();
  std::vector<glm::vec3> normals;
  deform::computeVertexNormals(f.skin.positions, f.skin.triangles, normals);
  std::vector<glm::vec4> curves;
  deform::fibreCurves(f, f.skin.positions, normals, curves);
  // The head above the jaw's angle: the skin and points along every fibre.
  std::vector<glm::vec3> head;
  for (const glm::vec3& p : f.skin.positions)
    if (p.y > -60.0f) head.push_back(p);
  for (std::size_t i = 0; i + deform::kFibreControlPoints <= curves.size();
       i += deform::kFibreControlPoints)
    for (int k = 0; k <= 8; ++k)
      head.push_back(deform::bezierPoint(&curves[i], 0.125f * static_cast<float>(k)));
  const Scene scene = loadScene(core::scenesDir() / "profile.toml");
  for (const auto& [w, h] : {std::pair{scene.width, scene.height}, std::pair{800, 800}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const CameraRays rays(scene.camera, w, h);
    float left = 1e9f, right = -1e9f, top = 1e9f;
    for (const glm::vec3& p : head) {
      const Projected q = projectOrFail(rays, p);
      left = std::min(left, q.x);
      right = std::max(right, q.x);
      top = std::min(top, q.y);
    }
    const float width = static_cast<float>(w), height = static_cast<float>(h);
    EXPECT_GT(left, 0.08f * width) << "nose tip at column " << left;
    EXPECT_LT(right, 0.92f * width) << "back of the hair at column " << right;
    EXPECT_GT(top, 0.02f * height) << "top of the hair at row " << top;
  }
}

}  // namespace
}  // namespace faceanim::render
