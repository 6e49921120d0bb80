#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace faceanim::text {

/// The 29 letters of the Turkish alphabet in order, lower case (UTF-8).
inline constexpr std::u32string_view kTurkishLetters = U"abcçdefgğhıijklmnoöprsştuüvyz";

/// True for one of the 29 lower-case Turkish letters.
bool isTurkishLetter(char32_t c);

/// True for the eight Turkish vowels a e ı i o ö u ü (lower case).
bool isVowel(char32_t c);

/// How the text front end treats one character (docs/text.md, "Characters").
enum class CharClass : std::uint8_t {
  kLetter,      ///< a Turkish letter in either case; `letters` holds its lower case
  kCircumflex,  ///< â î û (either case): read as a i u, silently
  kForeign,     ///< a Latin letter outside Turkish: `letters` holds its Turkish reading
  kSpace,       ///< spaces, tabs, line breaks: a word boundary
  kShortPause,  ///< , ; : and brackets ( ) [ ] and the dashes – —
  kLongPause,   ///< . ? ! and … ‽
  kHyphen,      ///< - : a word boundary between letters, a short pause elsewhere
  kSilent,      ///< quotes and apostrophes ("Ankara'da"), the BOM, soft hyphen: ignored
  kDigit,       ///< 0-9: numbers are read out in Turkish
  kCombining,   ///< a combining mark (U+0300..U+036F)
  kBackslash,   ///< starts a tag
  kBrace,       ///< { or } outside a tag
  kControl,     ///< a control character that has no place in text
  kSymbol,      ///< anything else: not spoken, a short pause with a warning
};

/// A character's class and, for letters, its Turkish lower-case reading (one or two
/// letters: x reads "ks").
struct CharInfo {
  CharClass cls = CharClass::kSymbol;
  std::u32string_view letters;
};

/// Classifies a code point. Upper case follows Turkish rules: I → ı, İ → i.
CharInfo classify(char32_t c);

/// The lower case of a Turkish letter in either case (Turkish rules: I → ı, İ → i,
/// Ç → ç, ...); any other character unchanged.
char32_t turkishLower(char32_t c);

/// The capital of a Turkish lower-case letter (Turkish rules: i → İ, ı → I, ç → Ç, ...);
/// any other character unchanged.
char32_t turkishUpper(char32_t c);

/// Composes a letter with a following combining mark as Turkish text written in
/// decomposed form (NFD) needs: c/s + cedilla → ç/ş, g + breve → ğ, o/u + diaeresis →
/// ö/ü, I/i + dot above → i, a/i/u + circumflex → a/i/u. Returns 0 when the pair is not
/// one of these. `base` is the original character (either case).
char32_t composeWithMark(char32_t base, char32_t mark);

/// Whether spellNumber reads a run of ASCII digits as one number (1 to 18 digits, no
/// leading zero) rather than digit by digit.
bool readsAsNumber(std::string_view digits);

/// Reads a run of ASCII digits as Turkish words separated by single spaces:
/// "12" → "on iki", "1984" → "bin dokuz yüz seksen dört", "100" → "yüz",
/// "1000" → "bin". A run with a leading zero ("007") or longer than 18 digits is read
/// digit by digit ("sıfır sıfır yedi"). Returns UTF-8.
std::string spellNumber(std::string_view digits);

}  // namespace faceanim::text
