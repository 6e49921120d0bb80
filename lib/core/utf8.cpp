#include "core/utf8.h"

#include <fmt/format.h>

#include <cstdint>

namespace faceanim::core {

char32_t decodeNext(std::string_view s, std::size_t& i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  int len = 0;
  char32_t c = 0;
  if (b0 < 0x80) {
    ++i;
    return b0;
  }
  if ((b0 & 0xE0) == 0xC0) {
    len = 2;
    c = b0 & 0x1Fu;
  } else if ((b0 & 0xF0) == 0xE0) {
    len = 3;
    c = b0 & 0x0Fu;
  } else if ((b0 & 0xF8) == 0xF0) {
    len = 4;
    c = b0 & 0x07u;
  }
  bool ok = len > 0 && i + static_cast<std::size_t>(len) <= s.size();
  for (int k = 1; ok && k < len; ++k) {
    const auto b = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
    if ((b & 0xC0) != 0x80) ok = false;
    c = (c << 6) | (b & 0x3Fu);
  }
  // Overlong forms, surrogates and values past U+10FFFF are invalid too.
  static constexpr char32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (ok && (c < kMin[len] || (c >= 0xD800 && c <= 0xDFFF) || c > 0x10FFFF)) ok = false;
  if (!ok) {
    ++i;
    return U'\uFFFD';
  }
  i += static_cast<std::size_t>(len);
  return c;
}

std::u32string decodeLossy(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) out.push_back(decodeNext(s, i));
  return out;
}

void appendUtf8(std::string& out, char32_t c) {
  if (c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) c = 0xFFFD;
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

std::string toUtf8(char32_t c) {
  std::string s;
  appendUtf8(s, c);
  return s;
}

bool needsEscape(char32_t c) {
  if (c < 0x20) return c != U'\t';
  if (c >= 0x7F && c <= 0x9F) return true;
  return c == 0x061C || c == 0x200E || c == 0x200F || (c >= 0x202A && c <= 0x202E) ||
         (c >= 0x2066 && c <= 0x2069);
}

void appendForTerminal(std::string& out, char32_t c) {
  if (c >= 0x20 && c < 0x7F) {  // printable ASCII, most of any text
    out += static_cast<char>(c);
  } else if (needsEscape(c)) {
    out += fmt::format("<U+{:04X}>", static_cast<std::uint32_t>(c));
  } else {
    appendUtf8(out, c);
  }
}

int terminalWidth(char32_t c) {
  return needsEscape(c) ? 8 : 1;
}

std::string forTerminal(std::string_view text, std::size_t maxChars) {
  std::string out;
  std::size_t i = 0;
  for (std::size_t n = 0; i < text.size() && n < maxChars; ++n) {
    appendForTerminal(out, decodeNext(text, i));
  }
  if (i < text.size()) out += "\u2026";
  return out;
}

}  // namespace faceanim::core
