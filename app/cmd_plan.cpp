#include "app/commands.h"
#include "core/error.h"

namespace faceanim::app {

void addPlanCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand("plan", "(not built yet)");
  cmd->callback([&status] {
    status = 3;
    throw core::InternalError("'faceanim plan' is not built yet");
  });
}

}  // namespace faceanim::app
