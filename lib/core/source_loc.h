#pragma once

#include <string>

namespace faceanim::core {

/// A position in a source file. Lines and columns are 1-based; columns count Unicode
/// characters (code points), not bytes, so a caret lands under the right letter in
/// Turkish text. line == 0 means "the file as a whole".
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:column", "file:line" or "file", as much as is known.
  std::string str() const;
};

}  // namespace faceanim::core
