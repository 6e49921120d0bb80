// faceanim: the command-line front end. Options become library calls; errors become
// one message on stderr and a documented exit code (core::ExitCode).

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/commands.h"
#include "core/error.h"

namespace {

constexpr const char* kExitCodes =
    "Exit codes:\n"
    "  0    success\n"
    "  1    invalid input, data file or command-line usage\n"
    "  2    a file that cannot be read or written\n"
    "  3    internal error (a bug: please report it)\n"
    "  130  interrupted (Ctrl-C or SIGTERM); only complete frames are left behind\n";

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
    // --help and --version end parsing "successfully"; anything else is a usage error.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::kInvalidInput);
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
