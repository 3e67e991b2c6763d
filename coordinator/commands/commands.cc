#include "coordinator/commands/commands.h"

#include <vector>

#include "coordinator/commands/security_command.h"

namespace dpw {

std::function<int()> AddCoordinatorCommands(CLI::App& app) {
  std::vector<cli::Command> all = {
      cli::AddSweepCommand(app),   cli::AddResumeCommand(app), cli::AddStatusCommand(app),
      cli::AddResultsCommand(app), cli::AddExportCommand(app), cli::AddPlotCommand(app),
      cli::AddCompareCommand(app),  cli::AddDashboardCommand(app),
  };
  cli::Command security;
  security.app = AddSecurityCommand(app, &security.run);
  all.push_back(security);
  return [all]() -> int {
    for (const auto& c : all)
      if (c.app->parsed()) return c.run();
    return cli::kExitBadInput;
  };
}

}  // namespace dpw
