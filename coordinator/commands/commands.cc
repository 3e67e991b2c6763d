#include "coordinator/commands/commands.h"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "common/did_you_mean.h"
#include "coordinator/commands/security_command.h"

namespace dpw {

std::function<int()> AddCoordinatorCommands(CLI::App& app) {
  std::vector<cli::Command> all = {
      cli::AddSweepCommand(app),   cli::AddResumeCommand(app), cli::AddStatusCommand(app),
      cli::AddResultsCommand(app), cli::AddExportCommand(app), cli::AddPlotCommand(app),
      cli::AddCompareCommand(app), cli::AddListCommand(app),   cli::AddShowCommand(app),
      cli::AddDeleteCommand(app),  cli::AddNoteCommand(app),   cli::AddTagCommand(app),
      cli::AddDashboardCommand(app),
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

int CheckCommandWord(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "%s", app.help().c_str());
    return cli::kExitBadInput;
  }
  const std::string word = argv[1];
  if (word.empty() || word[0] == '-') return -1;
  std::vector<std::pair<std::string, std::string>> commands;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (c->get_name() == word) return -1;
    commands.emplace_back(c->get_name(), c->get_description());
  }
  std::fprintf(stderr, "%s", UnknownCommandMessage(app.get_name(), word, commands).c_str());
  return cli::kExitBadInput;
}

}  // namespace dpw
