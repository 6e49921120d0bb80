#include "text/turkish.h"

#include <algorithm>
#include <array>
#include <cstdint>

namespace faceanim::text {
namespace {

struct Mapping {
  char32_t from;
  std::u32string_view to;
};

// Turkish letters (both cases). The capitals I and İ follow Turkish rules.
constexpr Mapping kLetters[] = {
    {U'A', U"a"}, {U'B', U"b"}, {U'C', U"c"}, {U'Ç', U"ç"}, {U'D', U"d"}, {U'E', U"e"},
    {U'F', U"f"}, {U'G', U"g"}, {U'Ğ', U"ğ"}, {U'H', U"h"}, {U'I', U"ı"}, {U'İ', U"i"},
    {U'J', U"j"}, {U'K', U"k"}, {U'L', U"l"}, {U'M', U"m"}, {U'N', U"n"}, {U'O', U"o"},
    {U'Ö', U"ö"}, {U'P', U"p"}, {U'R', U"r"}, {U'S', U"s"}, {U'Ş', U"ş"}, {U'T', U"t"},
    {U'U', U"u"}, {U'Ü', U"ü"}, {U'V', U"v"}, {U'Y', U"y"}, {U'Z', U"z"},
    {U'a', U"a"}, {U'b', U"b"}, {U'c', U"c"}, {U'ç', U"ç"}, {U'd', U"d"}, {U'e', U"e"},
    {U'f', U"f"}, {U'g', U"g"}, {U'ğ', U"ğ"}, {U'h', U"h"}, {U'ı', U"ı"}, {U'i', U"i"},
    {U'j', U"j"}, {U'k', U"k"}, {U'l', U"l"}, {U'm', U"m"}, {U'n', U"n"}, {U'o', U"o"},
    {U'ö', U"ö"}, {U'p', U"p"}, {U'r', U"r"}, {U's', U"s"}, {U'ş', U"ş"}, {U't', U"t"},
    {U'u', U"u"}, {U'ü', U"ü"}, {U'v', U"v"}, {U'y', U"y"}, {U'z', U"z"},
};

// Circumflex vowels of Turkish spelling (hikâye, kâğıt): silent.
constexpr Mapping kCircumflex[] = {
    {U'â', U"a"}, {U'î', U"i"}, {U'û', U"u"}, {U'Â', U"a"}, {U'Î', U"i"}, {U'Û', U"u"},
};

// Foreign Latin letters: the nearest Turkish sound, with a warning.
constexpr Mapping kForeign[] = {
    {U'q', U"k"}, {U'Q', U"k"}, {U'w', U"v"}, {U'W', U"v"}, {U'x', U"ks"}, {U'X', U"ks"},
    {U'à', U"a"}, {U'á', U"a"}, {U'ã', U"a"}, {U'å', U"a"}, {U'ā', U"a"}, {U'ă', U"a"},
    {U'ą', U"a"}, {U'À', U"a"}, {U'Á', U"a"}, {U'Ã', U"a"}, {U'Å', U"a"}, {U'Ā', U"a"},
    {U'ä', U"e"}, {U'Ä', U"e"}, {U'æ', U"e"}, {U'Æ', U"e"},
    {U'è', U"e"}, {U'é', U"e"}, {U'ê', U"e"}, {U'ë', U"e"}, {U'ē', U"e"}, {U'ę', U"e"},
    {U'ě', U"e"}, {U'È', U"e"}, {U'É', U"e"}, {U'Ê', U"e"}, {U'Ë', U"e"}, {U'Ē', U"e"},
    {U'ì', U"i"}, {U'í', U"i"}, {U'ï', U"i"}, {U'ī', U"i"}, {U'Ì', U"i"}, {U'Í', U"i"},
    {U'Ï', U"i"}, {U'Ī', U"i"},
    {U'ò', U"o"}, {U'ó', U"o"}, {U'ô', U"o"}, {U'õ', U"o"}, {U'ō', U"o"}, {U'Ò', U"o"},
    {U'Ó', U"o"}, {U'Ô', U"o"}, {U'Õ', U"o"}, {U'Ō', U"o"},
    {U'ø', U"ö"}, {U'Ø', U"ö"}, {U'œ', U"ö"}, {U'Œ', U"ö"}, {U'ő', U"ö"}, {U'Ő', U"ö"},
    {U'ù', U"u"}, {U'ú', U"u"}, {U'ū', U"u"}, {U'ů', U"u"}, {U'Ù', U"u"}, {U'Ú', U"u"},
    {U'Ū', U"u"}, {U'Ů', U"u"}, {U'ű', U"ü"}, {U'Ű', U"ü"},
    {U'ý', U"y"}, {U'ÿ', U"y"}, {U'Ý', U"y"}, {U'Ÿ', U"y"},
    {U'ñ', U"n"}, {U'Ñ', U"n"}, {U'ń', U"n"}, {U'Ń', U"n"}, {U'ň', U"n"}, {U'Ň', U"n"},
    {U'ß', U"s"}, {U'ś', U"s"}, {U'Ś', U"s"},
    {U'š', U"ş"}, {U'Š', U"ş"}, {U'ș', U"ş"}, {U'Ș', U"ş"},
    {U'ć', U"ç"}, {U'Ć', U"ç"}, {U'č', U"ç"}, {U'Č', U"ç"},
    {U'ž', U"j"}, {U'Ž', U"j"}, {U'ź', U"z"}, {U'Ź', U"z"}, {U'ż', U"z"}, {U'Ż', U"z"},
    {U'ł', U"l"}, {U'Ł', U"l"}, {U'đ', U"d"}, {U'Đ', U"d"}, {U'ď', U"d"}, {U'Ď', U"d"},
    {U'ť', U"t"}, {U'Ť', U"t"}, {U'ț', U"t"}, {U'Ț', U"t"}, {U'ř', U"r"}, {U'Ř', U"r"},
};

// The three tables as one, sorted by character, so a character is found by binary search
// (eight comparisons) rather than by a scan of up to 171 entries: classify runs once per
// character of every text.
struct Entry {
  char32_t from;
  CharClass cls;
  std::u32string_view to;
};

constexpr std::size_t kEntryCount =
    std::size(kLetters) + std::size(kCircumflex) + std::size(kForeign);

constexpr std::array<Entry, kEntryCount> makeEntries() {
  std::array<Entry, kEntryCount> all{};
  std::size_t n = 0;
  for (const Mapping& m : kLetters) all[n++] = {m.from, CharClass::kLetter, m.to};
  for (const Mapping& m : kCircumflex) all[n++] = {m.from, CharClass::kCircumflex, m.to};
  for (const Mapping& m : kForeign) all[n++] = {m.from, CharClass::kForeign, m.to};
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) { return a.from < b.from; });
  return all;
}

constexpr std::array<Entry, kEntryCount> kEntries = makeEntries();

constexpr bool entriesUnique() {
  for (std::size_t k = 1; k < kEntries.size(); ++k) {
    if (kEntries[k - 1].from == kEntries[k].from) return false;
  }
  return true;
}
static_assert(entriesUnique(), "a character is in two of the letter tables");

/// The entry of `c`, or null.
constexpr const Entry* lookup(char32_t c) {
  const auto* it = std::lower_bound(kEntries.begin(), kEntries.end(), c,
                                    [](const Entry& e, char32_t x) { return e.from < x; });
  return it != kEntries.end() && it->from == c ? it : nullptr;
}

constexpr std::array<std::string_view, 10> kOnes = {
    "sıfır", "bir", "iki", "üç", "dört", "beş", "altı", "yedi", "sekiz", "dokuz"};
constexpr std::array<std::string_view, 10> kTens = {
    "", "on", "yirmi", "otuz", "kırk", "elli", "altmış", "yetmiş", "seksen", "doksan"};
constexpr std::array<std::string_view, 7> kScales = {
    "", "bin", "milyon", "milyar", "trilyon", "katrilyon", "kentilyon"};

void appendWord(std::string& out, std::string_view w) {
  if (!out.empty()) out += ' ';
  out += w;
}

/// 1..999 in words ("yüz" and "bin" take no "bir" before them).
void spellBelowThousand(std::string& out, unsigned n) {
  const unsigned h = n / 100;
  const unsigned t = (n / 10) % 10;
  const unsigned o = n % 10;
  if (h > 1) appendWord(out, kOnes[h]);
  if (h > 0) appendWord(out, "yüz");
  if (t > 0) appendWord(out, kTens[t]);
  if (o > 0) appendWord(out, kOnes[o]);
}

}  // namespace

bool isTurkishLetter(char32_t c) { return kTurkishLetters.find(c) != std::u32string_view::npos; }

bool isVowel(char32_t c) { return std::u32string_view(U"aeıioöuü").find(c) != std::u32string_view::npos; }

char32_t turkishLower(char32_t c) {
  const Entry* e = lookup(c);
  return e != nullptr && e->cls == CharClass::kLetter ? e->to[0] : c;
}

char32_t turkishUpper(char32_t c) {
  switch (c) {
    case U'i':
      return U'\u0130';
    case U'ı':
      return U'I';
    case U'ç':
      return U'\u00C7';
    case U'ğ':
      return U'\u011E';
    case U'ö':
      return U'\u00D6';
    case U'ş':
      return U'\u015E';
    case U'ü':
      return U'\u00DC';
    default:
      return c >= U'a' && c <= U'z' ? c - U'a' + U'A' : c;
  }
}

CharInfo classify(char32_t c) {
  if (const Entry* e = lookup(c)) return {e->cls, e->to};
  switch (c) {
    case U' ': case U'\t': case U'\n': case U'\r': case U'\f': case U'\v':
    case U'\u00A0': case U'\u2028': case U'\u2029': case U'\u202F': case U'\u205F':
    case U'\u3000':
      return {CharClass::kSpace, {}};
    case U',': case U';': case U':': case U'(': case U')': case U'[': case U']':
    case U'\u2013': case U'\u2014':
      return {CharClass::kShortPause, {}};
    case U'.': case U'?': case U'!': case U'\u2026': case U'\u203D':
      return {CharClass::kLongPause, {}};
    case U'-': case U'\u2010': case U'\u2011':
      return {CharClass::kHyphen, {}};
    case U'"': case U'\'': case U'`': case U'\u00AB': case U'\u00BB': case U'\u2018':
    case U'\u2019': case U'\u201A': case U'\u201C': case U'\u201D': case U'\u201E':
    case U'\u2039': case U'\u203A': case U'\uFEFF': case U'\u00AD': case U'\u200B':
    case U'\u200C': case U'\u200D': case U'\u2060':
      return {CharClass::kSilent, {}};
    case U'\\': return {CharClass::kBackslash, {}};
    case U'{': case U'}': return {CharClass::kBrace, {}};
    default: break;
  }
  if (c >= U'0' && c <= U'9') return {CharClass::kDigit, {}};
  if (c >= 0x2000 && c <= 0x200A) return {CharClass::kSpace, {}};
  if (c >= 0x0300 && c <= 0x036F) return {CharClass::kCombining, {}};
  if (c < 0x20 || (c >= 0x7F && c < 0xA0)) return {CharClass::kControl, {}};
  return {CharClass::kSymbol, {}};
}

char32_t composeWithMark(char32_t base, char32_t mark) {
  switch (mark) {
    case 0x0327:  // combining cedilla
      if (base == U'c' || base == U'C') return U'ç';
      if (base == U's' || base == U'S') return U'ş';
      return 0;
    case 0x0306:  // combining breve
      return (base == U'g' || base == U'G') ? U'ğ' : 0;
    case 0x0308:  // combining diaeresis
      if (base == U'o' || base == U'O') return U'ö';
      if (base == U'u' || base == U'U') return U'ü';
      return 0;
    case 0x0307:  // combining dot above: İ written as I + dot, or i̇ from a lowercased İ
      return (base == U'I' || base == U'i') ? U'i' : 0;
    case 0x0302:  // combining circumflex
      if (base == U'a' || base == U'A') return U'a';
      if (base == U'i' || base == U'I') return U'i';
      if (base == U'u' || base == U'U') return U'u';
      return 0;
    default: return 0;
  }
}

bool readsAsNumber(std::string_view digits) {
  const bool leadingZero = digits.size() > 1 && digits.front() == '0';
  return !digits.empty() && !leadingZero && digits.size() <= 18;
}

std::string spellNumber(std::string_view digits) {
  std::string out;
  if (!readsAsNumber(digits)) {
    for (char d : digits) appendWord(out, kOnes[static_cast<std::size_t>(d - '0')]);
    return out;
  }
  std::uint64_t n = 0;
  for (char d : digits) n = n * 10 + static_cast<std::uint64_t>(d - '0');
  if (n == 0) return std::string(kOnes[0]);
  // Groups of three digits, most significant first.
  std::array<unsigned, 7> groups{};
  for (std::size_t k = 0; k < groups.size(); ++k) {
    groups[k] = static_cast<unsigned>(n % 1000);
    n /= 1000;
  }
  for (std::size_t k = groups.size(); k-- > 0;) {
    const unsigned g = groups[k];
    if (g == 0) continue;
    if (!(k == 1 && g == 1)) spellBelowThousand(out, g);  // "bin", not "bir bin"
    if (k > 0) appendWord(out, kScales[k]);
  }
  return out;
}

}  // namespace faceanim::text
