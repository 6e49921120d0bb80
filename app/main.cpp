// faceanim: the command-line front end. Options become library calls; errors become
// one message on stderr and a documented exit code (core::ExitCode).

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "core/suggest.h"

namespace {

constexpr const char* kExitCodes =
    "Exit codes:\n"
    "  0    success\n"
    "  1    invalid input, data file or command-line usage\n"
    "  2    a file that cannot be read or written\n"
    "  3    internal error (a bug: please report it)\n"
    "  130  interrupted (Ctrl-C or SIGTERM); only complete frames are left behind\n";

/// "faceanim" and the commands the command line reached ("faceanim say"): the program
/// name in a usage error.
std::string commandPath(const CLI::App& app) {
  std::string who = "faceanim";
  for (const CLI::App* sub : app.get_subcommands()) who += " " + sub->get_name();
  return who;
}

/// What went wrong on the command line, in faceanim's words where CLI11's would puzzle:
/// an unknown command is named with the commands there are.
std::string usageProblem(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    return fmt::format("unknown command \"{}\"{}; the commands are {}", argv[1],
                       faceanim::core::didYouMean(argv[1], names), fmt::join(names, ", "));
  }
  if (app.get_subcommands().empty() && e.get_name() == "RequiredError") {
    return "a command is required: say, check, plan, pose, sheet or info";
  }
  const std::string what = e.what();
  // CLI11's messages are matched by hand: std::regex trips GCC 12's
  // -Wmaybe-uninitialized under the sanitizer build.
  const std::size_t colon = what.find(": ");
  const std::string option = what.starts_with("-") && colon != std::string::npos
                                 ? what.substr(0, colon)
                                 : std::string();
  const std::string rest = colon != std::string::npos ? what.substr(colon + 2) : std::string();
  // "--output: 1 required TEXT missing"
  if (!option.empty() && rest.find(" required ") != std::string::npos &&
      rest.ends_with(" missing")) {
    return fmt::format("{} needs a value", option);
  }
  // "--format: tiff not in {png,exr}"
  if (const std::size_t in = rest.rfind(" not in {");
      !option.empty() && in != std::string::npos && rest.ends_with("}")) {
    std::string choices = rest.substr(in + 9, rest.size() - in - 10);
    for (std::size_t at = 0; (at = choices.find(',', at)) != std::string::npos; at += 2)
      choices.replace(at, 1, ", ");
    return fmt::format("{} must be one of {}, not \"{}\"", option, choices, rest.substr(0, in));
  }
  // "The following argument was not expected: --bogus" (or "arguments were")
  if (what.starts_with("The following argument") && what.find(" not expected: ") != std::string::npos) {
    // CLI11 lists them space-separated, not in command-line order: an unknown option
    // explains the rest (its value was taken for an argument), so it is named first.
    std::vector<std::string> extras;
    std::istringstream words(what.substr(what.find(" not expected: ") + 15));
    for (std::string w; words >> w;) extras.push_back(w);
    const auto dashed = std::find_if(extras.begin(), extras.end(),
                                     [](const std::string& w) { return w.starts_with("-"); });
    const std::string first = dashed != extras.end() ? *dashed : extras.empty() ? "" : extras[0];
    if (first.starts_with("-")) {
      std::vector<std::string> names;
      const CLI::App* cmd = app.get_subcommands().empty() ? &app : app.get_subcommands().back();
      for (const CLI::Option* o : cmd->get_options()) {
        for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
      }
      return fmt::format("unknown option {}{}", first, faceanim::core::didYouMean(first, names));
    }
    return fmt::format("unexpected argument \"{}\"", first);
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  using faceanim::core::ExitCode;
  CLI::App app{"faceanim: makes a synthetic face speak Turkish text, ray-traced with Embree."};
  app.set_version_flag("--version", fmt::format("faceanim {}", FACEANIM_VERSION));
  app.footer(kExitCodes);
  app.require_subcommand(1);
  app.fallthrough(false);

  int status = 0;
  faceanim::app::addSayCommand(app, status);
  faceanim::app::addCheckCommand(app, status);
  faceanim::app::addPlanCommand(app, status);
  faceanim::app::addPoseCommand(app, status);
  faceanim::app::addSheetCommand(app, status);
  faceanim::app::addInfoCommand(app, status);
  for (CLI::App* sub : app.get_subcommands({})) sub->footer(kExitCodes);

  try {
    app.parse(argc, argv);
    return status;
  } catch (const CLI::ParseError& e) {
    // --help and --version end parsing "successfully"; anything else is a usage error,
    // one line in faceanim's form and a pointer to the help.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    const std::string who = commandPath(app);
    std::cerr << who << ": error: " << usageProblem(app, e, argc, argv) << "\nRun '" << who
              << " --help' for the options.\n";
    return static_cast<int>(ExitCode::kInvalidInput);
  } catch (const faceanim::core::InputError& e) {
    if (!e.diagnostics().all().empty()) {
      e.diagnostics().print(std::cerr);
    } else {
      std::cerr << e.what() << '\n';
    }
    return static_cast<int>(e.exitCode());
  } catch (const faceanim::core::Error& e) {
    std::cerr << "faceanim: error: " << e.what() << '\n';
    return static_cast<int>(e.exitCode());
  } catch (const std::exception& e) {
    std::cerr << "faceanim: internal error: " << e.what() << '\n';
    return static_cast<int>(ExitCode::kInternal);
  }
}
