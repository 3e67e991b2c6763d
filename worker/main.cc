// dpw-worker: serves DPW Q-learning jobs; `run-one` runs a single job locally.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "worker/run_one_command.h"

int main(int argc, char** argv) {
  CLI::App app{"dpw-worker: runs DPW Q-learning jobs (paper: Sokolovska, Teytaud, Milone)"};
  app.require_subcommand(1);
  CLI::App* run_one = dpw::AddRunOneCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (run_one->parsed()) return dpw::RunOneMain();
  return 2;
}
