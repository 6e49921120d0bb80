// libFuzzer target: the text parser must never crash, hang, leak or trip a sanitizer on
// any bytes, and what it produces must hold its invariants.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/diagnostics.h"
#include "fuzz_check.h"
#include "text/script.h"
#include "text/turkish.h"

namespace {

const faceanim::text::ExpressionCatalogue& catalogue() {
  static const faceanim::text::ExpressionCatalogue cat = {
      {"SMILE", 5}, {"EYEBROW", 5}, {"HAPPINESS", 5}, {"SADNESS", 5},
      {"ANGER", 5}, {"FEAR", 5},    {"SURPRISE", 5},  {"DISGUST", 3}};
  return cat;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace faceanim;
  using fuzz::check;
  core::Diagnostics diags;
  const text::Script script = text::parseScript(
      "fuzz.txt", std::string(reinterpret_cast<const char*>(data), size), catalogue(), diags);

  // Every message has a text and a location in the file; the first few format (each
  // formatting decodes its whole source line, so formatting all of them would make the
  // fuzzer spend its time in the formatter rather than the parser).
  int formatted = 0;
  for (const core::Diagnostic& d : diags.all()) {
    check(!d.message.empty());
    check(d.loc.file == "fuzz.txt" && d.loc.line >= 0 && d.loc.column >= 0);
    if (formatted++ < 4) check(!core::format(d).empty());
  }
  check(diags.errorCount() <= text::kMaxErrorsPerFile + 2);
  if (diags.hasErrors()) return 0;

  // A valid text has letters, all of them Turkish, all located; expression degrees stay
  // within their range.
  check(script.letterCount() > 0);
  for (const text::Item& it : script.items) {
    check(it.loc.line >= 1 && it.loc.column >= 1);
    if (it.kind == text::ItemKind::kLetter) check(text::isTurkishLetter(it.letter));
    if (it.kind == text::ItemKind::kExpression) {
      check(it.expression.degreeAfter >= 0);
      check(it.expression.degreeAfter <= it.expression.maxDegree);
    }
  }
  return 0;
}
