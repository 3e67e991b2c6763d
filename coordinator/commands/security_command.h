// `dpw-coordinator security create|add-worker`: makes the DDS Security material of a
// multi-host sweep (docs/security.md).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace dpw {

// Registers the `security` subcommand and its own subcommands on `app`; returns it.
// `*run` is set to the function that runs the chosen one and returns the exit code.
CLI::App* AddSecurityCommand(CLI::App& app, std::function<int()>* run);

}  // namespace dpw
