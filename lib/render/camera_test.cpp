#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

namespace faceanim::render {
namespace {

TEST(CameraRays, CentreRayLooksAtTarget) {
  Camera cam;
  cam.position = {0.0f, 0.0f, 500.0f};
  cam.target = {0.0f, 0.0f, 0.0f};
  const CameraRays rays(cam, 64, 48);
  const Ray r = rays.ray(32.0f, 24.0f);
  EXPECT_FLOAT_EQ(r.origin.z, 500.0f);
  EXPECT_NEAR(r.direction.x, 0.0f, 1e-6f);
  EXPECT_NEAR(r.direction.y, 0.0f, 1e-6f);
  EXPECT_NEAR(r.direction.z, -1.0f, 1e-6f);
}

TEST(CameraRays, TopEdgeIsHalfTheFieldOfViewUp) {
  Camera cam;
  cam.position = {0.0f, 0.0f, 500.0f};
  cam.target = {0.0f, 0.0f, 0.0f};
  cam.fovDeg = 60.0f;
  const CameraRays rays(cam, 64, 48);
  // The middle of the top edge: 30° above the axis.
  const Ray top = rays.ray(32.0f, 0.0f);
  EXPECT_NEAR(std::atan2(top.direction.y, -top.direction.z), 30.0f * 3.14159265f / 180.0f, 1e-5f);
  // The right edge's middle: atan(tan(30°)·aspect) to the right (+x).
  const Ray right = rays.ray(64.0f, 24.0f);
  EXPECT_NEAR(right.direction.x / -right.direction.z, std::tan(0.5235988f) * 64.0f / 48.0f, 1e-5f);
  EXPECT_NEAR(right.direction.y, 0.0f, 1e-6f);
}

TEST(CameraRays, KnownPixelHitsKnownPoint) {
  // Camera at z = 100 looking down −z with a 90° field of view on a 100×100 image: the
  // plane z = 0 spans x, y ∈ [−100, 100], so pixel (75, 25)'s centre-to-corner
  // position (75, 25) maps to (50, 50).
  Camera cam;
  cam.position = {0.0f, 0.0f, 100.0f};
  cam.target = {0.0f, 0.0f, 0.0f};
  cam.fovDeg = 90.0f;
  const CameraRays rays(cam, 100, 100);
  const Ray r = rays.ray(75.0f, 25.0f);
  const float t = -r.origin.z / r.direction.z;
  const glm::vec3 p = r.origin + t * r.direction;
  EXPECT_NEAR(p.x, 50.0f, 1e-3f);
  EXPECT_NEAR(p.y, 50.0f, 1e-3f);
}

TEST(CameraRays, ProjectInvertsRay) {
  Camera cam;
  cam.position = {30.0f, -20.0f, 400.0f};
  cam.target = {0.0f, -10.0f, 0.0f};
  cam.fovDeg = 25.0f;
  const CameraRays rays(cam, 80, 60);
  for (const glm::vec2 px :
       {glm::vec2(0.0f, 0.0f), glm::vec2(80.0f, 60.0f), glm::vec2(13.5f, 47.25f)}) {
    const Ray r = rays.ray(px.x, px.y);
    float x = -1.0f, y = -1.0f;
    ASSERT_TRUE(rays.project(r.origin + 250.0f * r.direction, x, y));
    EXPECT_NEAR(x, px.x, 1e-3f);
    EXPECT_NEAR(y, px.y, 1e-3f);
  }
  float x = 0.0f, y = 0.0f;
  EXPECT_FALSE(rays.project(cam.position + (cam.position - cam.target), x, y));  // behind
}

}  // namespace
}  // namespace faceanim::render
