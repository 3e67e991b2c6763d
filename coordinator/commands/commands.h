// The dpw-coordinator commands, one file each (docs/design.md §1): sweep, resume,
// status, results, export, plot, compare, dashboard, security, and the lifecycle:
// list, show, delete, note, tag.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "coordinator/commands/cli.h"

namespace dpw {

// Registers every subcommand on `app`. Returns a function that runs the chosen one and
// returns the process exit code.
std::function<int()> AddCoordinatorCommands(CLI::App& app);

// Before parsing: returns -1 when `argv` names one of `app`'s subcommands (or starts with
// an option, e.g. --help); else prints the usage (no command) or the unknown-command
// error with a suggestion and the commands on stderr and returns the exit code (2).
int CheckCommandWord(const CLI::App& app, int argc, char** argv);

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
Command AddListCommand(CLI::App& app);
Command AddShowCommand(CLI::App& app);
Command AddDeleteCommand(CLI::App& app);
Command AddNoteCommand(CLI::App& app);
Command AddTagCommand(CLI::App& app);

}  // namespace cli
}  // namespace dpw
