#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "text/source.h"

namespace faceanim::text {

/// One decoded code point with where it came from.
struct DecodedChar {
  char32_t c = 0;          ///< the code point; U+FFFD for an invalid byte
  bool valid = true;       ///< false for an invalid byte (already reported)
  std::size_t byteOffset = 0;  ///< 0-based offset of its first byte in the file
  int line = 1;            ///< 1-based
  int column = 1;          ///< 1-based, in code points (an invalid byte counts as one)
};

/// Strict UTF-8 decoding. Every maximal run of bytes that is not well-formed UTF-8
/// (stray continuation bytes, truncated sequences, overlong forms, surrogates, values
/// past U+10FFFF) gives one error naming the byte offset of its first byte and the
/// bytes themselves; each invalid byte becomes one DecodedChar with valid == false, so
/// the columns of what follows match core::decodeLossy and the caret line.
/// Decoding stops early when `diags` reaches kMaxErrorsPerFile errors.
std::vector<DecodedChar> decodeStrict(const SourceBuffer& src, core::Diagnostics& diags);

/// Checks that the bytes look like text before decoding: a NUL byte, or more than 10 %
/// control bytes (other than tab, line feed, carriage return, form feed, vertical tab)
/// in the first 64 KiB, mean a binary file. Reports one error and returns false then.
bool checkLooksLikeText(const SourceBuffer& src, core::Diagnostics& diags);

}  // namespace faceanim::text
