#include "app/commands.h"
#include "core/error.h"

namespace faceanim::app {

void addCheckCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand("check", "(not built yet)");
  cmd->callback([&status] {
    status = 3;
    throw core::InternalError("'faceanim check' is not built yet");
  });
}

}  // namespace faceanim::app
