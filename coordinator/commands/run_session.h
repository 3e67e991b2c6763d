// What `sweep` and `resume` share: the options of a run (workers, DDS, security), turning
// them into SweepRunOptions, running the sweep and reporting its outcome.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/job.h"
#include "common/security/ephemeral.h"
#include "common/status.h"
#include "coordinator/commands/cli.h"
#include "coordinator/dashboard/server.h"
#include "coordinator/service/sweep_runner.h"
#include "coordinator/spec/sweep_spec.h"
#include "coordinator/store/results_reader.h"

namespace dpw::cli {

// The options of a run. Value type.
struct RunFlags {
  int local_workers = -1;  // -1: one per core
  bool network = false;
  std::string service;
  int domain = 0;
  std::string dds_config;
  std::string interface;
  std::vector<std::string> peers;
  int64_t prefetch = 3;
  double checkpoint_every = 30.0;
  std::string heartbeat;
  std::string security;  // the coordinator's bundle
  bool insecure = false;
  bool retry_failed = false;  // give the sweep's failed jobs fresh attempts first
  CLI::Option* dashboard = nullptr;  // --dashboard [PORT]: given when count() > 0
  std::string dashboard_port;        // its value ("" when given without one)
};

// Adds the run options to `c`, bound to `*f`.
void AddRunFlags(CLI::App* c, RunFlags* f);

// One run of a sweep from the command line: its options, its throw-away security
// material (deleted when the session ends) and its outcome. Not copyable.
class RunSession {
 public:
  RunSession(const DbFlags& db, const RunFlags& run) : db_(db), run_(run) {}
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  // Returns how to run a sweep of `spec` under these options (security set up, SIGINT
  // and SIGTERM caught); InvalidArgument naming the option that cannot work.
  StatusOr<SweepRunOptions> Options(const SweepSpec& spec);
  // Warns once, when the sweep is about to join DDS `domain`, that it runs without DDS
  // Security (an open sweep without --security or --insecure).
  void WarnIfInsecure(int domain);
  // With --dashboard, serves the DB's dashboard on loopback until the session ends and
  // prints its URL once; IoError when it cannot listen.
  Status StartDashboard();
  // Runs `runner` until done or interrupted, then prints the outcome from `store` while
  // the workers exit (the failures' cells keyed in the order of `spec`, the sweep's spec
  // as parsed by the command); returns the exit code.
  int RunAndReport(SweepRunner& runner, ResultsReader& store, const SweepSpec& spec,
                   const std::string& sweep, const SweepRunOptions& options,
                   const SweepExpansion* jobs);

 private:
  Status SetUpSecurity(bool user_uri, SweepRunOptions* opt);
  int Report(ResultsReader& store, const SweepSpec& spec, const std::string& sweep,
             const StatusOr<SweepOutcome>& out, int local_cores);

  const DbFlags& db_;
  const RunFlags& run_;
  std::unique_ptr<security::EphemeralSecurity> ephemeral_;
  std::unique_ptr<dashboard::Server> dashboard_;
  bool warn_insecure_ = false;
};

}  // namespace dpw::cli
