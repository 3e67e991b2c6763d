// `dpw-worker render`: train one room3d job (or none), then run one greedy test episode
// and write it as a video and a PNG film strip (the robot's view beside a top-down map).
#pragma once

#include <CLI/CLI.hpp>

namespace dpw {

// Registers the render subcommand on `app`; when it is chosen, RenderMain runs it.
// Returns the subcommand.
CLI::App* AddRenderCommand(CLI::App& app);

// Runs the parsed render subcommand. Returns the process exit code (0; 1 when a file
// cannot be written; 2 with a one-line "error: …" on stderr for bad input).
int RenderMain();

}  // namespace dpw
