#include "anim/expressions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "core/file_io.h"
#include "core/paths.h"
#include "core/suggest.h"
#include "core/toml_reader.h"
#include "text/source.h"

namespace faceanim::anim {
namespace {

constexpr int kFormatVersion = 1;
constexpr int kMaxDegrees = 20;
constexpr double kMinContraction = 0.0;
constexpr double kMaxContraction = 1.0;

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) ==
                  std::toupper(static_cast<unsigned char>(y));
         });
}

bool isUpperName(std::string_view s) {
  if (s.empty() || !(s[0] >= 'A' && s[0] <= 'Z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

bool isMuscleName(std::string_view s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

/// `muscle = contraction` (or jaw_deg = degrees) of an expression's min or max table.
void readMuscles(core::TomlTable& t, std::vector<MuscleValue>& out) {
  core::TomlDocument& doc = t.document();
  for (const core::TomlEntry& e : t.entries()) {
    const std::string name(e.name());
    if (!isMuscleName(name)) {
      doc.error(e.key->source(), fmt::format("\"{}\" in {} is not a muscle name (lower case "
                                             "letters, digits and _, as in zygomatic_major_l)",
                                             name, t.where()));
      continue;
    }
    const bool lid = name == kExpressionUpperLidKey || name == kExpressionLowerLidKey;
    const core::Range range = name == kExpressionJawKey
                                  ? core::Range{0.0, static_cast<double>(kMaxExpressionJawDeg)}
                              : lid ? core::Range{-1.0, 1.0}
                                    : core::Range{kMinContraction, kMaxContraction};
    float v = 0.0f;
    if (doc.read(*e.node, t.label(name), v, range)) out.push_back({name, v, doc.loc(e.node->source())});
  }
  t.finish();
}

void readExpression(core::TomlTable& t, const core::SourceLoc& loc, Expression& e) {
  e.name = t.name();
  e.loc = loc;
  t.require("description", e.description);
  t.require("degrees", e.degrees, {1, kMaxDegrees});
  if (auto m = t.table("min", core::Need::kRequired)) readMuscles(*m, e.atMin);
  if (auto m = t.table("max", core::Need::kRequired)) readMuscles(*m, e.atMax);
  t.finish();
}

}  // namespace

float Expression::contraction(std::string_view muscle, double degree) const {
  const auto find = [&](const std::vector<MuscleValue>& v) {
    for (const MuscleValue& m : v) {
      if (m.muscle == muscle) return static_cast<double>(m.contraction);
    }
    return 0.0;
  };
  if (!(degree > 0.0)) return 0.0f;  // also NaN
  const double lo = find(atMin);
  const double hi = find(atMax);
  if (degrees <= 1) return static_cast<float>(degree < 1.0 ? degree * hi : hi);
  if (degree < 1.0) return static_cast<float>(degree * lo);
  const double t = std::min(1.0, (degree - 1.0) / static_cast<double>(degrees - 1));
  return static_cast<float>(lo + t * (hi - lo));
}

bool isRigParameterKey(std::string_view key) {
  return key == kExpressionJawKey || key == kExpressionUpperLidKey || key == kExpressionLowerLidKey;
}

std::map<std::string, float> Expression::musclesAt(double degree) const {
  std::map<std::string, float> out;
  for (const MuscleValue& m : atMin) out[m.muscle] = 0.0f;
  for (const MuscleValue& m : atMax) out[m.muscle] = 0.0f;
  for (auto key : {kExpressionJawKey, kExpressionUpperLidKey, kExpressionLowerLidKey}) out.erase(std::string(key));
  for (auto& [muscle, value] : out) value = contraction(muscle, degree);
  return out;
}

ExpressionDatabase ExpressionDatabase::parse(std::string_view tomlText, const std::string& fileName,
                                             core::Diagnostics& diags) {
  ExpressionDatabase db;
  db.fileName_ = fileName;
  db.text_ = std::string(tomlText);
  core::TomlDocument doc(tomlText, fileName, diags);
  if (!doc.ok()) return db;
  core::TomlTable root = doc.root();
  if (const toml::node* version = root.node("version", core::Need::kRequired)) {
    const auto v = version->value_exact<std::int64_t>();
    if (!v || *v != kFormatVersion) {
      doc.error(*version, fmt::format("version must be {} (the format this faceanim reads)", kFormatVersion));
    }
  }
  for (const core::TomlEntry& entry : root.entries()) {
    const std::string k(entry.name());
    if (k == "version") continue;
    if (!entry.node->is_table()) {
      doc.error(entry.key->source(), fmt::format("unknown key \"{}\": the top level holds \"version\" "
                                                 "and one [NAME] table per expression",
                                                 k));
      continue;
    }
    if (!isUpperName(k)) {
      doc.error(entry.key->source(), fmt::format("expression name \"{}\" must be upper case (A-Z, 0-9, "
                                                 "_), as in [SMILE]",
                                                 k));
      continue;
    }
    for (const Expression& other : db.expressions_) {
      if (equalsIgnoreCase(other.name, k)) {
        doc.error(entry.key->source(), fmt::format("expression \"{}\" is defined twice", k));
      }
    }
    if (auto t = root.table(entry)) {
      Expression e;
      readExpression(*t, doc.loc(entry.key->source()), e);
      db.expressions_.push_back(std::move(e));
    }
  }
  root.finish();
  if (db.expressions_.empty()) root.error("the database defines no expressions");
  return db;
}

ExpressionDatabase ExpressionDatabase::load(const std::filesystem::path& path) {
  core::Diagnostics diags;
  ExpressionDatabase db =
      parse(core::readDataFile(path, kMaxExpressionsBytes, "an expression database"), path.string(), diags);
  if (diags.hasErrors()) throw core::InputError(std::move(diags));
  return db;
}

std::filesystem::path ExpressionDatabase::defaultPath() {
  return core::dataDir() / "expressions.toml";
}

const Expression* ExpressionDatabase::find(std::string_view name) const {
  for (const Expression& e : expressions_) {
    if (equalsIgnoreCase(e.name, name)) return &e;
  }
  return nullptr;
}

text::ExpressionCatalogue ExpressionDatabase::catalogue() const {
  text::ExpressionCatalogue out;
  for (const Expression& e : expressions_) out.push_back({e.name, e.degrees});
  return out;
}

void ExpressionDatabase::validateMuscles(const std::vector<std::string>& faceMuscleNames,
                                         core::Diagnostics& diags) const {
  const text::SourceBuffer src(fileName_, text_);
  for (const Expression& e : expressions_) {
    for (const auto* table : {&e.atMin, &e.atMax}) {
      for (const MuscleValue& m : *table) {
        if (isRigParameterKey(m.muscle) ||
            std::find(faceMuscleNames.begin(), faceMuscleNames.end(), m.muscle) !=
                faceMuscleNames.end()) {
          continue;
        }
        std::string msg = fmt::format("unknown muscle \"{}\": the face has no muscle of that name",
                                      m.muscle);
        if (const std::string n = core::nearestName(m.muscle, faceMuscleNames); !n.empty()) {
          msg = fmt::format("unknown muscle \"{}\" (did you mean \"{}\"?)", m.muscle, n);
        }
        diags.error(m.loc, msg, src.lineText(m.loc.line),
                    static_cast<int>(m.muscle.size()));
      }
    }
  }
}

std::map<std::string, float> ExpressionDatabase::musclesAt(std::string_view name,
                                                           double degree) const {
  const Expression* e = find(name);
  return e ? e->musclesAt(degree) : std::map<std::string, float>{};
}

}  // namespace faceanim::anim
