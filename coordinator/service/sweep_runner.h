// Runs a sweep to completion: the coordinator's event loop over the scheduler, the
// store, the DDS edge, local workers and the progress display.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>

#include "coordinator/service/scheduler.h"
#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/store/results_writer.h"
#include "idl/dds_config.h"

namespace dpw {

// How to run. Value type.
struct SweepRunOptions {
  int local_workers = 0;          // dpw-worker children to start (one slot each)
  dds::Options dds;               // domain, partition, config for this process
  std::string worker_dds_config;  // CYCLONEDDS_URI for the children (empty: inherit)
  std::string worker_security;    // the children's DDS Security bundle (empty: none)
  std::string service;            // the service instance (children join it)
  SchedulerOptions scheduler;
  bool progress_bar = false;  // draw a live bar (stderr is a terminal)
  bool quiet = false;
  std::string db_path;               // for messages
  std::string heartbeat;             // a file touched about once a second while running
  bool local_only = false;           // a private service: only the local workers serve it
  double checkpoint_every_s = 30.0;  // running jobs checkpoint this often (0: never)
  // With an expansion: its jobs that are not members of the sweep yet are recorded by
  // the run, in order and in batches while it assigns (a new sweep starts at once).
  bool record_jobs = false;
};

// The outcome of a run.
struct SweepOutcome {
  int64_t done = 0, failed = 0, total = 0;
  int64_t done_this_run = 0;
  bool interrupted = false;
  double wall_seconds = 0;
  double job_cpu_seconds = 0;  // the CPU time of the jobs done this run, as reported
};

// Runs one sweep's unfinished jobs: the event loop. Not thread-safe; not copyable.
class SweepRunner {
 public:
  // Prepares to run sweep `sweep` of `store` with `options`.
  SweepRunner(ResultsWriter& store, const std::string& sweep, const SweepRunOptions& options);
  ~SweepRunner();
  SweepRunner(const SweepRunner&) = delete;
  SweepRunner& operator=(const SweepRunner&) = delete;

  // Joins the DDS domain and starts the local workers, so that they are discovered
  // while the caller still prepares the jobs. Optional: Run starts them if needed.
  Status Start();
  // Runs every unfinished job of the sweep (already in the store) until all are done or
  // failed, or `stop` becomes true (then it stops assigning, flushes the store and
  // returns with interrupted set). `jobs`, when given, is the expansion of the sweep's
  // spec: each job is computed from it when it is sent (a member of the sweep that is
  // not in it is rebuilt from the store), and with options.record_jobs the members are a
  // prefix of it that the run completes; without it every job is rebuilt from the store.
  // Errors of the store or DDS end the run with that status.
  StatusOr<SweepOutcome> Run(const std::atomic<bool>& stop, const SweepExpansion* jobs = nullptr);
  // Waits for the local workers to exit (they were told to at the end of Run; SIGTERM
  // after a grace period) and leaves the DDS domain. Touches neither the store nor the
  // caller's state, so a caller may report from the store on another thread meanwhile.
  // Idempotent; the destructor calls it.
  void Close();

 private:
  class Loop;
  std::unique_ptr<Loop> loop_;
};

}  // namespace dpw
