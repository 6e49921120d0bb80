#include "core/suggest.h"

#include <gtest/gtest.h>

#include <vector>

namespace faceanim::core {
namespace {

TEST(Suggest, EditDistanceIgnoresAsciiCase) {
  EXPECT_EQ(editDistance("SMILE", "smile"), 0);
  EXPECT_EQ(editDistance("SMLE", "SMILE"), 1);
  EXPECT_EQ(editDistance("EYEBORW", "EYEBROW"), 2);
  EXPECT_EQ(editDistance("", "FEAR"), 4);
}

TEST(Suggest, NearestWithinALimitThatGrowsWithLength) {
  const std::vector<std::string> keys = {"position", "target", "fov_deg", "zygomatic_major_l"};
  EXPECT_EQ(nearestName("positon", keys), "position");
  EXPECT_EQ(nearestName("fov", keys), "fov_deg");
  EXPECT_EQ(nearestName("zygomatik_majr_l", keys), "zygomatic_major_l");  // 2 edits
  EXPECT_EQ(nearestName("banana", keys), "");
  EXPECT_EQ(didYouMean("targt", keys), " (did you mean \"target\"?)");
  EXPECT_EQ(didYouMean("banana", keys), "");
}

}  // namespace
}  // namespace faceanim::core
