#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "core/source_loc.h"
#include "text/source.h"

namespace faceanim::text {

/// One expression the tags may name, as the expression database defines it.
struct ExpressionInfo {
  std::string name;  ///< canonical spelling (upper case), e.g. "SMILE"
  int degrees = 1;   ///< highest degree; levels run 1..degrees
};

/// The expressions the parser accepts, given by the caller (lib/anim's database) so
/// that lib/text does not depend on lib/anim. Names match case-insensitively.
using ExpressionCatalogue = std::vector<ExpressionInfo>;

/// Where a tag or other multi-character construct sits, for messages with a caret.
struct SourceSpan {
  core::SourceLoc loc;
  int width = 1;                         ///< characters the caret underline covers
  const SourceBuffer* source = nullptr;  ///< the file (valid during the callback only)
  std::size_t byteOffset = 0;            ///< where the span starts in source->bytes()

  /// The span's line cut to a window around it, for a diagnostic; empty without a
  /// source. Costs a few hundred bytes' work whatever the line's length.
  core::Excerpt excerpt() const {
    return source ? source->excerpt(loc.line, byteOffset, width) : core::Excerpt{};
  }
};

/// The pause lengths of punctuation (design.md, "Input text").
enum class PauseKind { kShort, kLong };

/// Receives what the parser reads, in text order (pbrt's ParserTarget pattern: the
/// parser checks syntax and names and builds nothing itself). Semantic checks that need
/// state (is this expression active? does it pass its maximum?) are the target's job.
class ParserTarget {
 public:
  virtual ~ParserTarget() = default;
  /// One spoken Turkish letter (lower case, one of kTurkishLetters). `sourceText` is
  /// what the file has there: "X" for the two letters k s it reads as, "12" for the
  /// letters of "on iki".
  virtual void letter(char32_t letter, const core::SourceLoc& loc, std::string_view sourceText) = 0;
  /// Punctuation (or a symbol read as a pause).
  virtual void pause(PauseKind kind, const core::SourceLoc& loc, std::string_view sourceText) = 0;
  /// Spaces or line breaks between words (one call per run of them).
  virtual void wordBreak(const core::SourceLoc& loc) = 0;
  /// \b{NAME level}: `level` is within 1..expr.degrees.
  virtual void beginExpression(const ExpressionInfo& expr, int level, const SourceSpan& span) = 0;
  /// \e{NAME level}: `level` is -1 or within 1..expr.degrees.
  virtual void endExpression(const ExpressionInfo& expr, int level, const SourceSpan& span) = 0;
};

/// Parses a whole input text, calling `target` for everything it reads and adding
/// every problem to `diags` (all of them, up to kMaxErrorsPerFile errors). Never throws
/// for bad input. Errors: a binary file, a file over kMaxInputBytes, an empty file, a
/// text with no letters, invalid UTF-8, control characters, stray braces, unknown
/// backslash escapes, malformed tags, unknown expression names, levels that are not
/// whole numbers or out of range. Warnings: foreign letters, unspoken symbols, ignored
/// combining marks. The target is called even when there are errors; callers discard
/// the result when diags.hasErrors().
void parseText(const SourceBuffer& src, const ExpressionCatalogue& catalogue,
               ParserTarget& target, core::Diagnostics& diags);

/// The catalogue name nearest to `name` if it is close enough to be a likely typo
/// (distance ≤ 2, or ≤ a third of the length for long names), else empty.
std::string suggestName(std::string_view name, const ExpressionCatalogue& catalogue);

}  // namespace faceanim::text
