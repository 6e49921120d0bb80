#include "app/commands.h"
#include "core/error.h"

namespace faceanim::app {

void addSayCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand("say", "(not built yet)");
  cmd->callback([&status] {
    status = 3;
    throw core::InternalError("'faceanim say' is not built yet");
  });
}

}  // namespace faceanim::app
