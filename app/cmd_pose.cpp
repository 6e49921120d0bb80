#include "app/commands.h"
#include "core/error.h"

namespace faceanim::app {

void addPoseCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand("pose", "(not built yet)");
  cmd->callback([&status] {
    status = 3;
    throw core::InternalError("'faceanim pose' is not built yet");
  });
}

}  // namespace faceanim::app
