#include "app/commands.h"
#include "core/error.h"

namespace faceanim::app {

void addSheetCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand("sheet", "(not built yet)");
  cmd->callback([&status] {
    status = 3;
    throw core::InternalError("'faceanim sheet' is not built yet");
  });
}

}  // namespace faceanim::app
