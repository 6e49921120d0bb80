// libFuzzer target: the letter database reader (anim::LetterDatabase::parse, the format
// in data/letters.toml's header) against the paper's rig, on any bytes. It either gives
// a database whose shapes and letters hold together or throws one located
// core::InputError; anything else is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "anim/letters.h"
#include "core/error.h"
#include "fuzz_check.h"
#include "text/turkish.h"

namespace {

const faceanim::anim::RigLimits& rig() {
  static const faceanim::anim::RigLimits limits = faceanim::anim::standardRig();
  return limits;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace faceanim;
  using fuzz::check;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const anim::LetterDatabase db = anim::LetterDatabase::parse(text, "fuzz.toml", rig());
    const auto shapeCount = static_cast<int>(db.shapes().size());
    for (const anim::MouthShape& s : db.shapes()) {
      check(!s.name.empty());
      check(db.findShape(s.name) >= 0);
      check(s.contractions.size() == rig().muscles.size() && s.held.size() == rig().muscles.size());
      for (std::size_t m = 0; m < s.contractions.size(); ++m) {
        check(s.contractions[m] >= rig().muscles[m].minValue &&
              s.contractions[m] <= rig().muscles[m].maxValue);
      }
      check(std::isfinite(s.jawDeg) && s.jawDeg <= rig().maxJawDeg);
      check(s.coarticulation >= 0.0f && s.coarticulation <= 1.0f);
    }
    for (const auto& [c, entry] : db.letters()) {
      check(text::isTurkishLetter(c));
      check(entry.shape >= -1 && entry.shape < shapeCount);
      check(db.letter(c) == &entry);
    }
    for (const int shape : {db.restShape(), db.shortPauseShape(), db.longPauseShape()}) {
      check(shape >= 0 && shape < shapeCount);
    }
    for (const char32_t c : db.closureLetters()) check(db.letter(c) != nullptr);
  } catch (const core::InputError& e) {
    fuzz::checkInputError(e, {"fuzz.toml"});
  }
  return 0;
}
