#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "core/source_loc.h"

namespace faceanim::text {

/// The largest input text faceanim reads: 1 MiB (1,048,576 bytes), about 150,000 words
/// or a whole novel's chapter. The size is checked before the file is read, so a huge
/// or endless input (a pipe, /dev/zero) never takes more memory than this.
inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 20;

/// After this many errors in one file the parser stops and says so (as a compiler does),
/// so a binary or wrongly encoded file gives a screenful of messages, not a million.
inline constexpr int kMaxErrorsPerFile = 50;

/// Whether a line ends at byte `i` of `s`: at "\n", and at a "\r" that is not the first
/// half of "\r\n" (old Mac files end lines with a lone CR). "\r\n" ends its line at
/// the "\n". Every line count in faceanim (caret lines, decoded positions) uses this.
inline bool isLineBreak(std::string_view s, std::size_t i) {
  return s[i] == '\n' || (s[i] == '\r' && (i + 1 == s.size() || s[i + 1] != '\n'));
}

/// The bytes of one input file, with a line index for locations and caret lines.
class SourceBuffer {
 public:
  SourceBuffer(std::string fileName, std::string bytes);

  const std::string& fileName() const { return fileName_; }
  std::string_view bytes() const { return bytes_; }

  /// The bytes of a 1-based line without its line break, as the file has them (a
  /// Diagnostic's raw lineText: core::Diagnostics cuts it to an excerpt and escapes it).
  /// Empty for a line past the end.
  std::string lineText(int line) const { return std::string(lineView(line)); }

  /// The excerpt of a 1-based line shown under a message about the character that
  /// starts at byte `byteOffset` of the file (a position on that line, or its end),
  /// covering `width` characters: core::makeExcerpt, reading only the bytes it shows.
  core::Excerpt excerpt(int line, std::size_t byteOffset, int width) const;

  /// The location of a 1-based line and column (columns count code points).
  core::SourceLoc loc(int line, int column) const { return {fileName_, line, column}; }

  int lineCount() const { return static_cast<int>(lineStarts_.size()); }

 private:
  std::string_view lineView(int line) const;

  std::string fileName_;
  std::string bytes_;
  std::vector<std::size_t> lineStarts_;
};

/// Reads an input text file. Throws core::IoError (exit code 2) when it cannot be
/// opened or read (missing, a directory, no permission). A file larger than
/// kMaxInputBytes is not read: it gives an error in `diags` and an empty result.
/// `displayName` is the name used in messages (defaults to the path as given).
std::string readInputFile(const std::filesystem::path& path, core::Diagnostics& diags,
                          const std::string& displayName = {});

}  // namespace faceanim::text
