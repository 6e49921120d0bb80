// Shared by the libFuzzer targets: the invariants every reader of user files must keep.
#pragma once

#include <cstdlib>
#include <initializer_list>
#include <string_view>

#include "core/diagnostics.h"
#include "core/error.h"

namespace faceanim::fuzz {

/// Aborts (a finding for libFuzzer) when an invariant does not hold.
inline void check(bool ok) {
  if (!ok) std::abort();
}

/// Whether `message` starts with "NAME:" for one of `sources`: a message that names the
/// file it is about.
inline bool namesASource(std::string_view message,
                         std::initializer_list<std::string_view> sources) {
  for (std::string_view s : sources) {
    if (message.size() > s.size() && message.substr(0, s.size()) == s && message[s.size()] == ':') {
      return true;
    }
  }
  return false;
}

/// What bad input may do: one core::InputError whose message reads
/// "file:line:column: error: ..." about one of `sources`, and whose diagnostics (when it
/// carries any) each have a message, a location in one of `sources` and a formatting.
/// Only the first few diagnostics are formatted: formatting echoes the source line, and
/// doing it for all of them would make the fuzzer measure the formatter.
inline void checkInputError(const core::InputError& e,
                            std::initializer_list<std::string_view> sources) {
  const std::string_view what = e.what();
  check(namesASource(what, sources));
  check(what.find(": error: ") != std::string_view::npos);
  int formatted = 0;
  for (const core::Diagnostic& d : e.diagnostics().all()) {
    check(!d.message.empty());
    check(namesASource(d.loc.str() + ":", sources));
    check(d.loc.line >= 0 && d.loc.column >= 0);
    if (formatted++ < 4) check(!core::format(d).empty());
  }
  check(e.diagnostics().all().empty() || e.diagnostics().hasErrors());
}

}  // namespace faceanim::fuzz
