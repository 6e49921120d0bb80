#include "core/utf8.h"

#include <gtest/gtest.h>

namespace faceanim::core {
namespace {

TEST(Utf8, RoundTripsTurkishLetters) {
  const std::string s = "ığüşöçİI";
  std::u32string cps = decodeLossy(s);
  EXPECT_EQ(cps, U"ığüşöçİI");
  std::string back;
  for (char32_t c : cps) appendUtf8(back, c);
  EXPECT_EQ(back, s);
}

TEST(Utf8, ReplacesInvalidSequences) {
  EXPECT_EQ(decodeLossy("a\xff" "b"), U"a\uFFFDb");
  EXPECT_EQ(decodeLossy("\xc3"), U"\uFFFD");            // truncated
  EXPECT_EQ(decodeLossy("\xc0\xaf"), U"\uFFFD\uFFFD");  // overlong
  EXPECT_EQ(decodeLossy("\xed\xa0\x80"), U"\uFFFD\uFFFD\uFFFD");  // surrogate
}

}  // namespace
}  // namespace faceanim::core
