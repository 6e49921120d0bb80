#pragma once
// The one reader of faceanim's TOML files (scenes, the face rig, the letter and the
// expression databases). A file is parsed once into a TomlDocument; each table is read
// through a TomlTable, one line per key:
//
//     core::TomlTable cam = ...;
//     cam.read("fov_deg", camera.fovDeg, {1.0, 179.0});
//     cam.require("position", camera.position, {-1e6, 1e6});
//     cam.finish();  // every key nobody asked for is an error (pbrt's ReportUnused)
//
// Every problem goes into core::Diagnostics as "file:line:column: error: ..." with the
// line and a caret, in one wording for all files:
//
//     unknown key "fov" in [camera] (did you mean "fov_deg"?)
//     unknown key "x" in [image]; expected one of: width, height, samples
//     [camera] fov_deg must be a number, not a string
//     [camera] fov_deg = 200 is out of range (1 to 179)
//     [camera] fov_deg must be a finite number, not nan
//     [light #1] kind = "spot" is not one of "directional", "point"
//     [camera] position must be an array of 3 numbers, not 2 elements
//     missing key "degrees" in [SMILE]
//     unknown muscle "risorious_l" in [shapes.x.muscles] (did you mean "risorius_l"?)
//
// Tables are named by their TOML path ("camera", "materials.skin", "SMILE.max"); the
// tables of an array of tables by the array's name and their 1-based number
// ("light #1", "muscles #3"). The top level has no name.

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <toml++/toml.h>

#include "core/diagnostics.h"

namespace faceanim::core {

/// The values a number may take. Messages print it in parentheses after "is out of
/// range": "(1 to 179)", "(more than 0, at most 180)", "(more than 0)", "(at least 0)".
/// NaN is never in range; infinity only when a bound is infinite (reads refuse it first).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool excludeLo = false;  ///< lo itself is out of range

  /// (lo, hi]: more than `lo`, at most `hi`.
  static Range above(double lo, double hi = std::numeric_limits<double>::infinity()) {
    return {lo, hi, true};
  }
  bool contains(double v) const { return (excludeLo ? v > lo : v >= lo) && v <= hi; }
  /// "1 to 179", "more than 0, at most 180", ...
  std::string str() const;
};

/// Whether a key must be present. A missing required key is reported by finish().
enum class Need { kOptional, kRequired };

/// What a message calls a value: "[camera] fov_deg", "[skin] tags[3]", "version".
struct TomlLabel {
  std::string_view table;  ///< the table's name; empty at the top level
  std::string_view key;
  std::ptrdiff_t index = -1;  ///< an array element's index, or -1

  std::string str() const;
};

/// The TOML type of a node as messages name it: "a table", "an array", "a string",
/// "an integer", "a floating-point number", "a boolean", "a date", "a time", "a date-time".
const char* tomlTypeName(const toml::node& node);

class TomlTable;

/// One parsed TOML file: its name, its lines (for the caret under a message) and where
/// its messages go.
class TomlDocument {
 public:
  /// Parses `text`, named `fileName` in messages. A syntax error goes into
  /// `diagnostics` with its position ("invalid TOML in table header: expected ']', ..."
  /// from toml++'s description) and ok() is false; root() is then an empty table.
  TomlDocument(std::string_view text, std::string fileName, Diagnostics& diagnostics);
  TomlDocument(const TomlDocument&) = delete;
  TomlDocument& operator=(const TomlDocument&) = delete;

  bool ok() const { return ok_; }
  /// The top-level table, to read like any other.
  TomlTable root();
  const toml::table& rootTable() const { return root_; }

  const std::string& fileName() const { return fileName_; }
  Diagnostics& diagnostics() { return diagnostics_; }
  /// The 1-based line and column (in code points) where `region` begins.
  SourceLoc loc(const toml::source_region& region) const;
  /// The text of a 1-based line without its line break, control characters shown as
  /// U+FFFD; empty past the end.
  std::string lineText(int line) const;

  /// An error at `region`, the caret covering `caretWidth` characters (0: the region
  /// itself when it lies on one line, else 1).
  void error(const toml::source_region& region, std::string message, int caretWidth = 0);
  void error(const toml::node& node, std::string message) { error(node.source(), std::move(message)); }

  // Typed reads of one value (a key's or an array element's); each reports what is
  // wrong and returns false, leaving `out` as it was.

  /// An integer or floating-point number, finite and in `range`.
  bool read(const toml::node& node, const TomlLabel& label, double& out, const Range& range = {});
  bool read(const toml::node& node, const TomlLabel& label, float& out, const Range& range = {});
  /// An integer in `range` (and in int's range).
  bool read(const toml::node& node, const TomlLabel& label, int& out, const Range& range = {});
  /// true or false.
  bool read(const toml::node& node, const TomlLabel& label, bool& out);
  bool read(const toml::node& node, const TomlLabel& label, std::string& out);
  /// An array of 3 numbers, each finite and in `range`.
  bool read(const toml::node& node, const TomlLabel& label, glm::vec3& out, const Range& range = {});
  /// A string that is one of `choices`.
  bool readChoice(const toml::node& node, const TomlLabel& label, std::span<const std::string> choices,
                  std::string& out);
  /// A string that is one of the names of `options`; `out` gets its value.
  template <class E>
  bool readChoice(const toml::node& node, const TomlLabel& label, E& out,
                  std::initializer_list<std::pair<std::string_view, E>> options) {
    std::vector<std::string> names;
    for (const auto& o : options) names.emplace_back(o.first);
    std::string s;
    if (!readChoice(node, label, names, s)) return false;
    for (const auto& o : options) {
      if (o.first == s) out = o.second;
    }
    return true;
  }

  /// "LABEL must be EXPECTED, not TYPE" (EXPECTED as "a number", "a table", ...).
  void wrongType(const toml::node& node, const TomlLabel& label, std::string_view expected);
  /// `unknown WHAT "NAME" in WHERE (did you mean "..."?)`, for the names that a table
  /// of names holds (muscles, materials, shapes); WHERE is a table as "[name]" or a
  /// label; without WHERE the " in" part is left out.
  void unknownName(const toml::source_region& region, std::string_view what, std::string_view name,
                   std::string_view where, std::span<const std::string> candidates);

 private:
  std::string fileName_;
  Diagnostics& diagnostics_;
  std::vector<std::string> lines_;
  toml::table root_;
  bool ok_ = true;
};

/// One key of a table, as TomlTable::entries() lists them.
struct TomlEntry {
  const toml::key* key;
  const toml::node* node;
  std::string_view name() const { return key->str(); }
};

/// Reads one table of a TomlDocument. Remembers which keys were asked for, so that
/// finish() reports every other key as unknown (with a "did you mean" among the keys
/// asked for) and every missing required key.
class TomlTable {
 public:
  /// `anchor` is where messages about the table as a whole point: the table's key in
  /// its header ("camera" of [camera]), or the header of an array's table.
  TomlTable(TomlDocument& doc, const toml::table& table, std::string name,
            const toml::source_region& anchor, int anchorWidth = 1);

  const std::string& name() const { return name_; }
  /// "[camera]", or "" at the top level.
  std::string where() const;
  /// The label of one of this table's keys (or of an element of it).
  TomlLabel label(std::string_view key, std::ptrdiff_t index = -1) const { return {name_, key, index}; }
  TomlDocument& document() { return *doc_; }
  const toml::table& raw() const { return *table_; }

  /// Reads `key` into `out` when present (see TomlDocument::read for each type); false
  /// when absent or wrong. `range` applies to numbers and vectors.
  template <class T>
  bool read(std::string_view key, T& out, const Range& range = {}) {
    return get(key, out, range, Need::kOptional);
  }
  /// The same for a key that must be present.
  template <class T>
  bool require(std::string_view key, T& out, const Range& range = {}) {
    return get(key, out, range, Need::kRequired);
  }
  /// A string key naming one of `options`: `out` gets the value of the one named.
  template <class E>
  bool choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> options,
              Need need = Need::kOptional) {
    const toml::node* n = take(key, need);
    return n != nullptr && doc_->readChoice(*n, label(key), out, options);
  }

  /// A sub-table ("KEY must be a table, not ...").
  std::optional<TomlTable> table(std::string_view key, Need need = Need::kOptional);
  /// An array of tables ([[key]]); its tables are named "KEY #1", "KEY #2", ...
  std::optional<std::vector<TomlTable>> tables(std::string_view key, Need need = Need::kOptional);
  /// An array of any length; `items` says what it holds in the message for a wrong type
  /// ("must be an array of muscle names, not a string").
  const toml::array* array(std::string_view key, std::string_view items, Need need = Need::kOptional);
  /// An array of exactly `count` elements ("must be an array of 4 numbers (one per skin
  /// vertex), not 3 elements").
  const toml::array* array(std::string_view key, std::size_t count, std::string_view items,
                           Need need = Need::kOptional);
  /// Element `index` of `array` (the value of `key`) into `out`.
  template <class T>
  bool element(const toml::array& array, std::string_view key, std::size_t index, T& out,
               const Range& range = {}) {
    const TomlLabel l = label(key, static_cast<std::ptrdiff_t>(index));
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      return doc_->read(*array.get(index), l, out);
    } else {
      return doc_->read(*array.get(index), l, out, range);
    }
  }

  /// The node of `key` without any check (nullptr when absent); counts as asked for.
  const toml::node* node(std::string_view key, Need need = Need::kOptional) { return take(key, need); }
  /// The node of `key` without counting it as asked for.
  const toml::node* peek(std::string_view key) const { return table_->get(key); }

  /// Every key in the order of the file, for a table whose keys are names (muscles,
  /// shapes, materials): the caller checks the names, so finish() reports none unknown.
  std::vector<TomlEntry> entries();
  /// The table of an entry, named "NAME.KEY" ("KEY must be a table, not ...").
  std::optional<TomlTable> table(const TomlEntry& entry);

  /// Reports `key` missing (at finish(), with the other missing keys).
  void missing(std::string_view key) { missing_.emplace_back(key); }
  /// An error about the table as a whole, at its anchor.
  void error(std::string message);
  /// An error at one of its nodes.
  void error(const toml::node& node, std::string message) { doc_->error(node, std::move(message)); }

  /// Reports the keys nobody asked for (when entries() was not used), then the missing
  /// required ones.
  void finish();

 private:
  const toml::node* take(std::string_view key, Need need);
  std::vector<TomlEntry> inFileOrder() const;
  template <class T>
  bool get(std::string_view key, T& out, const Range& range, Need need) {
    const toml::node* n = take(key, need);
    if (n == nullptr) return false;
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      return doc_->read(*n, label(key), out);
    } else {
      return doc_->read(*n, label(key), out, range);
    }
  }

  TomlDocument* doc_;
  const toml::table* table_;
  std::string name_;
  toml::source_region anchor_;
  int anchorWidth_ = 1;
  std::vector<std::string> known_;
  std::vector<std::string> missing_;
  bool open_ = false;
};

}  // namespace faceanim::core
