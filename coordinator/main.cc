// dpw-coordinator: expands sweep specs into jobs, runs them on dpw-worker processes over
// Cyclone DDS, stores every curve in SQLite, and reports on the results.
#include <malloc.h>

#include <cstdio>

#include <CLI/CLI.hpp>

#include "common/version.h"
#include "coordinator/commands/commands.h"

int main(int argc, char** argv) {
  // Keep freed memory in the heap: every curve chunk is a ~100 KB buffer, and glibc's
  // default (trim the heap top past 128 KB) returned it to the kernel after each chunk,
  // so that the next one paid a page fault per 4 KB (~15% of the coordinator's CPU time
  // on one-step-episode ingest).
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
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
