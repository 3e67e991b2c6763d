// The dpw-coordinator commands, one file each (DESIGN: docs/design.md §1): sweep, resume,
// status, results, export, plot, compare, dashboard, security.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "coordinator/commands/cli.h"

namespace dpw {

// Registers every subcommand on `app`. Returns a function that runs the chosen one and
// returns the process exit code.
std::function<int()> AddCoordinatorCommands(CLI::App& app);

namespace cli {

// Each registers its subcommand on `app` and returns it with what runs it.
Command AddSweepCommand(CLI::App& app);
Command AddResumeCommand(CLI::App& app);
Command AddStatusCommand(CLI::App& app);
Command AddResultsCommand(CLI::App& app);
Command AddExportCommand(CLI::App& app);
Command AddPlotCommand(CLI::App& app);
Command AddCompareCommand(CLI::App& app);
Command AddDashboardCommand(CLI::App& app);

}  // namespace cli
}  // namespace dpw
