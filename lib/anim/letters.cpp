#include "anim/letters.h"

#include <fmt/format.h>

#include <optional>

#include "core/diagnostics.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/paths.h"
#include "core/toml_reader.h"
#include "core/utf8.h"
#include "text/turkish.h"

namespace faceanim::anim {
namespace {

constexpr std::string_view kPrevious = "previous";

/// The muscles of a shape: `name = contraction`, each within the rig's range.
void readMuscles(core::TomlTable& t, const RigLimits& rig, const std::vector<std::string>& muscleNames,
                 MouthShape& shape) {
  for (const core::TomlEntry& e : t.entries()) {
    const int index = rig.find(e.name());
    if (index < 0) {
      t.document().unknownName(e.key->source(), "muscle", e.name(), t.where(), muscleNames);
      continue;
    }
    const MuscleLimit& lim = rig.muscles[static_cast<size_t>(index)];
    t.document().read(*e.node, t.label(e.name()), shape.contractions[static_cast<size_t>(index)],
                      {static_cast<double>(lim.minValue), static_cast<double>(lim.maxValue)});
  }
  t.finish();
}

MouthShape parseShape(core::TomlTable& t, const RigLimits& rig, const core::TomlEntry& entry) {
  MouthShape shape;
  shape.name = std::string(entry.name());
  shape.loc = t.document().loc(entry.key->source());
  shape.contractions.assign(rig.muscles.size(), 0.0f);
  shape.held.assign(rig.muscles.size(), false);

  std::vector<std::string> muscleNames;
  for (const MuscleLimit& m : rig.muscles) muscleNames.push_back(m.name);

  t.require("jaw_deg", shape.jawDeg, {0.0, static_cast<double>(rig.maxJawDeg)});
  if (auto muscles = t.table("muscles")) readMuscles(*muscles, rig, muscleNames, shape);
  if (const toml::array* hold = t.array("hold", "muscle names")) {
    for (std::size_t i = 0; i < hold->size(); ++i) {
      std::string m;
      if (!t.element(*hold, "hold", i, m)) continue;
      const int index = rig.find(m);
      if (index < 0) {
        t.document().unknownName(hold->get(i)->source(), "muscle", m, t.label("hold").str(), muscleNames);
        continue;
      }
      shape.held[static_cast<size_t>(index)] = true;
    }
  }
  t.read("coarticulation", shape.coarticulation, {0.0, 1.0});
  t.read("expression_jaw", shape.expressionJawShare, {0.0, 1.0});
  t.read("closure", shape.closure);
  t.read("upper_lid", shape.upperLid, {-1.0, 1.0});
  t.read("lower_lid", shape.lowerLid, {-1.0, 1.0});
  t.read("tongue_tip", shape.tongueTip, {0.0, 1.0});
  t.read("tongue_back", shape.tongueBack, {0.0, 1.0});
  t.read("lip_seal", shape.lipSeal, {0.0, 1.0});
  t.read("note", shape.note);
  t.finish();
  return shape;
}

/// The [timing] table: how long the sounds last at rate 1, every key in milliseconds.
void readTiming(core::TomlTable& t, TimingModel& timing) {
  constexpr double kMaxMs = 60000.0;
  struct Key {
    const char* name;
    double TimingModel::*sec;
    bool sound;  ///< a letter's own duration: more than 0
  };
  static constexpr Key kKeys[] = {
      {"vowel_ms", &TimingModel::vowelSec, true},
      {"consonant_ms", &TimingModel::consonantSec, true},
      {"closure_ms", &TimingModel::closureSec, true},
      {"closure_hold_ms", &TimingModel::closureHoldSec, false},
      {"soft_g_ms", &TimingModel::softGSec, true},
      {"word_gap_ms", &TimingModel::wordGapSec, false},
      {"short_pause_ms", &TimingModel::shortPauseSec, false},
      {"long_pause_ms", &TimingModel::longPauseSec, false},
      {"pause_release_ms", &TimingModel::pauseReleaseSec, false},
      {"lead_in_ms", &TimingModel::leadInSec, false},
      {"tail_ms", &TimingModel::tailSec, false},
      {"expression_ramp_ms", &TimingModel::expressionRampSec, false},
  };
  for (const Key& k : kKeys) {
    double ms = 0.0;
    if (t.require(k.name, ms, k.sound ? core::Range::above(0.0, kMaxMs) : core::Range{0.0, kMaxMs})) {
      timing.*k.sec = ms / 1000.0;
    }
  }
  t.finish();
}

/// The [speed] table: every key optional, 0 (or absent) for no limit.
void readSpeed(core::TomlTable& t, ArticulatorSpeed& speed) {
  const core::Range range{0.0, 10000.0};
  t.read("jaw_deg_per_s", speed.jawDegPerSec, range);
  t.read("tongue_per_s", speed.tonguePerSec, range);
  t.read("lip_seal_per_s", speed.lipSealPerSec, range);
  t.read("muscle_per_s", speed.musclePerSec, range);
  t.finish();
}

}  // namespace

int RigLimits::find(std::string_view name) const {
  for (size_t i = 0; i < muscles.size(); ++i)
    if (muscles[i].name == name) return static_cast<int>(i);
  return -1;
}

RigLimits standardRig() {
  RigLimits rig;
  // The lower orbicularis also pushes (a negative contraction tucks the lower lip under
  // the upper incisors for f and v; tools/facegen/rig.cpp).
  rig.muscles.push_back({"orbicularis_oris_upper", 0.0f, 1.0f});
  rig.muscles.push_back({"orbicularis_oris_lower", -0.9f, 1.0f});
  rig.muscles.push_back({"orbicularis_oris_l", 0.0f, 1.0f});
  rig.muscles.push_back({"orbicularis_oris_r", 0.0f, 1.0f});
  for (const char* pair :
       {"zygomatic_major", "zygomatic_minor", "risorius", "levator_labii_superioris",
        "levator_labii_superioris_alaeque_nasi", "levator_anguli_oris", "depressor_anguli_oris",
        "depressor_labii_inferioris", "mentalis", "buccinator", "platysma", "frontalis_inner",
        "frontalis_outer", "corrugator_supercilii", "orbicularis_oculi"}) {
    rig.muscles.push_back({std::string(pair) + "_l", 0.0f, 1.0f});
    rig.muscles.push_back({std::string(pair) + "_r", 0.0f, 1.0f});
  }
  return rig;
}

LetterDatabase LetterDatabase::load(const std::filesystem::path& path, const RigLimits& rig) {
  return parse(core::readDataFile(path, kMaxLettersBytes, "a letter database"), path.string(), rig);
}

LetterDatabase LetterDatabase::parse(std::string_view text, const std::string& sourceName,
                                     const RigLimits& rig) {
  core::Diagnostics diagnostics;
  core::TomlDocument doc(text, sourceName, diagnostics);
  if (!doc.ok()) throw core::InputError(std::move(diagnostics));
  LetterDatabase db;
  db.source_ = sourceName;
  core::TomlTable root = doc.root();

  // Shapes first: letters and pauses refer to them by name (in the file's order: the
  // sheet shows it).
  std::vector<std::string> shapeNames;
  if (auto shapes = root.table("shapes", core::Need::kRequired)) {
    for (const core::TomlEntry& e : shapes->entries()) {
      if (e.name() == kPrevious) {
        doc.error(e.key->source(), "\"previous\" is reserved (a letter that keeps the previous shape)");
        continue;
      }
      if (auto t = shapes->table(e)) {
        db.shapes_.push_back(parseShape(*t, rig, e));
        shapeNames.emplace_back(e.name());
      }
    }
    shapes->finish();
  }

  // The index of the shape a letter or pause names; -1 for "previous" when allowed.
  auto shapeRef = [&](core::TomlTable& t, const toml::node& n, std::string_view key,
                      bool allowPrevious) -> std::optional<int> {
    std::string s;
    if (!doc.read(n, t.label(key), s)) return std::nullopt;
    if (allowPrevious && s == kPrevious) return -1;
    const int index = db.findShape(s);
    if (index < 0) {
      doc.unknownName(n.source(), "shape", s, t.where(), shapeNames);
      return std::nullopt;
    }
    return index;
  };

  if (auto letters = root.table("letters", core::Need::kRequired)) {
    for (const core::TomlEntry& e : letters->entries()) {
      const std::u32string cps = core::decodeLossy(e.name());
      if (cps.size() != 1 || !text::isTurkishLetter(cps[0])) {
        doc.error(e.key->source(),
                  fmt::format("\"{}\" is not a lower-case letter of the Turkish alphabet", e.name()));
        continue;
      }
      if (auto index = shapeRef(*letters, *e.node, e.name(), true)) {
        db.letters_[cps[0]] = LetterEntry{*index, doc.loc(e.key->source())};
      }
    }
    for (char32_t c : text::kTurkishLetters) {
      if (!db.letters_.count(c) && !letters->peek(core::toUtf8(c))) letters->missing(core::toUtf8(c));
    }
    letters->finish();
  }

  if (auto pauses = root.table("pauses", core::Need::kRequired)) {
    for (auto [key, out] : {std::pair{"rest", &db.rest_}, std::pair{"short", &db.shortPause_},
                            std::pair{"long", &db.longPause_}}) {
      if (const toml::node* n = pauses->node(key, core::Need::kRequired)) {
        if (auto index = shapeRef(*pauses, *n, key, false)) *out = *index;
      }
    }
    pauses->finish();
  }

  if (auto timing = root.table("timing", core::Need::kRequired)) readTiming(*timing, db.timing_);
  if (auto speed = root.table("speed")) readSpeed(*speed, db.speed_);

  root.finish();
  if (diagnostics.hasErrors()) throw core::InputError(std::move(diagnostics));
  db.timing_.closureLetters = db.closureLetters();
  return db;
}

int LetterDatabase::findShape(std::string_view name) const {
  for (size_t i = 0; i < shapes_.size(); ++i)
    if (shapes_[i].name == name) return static_cast<int>(i);
  return -1;
}

const LetterEntry* LetterDatabase::letter(char32_t c) const {
  auto it = letters_.find(c);
  return it == letters_.end() ? nullptr : &it->second;
}

std::u32string LetterDatabase::closureLetters() const {
  std::u32string out;  // letters_ is ordered by code point
  for (const auto& [c, e] : letters_) {
    if (e.shape >= 0 && shapes_[static_cast<size_t>(e.shape)].closure) out.push_back(c);
  }
  return out;
}

std::filesystem::path defaultLettersPath() { return core::dataDir() / "letters.toml"; }

}  // namespace faceanim::anim
