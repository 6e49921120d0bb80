#include "core/diagnostics.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/error.h"
#include "core/utf8.h"

namespace faceanim::core {
namespace {

Diagnostic make(Severity severity, SourceLoc loc, std::string message, std::string lineText,
                int caretWidth) {
  Diagnostic d;
  d.severity = severity;
  d.loc = std::move(loc);
  d.message = std::move(message);
  d.lineText = std::move(lineText);
  d.caretWidth = caretWidth;
  return d;
}

std::string printed(const Diagnostics& ds) {
  std::ostringstream out;
  ds.print(out);
  return out.str();
}

int countOf(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (auto p = haystack.find(needle); p != std::string::npos; p = haystack.find(needle, p + 1))
    ++n;
  return n;
}

TEST(Diagnostics, FormatsCompilerStyleWithCaret) {
  Diagnostic d = make(Severity::Error, {"input.txt", 3, 4}, "unknown expression \"SMLE\"",
                      "\\b{SMLE 2} merhaba", 4);
  EXPECT_EQ(format(d),
            "input.txt:3:4: error: unknown expression \"SMLE\"\n"
            "  \\b{SMLE 2} merhaba\n"
            "     ^~~~\n");
}

TEST(Diagnostics, CaretCountsCodePointsNotBytes) {
  Diagnostic d = make(Severity::Warning, {"t.txt", 1, 4}, "w", "çöq", 1);
  EXPECT_EQ(format(d), "t.txt:1:4: warning: w\n  çöq\n     ^\n");
}

TEST(Diagnostics, CountsErrorsAndWarnings) {
  Diagnostics ds;
  ds.warning({"a", 1, 1}, "w");
  ds.error({"a", 2, 1}, "e1");
  ds.error({"a", 3, 1}, "e2");
  EXPECT_EQ(ds.errorCount(), 2);
  EXPECT_EQ(ds.warningCount(), 1);
  InputError err(ds);
  EXPECT_STREQ(err.what(), "a:2:1: error: e1 (and 1 more errors)");
  EXPECT_EQ(err.exitCode(), ExitCode::kInvalidInput);
}

TEST(Excerpt, ShowsAShortLineWhole) {
  const Excerpt e = makeExcerpt("şöyle güldü", 8, 5);  // byte 8: the 'g'
  EXPECT_EQ(e.text, "şöyle güldü");
  EXPECT_EQ(e.column, 7);
  EXPECT_EQ(e.width, 5);
}

TEST(Excerpt, CutsALongLineToAWindowAroundTheCaret) {
  const std::string line = std::string(50000, 'a') + "X" + std::string(50000, 'b');
  const Excerpt e = makeExcerpt(line, 50000, 1);
  const std::u32string shown = decodeLossy(e.text);
  EXPECT_LE(shown.size(), static_cast<std::size_t>(kMaxExcerptColumns) + 2);
  EXPECT_EQ(shown.front(), U'\u2026');
  EXPECT_EQ(shown.back(), U'\u2026');
  ASSERT_GE(e.column, 2);
  EXPECT_EQ(shown[static_cast<std::size_t>(e.column - 1)], U'X');
  EXPECT_EQ(e.column - 2, kExcerptColumnsBefore);  // the context kept before the caret
}

TEST(Excerpt, KeepsMoreBeforeTheCaretNearTheLineEnd) {
  const std::string line = std::string(5000, 'a') + "Z.";
  const Excerpt e = makeExcerpt(line, 5000, 1);
  const std::u32string shown = decodeLossy(e.text);
  EXPECT_EQ(shown.size(), static_cast<std::size_t>(kMaxExcerptColumns) + 1);  // "…" + 100
  EXPECT_EQ(shown.front(), U'\u2026');
  EXPECT_EQ(shown.substr(shown.size() - 2), U"Z.");
  EXPECT_EQ(shown[static_cast<std::size_t>(e.column - 1)], U'Z');
}

TEST(Excerpt, StrayContinuationBytesBeforeTheCaretAreCutLikeCharacters) {
  // Each stray continuation byte shows as its own U+FFFD, so the bytes before the caret
  // hold more characters than the window: only the last of them are shown.
  const std::string line = "ab" + std::string(300, '\x80') + "X" + std::string(10, 'c');
  const Excerpt e = makeExcerpt(line, 302, 1);
  const std::u32string shown = decodeLossy(e.text);
  EXPECT_EQ(shown.size(), static_cast<std::size_t>(kMaxExcerptColumns) + 1);  // "…" + 100
  EXPECT_EQ(shown.front(), U'\u2026');
  ASSERT_GE(e.column, 2);
  EXPECT_EQ(shown[static_cast<std::size_t>(e.column - 1)], U'X');
  EXPECT_EQ(shown[static_cast<std::size_t>(e.column - 2)], U'\uFFFD');
  EXPECT_EQ(shown.substr(shown.size() - 10), std::u32string(10, U'c'));
}

TEST(Excerpt, ClipsTheUnderlineAtTheWindow) {
  const std::string line = "\\b{" + std::string(3000, 'N') + " 1}";
  const Excerpt e = makeExcerpt(line, 3, 3000);
  EXPECT_EQ(e.column, 4);
  EXPECT_EQ(e.width, kMaxExcerptColumns - 3);
}

TEST(Excerpt, EscapesControlAndBidiCharactersKeepingTheCaretRight) {
  // U+202E would reverse the rest of the line on screen; U+0007 rings the bell.
  Diagnostic d = make(Severity::Error, {"t.txt", 1, 8}, "m",
                      "ab\u202Ecd\x07"
                      "e}",
                      1);
  EXPECT_EQ(format(d),
            "t.txt:1:8: error: m\n"
            "  ab<U+202E>cd<U+0007>e}\n"
            "  " +
                std::string(21, ' ') + "^\n");
  for (const char* raw : {"\u202A", "\u202B", "\u202C", "\u202D", "\u2066", "\u2067", "\u2068",
                          "\u2069", "\u200E", "\u200F", "\u061C", "\x1b", "\x7f", "\u0085"}) {
    const Excerpt e = makeExcerptAtColumn(std::string("a") + raw + "b", 3, 1);
    EXPECT_EQ(e.text.find(raw), std::string::npos) << e.text;
    EXPECT_EQ(decodeLossy(e.text)[static_cast<std::size_t>(e.column - 1)], U'b') << e.text;
  }
  EXPECT_EQ(makeExcerptAtColumn("a\tb", 3, 1).text, "a\tb");  // tabs stay, for the caret
}

TEST(Diagnostics, AddCutsARawLineToItsExcerpt) {
  Diagnostics ds;
  ds.warning({"t.txt", 1, 30001}, "w", std::string(60000, 'q'), 1);
  ASSERT_EQ(ds.all().size(), 1u);
  EXPECT_LE(decodeLossy(ds.all()[0].lineText).size(),
            static_cast<std::size_t>(kMaxExcerptColumns) + 2);
  EXPECT_LT(format(ds.all()[0]).size(), 400u);
}

TEST(Diagnostics, CapsRepeatsOfOneKindAndCountsTheRest) {
  Diagnostics ds;
  for (int i = 1; i <= 10000; ++i) {
    Diagnostic d = make(Severity::Warning, {"t.txt", 1, i}, "'q' is not a Turkish letter",
                        std::string(10000, 'q'), 1);
    d.kind = "foreign-letter";
    ds.add(std::move(d));
  }
  ds.warning({"t.txt", 2, 1}, "another kind");
  EXPECT_EQ(ds.warningCount(), 10001);
  ASSERT_EQ(ds.all().size(), static_cast<std::size_t>(kMaxDiagnosticsPerKind) + 1);
  const std::string out = printed(ds);
  EXPECT_EQ(countOf(out, ": warning: 'q'"), kMaxDiagnosticsPerKind);
  EXPECT_EQ(countOf(out, ": warning: another kind"), 1);
  EXPECT_EQ(countOf(out, "t.txt: note: \u2026 and 9,980 more warnings like this\n"), 1);
  EXPECT_LT(out.size(), 10000u);  // one line of the input, not 10,000 of them
  // The note follows the last warning kept.
  EXPECT_LT(out.find("9,980 more"), out.find("another kind"));
}

TEST(Diagnostics, CapsErrorsButStillCountsThemAll) {
  Diagnostics ds;
  for (int i = 1; i <= 500; ++i) ds.error({"t.txt", i, 1}, "unexpected '}'");
  EXPECT_TRUE(ds.hasErrors());
  EXPECT_EQ(ds.errorCount(), 500);
  EXPECT_EQ(ds.all().size(), static_cast<std::size_t>(kMaxDiagnosticsPerKind));
  EXPECT_EQ(countOf(printed(ds), "\u2026 and 480 more errors like this"), 1);
  InputError err(ds);
  EXPECT_STREQ(err.what(), "t.txt:1:1: error: unexpected '}' (and 499 more errors)");
}

TEST(Diagnostics, SortAndAppendKeepTheCounts) {
  Diagnostics local;
  for (int i = 30; i >= 1; --i) local.warning({"t.txt", 1, i}, "same");
  local.error({"t.txt", 1, 15}, "other");
  local.sortByLocation();
  // Kept: "same" at columns 30 to 11 (the first 20 added), and "other"; now by column.
  EXPECT_EQ(local.all().front().loc.column, 11);
  EXPECT_EQ(local.all().back().loc.column, 30);
  Diagnostics all;
  all.warning({"t.txt", 9, 1}, "earlier");
  all.append(std::move(local));
  EXPECT_EQ(all.warningCount(), 31);
  EXPECT_EQ(all.errorCount(), 1);
  int more = 0;
  for (const Diagnostic& d : all.all()) more += d.moreLikeThis;
  EXPECT_EQ(more, 10);
  EXPECT_EQ(all.all().back().moreLikeThis, 10);  // the note after the last "same" kept
}

TEST(Utf8, ForTerminalEscapesAndCuts) {
  EXPECT_EQ(forTerminal("SMILE\u202E3"), "SMILE<U+202E>3");
  EXPECT_EQ(forTerminal(std::string(100, 'x'), 10), "xxxxxxxxxx\u2026");
  EXPECT_EQ(forTerminal("a\xff"), "a\uFFFD");
}

TEST(SourceLoc, PrintsWhatIsKnown) {
  EXPECT_EQ((SourceLoc{"f", 0, 0}).str(), "f");
  EXPECT_EQ((SourceLoc{"f", 2, 0}).str(), "f:2");
  EXPECT_EQ((SourceLoc{"f", 2, 7}).str(), "f:2:7");
}

}  // namespace
}  // namespace faceanim::core
