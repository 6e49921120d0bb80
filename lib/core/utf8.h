#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace faceanim::core {

/// Decodes UTF-8, replacing every invalid or truncated sequence by U+FFFD. For
/// display only (caret lines, messages); the text front end has a strict decoder that
/// reports the offending byte offset.
std::u32string decodeLossy(std::string_view bytes);

/// Decodes the code point that starts at byte `i` of `s` (i < s.size()) and moves `i`
/// past it, exactly as decodeLossy does: an invalid or truncated sequence gives U+FFFD
/// and moves one byte, so every byte that is not a continuation byte starts a character.
char32_t decodeNext(std::string_view s, std::size_t& i);

/// Appends the UTF-8 encoding of a code point (U+FFFD for an invalid one).
void appendUtf8(std::string& out, char32_t c);

/// The UTF-8 encoding of one code point.
std::string toUtf8(char32_t c);

/// True for a character that must not reach a terminal as it is: the C0 controls other
/// than tab, DEL, the C1 controls (U+0080–U+009F), and the bidirectional controls
/// U+061C, U+200E, U+200F, U+202A–U+202E and U+2066–U+2069, which reorder the text
/// that follows them on screen.
bool needsEscape(char32_t c);

/// Appends `c` for a terminal: "<U+202E>" when needsEscape(c), else its UTF-8.
void appendForTerminal(std::string& out, char32_t c);

/// How many terminal columns appendForTerminal(c) takes (8 for an escape, else 1;
/// wide East Asian characters count as 1).
int terminalWidth(char32_t c);

/// User text quoted in a message (a tag's name, a level): escaped as appendForTerminal
/// does, invalid UTF-8 as U+FFFD, and at most `maxChars` characters of it shown, with
/// "…" where it is cut.
std::string forTerminal(std::string_view text, std::size_t maxChars = 64);

}  // namespace faceanim::core
