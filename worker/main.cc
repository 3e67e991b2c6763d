// dpw-worker: serves DPW Q-learning jobs over DDS; `run-one` runs a single job locally;
// `render` draws a room3d test episode.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "common/version.h"
#include "worker/render_command.h"
#include "worker/run_one_command.h"
#include "worker/serve_command.h"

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
