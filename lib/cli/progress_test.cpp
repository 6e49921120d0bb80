#include "cli/progress.h"

#include <gtest/gtest.h>

namespace faceanim::cli {
namespace {

TEST(Progress, BarText) {
  EXPECT_EQ(Progress::barText(50, 100, 4.0, 10), "[#####-----]  50/100 frames  12.5 fps  0:04 left");
  EXPECT_EQ(Progress::barText(0, 7, 0.0, 4), "[----] 0/7 frames  0.0 fps  --:-- left");
  EXPECT_EQ(Progress::barText(7, 7, 1.0, 4), "[####] 7/7 frames  7.0 fps  0:00 left");
}

}  // namespace
}  // namespace faceanim::cli
