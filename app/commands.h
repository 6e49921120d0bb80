#pragma once

#include <CLI/CLI.hpp>

namespace faceanim::app {

/// Each command adds its subcommand to `app`. When the subcommand runs, its callback
/// does the work and stores the process exit code in `status`; errors are thrown as
/// core::Error and turned into messages and exit codes by main().
void addCheckCommand(CLI::App& app, int& status);
void addPlanCommand(CLI::App& app, int& status);
void addSayCommand(CLI::App& app, int& status);
void addPoseCommand(CLI::App& app, int& status);
void addSheetCommand(CLI::App& app, int& status);
void addInfoCommand(CLI::App& app, int& status);

}  // namespace faceanim::app
