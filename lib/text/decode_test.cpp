#include "text/decode.h"

#include <gtest/gtest.h>

#include "core/utf8.h"

namespace faceanim::text {
namespace {

TEST(DecodeStrict, DecodesTurkishWithLinesAndColumns) {
  const SourceBuffer src("t.txt", "şa\nİı");
  core::Diagnostics diags;
  const auto chars = decodeStrict(src, diags);
  EXPECT_FALSE(diags.hasErrors());
  ASSERT_EQ(chars.size(), 5u);
  EXPECT_EQ(chars[0].c, U'ş');
  EXPECT_EQ(chars[1].byteOffset, 2u);
  EXPECT_EQ(chars[1].column, 2);
  EXPECT_EQ(chars[3].c, U'İ');
  EXPECT_EQ(chars[3].line, 2);
  EXPECT_EQ(chars[3].column, 1);
  EXPECT_EQ(chars[4].column, 2);
  EXPECT_EQ(chars[4].byteOffset, 6u);
}

TEST(DecodeStrict, ReportsByteOffsetOfInvalidBytes) {
  const SourceBuffer src("t.txt", "ab\ncç\xff\xfe" "d");
  core::Diagnostics diags;
  const auto chars = decodeStrict(src, diags);
  ASSERT_EQ(diags.errorCount(), 1);
  const core::Diagnostic& d = diags.all()[0];
  EXPECT_EQ(d.loc.line, 2);
  EXPECT_EQ(d.loc.column, 3);
  EXPECT_EQ(d.message, "invalid UTF-8 at byte offset 6 (0xFF 0xFE); save the file as UTF-8");
  EXPECT_EQ(d.caretWidth, 2);
  ASSERT_EQ(chars.size(), 8u);
  EXPECT_FALSE(chars[5].valid);
  EXPECT_FALSE(chars[6].valid);
  EXPECT_EQ(chars[7].c, U'd');
  EXPECT_EQ(chars[7].column, 5);  // each invalid byte is one column, as core::decodeLossy
}

TEST(DecodeStrict, RejectsOverlongSurrogateTruncatedAndTooLarge) {
  for (const char* bad : {"\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xc3",
                          "\xe2\x82", "\x80"}) {
    const SourceBuffer src("t.txt", std::string("a") + bad);
    core::Diagnostics diags;
    decodeStrict(src, diags);
    EXPECT_EQ(diags.errorCount(), 1) << bad;
  }
}

TEST(DecodeStrict, AcceptsEdgesOfTheValidRange) {
  const SourceBuffer src("t.txt", "\x7f\xc2\x80\xed\x9f\xbf\xee\x80\x80\xf4\x8f\xbf\xbf");
  core::Diagnostics diags;
  const auto chars = decodeStrict(src, diags);
  EXPECT_FALSE(diags.hasErrors());
  ASSERT_EQ(chars.size(), 5u);
  EXPECT_EQ(chars[4].c, char32_t{0x10FFFF});
}

TEST(LooksLikeText, NulByteMeansBinary) {
  const SourceBuffer src("t.bin", std::string("ab\ncd\0ef", 8));
  core::Diagnostics diags;
  EXPECT_FALSE(checkLooksLikeText(src, diags));
  ASSERT_EQ(diags.errorCount(), 1);
  EXPECT_EQ(diags.all()[0].loc.str(), "t.bin:2:3");
  EXPECT_EQ(diags.all()[0].message,
            "this is a binary file, not text (a NUL byte at byte offset 5); faceanim reads UTF-8 "
            "text");
}

TEST(LooksLikeText, MostlyControlBytesMeansBinary) {
  const SourceBuffer src("t.bin", "\x01\x02\x03\x04merhaba");
  core::Diagnostics diags;
  EXPECT_FALSE(checkLooksLikeText(src, diags));
  const SourceBuffer ok("t.txt", "merhaba\tdünya\r\n");
  EXPECT_TRUE(checkLooksLikeText(ok, diags));
}

TEST(SourceBuffer, LineTextIsRawAndTheExcerptSafeForTerminals) {
  const SourceBuffer src("t.txt", "a\x01\xff" "b\r\nsecond");
  EXPECT_EQ(src.lineText(1),
            "a\x01\xff"
            "b");
  const core::Excerpt e = src.excerpt(1, 3, 1);  // the b
  EXPECT_EQ(e.text, "a<U+0001>\uFFFDb");
  EXPECT_EQ(e.column, 11);
  EXPECT_EQ(src.lineText(2), "second");
  EXPECT_EQ(src.lineText(3), "");
  EXPECT_EQ(src.lineCount(), 2);
  EXPECT_EQ(src.excerpt(2, 9, 1).column, 4);  // a byte offset on line 2: the o
}

TEST(DecodeStrict, ManyInvalidBytesGiveAShortExcerptEach) {
  // Invalid bytes every other character of one long line: the errors are capped, and
  // each kept one shows a window of the line, not the whole line.
  std::string line;
  for (int i = 0; i < 5000; ++i) line += "a\xff";
  const SourceBuffer src("t.txt", line);
  core::Diagnostics diags;
  decodeStrict(src, diags);
  EXPECT_EQ(diags.errorCount(), kMaxErrorsPerFile);
  ASSERT_EQ(diags.all().size(), static_cast<std::size_t>(core::kMaxDiagnosticsPerKind));
  for (const core::Diagnostic& d : diags.all()) {
    EXPECT_LE(core::decodeLossy(d.lineText).size(),
              static_cast<std::size_t>(core::kMaxExcerptColumns) + 2);
  }
  EXPECT_EQ(diags.all().back().moreLikeThis, kMaxErrorsPerFile - core::kMaxDiagnosticsPerKind);
}

}  // namespace
}  // namespace faceanim::text
