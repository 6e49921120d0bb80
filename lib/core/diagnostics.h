#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/source_loc.h"

namespace faceanim::core {

enum class Severity { Note, Warning, Error };

/// The widest excerpt of a source line that a diagnostic shows, in terminal columns
/// (not counting the "…" markers). A longer line is cut to a window around the caret.
inline constexpr int kMaxExcerptColumns = 100;

/// Columns kept before the caret when a long line is cut (more when the caret is near
/// the line's end).
inline constexpr int kExcerptColumnsBefore = 40;

/// A Diagnostics keeps this many diagnostics of one kind and severity; the rest are
/// counted (errorCount(), warningCount()) and summed up in one note, "… and 9,950 more
/// warnings like this", after the last one kept.
inline constexpr int kMaxDiagnosticsPerKind = 20;

/// The part of a source line shown under a message, safe for a terminal.
struct Excerpt {
  std::string text;  ///< at most kMaxExcerptColumns columns, "…" where the line is cut
  int column = 1;    ///< 1-based code point of `text` the caret goes under
  int width = 1;     ///< code points of `text` the caret underline covers (at least 1)
};

/// The excerpt of `line` (one source line's bytes, without its line break) for a caret
/// at byte `caretByte` (the start of a character, or line.size() for the line's end)
/// covering `caretWidth` characters. Reads only the bytes it may show (a few hundred),
/// whatever the line's length. Control and bidirectional characters are escaped as
/// "<U+202E>" (core::appendForTerminal) and invalid UTF-8 becomes U+FFFD, one per byte,
/// with the caret column and width counted in what is shown.
Excerpt makeExcerpt(std::string_view line, std::size_t caretByte, int caretWidth);

/// The same for a caret at a 1-based `column` (code points, as core::decodeLossy
/// counts them); reads the line up to the column.
Excerpt makeExcerptAtColumn(std::string_view line, int column, int caretWidth);

/// One message about a user's input, compiler style:
///   input.txt:3:14: error: unknown expression "SMLE" (did you mean "SMILE"?)
///     \b{SMLE 2} merhaba
///        ^~~~
struct Diagnostic {
  Severity severity = Severity::Error;
  SourceLoc loc;
  std::string message;
  /// The offending source line, without its newline; may be empty. When excerptColumn
  /// is 0 it is the raw line and loc.column the caret's column in it (Diagnostics::add
  /// turns it into an excerpt); otherwise it is an Excerpt's text.
  std::string lineText;
  int caretWidth = 1;     ///< how many characters the caret underline covers
  int excerptColumn = 0;  ///< the caret's code point in lineText when it is an excerpt
  /// What sort of message this is ("foreign-letter"), for capping repeats; empty means
  /// the message itself is its kind.
  std::string kind;
  /// How many more diagnostics like this one were counted but not kept.
  int moreLikeThis = 0;
};

/// "file:line:column: error: message" followed, when lineText is known, by the line
/// (an excerpt of it, for a long line) and a caret under the column, and by a note
/// "… and N more errors like this" when moreLikeThis > 0.
std::string format(const Diagnostic& d);

/// Collects diagnostics so that all the errors of a file are reported at once. Of each
/// kind and severity it keeps kMaxDiagnosticsPerKind and counts the rest, so a file
/// with a million repeated warnings takes a screenful, and memory that does not grow.
class Diagnostics {
 public:
  /// Adds `d` (which stands for 1 + d.moreLikeThis diagnostics). A raw lineText is cut
  /// to its excerpt here.
  void add(Diagnostic d);
  void error(SourceLoc loc, std::string message, std::string lineText = {}, int caretWidth = 1);
  void warning(SourceLoc loc, std::string message, std::string lineText = {},
               int caretWidth = 1);

  /// False when a diagnostic of this severity and kind would only be counted, so that
  /// a caller can skip making its excerpt. `kind` as in Diagnostic::kind.
  bool keeps(Severity severity, std::string_view kind) const;

  /// Sorts the kept diagnostics by line and column (stable); each kind's note moves to
  /// its last one.
  void sortByLocation();

  /// Adds every diagnostic of `other`, in its order.
  void append(Diagnostics&& other);

  bool hasErrors() const { return errorCount_ > 0; }
  int errorCount() const { return errorCount_; }      ///< kept and counted ones
  int warningCount() const { return warningCount_; }  ///< kept and counted ones
  /// The diagnostics kept (at most kMaxDiagnosticsPerKind of each kind).
  const std::vector<Diagnostic>& all() const { return list_; }

  /// Writes every diagnostic kept, in the order added, with the notes on the rest.
  void print(std::ostream& out) const;

 private:
  struct KindCount {
    int kept = 0;
    std::size_t last = 0;  ///< index in list_ of the last one kept
  };
  static std::string keyOf(Severity severity, std::string_view kind);
  /// What error() and warning() add.
  void add(Severity severity, SourceLoc loc, std::string message, std::string lineText,
           int caretWidth);

  std::vector<Diagnostic> list_;
  std::unordered_map<std::string, KindCount> kinds_;
  int errorCount_ = 0;
  int warningCount_ = 0;
};

}  // namespace faceanim::core
