#include "text/parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>

#include "core/suggest.h"
#include "core/utf8.h"
#include "text/decode.h"
#include "text/turkish.h"

namespace faceanim::text {
namespace {

char asciiUpper(char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); }

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (asciiUpper(a[i]) != asciiUpper(b[i])) return false;
  }
  return true;
}

std::string codePointName(char32_t c) { return fmt::format("U+{:04X}", static_cast<std::uint32_t>(c)); }

class Parser {
 public:
  Parser(const SourceBuffer& src, const ExpressionCatalogue& catalogue, ParserTarget& target,
         core::Diagnostics& diags)
      : src_(src), catalogue_(catalogue), target_(target), diags_(diags),
        errorsBefore_(diags.errorCount()) {}

  void run();

 private:
  bool tooManyErrors() const { return diags_.errorCount() - errorsBefore_ >= kMaxErrorsPerFile; }
  bool lineEnd(std::size_t k) const { return k >= chars_.size() || chars_[k].c == U'\n'; }
  /// A space inside a tag: any character that is a space in text (tab, U+00A0,
  /// U+2000–U+200A, U+202F, U+205F, U+3000, ...) except the line break that ends it.
  bool blank(std::size_t k) const {
    return k < chars_.size() && chars_[k].valid && chars_[k].c != U'\n' &&
           classify(chars_[k].c).cls == CharClass::kSpace;
  }
  void skipBlanks(std::size_t& k) const {
    while (blank(k)) ++k;
  }
  core::SourceLoc locAt(std::size_t k) const;
  std::string textOf(std::size_t begin, std::size_t end) const;
  bool letterAt(std::size_t k) const;
  std::size_t byteAt(std::size_t k) const {
    return k < chars_.size() ? chars_[k].byteOffset : src_.bytes().size();
  }
  /// Reports at chars_[k]; `kind` names the sort of message, so that repeats are
  /// capped (core::Diagnostics) and their excerpt is not even made.
  void report(core::Severity severity, std::size_t k, int width, const char* kind,
              std::string message);
  void error(std::size_t k, int width, const char* kind, std::string message) {
    report(core::Severity::Error, k, width, kind, std::move(message));
  }
  void warning(std::size_t k, int width, const char* kind, std::string message) {
    report(core::Severity::Warning, k, width, kind, std::move(message));
  }
  /// Says `reading` (Turkish words separated by single spaces) as letters whose source
  /// is chars_[begin, end).
  void speak(std::string_view reading, std::size_t begin, std::size_t end);

  void parseLetter(std::size_t& i, const CharInfo& info);
  void parseDigits(std::size_t& i);
  void parseTag(std::size_t& i);
  void checkTag(std::size_t start, std::size_t close, bool begin, std::size_t nameStart,
                const std::string& name, std::size_t levelStart, const std::string& levelText);

  const SourceBuffer& src_;
  const ExpressionCatalogue& catalogue_;
  ParserTarget& target_;
  core::Diagnostics& diags_;
  const int errorsBefore_;
  std::vector<DecodedChar> chars_;
  int letterCount_ = 0;
};

core::SourceLoc Parser::locAt(std::size_t k) const {
  if (k < chars_.size()) return src_.loc(chars_[k].line, chars_[k].column);
  if (chars_.empty()) return src_.loc(1, 1);
  const DecodedChar& last = chars_.back();
  if (last.c == U'\n') return src_.loc(last.line + 1, 1);
  return src_.loc(last.line, last.column + 1);
}

std::string Parser::textOf(std::size_t begin, std::size_t end) const {
  std::string s;
  for (std::size_t k = begin; k < end && k < chars_.size(); ++k) core::appendUtf8(s, chars_[k].c);
  return s;
}

bool Parser::letterAt(std::size_t k) const {
  if (k >= chars_.size() || !chars_[k].valid) return false;
  const CharClass c = classify(chars_[k].c).cls;
  return c == CharClass::kLetter || c == CharClass::kCircumflex || c == CharClass::kForeign ||
         c == CharClass::kDigit;
}

void Parser::report(core::Severity severity, std::size_t k, int width, const char* kind,
                    std::string message) {
  core::Diagnostic d;
  d.severity = severity;
  d.loc = locAt(k);
  d.kind = kind;
  if (diags_.keeps(severity, d.kind)) {
    d.message = std::move(message);
    core::Excerpt e = src_.excerpt(d.loc.line, byteAt(k), std::max(1, width));
    d.lineText = std::move(e.text);
    d.excerptColumn = e.column;
    d.caretWidth = e.width;
  }
  diags_.add(std::move(d));
}

void Parser::run() {
  const std::string_view bytes = src_.bytes();
  if (bytes.size() > kMaxInputBytes) {
    diags_.error(src_.loc(1, 1), fmt::format("file is too large: {} bytes; faceanim reads at "
                                             "most {} bytes (1 MiB) of text",
                                             bytes.size(), kMaxInputBytes));
    return;
  }
  if (bytes.empty()) {
    diags_.error(src_.loc(1, 1), "file is empty: there is nothing to say");
    return;
  }
  if (!checkLooksLikeText(src_, diags_)) return;
  chars_ = decodeStrict(src_, diags_);

  std::size_t i = 0;
  while (i < chars_.size()) {
    if (tooManyErrors()) {
      diags_.error(locAt(i), fmt::format("too many errors ({}); stopping here", kMaxErrorsPerFile));
      return;
    }
    const DecodedChar& d = chars_[i];
    if (!d.valid) {  // reported by decodeStrict
      ++i;
      continue;
    }
    const CharInfo info = classify(d.c);
    switch (info.cls) {
      case CharClass::kLetter:
      case CharClass::kCircumflex:
      case CharClass::kForeign:
        parseLetter(i, info);
        break;
      case CharClass::kDigit:
        parseDigits(i);
        break;
      case CharClass::kSpace:
        target_.wordBreak(locAt(i));
        while (i < chars_.size() && chars_[i].valid && classify(chars_[i].c).cls == CharClass::kSpace) ++i;
        break;
      case CharClass::kShortPause:
      case CharClass::kLongPause:
        target_.pause(info.cls == CharClass::kLongPause ? PauseKind::kLong : PauseKind::kShort,
                      locAt(i), textOf(i, i + 1));
        ++i;
        break;
      case CharClass::kHyphen:
        // "Türk-İslam": a word boundary; " - " or "--": a dash, a short pause.
        if (i > 0 && letterAt(i - 1) && letterAt(i + 1)) {
          target_.wordBreak(locAt(i));
        } else {
          target_.pause(PauseKind::kShort, locAt(i), textOf(i, i + 1));
        }
        ++i;
        break;
      case CharClass::kSilent:
        ++i;
        break;
      case CharClass::kCombining:
        warning(i, 1, "combining-mark",
                fmt::format("combining mark {} is not read and is ignored", codePointName(d.c)));
        ++i;
        break;
      case CharClass::kBackslash:
        parseTag(i);
        break;
      case CharClass::kBrace:
        error(i, 1, "stray-brace",
              d.c == U'{' ? "unexpected '{' outside a tag; a tag starts with \\b or \\e, as in "
                            "\\b{SMILE 2}"
                          : "unexpected '}' outside a tag; a tag looks like \\b{SMILE 2}");
        ++i;
        break;
      case CharClass::kControl:
        error(i, 1, "control-character",
              fmt::format("control character {} is not allowed in text", codePointName(d.c)));
        ++i;
        break;
      case CharClass::kSymbol:
        warning(i, 1, "symbol",
                fmt::format("'{}' ({}) is not spoken; it is read as a short pause",
                            core::forTerminal(textOf(i, i + 1)), codePointName(d.c)));
        target_.pause(PauseKind::kShort, locAt(i), textOf(i, i + 1));
        ++i;
        break;
    }
  }
  if (letterCount_ == 0 && !tooManyErrors()) {
    diags_.error(src_.loc(1, 1), "there is nothing to say: the text has no letters");
  }
}

void Parser::parseLetter(std::size_t& i, const CharInfo& info) {
  std::u32string_view letters = info.letters;
  CharClass cls = info.cls;
  std::size_t len = 1;
  char32_t composed = 0;
  if (i + 1 < chars_.size() && chars_[i + 1].valid &&
      classify(chars_[i + 1].c).cls == CharClass::kCombining) {
    composed = composeWithMark(chars_[i].c, chars_[i + 1].c);
    if (composed != 0) {
      letters = std::u32string_view(&composed, 1);
      cls = CharClass::kLetter;
      len = 2;
    }
  }
  const std::string source = textOf(i, i + len);
  const core::SourceLoc loc = locAt(i);
  if (cls == CharClass::kForeign) {
    std::string reading;
    for (char32_t c : letters) core::appendUtf8(reading, c);
    warning(i, 1, "foreign-letter",
            fmt::format("'{}' is not a Turkish letter; it is read as '{}'", source, reading));
  }
  for (char32_t c : letters) target_.letter(c, loc, source);
  ++letterCount_;
  i += len;
}

void Parser::speak(std::string_view reading, std::size_t begin, std::size_t end) {
  const core::SourceLoc loc = locAt(begin);
  const std::string source = textOf(begin, end);
  for (char32_t c : core::decodeLossy(reading)) {
    if (c == U' ') {
      target_.wordBreak(loc);
    } else {
      target_.letter(c, loc, source);
    }
  }
}

void Parser::parseDigits(std::size_t& i) {
  const std::size_t start = i;
  const auto digitAt = [&](std::size_t k) {
    return k < chars_.size() && chars_[k].c >= U'0' && chars_[k].c <= U'9';
  };
  std::string digits;               // the integer part's digits, without the dots
  std::vector<std::size_t> places;  // where each of them is in chars_
  const auto takeDigit = [&](std::string& into, std::size_t k) {
    into += static_cast<char>(chars_[k].c);
    places.push_back(k);
  };
  while (digitAt(i)) takeDigit(digits, i++);
  // Turkish writes thousands with dots: "1.000", "12.500.000". A dot followed by exactly
  // three digits after a group of one to three digits (no leading zero) joins the groups;
  // any other dot is punctuation ("3.5" reads "üç", a pause, "beş").
  if (digits.size() <= 3 && digits.front() != '0') {
    while (i < chars_.size() && chars_[i].c == U'.' && digitAt(i + 1) && digitAt(i + 2) &&
           digitAt(i + 3) && !digitAt(i + 4)) {
      for (std::size_t k = i + 1; k <= i + 3; ++k) takeDigit(digits, k);
      i += 4;
    }
  }
  const std::size_t integerEnd = i;
  const std::size_t integerDigits = places.size();
  // A decimal comma: "3,5" reads "üç virgül beş" (the fraction's digits as a number, a
  // leading zero digit by digit: "3,05" → "üç virgül sıfır beş").
  std::string fraction;
  const std::size_t comma = i;
  if (i + 1 < chars_.size() && chars_[i].c == U',' && digitAt(i + 1)) {
    ++i;
    while (digitAt(i)) takeDigit(fraction, i++);
  }
  if (readsAsNumber(digits) && (fraction.empty() || readsAsNumber(fraction))) {
    // At most 18 digits each side: every letter's source is the whole number ("1.000,5").
    std::string reading = spellNumber(digits);
    if (!fraction.empty()) reading += " virgül " + spellNumber(fraction);
    speak(reading, start, i);
  } else {
    // Digit by digit (a leading zero or a long run): each digit is its own word with its
    // own place, so a letter's source is one digit and never the whole run.
    const auto part = [&](std::string_view ds, std::size_t firstPlace, std::size_t partBegin,
                          std::size_t partEnd) {
      if (readsAsNumber(ds)) {
        speak(spellNumber(ds), partBegin, partEnd);
        return;
      }
      for (std::size_t n = 0; n < ds.size(); ++n) {
        const std::size_t k = places[firstPlace + n];
        if (n > 0) target_.wordBreak(locAt(k));
        speak(spellNumber(ds.substr(n, 1)), k, k + 1);
      }
    };
    part(digits, 0, start, integerEnd);
    if (!fraction.empty()) {
      target_.wordBreak(locAt(comma));
      speak("virgül", comma, comma + 1);
      target_.wordBreak(locAt(comma + 1));
      part(fraction, integerDigits, comma + 1, i);
    }
  }
  ++letterCount_;
}

void Parser::parseTag(std::size_t& i) {
  const std::size_t start = i;
  if (lineEnd(i + 1)) {
    error(start, 1, "tag-syntax",
          "a lone '\\' at the end of a line; a tag is \\b{NAME level} or \\e{NAME level}");
    ++i;
    return;
  }
  const char32_t kind = chars_[i + 1].c;
  if (kind != U'b' && kind != U'e') {
    error(start, 2, "tag-syntax",
          fmt::format("unknown escape '\\{}'; a tag is \\b{{NAME level}} (begin) or "
                      "\\e{{NAME level}} (end)",
                      core::forTerminal(textOf(i + 1, i + 2))));
    i += 2;
    return;
  }
  const bool begin = kind == U'b';
  const char* tagName = begin ? "\\b" : "\\e";
  std::size_t k = i + 2;
  if (lineEnd(k) || chars_[k].c != U'{') {
    error(k, 1, "tag-syntax",
          fmt::format("expected '{{' after '{}', as in {}{{SMILE 2}}", tagName, tagName));
    i += 2;
    return;
  }
  ++k;
  const auto tokenChar = [&](std::size_t p) {
    if (lineEnd(p) || blank(p)) return false;
    const char32_t c = chars_[p].c;
    return c != U'}' && c != U'{' && c != U'\\';
  };
  skipBlanks(k);
  const std::size_t nameStart = k;
  while (tokenChar(k)) ++k;
  const std::string name = textOf(nameStart, k);
  skipBlanks(k);
  const std::size_t levelStart = k;
  while (tokenChar(k)) ++k;
  const std::string levelText = textOf(levelStart, k);
  skipBlanks(k);

  const bool closed = !lineEnd(k) && chars_[k].c == U'}';
  if (name.empty()) {
    error(k, 1, "tag-syntax",
          closed ? fmt::format("missing expression name and level in {}{{}}; write, for "
                               "example, {}{{SMILE 2}}",
                               tagName, tagName)
                 : fmt::format("expected an expression name after '{}{{'", tagName));
  } else if (!closed) {
    if (lineEnd(k)) {
      error(k, 1, "tag-syntax",
            levelText.empty()
                ? fmt::format("tag is not closed: expected a level and '}}', as in {}{{{} 2}}",
                              tagName, core::forTerminal(name))
                : "tag is not closed: expected '}' (a tag ends on the line where it starts)");
    } else {
      std::size_t e = k;
      while (tokenChar(e)) ++e;
      error(k, static_cast<int>(std::max<std::size_t>(1, e - k)), "tag-syntax",
            fmt::format("expected '}}' after the level, found '{}'; a tag holds a name and a level",
                        core::forTerminal(textOf(k, std::max(e, k + 1)))));
    }
  }
  if (name.empty() || !closed) {
    // Recover: resume after the next '}' on this line, or where the tag stopped.
    std::size_t e = k;
    while (!lineEnd(e) && chars_[e].c != U'}' && chars_[e].c != U'\\') ++e;
    i = (!lineEnd(e) && chars_[e].c == U'}') ? e + 1 : std::max(k, i + 2);
    return;
  }
  i = k + 1;
  checkTag(start, k, begin, nameStart, name, levelStart, levelText);
}

void Parser::checkTag(std::size_t start, std::size_t close, bool begin, std::size_t nameStart,
                      const std::string& name, std::size_t levelStart,
                      const std::string& levelText) {
  const char* tagName = begin ? "\\b" : "\\e";
  const ExpressionInfo* expr = nullptr;
  for (const ExpressionInfo& e : catalogue_) {
    if (equalsIgnoreCase(e.name, name)) expr = &e;
  }
  // What the messages quote of the user's text: escaped, and cut when very long.
  const std::string shownName = core::forTerminal(name);
  const std::string shownLevel = core::forTerminal(levelText);
  const int nameWidth = static_cast<int>(core::decodeLossy(name).size());
  if (!expr) {
    const std::string suggestion = suggestName(name, catalogue_);
    if (!suggestion.empty()) {
      error(nameStart, nameWidth, "unknown-expression",
            fmt::format("unknown expression \"{}\" (did you mean \"{}\"?)", shownName, suggestion));
    } else {
      std::string known;
      for (const ExpressionInfo& e : catalogue_) known += (known.empty() ? "" : ", ") + e.name;
      error(nameStart, nameWidth, "unknown-expression",
            fmt::format("unknown expression \"{}\"; the expressions are {}", shownName,
                        known.empty() ? "(none)" : known));
    }
  }
  if (levelText.empty()) {
    error(close, 1, "tag-level",
          fmt::format("missing level in {}{{{}}}; write, for example, {}{{{} 2}}", tagName,
                      shownName, tagName, expr ? expr->name : shownName));
    return;
  }
  const int levelWidth = static_cast<int>(core::decodeLossy(levelText).size());
  // A whole number: an optional minus sign and ASCII digits.
  const std::string_view digits =
      levelText[0] == '-' ? std::string_view(levelText).substr(1) : std::string_view(levelText);
  const bool integer = !digits.empty() && std::all_of(digits.begin(), digits.end(), [](char c) {
    return c >= '0' && c <= '9';
  });
  if (!integer) {
    error(levelStart, levelWidth, "tag-level",
          fmt::format("level \"{}\" is not a whole number; write, for example, {}{{{} 2}}",
                      shownLevel, tagName, expr ? expr->name : shownName));
    return;
  }
  long long level = 0;
  const auto [ptr, ec] = std::from_chars(levelText.data(), levelText.data() + levelText.size(), level);
  if (ec != std::errc{} || ptr != levelText.data() + levelText.size()) {
    level = std::numeric_limits<long long>::max();  // too many digits: out of any range
  }
  if (!expr) return;
  if (begin) {
    if (level == -1) {
      error(levelStart, levelWidth, "tag-level",
            fmt::format("level -1 only works with \\e, to remove an expression: \\e{{{} -1}}",
                        expr->name));
      return;
    }
    if (level < 1 || level > expr->degrees) {
      error(levelStart, levelWidth, "tag-level",
            fmt::format("level {} is out of range: {} has degrees 1 to {}", shownLevel, expr->name,
                        expr->degrees));
      return;
    }
  } else if (level != -1 && (level < 1 || level > expr->degrees)) {
    error(levelStart, levelWidth, "tag-level",
          fmt::format("level {} is out of range: \\e lowers {} by 1 to {}, or removes it with -1",
                      shownLevel, expr->name, expr->degrees));
    return;
  }
  // The span points into the file; the target makes an excerpt only if it reports.
  const SourceSpan span{locAt(start), static_cast<int>(close - start + 1), &src_, byteAt(start)};
  if (begin) {
    target_.beginExpression(*expr, static_cast<int>(level), span);
  } else {
    target_.endExpression(*expr, static_cast<int>(level), span);
  }
}

}  // namespace

void parseText(const SourceBuffer& src, const ExpressionCatalogue& catalogue, ParserTarget& target,
               core::Diagnostics& diags) {
  Parser(src, catalogue, target, diags).run();
}

std::string suggestName(std::string_view name, const ExpressionCatalogue& catalogue) {
  if (name.size() > 64) return {};
  std::string best;
  int bestScore = std::numeric_limits<int>::max();
  for (const ExpressionInfo& e : catalogue) {
    const int d = core::editDistance(name, e.name);
    std::size_t common = 0;
    while (common < name.size() && common < e.name.size() &&
           asciiUpper(name[common]) == asciiUpper(e.name[common])) {
      ++common;
    }
    const bool close = d <= 2 || d * 3 <= static_cast<int>(e.name.size()) ||
                       (common >= 3 && common == name.size()) || common >= 4;
    if (close && d < bestScore) {
      bestScore = d;
      best = e.name;
    }
  }
  return best;
}

}  // namespace faceanim::text
