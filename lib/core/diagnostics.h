#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "core/source_loc.h"

namespace faceanim::core {

enum class Severity { Note, Warning, Error };

/// One message about a user's input, compiler style:
///   input.txt:3:14: error: unknown expression "SMLE" (did you mean "SMILE"?)
///     \b{SMLE 2} merhaba
///        ^~~~
struct Diagnostic {
  Severity severity = Severity::Error;
  SourceLoc loc;
  std::string message;
  std::string lineText;  ///< the offending source line, without its newline; may be empty
  int caretWidth = 1;    ///< how many characters the caret underline covers
};

/// "file:line:column: error: message" followed, when lineText is known, by the line
/// and a caret under the column.
std::string format(const Diagnostic& d);

/// Collects diagnostics so that all the errors of a file are reported at once.
class Diagnostics {
 public:
  void add(Diagnostic d);
  void error(SourceLoc loc, std::string message, std::string lineText = {}, int caretWidth = 1);
  void warning(SourceLoc loc, std::string message, std::string lineText = {},
               int caretWidth = 1);

  bool hasErrors() const { return errorCount_ > 0; }
  int errorCount() const { return errorCount_; }
  int warningCount() const { return warningCount_; }
  const std::vector<Diagnostic>& all() const { return list_; }

  /// Writes every diagnostic in the order added.
  void print(std::ostream& out) const;

 private:
  std::vector<Diagnostic> list_;
  int errorCount_ = 0;
  int warningCount_ = 0;
};

}  // namespace faceanim::core
