#include "text/script.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/utf8.h"
#include "text/source.h"
#include "text/test_catalogue.h"

namespace faceanim::text {
namespace {

using testing::testCatalogue;

Script parseOk(const std::string& text, core::Diagnostics* out = nullptr) {
  core::Diagnostics diags;
  Script s = parseScript("t.txt", text, testCatalogue(), diags);
  EXPECT_FALSE(diags.hasErrors()) << (diags.all().empty() ? "" : core::format(diags.all()[0]));
  if (out) *out = diags;
  return s;
}

/// The script in a compact form: letters as themselves, "|" word break, "," short
/// pause, "." long pause, "[SMILE=3]" an expression change.
std::string compact(const Script& s) {
  std::string out;
  for (const Item& it : s.items) {
    switch (it.kind) {
      case ItemKind::kLetter: core::appendUtf8(out, it.letter); break;
      case ItemKind::kWordBreak: out += '|'; break;
      case ItemKind::kPause: out += it.pause == PauseKind::kLong ? '.' : ','; break;
      case ItemKind::kExpression:
        out += "[" + it.expression.name + "=" + std::to_string(it.expression.degreeAfter) + "]";
        break;
    }
  }
  return out;
}

TEST(Script, PaperExample) {
  const Script s = parseOk(
      "\\b{SMILE 3} merhaba, nasılsın? \\e{SMILE 1}\n"
      "\\b{EYEBROW 4} yeni araban nasıl? \\e{SMILE -1}\n");
  EXPECT_EQ(compact(s), "[SMILE=3]merhaba,nasılsın.[SMILE=2][EYEBROW=4]yeni|araban|nasıl.[SMILE=0]");
  EXPECT_EQ(s.letterCount(), 30);
  const auto final = s.finalDegrees();
  ASSERT_EQ(final.size(), 1u);
  EXPECT_EQ(final.at("EYEBROW"), 4);
  // Every item knows where it came from.
  EXPECT_EQ(s.items[0].loc.str(), "t.txt:1:1");
  EXPECT_EQ(s.items[1].loc.str(), "t.txt:1:13");  // the m of merhaba
  EXPECT_EQ(s.items[0].expression.degreeBefore, 0);
  const Item& remove = s.items.back();
  EXPECT_EQ(remove.loc.str(), "t.txt:2:34");
  EXPECT_EQ(remove.expression.level, -1);
  EXPECT_EQ(remove.expression.degreeBefore, 2);
}

TEST(Script, TurkishCaseRules) {
  EXPECT_EQ(compact(parseOk("IĞDIR İZMİR ıi")), "ığdır|izmir|ıi");
  EXPECT_EQ(compact(parseOk("ÇAĞLAYAN ŞÖYLE ÜZÜM")), "çağlayan|şöyle|üzüm");
}

TEST(Script, DecomposedLettersCompose) {
  EXPECT_EQ(compact(parseOk("s\u0327eker g\u0306 o\u0308 I\u0307stanbul")), "şeker|ğ|ö|istanbul");
}

TEST(Script, CircumflexIsSilent) {
  core::Diagnostics diags;
  EXPECT_EQ(compact(parseOk("hikâye kâğıt Îran ûmit", &diags)), "hikaye|kağıt|iran|umit");
  EXPECT_EQ(diags.warningCount(), 0);
}

TEST(Script, ForeignLettersWarnWithTheirPosition) {
  core::Diagnostics diags;
  const Script s = parseOk("taxi\nwéb", &diags);
  EXPECT_EQ(compact(s), "taksi|veb");
  ASSERT_EQ(diags.warningCount(), 3);
  EXPECT_EQ(diags.all()[0].loc.str(), "t.txt:1:3");
  EXPECT_EQ(diags.all()[0].message, "'x' is not a Turkish letter; it is read as 'ks'");
  EXPECT_EQ(diags.all()[1].loc.str(), "t.txt:2:1");
  EXPECT_EQ(diags.all()[2].message, "'é' is not a Turkish letter; it is read as 'e'");
  // Both letters of x keep the x's position and spelling.
  EXPECT_EQ(s.items[2].sourceText, "x");
  EXPECT_EQ(s.items[3].sourceText, "x");
  EXPECT_EQ(s.items[3].loc.str(), "t.txt:1:3");
}

TEST(Script, PunctuationPauses) {
  EXPECT_EQ(compact(parseOk("a, b; c: d. e? f! g")), "a,b,c,d.e.f.g");
  EXPECT_EQ(compact(parseOk("peki... ya?! (evet) o")), "peki.ya.evet,o");
  EXPECT_EQ(compact(parseOk("a — b – c")), "a,b,c");
}

TEST(Script, QuotesAreSilentAndHyphensJoinWords) {
  EXPECT_EQ(compact(parseOk("Ankara'da «evet» dedi \"tamam\"")), "ankarada|evet|dedi|tamam");
  EXPECT_EQ(compact(parseOk("Türk-İslam - yok")), "türk|islam,yok");
}

TEST(Script, WordBreaksOnlyBetweenLetters) {
  EXPECT_EQ(compact(parseOk("  bir   iki\n\n üç  ")), "bir|iki|üç");
  EXPECT_EQ(compact(parseOk("bir \\b{SMILE 1} iki")), "bir|[SMILE=1]iki");
}

TEST(Script, DigitsAreSpelledInTurkish) {
  core::Diagnostics diags;
  const Script s = parseOk("saat 12'de 3 kişi", &diags);
  EXPECT_EQ(compact(s), "saat|on|ikide|üç|kişi");
  EXPECT_EQ(diags.warningCount(), 0);
  const Script n = parseOk("12");
  EXPECT_EQ(compact(n), "on|iki");
  EXPECT_EQ(n.items[0].sourceText, "12");
  EXPECT_EQ(n.items[0].loc.str(), "t.txt:1:1");
}

TEST(Script, ThousandsDotsAndDecimalCommas) {
  EXPECT_EQ(compact(parseOk("1.000")), "bin");
  EXPECT_EQ(compact(parseOk("12.500.000 kişi")), "on|iki|milyon|beş|yüz|bin|kişi");
  EXPECT_EQ(compact(parseOk("3,5")), "üç|virgül|beş");
  EXPECT_EQ(compact(parseOk("3,05")), "üç|virgül|sıfır|beş");
  EXPECT_EQ(compact(parseOk("2.500,75")), "iki|bin|beş|yüz|virgül|yetmiş|beş");
  // Not a thousands group: a sentence end, a short group, a leading zero, four digits.
  EXPECT_EQ(compact(parseOk("3.5")), "üç.beş");
  EXPECT_EQ(compact(parseOk("1.00")), "bir.sıfır|sıfır");
  EXPECT_EQ(compact(parseOk("1234.567")), "bin|iki|yüz|otuz|dört.beş|yüz|altmış|yedi");
  EXPECT_EQ(compact(parseOk("1.0000")), "bir.sıfır|sıfır|sıfır|sıfır");
  EXPECT_EQ(compact(parseOk("bir, 2")), "bir,iki");
  const Script n = parseOk("a 1.000,5");
  EXPECT_EQ(n.items[2].sourceText, "1.000,5");
  EXPECT_EQ(n.items[2].loc.str(), "t.txt:1:3");
}

TEST(Script, SymbolsWarnAndPause) {
  core::Diagnostics diags;
  EXPECT_EQ(compact(parseOk("a & b", &diags)), "a,b");
  EXPECT_EQ(diags.warningCount(), 1);
}

TEST(Script, TagsRaiseLowerAndRemove) {
  const Script s = parseOk(
      "\\b{SMILE 1}a \\b{SMILE 2}b \\e{SMILE 1}c \\b{smile 1}d \\e{Smile -1}e \\b{SMILE 5}f");
  EXPECT_EQ(compact(s), "[SMILE=1]a|[SMILE=3]b|[SMILE=2]c|[SMILE=3]d|[SMILE=0]e|[SMILE=5]f");
}

TEST(Script, RaisePastMaximumClampsWithAWarning) {
  core::Diagnostics diags;
  const Script s = parseOk("\\b{SMILE 4}a \\b{SMILE 3}b", &diags);
  EXPECT_EQ(compact(s), "[SMILE=4]a|[SMILE=5]b");
  EXPECT_EQ(diags.warningCount(), 1);
}

TEST(Script, EndOfInactiveExpressionIsIgnoredWithAWarning) {
  core::Diagnostics diags;
  const Script s = parseOk("\\e{FEAR 1}a \\b{ANGER 2}b \\e{FEAR -1}c", &diags);
  EXPECT_EQ(compact(s), "a|[ANGER=2]b|c");
  EXPECT_EQ(diags.warningCount(), 2);
}

TEST(Script, SeveralExpressionsBlend) {
  const Script s = parseOk("\\b{HAPPINESS 2}\\b{SURPRISE 3}vay \\e{HAPPINESS -1}be");
  EXPECT_EQ(compact(s), "[HAPPINESS=2][SURPRISE=3]vay|[HAPPINESS=0]be");
  const auto final = s.finalDegrees();
  EXPECT_EQ(final.size(), 1u);
  EXPECT_EQ(final.at("SURPRISE"), 3);
}

TEST(Script, ByteOrderMarkAndCrLf) {
  EXPECT_EQ(compact(parseOk("\xEF\xBB\xBFsel\r\nam")), "sel|am");
}

TEST(Script, LoneCarriageReturnsEndLines) {
  // Old Mac line endings: every CR is a line break, for words and for locations.
  const Script s = parseOk("sel\ram\r\rb");
  EXPECT_EQ(compact(s), "sel|am|b");
  EXPECT_EQ(s.items.back().loc.str(), "t.txt:4:1");
  core::Diagnostics diags;
  parseScript("t.txt", "a\rb \\b{SMIL 1}", testCatalogue(), diags);
  ASSERT_EQ(diags.errorCount(), 1);
  EXPECT_EQ(diags.all()[0].loc.str(), "t.txt:2:6");
  EXPECT_EQ(diags.all()[0].lineText, "b \\b{SMIL 1}");
}

// Inputs that once took memory or time quadratic in their length (issue 13). Each is
// large enough that a quadratic cost would show as a copy of the input per letter or per
// message; the tests measure what is deterministic: what each item holds, how many
// diagnostics are kept and printed, and the size of what is printed.

std::string printed(const core::Diagnostics& diags) {
  std::ostringstream out;
  diags.print(out);
  return out.str();
}

int countOf(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (auto p = haystack.find(needle); p != std::string::npos; p = haystack.find(needle, p + 1))
    ++n;
  return n;
}

TEST(Linear, ALetterOfALongDigitRunHoldsItsDigitNotTheRun) {
  const int n = 20000;
  const Script s = parseOk(std::string(static_cast<std::size_t>(n), '7'));
  // Digit by digit: "yedi yedi ...", each digit's letters from that digit alone.
  EXPECT_EQ(s.letterCount(), 4 * n);
  int letters = 0;
  for (const Item& it : s.items) {
    if (it.kind != ItemKind::kLetter) continue;
    EXPECT_EQ(it.sourceText, "7");
    EXPECT_EQ(it.loc.column, 1 + letters / 4);
    ++letters;
    if (::testing::Test::HasFailure()) break;
  }
  // The same for a long fraction, and a leading zero; a number keeps its whole text.
  const Script f = parseOk("3," + std::string(100, '5'));
  EXPECT_EQ(f.items[0].sourceText, "3");
  EXPECT_EQ(f.items[3].sourceText, ",");  // v of virgül, after the word break
  EXPECT_EQ(f.items.back().sourceText, "5");
  EXPECT_EQ(f.items.back().loc.column, 102);
  const Script z = parseOk("007");
  EXPECT_EQ(compact(z), "sıfır|sıfır|yedi");
  EXPECT_EQ(z.items.back().sourceText, "7");
  EXPECT_EQ(z.items.back().loc.column, 3);
  EXPECT_EQ(parseOk("3,05").items[0].sourceText, "3");
  EXPECT_EQ(parseOk("12.500.000").items.back().sourceText, "12.500.000");
}

TEST(Linear, RepeatedWarningsOnOneLongLineAreCappedAndCut) {
  const int n = 16384;  // 16 KiB of q on one line
  core::Diagnostics diags;
  const Script s = parseOk(std::string(static_cast<std::size_t>(n), 'q'), &diags);
  EXPECT_EQ(s.letterCount(), n);
  EXPECT_EQ(diags.warningCount(), n);
  ASSERT_EQ(diags.all().size(), static_cast<std::size_t>(core::kMaxDiagnosticsPerKind));
  for (const core::Diagnostic& d : diags.all()) {
    EXPECT_LE(core::decodeLossy(d.lineText).size(),
              static_cast<std::size_t>(core::kMaxExcerptColumns) + 2);
  }
  const std::string out = printed(diags);
  EXPECT_EQ(countOf(out, ": warning: "), core::kMaxDiagnosticsPerKind);
  EXPECT_EQ(countOf(out, "t.txt: note: \u2026 and 16,364 more warnings like this\n"), 1);
  EXPECT_LT(out.size(), static_cast<std::size_t>(n) / 2);  // smaller than the input
}

TEST(Linear, ManyTagsOnOneLineGiveShortCappedWarnings) {
  // 20,000 tags on one line after one letter: each \e ends an expression that is not
  // active, a warning from the builder made without copying the line.
  const int n = 20000;
  std::string text = "a";
  for (int i = 0; i < n; ++i) text += "\\e{FEAR 1}";
  core::Diagnostics diags;
  const Script s = parseOk(text, &diags);
  EXPECT_EQ(s.letterCount(), 1);
  EXPECT_EQ(diags.warningCount(), n);
  ASSERT_EQ(diags.all().size(), static_cast<std::size_t>(core::kMaxDiagnosticsPerKind));
  EXPECT_EQ(diags.all()[1].loc.column, 2 + 10);
  EXPECT_EQ(diags.all()[1].caretWidth, 10);
  const std::string out = printed(diags);
  EXPECT_EQ(countOf(out, ": warning: FEAR is not active here"), core::kMaxDiagnosticsPerKind);
  EXPECT_LT(out.size(), 10000u);
  // Valid tags between pauses merge the pauses: the items stay one per tag.
  std::string paused = "a";
  for (int i = 0; i < n; ++i) paused += ".\\b{SMILE 1}\\e{SMILE 1}";
  const Script p = parseOk(paused);
  EXPECT_EQ(p.items.size(), 2u + 2u * static_cast<std::size_t>(n));
}

TEST(Linear, ALetterWithManyCombiningMarks) {
  const int n = 20000;
  std::string text = "a";
  for (int i = 0; i < n; ++i) text += "\u0301";
  core::Diagnostics diags;
  const Script s = parseOk(text, &diags);
  EXPECT_EQ(compact(s), "a");
  EXPECT_EQ(diags.warningCount(), n);
  ASSERT_EQ(diags.all().size(), static_cast<std::size_t>(core::kMaxDiagnosticsPerKind));
  EXPECT_EQ(diags.all().back().moreLikeThis, n - core::kMaxDiagnosticsPerKind);
  const std::string out = printed(diags);
  EXPECT_EQ(countOf(out, ": warning: combining mark U+0301"), core::kMaxDiagnosticsPerKind);
  EXPECT_LT(out.size(), 20000u);
}

TEST(Script, LabelsNameLettersAndPauses) {
  const Script s = parseOk("ş.");
  EXPECT_EQ(s.items[0].label(), "ş");
  EXPECT_EQ(s.items[1].label(), "pause_long");
}

TEST(Script, LoadScriptRejectsFilesOverTheLimitBeforeReading) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("faceanim_big_input_" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream out(p, std::ios::binary);
    out << std::string(kMaxInputBytes + 10, 'a');
  }
  core::Diagnostics diags;
  const Script s = loadScript(p, testCatalogue(), diags);
  std::filesystem::remove(p);
  ASSERT_EQ(diags.errorCount(), 1);
  EXPECT_EQ(diags.all()[0].loc.str(), p.string() + ":1:1");
  EXPECT_EQ(diags.all()[0].message,
            "file is too large: 1048586 bytes; faceanim reads at most 1048576 bytes (1 MiB) of "
            "text");
  EXPECT_TRUE(s.items.empty());
}

TEST(Script, LoadScriptReadsAFile) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("faceanim_small_input_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(p, std::ios::binary) << "\\b{SMILE 2}selam";
  core::Diagnostics diags;
  const Script s = loadScript(p, testCatalogue(), diags);
  std::filesystem::remove(p);
  EXPECT_FALSE(diags.hasErrors());
  EXPECT_EQ(compact(s), "[SMILE=2]selam");
  EXPECT_EQ(s.fileName, p.string());
}

TEST(Script, LoadScriptReportsMissingFilesAsIoErrors) {
  core::Diagnostics diags;
  EXPECT_THROW(loadScript("/nonexistent/input.txt", testCatalogue(), diags), core::IoError);
  EXPECT_THROW(loadScript("/tmp", testCatalogue(), diags), core::IoError);
}

}  // namespace
}  // namespace faceanim::text
