// Runs a sweep to completion: the coordinator's event loop over the scheduler, the
// store, the DDS edge, local workers and the progress display.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "coordinator/scheduler.h"
#include "coordinator/store/results_store.h"
#include "idl/protocol.h"

namespace dpw {

// How to run. Value type.
struct SweepRunOptions {
  int local_workers = 0;        // dpw-worker children to start (one slot each)
  dds::Options dds;             // domain, partition, config for this process
  std::string worker_dds_config;  // CYCLONEDDS_URI for the children (empty: inherit)
  std::string service;          // the service instance (children join it)
  SchedulerOptions scheduler;
  bool progress_bar = false;    // draw a live bar (stderr is a terminal)
  bool quiet = false;
  std::string db_path;          // for messages
};

// The outcome of a run.
struct SweepOutcome {
  int64_t done = 0, failed = 0, total = 0;
  int64_t done_this_run = 0;
  bool interrupted = false;
  double wall_seconds = 0;
};

// Runs every unfinished job of sweep `sweep` (already in `store`) until all are done or
// failed, or `stop` becomes true (then it stops assigning, flushes the store and returns
// with interrupted set). Errors of the store or DDS end the run with that status.
StatusOr<SweepOutcome> RunSweep(ResultsStore& store, const std::string& sweep,
                                const SweepRunOptions& options, const std::atomic<bool>& stop);

}  // namespace dpw
