// `dpw-worker` without a subcommand: join the service and serve jobs until stopped.
#pragma once

#include <CLI/CLI.hpp>

namespace dpw {

// Adds the serving options to the top-level `app`.
void AddServeOptions(CLI::App& app);

// Serves until SIGTERM/SIGINT or a shutdown message. Returns the exit code.
int ServeMain();

}  // namespace dpw
