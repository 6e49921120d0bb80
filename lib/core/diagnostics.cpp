#include "core/diagnostics.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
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

/// 9950 → "9,950".
std::string grouped(int n) {
  std::string digits = std::to_string(n);
  std::string out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

bool continuationByte(char b) {
  return (static_cast<unsigned char>(b) & 0xC0) == 0x80;
}

}  // namespace

Excerpt makeExcerpt(std::string_view line, std::size_t caretByte, int caretWidth) {
  caretByte = std::min(caretByte, line.size());
  // Back up over at most kMaxExcerptColumns characters; every byte that is not a
  // continuation byte starts one (core::decodeNext), so `from` is a character's start.
  std::size_t from = caretByte;
  for (int n = 0; from > 0 && n < kMaxExcerptColumns;) {
    --from;
    if (!continuationByte(line[from])) ++n;
  }
  // The characters either side of the caret with their widths, on the stack, so that an
  // excerpt allocates nothing but its text. From the caret on, at most
  // kMaxExcerptColumns + 1 are read (each is at least one column wide). Before it, stray
  // continuation bytes make characters of their own, so there may be more than
  // kMaxExcerptColumns: `left` keeps the last ones, as a ring.
  struct Cell {
    char32_t c;
    int width;
  };
  std::array<Cell, kMaxExcerptColumns> left;
  std::size_t leftTotal = 0;
  int leftWidth = 0;
  for (std::size_t i = from; i < caretByte; ++leftTotal) {
    const char32_t c = decodeNext(line, i);
    const Cell cell{c, terminalWidth(c)};
    left[leftTotal % left.size()] = cell;
    leftWidth += cell.width;
  }
  const std::size_t leftCount = std::min(leftTotal, left.size());
  // The k-th of the last leftCount characters before the caret (0 = the earliest kept).
  const auto leftAt = [&](std::size_t k) -> const Cell& {
    return left[(leftTotal - leftCount + k) % left.size()];
  };
  std::array<Cell, kMaxExcerptColumns + 1> right;
  std::size_t rightCount = 0;
  std::size_t to = caretByte;
  for (int w = 0; to < line.size() && w <= kMaxExcerptColumns;) {
    const char32_t c = decodeNext(line, to);
    right[rightCount++] = {c, terminalWidth(c)};
    w += right[rightCount - 1].width;
  }

  // The right side first (the caret and what follows), leaving room for the context
  // before it; then as much of the left as fits.
  const int rightBudget = kMaxExcerptColumns - std::min(leftWidth, kExcerptColumnsBefore);
  std::size_t rightKeep = 0;
  int rightWidth = 0;
  for (; rightKeep < rightCount; ++rightKeep) {
    const int cw = right[rightKeep].width;
    if (rightWidth + cw > rightBudget && rightKeep > 0) break;
    rightWidth += cw;
  }
  std::size_t leftKeep = 0;
  for (int w = rightWidth; leftKeep < leftCount; ++leftKeep) {
    const int cw = leftAt(leftCount - 1 - leftKeep).width;
    if (w + cw > kMaxExcerptColumns) break;
    w += cw;
  }
  const bool cutLeft = from > 0 || leftKeep < leftTotal;
  const bool cutRight = to < line.size() || rightKeep < rightCount;

  Excerpt e;
  e.text.reserve(4 * (leftKeep + rightKeep) + 6);
  int column = 1;
  if (cutLeft) {
    e.text += "\u2026";
    ++column;
  }
  for (std::size_t k = leftCount - leftKeep; k < leftCount; ++k) {
    appendForTerminal(e.text, leftAt(k).c);
    column += leftAt(k).width;
  }
  int width = 0;
  for (std::size_t k = 0; k < rightKeep; ++k) {
    appendForTerminal(e.text, right[k].c);
    if (static_cast<int>(k) < caretWidth) width += right[k].width;
  }
  if (cutRight) e.text += "\u2026";
  e.column = column;
  e.width = std::max(1, width);
  return e;
}

Excerpt makeExcerptAtColumn(std::string_view line, int column, int caretWidth) {
  std::size_t i = 0;
  for (int col = 1; col < column && i < line.size(); ++col) decodeNext(line, i);
  return makeExcerpt(line, i, caretWidth);
}

std::string format(const Diagnostic& d) {
  std::string out = fmt::format("{}: {}: {}\n", d.loc.str(), severityName(d.severity), d.message);
  if (!d.lineText.empty() && d.loc.column > 0) {
    const Excerpt e = d.excerptColumn > 0
                          ? Excerpt{d.lineText, d.excerptColumn, d.caretWidth}
                          : makeExcerptAtColumn(d.lineText, d.loc.column, d.caretWidth);
    // The caret line copies tabs from the source so that it lines up in a terminal.
    std::string caret;
    int col = 1;
    for (char32_t c : decodeLossy(e.text)) {
      if (col >= e.column) break;
      caret += (c == U'\t') ? '\t' : ' ';
      ++col;
    }
    caret += '^';
    for (int i = 1; i < e.width; ++i) caret += '~';
    out += fmt::format("  {}\n  {}\n", e.text, caret);
  }
  if (d.moreLikeThis > 0) {
    out += fmt::format("{}: note: \u2026 and {} more {}{} like this\n",
                       d.loc.file.empty() ? "faceanim" : d.loc.file, grouped(d.moreLikeThis),
                       severityName(d.severity), d.moreLikeThis == 1 ? "" : "s");
  }
  return out;
}

std::string Diagnostics::keyOf(Severity severity, std::string_view kind) {
  std::string key(1, static_cast<char>('0' + static_cast<int>(severity)));
  key += kind;
  return key;
}

bool Diagnostics::keeps(Severity severity, std::string_view kind) const {
  const auto found = kinds_.find(keyOf(severity, kind));
  return found == kinds_.end() || found->second.kept < kMaxDiagnosticsPerKind;
}

void Diagnostics::add(Diagnostic d) {
  const int n = 1 + std::max(0, d.moreLikeThis);
  if (d.severity == Severity::Error) errorCount_ += n;
  if (d.severity == Severity::Warning) warningCount_ += n;
  KindCount& k = kinds_[keyOf(d.severity, d.kind.empty() ? d.message : d.kind)];
  if (k.kept >= kMaxDiagnosticsPerKind) {
    list_[k.last].moreLikeThis += n;
    return;
  }
  if (!d.lineText.empty() && d.excerptColumn == 0 && d.loc.column > 0) {
    Excerpt e = makeExcerptAtColumn(d.lineText, d.loc.column, d.caretWidth);
    d.lineText = std::move(e.text);
    d.excerptColumn = e.column;
    d.caretWidth = e.width;
  }
  ++k.kept;
  k.last = list_.size();
  list_.push_back(std::move(d));
}

void Diagnostics::add(Severity severity, SourceLoc loc, std::string message, std::string lineText,
                      int caretWidth) {
  Diagnostic d;
  d.severity = severity;
  d.loc = std::move(loc);
  d.message = std::move(message);
  d.lineText = std::move(lineText);
  d.caretWidth = caretWidth;
  add(std::move(d));
}

void Diagnostics::error(SourceLoc loc, std::string message, std::string lineText, int caretWidth) {
  add(Severity::Error, std::move(loc), std::move(message), std::move(lineText), caretWidth);
}

void Diagnostics::warning(SourceLoc loc, std::string message, std::string lineText,
                          int caretWidth) {
  add(Severity::Warning, std::move(loc), std::move(message), std::move(lineText), caretWidth);
}

void Diagnostics::sortByLocation() {
  std::stable_sort(list_.begin(), list_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.loc.line != b.loc.line ? a.loc.line < b.loc.line : a.loc.column < b.loc.column;
  });
  // Each kind's note goes after its last diagnostic in the new order.
  std::unordered_map<std::string, int> more;
  for (std::size_t i = 0; i < list_.size(); ++i) {
    Diagnostic& d = list_[i];
    const std::string key = keyOf(d.severity, d.kind.empty() ? d.message : d.kind);
    kinds_[key].last = i;
    more[key] += d.moreLikeThis;
    d.moreLikeThis = 0;
  }
  for (const auto& [key, n] : more) list_[kinds_[key].last].moreLikeThis = n;
}

void Diagnostics::append(Diagnostics&& other) {
  for (Diagnostic& d : other.list_) add(std::move(d));
  other = Diagnostics{};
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
