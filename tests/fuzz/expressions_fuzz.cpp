// libFuzzer target: the expression database reader (anim::ExpressionDatabase::parse, the
// format in data/expressions.toml) on any bytes. Bad input gives located errors in the
// diagnostics and no exception; a valid database answers every question about its
// expressions with finite values in range. Anything else is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "core/diagnostics.h"
#include "fuzz_check.h"

namespace {

const std::vector<std::string>& muscleNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const faceanim::anim::MuscleLimit& m : faceanim::anim::standardRig().muscles)
      out.push_back(m.name);
    return out;
  }();
  return names;
}

void checkDiagnostics(const faceanim::core::Diagnostics& diags) {
  int formatted = 0;
  for (const faceanim::core::Diagnostic& d : diags.all()) {
    faceanim::fuzz::check(!d.message.empty());
    faceanim::fuzz::check(d.loc.file == "fuzz.toml");
    if (formatted++ < 4) faceanim::fuzz::check(!faceanim::core::format(d).empty());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace faceanim;
  using fuzz::check;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  core::Diagnostics diags;
  const anim::ExpressionDatabase db = anim::ExpressionDatabase::parse(text, "fuzz.toml", diags);
  checkDiagnostics(diags);
  if (diags.hasErrors()) return 0;

  for (const anim::Expression& e : db.expressions()) {
    check(!e.name.empty() && e.degrees >= 1);
    check(db.find(e.name) == &e);
    for (const double degree :
         {0.0, 0.5, 1.0, 0.5 * (1.0 + e.degrees), double(e.degrees), e.degrees + 1.0}) {
      for (const auto& [muscle, c] : e.musclesAt(degree))
        check(!muscle.empty() && std::isfinite(c));
      check(std::isfinite(e.jawDegAt(degree)) && std::isfinite(e.upperLidAt(degree)));
    }
  }
  const text::ExpressionCatalogue cat = db.catalogue();
  check(cat.size() == db.expressions().size());
  core::Diagnostics muscles;
  db.validateMuscles(muscleNames(), muscles);
  checkDiagnostics(muscles);
  return 0;
}
