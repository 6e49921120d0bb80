#include "text/parser.h"

#include <gtest/gtest.h>

#include "core/diagnostics.h"
#include "text/script.h"
#include "text/test_catalogue.h"

namespace faceanim::text {
namespace {

using testing::testCatalogue;

std::string describe(const core::Diagnostic& d) {
  const char* sev = d.severity == core::Severity::Error     ? "error"
                    : d.severity == core::Severity::Warning ? "warning"
                                                            : "note";
  return d.loc.str() + ": " + sev + ": " + d.message;
}

core::Diagnostics parse(const std::string& text) {
  core::Diagnostics diags;
  parseScript("t.txt", text, testCatalogue(), diags);
  return diags;
}

struct BadInput {
  const char* name;
  std::string text;
  std::string expected;  ///< the first diagnostic, "file:line:column: severity: message"
  int caretWidth;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class BadInputs : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputs, GiveTheExactMessageAndLocation) {
  const BadInput& c = GetParam();
  const core::Diagnostics diags = parse(c.text);
  ASSERT_FALSE(diags.all().empty()) << c.name;
  EXPECT_EQ(describe(diags.all()[0]), c.expected) << c.name;
  EXPECT_EQ(diags.all()[0].caretWidth, c.caretWidth) << c.name;
}

const BadInput kBadInputs[] = {
    {"misspelt name", "\\b{SMLE 2} merhaba",
     "t.txt:1:4: error: unknown expression \"SMLE\" (did you mean \"SMILE\"?)", 4},
    {"misspelt lower case", "selam \\b{eyebrw 1}a",
     "t.txt:1:10: error: unknown expression \"eyebrw\" (did you mean \"EYEBROW\"?)", 6},
    {"prefix of a name", "\\b{SAD 1} a",
     "t.txt:1:4: error: unknown expression \"SAD\" (did you mean \"SADNESS\"?)", 3},
    {"unknown name", "\\b{JOY 2} a",
     "t.txt:1:4: error: unknown expression \"JOY\"; the expressions are SMILE, EYEBROW, "
     "HAPPINESS, SADNESS, ANGER, FEAR, SURPRISE, DISGUST",
     3},
    {"missing level", "\\b{SMILE} a",
     "t.txt:1:9: error: missing level in \\b{SMILE}; write, for example, \\b{SMILE 2}", 1},
    {"missing name", "\\e{} a",
     "t.txt:1:4: error: missing expression name and level in \\e{}; write, for example, "
     "\\e{SMILE 2}",
     1},
    {"missing opening brace", "\\b SMILE 2} a",
     "t.txt:1:3: error: expected '{' after '\\b', as in \\b{SMILE 2}", 1},
    {"missing closing brace at end of line", "a \\b{SMILE 2\nb",
     "t.txt:1:13: error: tag is not closed: expected '}' (a tag ends on the line where it "
     "starts)",
     1},
    {"missing closing brace and level", "a \\b{SMILE\nb",
     "t.txt:1:11: error: tag is not closed: expected a level and '}', as in \\b{SMILE 2}", 1},
    {"extra word in tag", "\\b{SMILE 2 merhaba",
     "t.txt:1:12: error: expected '}' after the level, found 'merhaba'; a tag holds a name and "
     "a level",
     7},
    {"level not a number", "\\b{SMILE two} a",
     "t.txt:1:10: error: level \"two\" is not a whole number; write, for example, \\b{SMILE 2}", 3},
    {"level a fraction", "\\b{SMILE 2.5} a",
     "t.txt:1:10: error: level \"2.5\" is not a whole number; write, for example, \\b{SMILE 2}", 3},
    {"level too high", "\\b{SMILE 9} a",
     "t.txt:1:10: error: level 9 is out of range: SMILE has degrees 1 to 5", 1},
    {"level zero", "\\b{SMILE 0} a",
     "t.txt:1:10: error: level 0 is out of range: SMILE has degrees 1 to 5", 1},
    {"level huge", "\\b{SMILE 99999999999999999999} a",
     "t.txt:1:10: error: level 99999999999999999999 is out of range: SMILE has degrees 1 to 5", 20},
    {"begin with -1", "\\b{SMILE -1} a",
     "t.txt:1:10: error: level -1 only works with \\e, to remove an expression: \\e{SMILE -1}", 2},
    {"end with 0", "a \\e{SMILE 0}",
     "t.txt:1:12: error: level 0 is out of range: \\e lowers SMILE by 1 to 5, or removes it "
     "with -1",
     1},
    {"end with -2", "a \\e{SMILE -2}",
     "t.txt:1:12: error: level -2 is out of range: \\e lowers SMILE by 1 to 5, or removes it "
     "with -1",
     2},
    {"unknown escape", "\\x merhaba",
     "t.txt:1:1: error: unknown escape '\\x'; a tag is \\b{NAME level} (begin) or \\e{NAME "
     "level} (end)",
     2},
    {"upper-case escape", "a\\B{SMILE 1}",
     "t.txt:1:2: error: unknown escape '\\B'; a tag is \\b{NAME level} (begin) or \\e{NAME "
     "level} (end)",
     2},
    {"lone backslash", "merhaba\\",
     "t.txt:1:8: error: a lone '\\' at the end of a line; a tag is \\b{NAME level} or \\e{NAME "
     "level}",
     1},
    {"stray closing brace", "mer}haba",
     "t.txt:1:4: error: unexpected '}' outside a tag; a tag looks like \\b{SMILE 2}", 1},
    {"stray opening brace", "{SMILE 2} merhaba",
     "t.txt:1:1: error: unexpected '{' outside a tag; a tag starts with \\b or \\e, as in "
     "\\b{SMILE 2}",
     1},
    {"empty file", "", "t.txt:1:1: error: file is empty: there is nothing to say", 1},
    {"only spaces", "  \n\t\n",
     "t.txt:1:1: error: there is nothing to say: the text has no letters", 1},
    {"only tags and punctuation", "\\b{SMILE 1} ... !",
     "t.txt:1:1: error: there is nothing to say: the text has no letters", 1},
    {"invalid UTF-8",
     "merhaba\ndün\xfc"
     "ya",
     "t.txt:2:4: error: invalid UTF-8 at byte offset 12 (0xFC); save the file as UTF-8", 1},
    {"Latin-1 text", "g\xfcn",
     "t.txt:1:2: error: invalid UTF-8 at byte offset 1 (0xFC); save the file as UTF-8", 1},
    {"NUL byte", std::string("merhaba\0", 8),
     "t.txt:1:8: error: this is a binary file, not text (a NUL byte at byte offset 7); faceanim "
     "reads UTF-8 text",
     1},
    {"control characters", "\x1b[31m\x1b[0m\x01\x02",
     "t.txt:1:1: error: this is a binary file, not text (4 of its first 11 bytes are control "
     "characters); faceanim reads UTF-8 text",
     1},
    {"one control character", "merhaba dünya, nasılsın\x07 bugün?",
     "t.txt:1:24: error: control character U+0007 is not allowed in text",
     8},  // the underline covers the character's escape, <U+0007>
    {"end of an inactive expression", "merhaba \\e{SMILE 1}",
     "t.txt:1:9: warning: SMILE is not active here, so there is nothing to end; the tag is "
     "ignored",
     11},
    {"raise past the maximum", "\\b{SMILE 4} a \\b{SMILE 3} b",
     "t.txt:1:15: warning: raising SMILE by 3 from 4 would pass its maximum degree 5; it stays "
     "at 5",
     11},
    {"lower below zero", "\\b{SMILE 2} a \\e{SMILE 3} b",
     "t.txt:1:15: warning: lowering SMILE by 3 from 2 goes below 0; it is removed", 11},
    {"foreign letter", "Taksim'de wifi var",
     "t.txt:1:11: warning: 'w' is not a Turkish letter; it is read as 'v'", 1},
    {"symbol", "yüzde 5 € indirim",
     "t.txt:1:9: warning: '€' (U+20AC) is not spoken; it is read as a short pause", 1},
    {"stray combining mark", "a \u0301b",
     "t.txt:1:3: warning: combining mark U+0301 is not read and is ignored", 1},
};

INSTANTIATE_TEST_SUITE_P(Parser, BadInputs, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& p) {
                           std::string n = p.param.name;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

TEST(Parser, CollectsEveryErrorOfAFile) {
  const core::Diagnostics diags = parse(
      "\\b{SMLE 2} merhaba\n"
      "nasılsın \\b{EYEBROW 9}\n"
      "iyiyim \\q teşekkürler \\b{ANGER x}\n");
  ASSERT_EQ(diags.errorCount(), 4);
  EXPECT_EQ(diags.all()[0].loc.str(), "t.txt:1:4");
  EXPECT_EQ(diags.all()[1].loc.str(), "t.txt:2:21");
  EXPECT_EQ(diags.all()[2].loc.str(), "t.txt:3:8");
  EXPECT_EQ(diags.all()[3].loc.str(), "t.txt:3:32");
}

TEST(Parser, ReportsNameAndLevelErrorsOfOneTag) {
  const core::Diagnostics diags = parse("\\b{SMLE x} a");
  ASSERT_EQ(diags.errorCount(), 2);
  EXPECT_EQ(diags.all()[0].loc.column, 4);
  EXPECT_EQ(diags.all()[1].loc.column, 9);
}

TEST(Parser, FormatsTheLineAndACaret) {
  const core::Diagnostics diags = parse("şöyle \\b{SMLE 2} güldü");
  ASSERT_EQ(diags.errorCount(), 1);
  EXPECT_EQ(core::format(diags.all()[0]),
            "t.txt:1:10: error: unknown expression \"SMLE\" (did you mean \"SMILE\"?)\n"
            "  şöyle \\b{SMLE 2} güldü\n"
            "           ^~~~\n");
}

TEST(Parser, StopsAfterTooManyErrors) {
  std::string text;
  for (int i = 0; i < 200; ++i) text += "a } ";
  const core::Diagnostics diags = parse(text);
  EXPECT_EQ(diags.errorCount(), kMaxErrorsPerFile + 1);
  EXPECT_EQ(diags.all().back().message, "too many errors (50); stopping here");
}

TEST(Parser, RejectsAFileOverTheSizeLimit) {
  const core::Diagnostics diags = parse(std::string(kMaxInputBytes + 1, 'a'));
  ASSERT_EQ(diags.errorCount(), 1);
  EXPECT_EQ(diags.all()[0].message,
            "file is too large: 1048577 bytes; faceanim reads at most 1048576 bytes (1 MiB) of "
            "text");
}

TEST(Parser, AcceptsBlanksInsideTags) {
  const core::Diagnostics diags = parse("\\b{  smile\t3 } a");
  EXPECT_EQ(diags.all().size(), 0u);
}

TEST(Parser, UnicodeSpacesAreSpacesInsideTags) {
  // A word processor's no-break space between name and level is a space, not part of
  // the name ("unknown expression \"SMILE 3\"").
  for (const char* space :
       {"\u00A0", "\u2000", "\u2001", "\u2002", "\u2003", "\u2004", "\u2005", "\u2006", "\u2007",
        "\u2008", "\u2009", "\u200A", "\u202F", "\u205F", "\u3000"}) {
    core::Diagnostics diags;
    const Script s =
        parseScript("t.txt", std::string("\\b{") + space + "SMILE" + space + "3" + space + "} a",
                    testCatalogue(), diags);
    EXPECT_TRUE(diags.all().empty()) << (diags.all().empty() ? "" : core::format(diags.all()[0]));
    ASSERT_FALSE(s.items.empty());
    EXPECT_EQ(s.items[0].kind, ItemKind::kExpression);
    EXPECT_EQ(s.items[0].expression.name, "SMILE");
    EXPECT_EQ(s.items[0].expression.degreeAfter, 3);
  }
}

TEST(Parser, EscapesBidiAndControlCharactersInEchoedLinesAndNames) {
  // U+202E in a name: the message names it instead of reversing the terminal's line.
  const core::Diagnostics named = parse("\\b{SM\u202EILE 2} a }");
  ASSERT_EQ(named.errorCount(), 2);
  EXPECT_EQ(named.all()[0].message.rfind("unknown expression \"SM<U+202E>ILE\"", 0), 0u)
      << named.all()[0].message;
  const std::string first = core::format(named.all()[0]);
  EXPECT_EQ(first.substr(first.find('\n')),
            "\n  \\b{SM<U+202E>ILE 2} a }\n"
            "     ^" +
                std::string(12, '~') + "\n");  // the name's 6 characters, 13 columns
  // The caret after the escape still lands under the '}' it reports.
  EXPECT_EQ(core::format(named.all()[1]),
            "t.txt:1:16: error: unexpected '}' outside a tag; a tag looks like \\b{SMILE 2}\n"
            "  \\b{SM<U+202E>ILE 2} a }\n"
            "  " +
                std::string(22, ' ') + "^\n");
  const core::Diagnostics control = parse("merhaba \x07 dünya }");
  ASSERT_EQ(control.errorCount(), 2);
  EXPECT_EQ(control.all()[0].message, "control character U+0007 is not allowed in text");
  EXPECT_EQ(core::format(control.all()[0]),
            "t.txt:1:9: error: control character U+0007 is not allowed in text\n"
            "  merhaba <U+0007> dünya }\n"
            "          ^" +
                std::string(7, '~') + "\n");
  EXPECT_EQ(core::format(control.all()[1]),
            "t.txt:1:17: error: unexpected '}' outside a tag; a tag looks like \\b{SMILE 2}\n"
            "  merhaba <U+0007> dünya }\n"
            "  " +
                std::string(23, ' ') + "^\n");
  // A bidi symbol in the text is a warning whose message and line are escaped too.
  const core::Diagnostics symbol = parse("a\u2066b");
  ASSERT_EQ(symbol.warningCount(), 1);
  EXPECT_EQ(symbol.all()[0].message,
            "'<U+2066>' (U+2066) is not spoken; it is read as a short pause");
  EXPECT_EQ(symbol.all()[0].lineText, "a<U+2066>b");
}

TEST(SuggestName, FindsLikelyTyposOnly) {
  EXPECT_EQ(suggestName("SUPRISE", testCatalogue()), "SURPRISE");
  EXPECT_EQ(suggestName("HAPPY", testCatalogue()), "HAPPINESS");
  EXPECT_EQ(suggestName("ANGRY", testCatalogue()), "ANGER");
  EXPECT_EQ(suggestName("BANANA", testCatalogue()), "");
}

}  // namespace
}  // namespace faceanim::text
