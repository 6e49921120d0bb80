#include "core/toml_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/suggest.h"
#include "core/utf8.h"

namespace faceanim::core {
namespace {

std::vector<std::string> splitLines(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.emplace_back(line);
    start = end + 1;
  }
  return lines;
}

/// How many characters a key covers (for the caret under it).
int widthOf(const toml::source_region& r) {
  if (r.end.line == r.begin.line && r.end.column > r.begin.column) {
    return static_cast<int>(r.end.column - r.begin.column);
  }
  return 1;
}

std::string quotedList(std::span<const std::string> names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
  return out;
}

std::string plainList(std::span<const std::string> names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// A bound as the file would write it: a float's bound (a rig's clamp of 0.4f) in the
/// float's shortest form ("0.4", not "0.4000000059604645").
std::string bound(double v) {
  if (v == std::floor(v) && std::abs(v) < 9.0e15) return fmt::format("{}", static_cast<std::int64_t>(v));
  const auto f = static_cast<float>(v);
  if (static_cast<double>(f) == v) return fmt::format("{}", f);
  return fmt::format("{}", v);
}

/// toml++'s description of a syntax error in our wording: "Error while parsing table
/// header: expected ']'" becomes "invalid TOML in table header: expected ']'", so the
/// message says "error" once, in its prefix.
std::string syntaxMessage(std::string_view description) {
  constexpr std::string_view kTomlPrefix = "Error while parsing ";
  if (description.substr(0, kTomlPrefix.size()) == kTomlPrefix) {
    return fmt::format("invalid TOML in {}", description.substr(kTomlPrefix.size()));
  }
  return fmt::format("invalid TOML: {}", description);
}

}  // namespace

std::string Range::str() const {
  const bool hasLo = std::isfinite(lo);
  const bool hasHi = std::isfinite(hi);
  if (excludeLo && hasHi) return fmt::format("more than {}, at most {}", bound(lo), bound(hi));
  if (excludeLo) return fmt::format("more than {}", bound(lo));
  if (hasLo && hasHi) return fmt::format("{} to {}", bound(lo), bound(hi));
  if (hasLo) return fmt::format("at least {}", bound(lo));
  if (hasHi) return fmt::format("at most {}", bound(hi));
  return "a finite number";
}

std::string TomlLabel::str() const {
  std::string out = table.empty() ? std::string(key) : fmt::format("[{}] {}", table, key);
  if (index >= 0) out += fmt::format("[{}]", index);
  return out;
}

const char* tomlTypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

TomlDocument::TomlDocument(std::string_view text, std::string fileName, Diagnostics& diagnostics)
    : fileName_(std::move(fileName)), diagnostics_(diagnostics), lines_(splitLines(text)) {
  try {
    root_ = toml::parse(text, std::string_view(fileName_));
  } catch (const toml::parse_error& e) {
    ok_ = false;
    error(e.source(), syntaxMessage(e.description()), 1);
  }
}

TomlTable TomlDocument::root() {
  toml::source_region start;
  start.begin = {1, 1};
  start.end = {1, 1};
  return TomlTable(*this, root_, "", start);
}

SourceLoc TomlDocument::loc(const toml::source_region& r) const {
  return {fileName_, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
}

std::string TomlDocument::lineText(int line) const {
  if (line < 1 || static_cast<std::size_t>(line) > lines_.size()) return {};
  std::string out;
  for (char32_t c : decodeLossy(lines_[static_cast<std::size_t>(line - 1)])) {
    const bool control = (c < 0x20 && c != U'\t') || (c >= 0x7F && c < 0xA0);
    appendUtf8(out, control ? U'\uFFFD' : c);
  }
  return out;
}

void TomlDocument::error(const toml::source_region& r, std::string message, int caretWidth) {
  const SourceLoc l = loc(r);
  diagnostics_.error(l, std::move(message), lineText(l.line), caretWidth > 0 ? caretWidth : widthOf(r));
}

bool TomlDocument::read(const toml::node& n, const TomlLabel& label, double& out, const Range& range) {
  double v = 0.0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    wrongType(n, label, "a number");
    return false;
  }
  if (!std::isfinite(v)) {
    error(n, fmt::format("{} must be a finite number, not {}", label.str(), v));
    return false;
  }
  if (!range.contains(v)) {
    error(n, fmt::format("{} = {} is out of range ({})", label.str(), v, range.str()));
    return false;
  }
  out = v;
  return true;
}

bool TomlDocument::read(const toml::node& n, const TomlLabel& label, float& out, const Range& range) {
  double v = 0.0;
  if (!read(n, label, v, range)) return false;
  out = static_cast<float>(v);
  return true;
}

bool TomlDocument::read(const toml::node& n, const TomlLabel& label, int& out, const Range& range) {
  const auto* i = n.as_integer();
  if (i == nullptr) {
    wrongType(n, label, "an integer");
    return false;
  }
  const std::int64_t v = i->get();
  Range r = range;
  r.lo = std::max(r.lo, static_cast<double>(std::numeric_limits<int>::min()));
  r.hi = std::min(r.hi, static_cast<double>(std::numeric_limits<int>::max()));
  if (!r.contains(static_cast<double>(v))) {
    error(n, fmt::format("{} = {} is out of range ({})", label.str(), v, r.str()));
    return false;
  }
  out = static_cast<int>(v);
  return true;
}

bool TomlDocument::read(const toml::node& n, const TomlLabel& label, bool& out) {
  const auto* b = n.as_boolean();
  if (b == nullptr) {
    wrongType(n, label, "true or false");
    return false;
  }
  out = b->get();
  return true;
}

bool TomlDocument::read(const toml::node& n, const TomlLabel& label, std::string& out) {
  const auto* s = n.as_string();
  if (s == nullptr) {
    wrongType(n, label, "a string");
    return false;
  }
  out = s->get();
  return true;
}

bool TomlDocument::read(const toml::node& n, const TomlLabel& label, glm::vec3& out, const Range& range) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 3) {
    error(n, fmt::format("{} must be an array of 3 numbers, not {}", label.str(),
                         a != nullptr ? fmt::format("{} elements", a->size()) : std::string(tomlTypeName(n))));
    return false;
  }
  glm::vec3 v{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    float c = 0.0f;
    if (read(*a->get(i), TomlLabel{label.table, label.key, static_cast<std::ptrdiff_t>(i)}, c, range)) {
      v[static_cast<glm::length_t>(i)] = c;
    } else {
      ok = false;
    }
  }
  if (ok) out = v;
  return ok;
}

bool TomlDocument::readChoice(const toml::node& n, const TomlLabel& label,
                              std::span<const std::string> choices, std::string& out) {
  std::string s;
  if (!read(n, label, s)) return false;
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    error(n, fmt::format("{} = \"{}\" is not one of {}{}", label.str(), s, quotedList(choices),
                         didYouMean(s, choices)));
    return false;
  }
  out = std::move(s);
  return true;
}

void TomlDocument::wrongType(const toml::node& n, const TomlLabel& label, std::string_view expected) {
  error(n, fmt::format("{} must be {}, not {}", label.str(), expected, tomlTypeName(n)));
}

void TomlDocument::unknownName(const toml::source_region& region, std::string_view what,
                               std::string_view name, std::string_view where,
                               std::span<const std::string> candidates) {
  error(region, fmt::format("unknown {} \"{}\"{}{}", what, name,
                            where.empty() ? std::string() : fmt::format(" in {}", where),
                            didYouMean(name, candidates)));
}

TomlTable::TomlTable(TomlDocument& doc, const toml::table& table, std::string name,
                     const toml::source_region& anchor, int anchorWidth)
    : doc_(&doc), table_(&table), name_(std::move(name)), anchor_(anchor), anchorWidth_(anchorWidth) {}

std::string TomlTable::where() const { return name_.empty() ? std::string() : "[" + name_ + "]"; }

const toml::node* TomlTable::take(std::string_view key, Need need) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  const toml::node* n = table_->get(key);
  if (n == nullptr && need == Need::kRequired) missing(key);
  return n;
}

std::optional<TomlTable> TomlTable::table(std::string_view key, Need need) {
  const toml::node* n = take(key, need);
  if (n == nullptr) return std::nullopt;
  if (!n->is_table()) {
    doc_->wrongType(*n, label(key), "a table");
    return std::nullopt;
  }
  const auto it = table_->find(key);
  const std::string name = name_.empty() ? std::string(key) : name_ + "." + std::string(key);
  return TomlTable(*doc_, *n->as_table(), name, it->first.source(), widthOf(it->first.source()));
}

std::optional<std::vector<TomlTable>> TomlTable::tables(std::string_view key, Need need) {
  const toml::node* n = take(key, need);
  if (n == nullptr) return std::nullopt;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    doc_->error(*n, fmt::format("{} must be an array of tables ([[{}]]), not {}", label(key).str(), key,
                                tomlTypeName(*n)));
    return std::nullopt;
  }
  std::vector<TomlTable> out;
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *a->get(i)->as_table();
    out.emplace_back(*doc_, t, fmt::format("{} #{}", key, i + 1), t.source());
  }
  return out;
}

const toml::array* TomlTable::array(std::string_view key, std::string_view items, Need need) {
  const toml::node* n = take(key, need);
  if (n == nullptr) return nullptr;
  const toml::array* a = n->as_array();
  if (a == nullptr) doc_->wrongType(*n, label(key), fmt::format("an array of {}", items));
  return a;
}

const toml::array* TomlTable::array(std::string_view key, std::size_t count, std::string_view items,
                                    Need need) {
  const toml::node* n = take(key, need);
  if (n == nullptr) return nullptr;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != count) {
    doc_->error(*n, fmt::format("{} must be an array of {} {}, not {}", label(key).str(), count, items,
                                a != nullptr ? fmt::format("{} elements", a->size())
                                             : std::string(tomlTypeName(*n))));
    return nullptr;
  }
  return a;
}

std::vector<TomlEntry> TomlTable::entries() {
  open_ = true;
  return inFileOrder();
}

std::vector<TomlEntry> TomlTable::inFileOrder() const {
  std::vector<TomlEntry> out;
  for (auto&& [key, node] : *table_) out.push_back({&key, &node});
  // toml++ orders a table by key; messages and the databases follow the file.
  std::stable_sort(out.begin(), out.end(), [](const TomlEntry& a, const TomlEntry& b) {
    const auto& pa = a.key->source().begin;
    const auto& pb = b.key->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return out;
}

std::optional<TomlTable> TomlTable::table(const TomlEntry& entry) {
  if (!entry.node->is_table()) {
    doc_->wrongType(*entry.node, label(entry.name()), "a table");
    return std::nullopt;
  }
  const std::string name =
      name_.empty() ? std::string(entry.name()) : name_ + "." + std::string(entry.name());
  return TomlTable(*doc_, *entry.node->as_table(), name, entry.key->source(),
                   widthOf(entry.key->source()));
}

void TomlTable::error(std::string message) { doc_->error(anchor_, std::move(message), anchorWidth_); }

void TomlTable::finish() {
  if (!open_) {
    for (const TomlEntry& e : inFileOrder()) {
      const toml::key& key = *e.key;
      const std::string_view k = key.str();
      if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
      std::string message = fmt::format("unknown key \"{}\"", k);
      if (!name_.empty()) message += " in " + where();
      if (const std::string suggestion = didYouMean(k, known_); !suggestion.empty()) {
        message += suggestion;
      } else if (!known_.empty()) {
        message += "; expected one of: " + plainList(known_);
      }
      doc_->error(key.source(), std::move(message));
    }
  }
  for (const std::string& key : missing_) {
    error(fmt::format("missing key \"{}\"{}", key, name_.empty() ? std::string() : " in " + where()));
  }
  missing_.clear();
}

}  // namespace faceanim::core
