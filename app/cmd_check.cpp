// faceanim check: parse and validate an input text, print every diagnostic.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "anim/expressions.h"
#include "app/commands.h"
#include "app/script_input.h"
#include "core/error.h"
#include "text/script.h"
#include "text/source.h"

namespace faceanim::app {
namespace {

struct CheckOptions {
  std::string input;
  std::string expressions;
};

void runCheck(const CheckOptions& o, int& status) {
  core::Diagnostics diags;
  const text::Script script = loadInputScript(o.input, o.expressions, diags);
  if (diags.hasErrors()) {
    std::cerr << fmt::format("{}: {} error{}, {} warning{}\n", o.input, diags.errorCount(),
                             diags.errorCount() == 1 ? "" : "s", diags.warningCount(),
                             diags.warningCount() == 1 ? "" : "s");
    status = static_cast<int>(core::ExitCode::kInvalidInput);
    return;
  }
  int pauses = 0;
  int tags = 0;
  for (const text::Item& it : script.items) {
    pauses += it.kind == text::ItemKind::kPause ? 1 : 0;
    tags += it.kind == text::ItemKind::kExpression ? 1 : 0;
  }
  std::cout << fmt::format("{}: ok: {} letters, {} pauses, {} expression changes, {} warning{}\n",
                           o.input, script.letterCount(), pauses, tags, diags.warningCount(),
                           diags.warningCount() == 1 ? "" : "s");
  status = static_cast<int>(core::ExitCode::kOk);
}

}  // namespace

void addCheckCommand(CLI::App& app, int& status) {
  auto opts = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Parse and validate an input text: its UTF-8, letters, punctuation and expression tags.");
  cmd->add_option("INPUT", opts->input, "the text file to check")->required();
  cmd->add_option("--expressions", opts->expressions,
                  "expression database (default: data/expressions.toml in the data folder)");
  // main() sets the exit-code table as the footer string; this text comes before it.
  cmd->footer([] {
    return std::string(
      "Parse and validate an input text (UTF-8, at most 1 MiB) against the expression\n"
      "database, and print every problem as 'file:line:column: error: ...' with the line\n"
      "and a caret, all of them at once, like a compiler. Warnings (foreign letters,\n"
      "symbols that are not spoken, \\e of an expression that is not active, a raise past\n"
      "an expression's maximum) do not fail the check.\n"
      "Tags: \\b{NAME level} begins NAME or raises it by level; \\e{NAME level} lowers it;\n"
      "\\e{NAME -1} removes it." "\n\n"
      "Prints the diagnostics on stderr and a one-line summary on stdout when the text is\n"
      "valid. Exits 0 when there are no errors (warnings alone are fine), 1 when there\n"
      "are errors, 2 when the file cannot be read.");
  });
  cmd->callback([opts, &status] { runCheck(*opts, status); });
}

}  // namespace faceanim::app
