#pragma once

#include <string>
#include <string_view>

namespace faceanim::core {

/// Decodes UTF-8, replacing every invalid or truncated sequence by U+FFFD. For
/// display only (caret lines, messages); the text front end has a strict decoder that
/// reports the offending byte offset.
std::u32string decodeLossy(std::string_view bytes);

/// Appends the UTF-8 encoding of a code point (U+FFFD for an invalid one).
void appendUtf8(std::string& out, char32_t c);

/// The UTF-8 encoding of one code point.
std::string toUtf8(char32_t c);

}  // namespace faceanim::core
