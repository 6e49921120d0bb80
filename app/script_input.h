#pragma once
// What `check` and `plan` share: reading the input text against the expression database.

#include <filesystem>
#include <iostream>
#include <string>

#include "anim/expressions.h"
#include "core/diagnostics.h"
#include "text/script.h"

namespace faceanim::app {

/// Loads the expression database (the bundled one when `expressionsPath` is empty),
/// reads `input` against its catalogue and prints every diagnostic on stderr. The
/// caller decides what the errors in `diags` mean for its exit code.
inline text::Script loadInputScript(const std::string& input, const std::string& expressionsPath,
                                    core::Diagnostics& diags) {
  const auto db = anim::ExpressionDatabase::load(
      expressionsPath.empty() ? anim::ExpressionDatabase::defaultPath()
                              : std::filesystem::path(expressionsPath));
  text::Script script = text::loadScript(input, db.catalogue(), diags);
  diags.print(std::cerr);
  return script;
}

}  // namespace faceanim::app
