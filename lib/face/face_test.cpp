#include "face/face.h"

#include <gtest/gtest.h>

namespace faceanim::face {
namespace {

TEST(Table1, MatchesThePaper) {
  // Rows of Table 1: UPPER moves UPPER and BOTH vertices; LOWER moves LOWER and BOTH;
  // BOTH moves UPPER, LOWER, BOTH; JAWROT moves LOWER, BOTH and JAWROT. NONE never moves.
  EXPECT_TRUE(moves(MotionTag::kUpper, VertexTag::kUpper));
  EXPECT_FALSE(moves(MotionTag::kUpper, VertexTag::kLower));
  EXPECT_TRUE(moves(MotionTag::kUpper, VertexTag::kBoth));
  EXPECT_FALSE(moves(MotionTag::kLower, VertexTag::kUpper));
  EXPECT_TRUE(moves(MotionTag::kLower, VertexTag::kLower));
  EXPECT_TRUE(moves(MotionTag::kBoth, VertexTag::kUpper));
  EXPECT_TRUE(moves(MotionTag::kBoth, VertexTag::kLower));
  EXPECT_FALSE(moves(MotionTag::kJawRot, VertexTag::kUpper));
  EXPECT_TRUE(moves(MotionTag::kJawRot, VertexTag::kLower));
  EXPECT_TRUE(moves(MotionTag::kJawRot, VertexTag::kJawRot));
  for (MotionTag m : {MotionTag::kUpper, MotionTag::kLower, MotionTag::kBoth, MotionTag::kJawRot})
    EXPECT_FALSE(moves(m, VertexTag::kNone));
  for (MotionTag m : {MotionTag::kUpper, MotionTag::kLower, MotionTag::kBoth})
    EXPECT_FALSE(moves(m, VertexTag::kJawRot));
}

TEST(Materials, NamesRoundTrip) {
  for (int i = 0; i < static_cast<int>(Material::kCount); ++i) {
    auto m = static_cast<Material>(i);
    EXPECT_EQ(materialFromName(materialName(m)), m);
  }
  EXPECT_EQ(materialFromName("chrome"), Material::kCount);
}

}  // namespace
}  // namespace faceanim::face
