#include "core/diagnostics.h"

#include <fmt/format.h>

#include <ostream>

#include "core/error.h"
#include "core/utf8.h"

namespace faceanim::core {

std::string SourceLoc::str() const {
  if (line <= 0) return file;
  if (column <= 0) return fmt::format("{}:{}", file, line);
  return fmt::format("{}:{}:{}", file, line, column);
}

namespace {

const char* severityName(Severity s) {
  switch (s) {
    case Severity::Note: return "note";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "error";
}

}  // namespace

std::string format(const Diagnostic& d) {
  std::string out = fmt::format("{}: {}: {}\n", d.loc.str(), severityName(d.severity), d.message);
  if (!d.lineText.empty() && d.loc.column > 0) {
    // The caret line copies tabs from the source so that it lines up in a terminal.
    std::string caret;
    int col = 1;
    for (char32_t c : decodeLossy(d.lineText)) {
      if (col >= d.loc.column) break;
      caret += (c == U'\t') ? '\t' : ' ';
      ++col;
    }
    caret += '^';
    for (int i = 1; i < d.caretWidth; ++i) caret += '~';
    out += fmt::format("  {}\n  {}\n", d.lineText, caret);
  }
  return out;
}

void Diagnostics::add(Diagnostic d) {
  if (d.severity == Severity::Error) ++errorCount_;
  if (d.severity == Severity::Warning) ++warningCount_;
  list_.push_back(std::move(d));
}

void Diagnostics::error(SourceLoc loc, std::string message, std::string lineText,
                        int caretWidth) {
  add({Severity::Error, std::move(loc), std::move(message), std::move(lineText), caretWidth});
}

void Diagnostics::warning(SourceLoc loc, std::string message, std::string lineText,
                          int caretWidth) {
  add({Severity::Warning, std::move(loc), std::move(message), std::move(lineText), caretWidth});
}

void Diagnostics::print(std::ostream& out) const {
  for (const Diagnostic& d : list_) out << format(d);
}

std::string InputError::summary(const Diagnostics& d) {
  for (const Diagnostic& x : d.all()) {
    if (x.severity == Severity::Error) {
      std::string s = x.loc.str() + ": error: " + x.message;
      if (d.errorCount() > 1) s += fmt::format(" (and {} more errors)", d.errorCount() - 1);
      return s;
    }
  }
  return "invalid input";
}

}  // namespace faceanim::core
