// The dpw-coordinator commands (DESIGN §1): sweep, resume, status, results, export,
// plot, compare.
#pragma once

#include <CLI/CLI.hpp>

namespace dpw {

// Registers every subcommand on `app`. Returns a function that runs the chosen one and
// returns the process exit code.
std::function<int()> AddCoordinatorCommands(CLI::App& app);

}  // namespace dpw
