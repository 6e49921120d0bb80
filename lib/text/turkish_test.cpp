#include "text/turkish.h"

#include <gtest/gtest.h>

namespace faceanim::text {
namespace {

TEST(Turkish, HasTwentyNineLettersAndEightVowels) {
  EXPECT_EQ(kTurkishLetters.size(), 29u);
  int vowels = 0;
  for (char32_t c : kTurkishLetters) {
    EXPECT_TRUE(isTurkishLetter(c));
    EXPECT_EQ(classify(c).cls, CharClass::kLetter);
    EXPECT_EQ(classify(c).letters, std::u32string(1, c));
    vowels += isVowel(c) ? 1 : 0;
  }
  EXPECT_EQ(vowels, 8);
  EXPECT_FALSE(isTurkishLetter(U'q'));
  EXPECT_FALSE(isTurkishLetter(U'w'));
  EXPECT_FALSE(isTurkishLetter(U'x'));
}

TEST(Turkish, UpperCaseIsTheInverseOfLowerForEveryLetter) {
  EXPECT_EQ(turkishUpper(U'i'), U'İ');
  EXPECT_EQ(turkishUpper(U'ı'), U'I');
  EXPECT_EQ(turkishUpper(U'-'), U'-');
  for (char32_t c : kTurkishLetters) EXPECT_EQ(turkishLower(turkishUpper(c)), c);
}

TEST(Turkish, LowerCaseFollowsTurkishRules) {
  EXPECT_EQ(turkishLower(U'I'), U'ı');
  EXPECT_EQ(turkishLower(U'İ'), U'i');
  EXPECT_EQ(turkishLower(U'Ğ'), U'ğ');
  EXPECT_EQ(turkishLower(U'A'), U'a');
  EXPECT_EQ(turkishLower(U'ş'), U'ş');
  EXPECT_EQ(turkishLower(U'Q'), U'Q');  // not a Turkish letter
  EXPECT_EQ(turkishLower(U'-'), U'-');
}

TEST(Turkish, CapitalsFollowTurkishRules) {
  EXPECT_EQ(classify(U'I').letters, U"ı");
  EXPECT_EQ(classify(U'İ').letters, U"i");
  EXPECT_EQ(classify(U'Ş').letters, U"ş");
  EXPECT_EQ(classify(U'Ğ').letters, U"ğ");
  EXPECT_EQ(classify(U'Ç').letters, U"ç");
  EXPECT_EQ(classify(U'Ö').letters, U"ö");
  EXPECT_EQ(classify(U'Ü').letters, U"ü");
  EXPECT_EQ(classify(U'A').letters, U"a");
}

TEST(Turkish, CircumflexVowelsAreSilentlyPlain) {
  EXPECT_EQ(classify(U'â').cls, CharClass::kCircumflex);
  EXPECT_EQ(classify(U'â').letters, U"a");
  EXPECT_EQ(classify(U'Î').letters, U"i");
  EXPECT_EQ(classify(U'û').letters, U"u");
}

TEST(Turkish, ForeignLettersMapToTheNearestSound) {
  struct Case {
    char32_t c;
    std::u32string_view reading;
  };
  for (const Case& k : {Case{U'q', U"k"}, Case{U'W', U"v"}, Case{U'x', U"ks"}, Case{U'ä', U"e"},
                        Case{U'é', U"e"}, Case{U'ñ', U"n"}, Case{U'ß', U"s"}, Case{U'ø', U"ö"},
                        Case{U'É', U"e"}}) {
    EXPECT_EQ(classify(k.c).cls, CharClass::kForeign);
    EXPECT_EQ(classify(k.c).letters, k.reading);
  }
}

TEST(Turkish, PunctuationAndOtherCharacters) {
  for (char32_t c : std::u32string_view(U",;:()[]–—")) EXPECT_EQ(classify(c).cls, CharClass::kShortPause);
  for (char32_t c : std::u32string_view(U".?!…")) EXPECT_EQ(classify(c).cls, CharClass::kLongPause);
  for (char32_t c : std::u32string_view(U"\"'«»“”’")) EXPECT_EQ(classify(c).cls, CharClass::kSilent);
  for (char32_t c : std::u32string_view(U" \t\n\r\u00A0")) EXPECT_EQ(classify(c).cls, CharClass::kSpace);
  for (char32_t c : std::u32string_view(U"#$%&*+=<>@^_|~€😀Ж")) EXPECT_EQ(classify(c).cls, CharClass::kSymbol);
  EXPECT_EQ(classify(U'-').cls, CharClass::kHyphen);
  EXPECT_EQ(classify(U'7').cls, CharClass::kDigit);
  EXPECT_EQ(classify(U'\\').cls, CharClass::kBackslash);
  EXPECT_EQ(classify(U'}').cls, CharClass::kBrace);
  EXPECT_EQ(classify(U'\x07').cls, CharClass::kControl);
  EXPECT_EQ(classify(U'\u0301').cls, CharClass::kCombining);
}

TEST(Turkish, ComposesDecomposedLetters) {
  EXPECT_EQ(composeWithMark(U's', 0x0327), U'ş');
  EXPECT_EQ(composeWithMark(U'C', 0x0327), U'ç');
  EXPECT_EQ(composeWithMark(U'g', 0x0306), U'ğ');
  EXPECT_EQ(composeWithMark(U'O', 0x0308), U'ö');
  EXPECT_EQ(composeWithMark(U'u', 0x0308), U'ü');
  EXPECT_EQ(composeWithMark(U'I', 0x0307), U'i');
  EXPECT_EQ(composeWithMark(U'a', 0x0302), U'a');
  EXPECT_EQ(composeWithMark(U'k', 0x0308), 0u);
}

TEST(Turkish, SpellsNumbers) {
  EXPECT_EQ(spellNumber("0"), "sıfır");
  EXPECT_EQ(spellNumber("7"), "yedi");
  EXPECT_EQ(spellNumber("10"), "on");
  EXPECT_EQ(spellNumber("12"), "on iki");
  EXPECT_EQ(spellNumber("40"), "kırk");
  EXPECT_EQ(spellNumber("99"), "doksan dokuz");
  EXPECT_EQ(spellNumber("100"), "yüz");
  EXPECT_EQ(spellNumber("101"), "yüz bir");
  EXPECT_EQ(spellNumber("256"), "iki yüz elli altı");
  EXPECT_EQ(spellNumber("1000"), "bin");
  EXPECT_EQ(spellNumber("1001"), "bin bir");
  EXPECT_EQ(spellNumber("1984"), "bin dokuz yüz seksen dört");
  EXPECT_EQ(spellNumber("2023"), "iki bin yirmi üç");
  EXPECT_EQ(spellNumber("11000"), "on bir bin");
  EXPECT_EQ(spellNumber("1000000"), "bir milyon");
  EXPECT_EQ(spellNumber("2000000001"), "iki milyar bir");
  EXPECT_EQ(spellNumber("007"), "sıfır sıfır yedi");
  EXPECT_EQ(spellNumber("1234567890123456789"),
            "bir iki üç dört beş altı yedi sekiz dokuz sıfır bir iki üç dört beş altı yedi "
            "sekiz dokuz");
  EXPECT_EQ(spellNumber("999999999999999999"),
            "dokuz yüz doksan dokuz katrilyon dokuz yüz doksan dokuz trilyon dokuz yüz doksan "
            "dokuz milyar dokuz yüz doksan dokuz milyon dokuz yüz doksan dokuz bin dokuz yüz "
            "doksan dokuz");
}

}  // namespace
}  // namespace faceanim::text
