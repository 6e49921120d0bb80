#include "app/commands.h"
#include "core/error.h"

namespace faceanim::app {

void addInfoCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand("info", "(not built yet)");
  cmd->callback([&status] {
    status = 3;
    throw core::InternalError("'faceanim info' is not built yet");
  });
}

}  // namespace faceanim::app
