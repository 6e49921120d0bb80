#include "text/decode.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/utf8.h"

namespace faceanim::text {
namespace {

/// Length of the well-formed UTF-8 sequence at `i`, or 0 if the byte there does not
/// start one (Unicode 15, table 3-7).
std::size_t sequenceLength(std::string_view s, std::size_t i, char32_t& out) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char b0 = b(0);
  if (b0 < 0x80) {
    out = b0;
    return 1;
  }
  std::size_t len = 0;
  unsigned char lo = 0x80;
  unsigned char hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    len = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    len = 3;
    if (b0 == 0xE0) lo = 0xA0;  // overlong
    if (b0 == 0xED) hi = 0x9F;  // surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    len = 4;
    if (b0 == 0xF0) lo = 0x90;  // overlong
    if (b0 == 0xF4) hi = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (i + len > s.size()) return 0;
  if (b(1) < lo || b(1) > hi) return 0;
  for (std::size_t k = 2; k < len; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
  }
  char32_t c = b0 & (len == 2 ? 0x1Fu : len == 3 ? 0x0Fu : 0x07u);
  for (std::size_t k = 1; k < len; ++k) c = (c << 6) | (b(k) & 0x3Fu);
  out = c;
  return len;
}

}  // namespace

std::vector<DecodedChar> decodeStrict(const SourceBuffer& src, core::Diagnostics& diags) {
  const std::string_view s = src.bytes();
  const int errorsBefore = diags.errorCount();
  std::vector<DecodedChar> out;
  out.reserve(s.size());
  int line = 1;
  int column = 1;
  std::size_t i = 0;
  while (i < s.size()) {
    char32_t c = 0;
    const std::size_t len = sequenceLength(s, i, c);
    if (len > 0) {
      // A lone CR ends a line like LF does (isLineBreak); the parser sees it as '\n'.
      if (c == U'\r' && isLineBreak(s, i)) c = U'\n';
      out.push_back({c, true, i, line, column});
      i += len;
      if (c == U'\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
      continue;
    }
    // A run of invalid bytes: one message, one replacement character per byte.
    const std::size_t start = i;
    const int startColumn = column;
    while (i < s.size() && sequenceLength(s, i, c) == 0) {
      out.push_back({U'\uFFFD', false, i, line, column});
      ++i;
      ++column;
    }
    core::Diagnostic d;
    d.severity = core::Severity::Error;
    d.loc = src.loc(line, startColumn);
    d.kind = "invalid-utf8";
    if (diags.keeps(d.severity, d.kind)) {
      std::string hex;
      const std::size_t shown = std::min<std::size_t>(i - start, 4);
      for (std::size_t k = 0; k < shown; ++k) {
        hex += fmt::format("{}0x{:02X}", k ? " " : "", static_cast<unsigned char>(s[start + k]));
      }
      if (i - start > shown) hex += " ...";
      d.message =
          fmt::format("invalid UTF-8 at byte offset {} ({}); save the file as UTF-8", start, hex);
      core::Excerpt e = src.excerpt(line, start, static_cast<int>(i - start));
      d.lineText = std::move(e.text);
      d.excerptColumn = e.column;
      d.caretWidth = e.width;
    }
    diags.add(std::move(d));
    if (diags.errorCount() - errorsBefore >= kMaxErrorsPerFile) break;
  }
  return out;
}

bool checkLooksLikeText(const SourceBuffer& src, core::Diagnostics& diags) {
  const std::string_view s = src.bytes();
  if (const auto nul = s.find('\0'); nul != std::string_view::npos) {
    int line = 1;
    std::size_t from = 0;
    for (std::size_t k = 0; k < nul; ++k) {
      if (isLineBreak(s, k)) {
        ++line;
        from = k + 1;
      }
    }
    const auto column = 1 + core::decodeLossy(s.substr(from, nul - from)).size();
    diags.error(src.loc(line, static_cast<int>(column)),
                fmt::format("this is a binary file, not text (a NUL byte at byte offset {}); "
                            "faceanim reads UTF-8 text",
                            nul));
    return false;
  }
  const std::string_view head = s.substr(0, 65536);
  std::size_t control = 0;
  for (char ch : head) {
    const auto b = static_cast<unsigned char>(ch);
    if ((b < 0x20 && b != '\t' && b != '\n' && b != '\r' && b != '\f' && b != '\v') ||
        b == 0x7F) {
      ++control;
    }
  }
  if (control * 10 > head.size()) {
    diags.error(src.loc(1, 1),
                fmt::format("this is a binary file, not text ({} of its first {} bytes are "
                            "control characters); faceanim reads UTF-8 text",
                            control, head.size()));
    return false;
  }
  return true;
}

}  // namespace faceanim::text
