// dpw-coordinator: expands sweep specs into jobs, runs them on dpw-worker processes over
// Cyclone DDS, stores every curve in SQLite, and reports on the results.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "common/version.h"
#include "coordinator/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"dpw-coordinator: parameter sweeps of DPW Q-learning over Cyclone DDS workers"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(dpw::kDpwVersion));
  auto run = dpw::AddCoordinatorCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return run();
}
