// dpw-worker: serves DPW Q-learning jobs over DDS; `run-one` runs a single job locally;
// `render` draws a room3d test episode.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "common/did_you_mean.h"
#include "common/version.h"
#include "worker/commands/render_command.h"
#include "worker/commands/run_one_command.h"
#include "worker/commands/serve_command.h"

int main(int argc, char** argv) {
  CLI::App app{
      "dpw-worker: runs DPW Q-learning jobs (Sokolovska, Teytaud, Milone).\n"
      "Without a subcommand: joins the service over Cyclone DDS and serves jobs until\n"
      "SIGTERM/SIGINT (running jobs are reported interrupted and reassigned)."};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string(dpw::kDpwVersion));
  dpw::AddServeOptions(app);
  CLI::App* run_one = dpw::AddRunOneCommand(app);
  CLI::App* render = dpw::AddRenderCommand(app);
  // Serving takes options only: a first word that is not a command is a misspelt one.
  std::vector<std::pair<std::string, std::string>> commands;
  bool known = false;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands.emplace_back(c->get_name(), c->get_description());
    known |= argc > 1 && c->get_name() == argv[1];
  }
  if (argc > 1 && argv[1][0] != '-' && argv[1][0] != '\0' && !known) {
    std::fprintf(stderr, "%s", dpw::UnknownCommandMessage("dpw-worker", argv[1], commands).c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (run_one->parsed()) return dpw::RunOneMain();
  if (render->parsed()) return dpw::RenderMain();
  return dpw::ServeMain();
}
