// `dpw-worker run-one`: one job in this process, no DDS; its curve to stdout.
#pragma once

#include <CLI/CLI.hpp>

namespace dpw {

// Registers the run-one subcommand on `app`; when it is chosen, RunOneMain runs it.
// Returns the subcommand.
CLI::App* AddRunOneCommand(CLI::App& app);

// Runs the parsed run-one subcommand: prints the curve (CSV or JSON) on stdout and a
// one-line summary on stderr. Returns the process exit code (0, or 2 with a one-line
// "error: …" on stderr for bad input).
int RunOneMain();

}  // namespace dpw
