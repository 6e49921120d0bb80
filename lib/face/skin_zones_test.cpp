#include "face/skin_zones.h"

#include <gtest/gtest.h>

namespace faceanim::face {
namespace {

TEST(SkinZones, ForeheadAndNoseAreOilyCheeksFlushed) {
  Face f;
  f.eyes[0].centre = {-31.5f, 0.0f, 0.0f};
  f.eyes[1].centre = {31.5f, 0.0f, 0.0f};
  EXPECT_NEAR(skinZoneAt(f, {0.0f, 50.0f, 12.0f}).oil, 1.0f, 1e-6f);     // forehead
  EXPECT_NEAR(skinZoneAt(f, {0.0f, -25.0f, 30.0f}).oil, 1.0f, 1e-6f);    // nose
  EXPECT_NEAR(skinZoneAt(f, {40.0f, -28.0f, 10.0f}).flush, 1.0f, 1e-6f); // cheek
  EXPECT_NEAR(skinZoneAt(f, {0.0f, -110.0f, 5.0f}).oil, 0.0f, 1e-6f);    // chin: neither
  EXPECT_NEAR(skinZoneAt(f, {0.0f, -110.0f, 5.0f}).flush, 0.0f, 1e-6f);
  EXPECT_NEAR(skinZoneAt(f, {0.0f, 50.0f, -80.0f}).oil, 0.0f, 1e-6f);    // back of the head
}

TEST(SkinZones, OnePerSkinVertexInOrder) {
  Face f;
  f.eyes[0].centre = {-31.5f, 0.0f, 0.0f};
  f.eyes[1].centre = {31.5f, 0.0f, 0.0f};
  f.skin.positions = {{0.0f, 50.0f, 12.0f}, {0.0f, -110.0f, 5.0f}, {40.0f, -28.0f, 10.0f}};
  const std::vector<SkinZone> z = skinZonesFromLandmarks(f);
  ASSERT_EQ(z.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(z[i].oil, skinZoneAt(f, f.skin.positions[i]).oil);
    EXPECT_EQ(z[i].flush, skinZoneAt(f, f.skin.positions[i]).flush);
  }
}

}  // namespace
}  // namespace faceanim::face
