#include "text/script.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/utf8.h"
#include "text/source.h"

namespace faceanim::text {

std::string Item::label() const {
  switch (kind) {
    case ItemKind::kLetter: return core::toUtf8(letter);
    case ItemKind::kPause: return pause == PauseKind::kLong ? "pause_long" : "pause_short";
    case ItemKind::kWordBreak: return "|";
    case ItemKind::kExpression: return sourceText;
  }
  return {};
}

int Script::letterCount() const {
  return static_cast<int>(std::count_if(items.begin(), items.end(), [](const Item& it) {
    return it.kind == ItemKind::kLetter;
  }));
}

std::map<std::string, int> Script::finalDegrees() const {
  std::map<std::string, int> degrees;
  for (const Item& it : items) {
    if (it.kind != ItemKind::kExpression) continue;
    if (it.expression.degreeAfter > 0) {
      degrees[it.expression.name] = it.expression.degreeAfter;
    } else {
      degrees.erase(it.expression.name);
    }
  }
  return degrees;
}

ScriptBuilder::ScriptBuilder(std::string fileName, core::Diagnostics& diags) : diags_(diags) {
  script_.fileName = std::move(fileName);
}

void ScriptBuilder::letter(char32_t c, const core::SourceLoc& loc, std::string_view sourceText) {
  if (pendingWordBreak_) {
    const int last = lastSound_;
    if (last >= 0 && script_.items[static_cast<std::size_t>(last)].kind == ItemKind::kLetter) {
      Item wb;
      wb.kind = ItemKind::kWordBreak;
      wb.loc = pendingWordBreakLoc_;
      wb.sourceText.push_back(' ');
      // Before any tags that came after the spaces, so tags stay next to their letter.
      auto pos = script_.items.begin() + last + 1;
      while (pos != script_.items.end() && pos->kind == ItemKind::kWordBreak) ++pos;
      script_.items.insert(pos, std::move(wb));
    }
    pendingWordBreak_ = false;
  }
  Item it;
  it.kind = ItemKind::kLetter;
  it.letter = c;
  it.sourceText = std::string(sourceText);
  it.loc = loc;
  lastSound_ = static_cast<int>(script_.items.size());
  script_.items.push_back(std::move(it));
}

void ScriptBuilder::pause(PauseKind kind, const core::SourceLoc& loc, std::string_view sourceText) {
  pendingWordBreak_ = false;
  const int last = lastSound_;
  if (last >= 0 && script_.items[static_cast<std::size_t>(last)].kind == ItemKind::kPause) {
    // Merge with the pause before ("?!", "..."): the longer one wins.
    Item& prev = script_.items[static_cast<std::size_t>(last)];
    if (kind == PauseKind::kLong) prev.pause = PauseKind::kLong;
    prev.sourceText += sourceText;
    return;
  }
  Item it;
  it.kind = ItemKind::kPause;
  it.pause = kind;
  it.sourceText = std::string(sourceText);
  it.loc = loc;
  lastSound_ = static_cast<int>(script_.items.size());
  script_.items.push_back(std::move(it));
}

void ScriptBuilder::wordBreak(const core::SourceLoc& loc) {
  if (!pendingWordBreak_) pendingWordBreakLoc_ = loc;
  pendingWordBreak_ = true;
}

void ScriptBuilder::warn(const SourceSpan& span, const char* kind, std::string message) {
  core::Diagnostic d;
  d.severity = core::Severity::Warning;
  d.loc = span.loc;
  d.kind = kind;
  if (diags_.keeps(d.severity, d.kind)) {
    d.message = std::move(message);
    core::Excerpt e = span.excerpt();
    d.lineText = std::move(e.text);
    d.excerptColumn = e.column;
    d.caretWidth = e.width;
  }
  diags_.add(std::move(d));
}

void ScriptBuilder::emitChange(const ExpressionInfo& expr, bool begin, int level, int before,
                               int after, const SourceSpan& span) {
  if (after > 0) {
    active_[expr.name] = after;
  } else {
    active_.erase(expr.name);
  }
  Item it;
  it.kind = ItemKind::kExpression;
  it.expression = {expr.name, begin, level, before, after, expr.degrees};
  it.sourceText = fmt::format("\\{}{{{} {}}}", begin ? 'b' : 'e', expr.name, level);
  it.loc = span.loc;
  script_.items.push_back(std::move(it));
}

void ScriptBuilder::beginExpression(const ExpressionInfo& expr, int level, const SourceSpan& span) {
  const auto found = active_.find(expr.name);
  const int before = found == active_.end() ? 0 : found->second;
  int after = before + level;
  if (after > expr.degrees) {
    warn(span, "expression-past-maximum",
         fmt::format("raising {} by {} from {} would pass its maximum degree {}; it stays at {}",
                     expr.name, level, before, expr.degrees, expr.degrees));
    after = expr.degrees;
  }
  emitChange(expr, true, level, before, after, span);
}

void ScriptBuilder::endExpression(const ExpressionInfo& expr, int level, const SourceSpan& span) {
  const auto found = active_.find(expr.name);
  if (found == active_.end()) {
    warn(span, "expression-not-active",
         fmt::format("{} is not active here, so there is nothing to end; the tag is ignored",
                     expr.name));
    return;
  }
  const int before = found->second;
  int after = level == -1 ? 0 : before - level;
  if (after < 0) {
    warn(span, "expression-below-zero",
         fmt::format("lowering {} by {} from {} goes below 0; it is removed", expr.name, level,
                     before));
    after = 0;
  }
  emitChange(expr, false, level, before, after, span);
}

Script parseScript(std::string fileName, std::string bytes, const ExpressionCatalogue& catalogue,
                   core::Diagnostics& diags) {
  const SourceBuffer src(fileName, std::move(bytes));
  core::Diagnostics local;
  ScriptBuilder builder(std::move(fileName), local);
  builder.reserve(std::min(src.bytes().size(), kMaxInputBytes) + 1);
  parseText(src, catalogue, builder, local);
  // Report in file order, as a compiler does (the UTF-8 check runs before the parse).
  local.sortByLocation();
  diags.append(std::move(local));
  return builder.take();
}

Script loadScript(const std::filesystem::path& path, const ExpressionCatalogue& catalogue,
                  core::Diagnostics& diags) {
  const int errorsBefore = diags.errorCount();
  std::string bytes = readInputFile(path, diags);
  if (diags.errorCount() > errorsBefore) {
    Script empty;
    empty.fileName = path.string();
    return empty;
  }
  return parseScript(path.string(), std::move(bytes), catalogue, diags);
}

}  // namespace faceanim::text
