#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "core/source_loc.h"
#include "text/parser.h"

namespace faceanim::text {

/// What one Script item is.
enum class ItemKind { kLetter, kPause, kWordBreak, kExpression };

/// A change of one expression's degree made by a tag (after the tag's rules: raising,
/// lowering, removal, clamping at the maximum).
struct ExpressionChange {
  std::string name;      ///< canonical name, e.g. "SMILE"
  bool begin = true;     ///< \b (true) or \e (false)
  int level = 0;         ///< the tag's level as written (-1 = remove)
  int degreeBefore = 0;  ///< 0 = not active
  int degreeAfter = 0;   ///< 0 = removed
  int maxDegree = 1;     ///< the expression's number of degrees
};

/// One item of a parsed text, in order.
struct Item {
  ItemKind kind = ItemKind::kLetter;
  char32_t letter = 0;                   ///< kLetter: a Turkish lower-case letter
  PauseKind pause = PauseKind::kShort;   ///< kPause
  ExpressionChange expression;           ///< kExpression
  std::string sourceText;  ///< what the file has here ("X" for k,s; "12"; ","; the tag)
  core::SourceLoc loc;

  /// The letter as UTF-8 ("ş"), "," / "." style pause names ("pause_short",
  /// "pause_long"), "|" for a word break, or the tag text.
  std::string label() const;
};

/// A parsed input text: the sequence the timeline schedules.
struct Script {
  std::string fileName;
  std::vector<Item> items;

  /// Number of kLetter items.
  int letterCount() const;
  /// The degree of every expression after the whole text (the active ones only).
  std::map<std::string, int> finalDegrees() const;
};

/// Builds a Script from the parser's calls and applies the tag semantics of design.md:
/// - \b{X n} starts X at degree n, or raises an active X by n. A raise past X's
///   maximum is clamped to the maximum with a warning.
/// - \e{X n} lowers X by n; reaching 0 removes it. Lowering below 0 removes it with a
///   warning. \e{X -1} removes X whatever its degree. \e of an X that is not active is
///   a warning and changes nothing.
/// - Runs of spaces become one word break, kept only between two letters; pauses that
///   follow each other (with only spaces or tags between) merge into one, the longer
///   wins ("?!", "...").
class ScriptBuilder : public ParserTarget {
 public:
  ScriptBuilder(std::string fileName, core::Diagnostics& diags);

  void letter(char32_t letter, const core::SourceLoc& loc, std::string_view sourceText) override;
  void pause(PauseKind kind, const core::SourceLoc& loc, std::string_view sourceText) override;
  void wordBreak(const core::SourceLoc& loc) override;
  void beginExpression(const ExpressionInfo& expr, int level, const SourceSpan& span) override;
  void endExpression(const ExpressionInfo& expr, int level, const SourceSpan& span) override;

  /// Makes room for `items` items at once: a text has about one item per byte, and
  /// growing the list by doubling copies it and touches fresh memory at every step.
  void reserve(std::size_t items) { script_.items.reserve(items); }

  Script take() { return std::move(script_); }

 private:
  void emitChange(const ExpressionInfo& expr, bool begin, int level, int before, int after,
                  const SourceSpan& span);
  /// A warning at a tag; its excerpt is made only when it is kept.
  void warn(const SourceSpan& span, const char* kind, std::string message);

  Script script_;
  core::Diagnostics& diags_;
  std::map<std::string, int> active_;
  int lastSound_ = -1;  ///< index of the last letter or pause item, or -1
  bool pendingWordBreak_ = false;
  core::SourceLoc pendingWordBreakLoc_;
};

/// Parses text held in memory. Never throws for bad input: problems go to `diags`;
/// when diags.hasErrors() the Script must not be used.
Script parseScript(std::string fileName, std::string bytes, const ExpressionCatalogue& catalogue,
                   core::Diagnostics& diags);

/// Reads (text::readInputFile: core::IoError when unreadable) and parses a file.
Script loadScript(const std::filesystem::path& path, const ExpressionCatalogue& catalogue,
                  core::Diagnostics& diags);

}  // namespace faceanim::text
