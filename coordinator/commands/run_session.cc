#include "coordinator/commands/run_session.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "common/format_seconds.h"
#include "common/security/bundle.h"
#include "coordinator/spec/sweep_sample.h"
#include "coordinator/analysis/failure_list.h"
#include "coordinator/analysis/report.h"

namespace dpw::cli {
namespace {

// Set by SIGINT and SIGTERM during a run (the only state a signal handler may touch).
std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }

}  // namespace

void AddRunFlags(CLI::App* c, RunFlags* f) {
  c->add_flag("--retry-failed", f->retry_failed,
              "give the sweep's failed jobs fresh attempts (their rows are discarded, each "
              "failure stays in the table attempt_failures)");
  c->add_option("--local-workers", f->local_workers,
                "dpw-worker processes to start on this machine, one slot each (0: wait for "
                "workers started elsewhere); default: the number of cores")
      ->check(CLI::Range(0, 1024));
  c->add_flag("--network", f->network,
              "open the sweep to workers on other hosts (Cyclone's default or $CYCLONEDDS_URI "
              "configuration, service 'default'); without it DDS stays on loopback");
  c->add_option("--service", f->service,
                "service instance (DDS partition) workers join; default: 'default' with "
                "--network or --local-workers 0, else private to this run");
  c->add_option("--domain", f->domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  c->add_option("--dds-config", f->dds_config,
                "Cyclone DDS configuration (XML text or file://PATH) for this process and its "
                "local workers");
  auto* iface = c->add_option(
      "--interface", f->interface,
      "bind DDS to this network interface (NAME or ADDR) for this process and its local "
      "workers, multicast discovery unless --peer is given; opens the sweep like --network");
  c->add_option("--peer", f->peers,
                "with --interface: discover by unicast to this host (ADDR or name; repeat for "
                "each host, this one included), multicast off")
      ->allow_extra_args(false)
      ->needs(iface);
  iface->excludes(c->get_option("--dds-config"));
  c->add_option("--heartbeat", f->heartbeat,
                "touch this file about once a second while the sweep runs (for health checks)")
      ->envname("DPW_HEARTBEAT");
  auto* sec = c->add_option("--security", f->security,
                            "DDS Security: the coordinator bundle made by 'dpw-coordinator "
                            "security create' (its service is the default --service); local "
                            "workers use the bundle worker-local beside it (docs/security.md)")
                  ->envname("DPW_SECURITY");
  c->add_flag("--insecure", f->insecure,
              "no DDS Security, also for a local sweep (which otherwise makes throw-away "
              "credentials for itself and its workers): anyone on the DDS domain can read "
              "assignments and results and join as a worker of its own (docs/security.md)")
      ->excludes(sec);
  c->add_option("--prefetch", f->prefetch,
                "jobs queued per worker slot beyond the running one (credit flow control)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  c->add_option("--checkpoint-every", f->checkpoint_every,
                "seconds between checkpoints of a running job, kept in the DB so that an "
                "interrupted job resumes from its last one (0: no checkpoints)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  f->dashboard = c->add_option("--dashboard", f->dashboard_port,
                               "serve the live dashboard on 127.0.0.1:PORT (default 8765; 0: any "
                               "free port) while the sweep runs, and print its URL")
                     ->expected(0, 1)
                     ->check(CLI::Range(0, 65535));
}

Status RunSession::StartDashboard() {
  if (run_.dashboard == nullptr || run_.dashboard->count() == 0) return Status::Ok();
  dashboard::ServerOptions o;
  o.db = db_.db;
  o.keys_of = KeysOf;
  o.port = run_.dashboard_port.empty() ? 8765 : std::stoi(run_.dashboard_port);
  auto s = dashboard::Server::Start(o);
  if (!s.ok()) return s.status();
  dashboard_ = std::move(s).value();
  std::fprintf(stdout, "dashboard: %s\n", dashboard_->url().c_str());
  std::fflush(stdout);
  return Status::Ok();
}

void RunSession::WarnIfInsecure(int domain) {
  if (!warn_insecure_) return;
  warn_insecure_ = false;
  spdlog::warn(
      "DDS Security is off (no --security): anyone who can reach DDS domain {} can read this "
      "sweep's assignments and results and join it as a worker of its own; see "
      "docs/security.md (--insecure silences this)",
      domain);
}

// Sets the DDS Security of `opt` from --security (the coordinator's bundle; local workers
// take worker-local beside it), or, for a local sweep (loopback config, local workers),
// from fresh throw-away material unless --insecure; else warns once that it is open.
Status RunSession::SetUpSecurity(bool user_uri, SweepRunOptions* opt) {
  const RunFlags& a = run_;
  // Only this machine's processes take part: the coordinator's loopback config, its own
  // workers.
  const bool local = !a.network && a.interface.empty() && a.dds_config.empty() && !user_uri &&
                     opt->local_workers > 0;
  std::string worker_bundle;
  if (!a.security.empty()) {
    auto b = security::ReadBundle(a.security);
    if (!b.ok()) return Status::InvalidArgument("--security: " + b.status().message());
    if (b->role != security::Role::kCoordinator)
      return Status::InvalidArgument("--security: " + a.security +
                                     " is a worker's bundle; give the coordinator's");
    if (!a.service.empty() && a.service != b->service)
      return Status::InvalidArgument("--service " + a.service + " conflicts with --security " +
                                     a.security + ", which is for service " + b->service);
    opt->service = b->service;
    opt->dds.partition = dds::PartitionOf(opt->service);
    opt->local_only = false;
    opt->dds.config = dds::ConfigWith(opt->dds.config, security::CycloneSecurityXml(*b));
    if (opt->local_workers > 0) {
      const std::string parent = b->dir.substr(0, b->dir.rfind('/'));
      const std::string local = parent + "/worker-local";
      auto w = security::ReadBundle(local);
      if (!w.ok() || w->role != security::Role::kWorker || w->service != b->service)
        return Status::InvalidArgument("--security: the " + std::to_string(opt->local_workers) +
                                       " local worker(s) need the worker bundle " + local +
                                       " (dpw-coordinator security add-worker " + parent +
                                       " local), or give --local-workers 0");
      worker_bundle = w->dir;
    }
  } else if (!a.insecure && local) {
    const auto t0 = std::chrono::steady_clock::now();
    auto e = security::EphemeralSecurity::Create(opt->service);
    if (!e.ok()) return e.status();
    ephemeral_ = std::move(e).value();
    auto b = security::ReadBundle(ephemeral_->coordinator_bundle());
    if (!b.ok()) return b.status();
    opt->dds.config = dds::ConfigWith(opt->dds.config, security::CycloneSecurityXml(*b));
    worker_bundle = ephemeral_->worker_bundle();
    spdlog::debug(
        "DDS Security: throw-away CA and identities in {} ({:.1f} ms)", ephemeral_->dir(),
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  } else if (!a.insecure) {
    warn_insecure_ = true;  // once the DB is known to be sound (WarnIfInsecure)
  }
  if ((!a.security.empty() || ephemeral_) && opt->dds.domain > 230)
    return Status::InvalidArgument("--domain " + std::to_string(opt->dds.domain) +
                                   ": DDS Security works on domains 0 to 230 only (or give "
                                   "--insecure)");
  opt->worker_security = worker_bundle;
  return Status::Ok();
}

StatusOr<SweepRunOptions> RunSession::Options(const SweepSpec& spec) {
  const RunFlags& a = run_;
  SweepRunOptions opt;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.local_workers = a.local_workers < 0 ? cores : a.local_workers;
  const char* uri_env = std::getenv("CYCLONEDDS_URI");
  const bool user_uri = uri_env != nullptr && *uri_env != '\0';  // empty: unset
  const bool open = a.network || !a.interface.empty() || opt.local_workers == 0;
  opt.service = !a.service.empty() ? a.service
                : open             ? "default"
                                   : "local-" + std::to_string(getpid());
  opt.dds.partition = dds::PartitionOf(opt.service);
  opt.dds.domain = a.domain;
  // The coordinator is a hub of the discovery, its local workers are workers: they find
  // the hubs and the hubs them, never one another (dds::Role).
  if (!a.interface.empty()) {
    auto xml = dds::InterfaceConfig(a.interface, dds::kHubParticipants, a.peers);
    if (!xml.ok()) return xml.status();
    opt.dds.config = *xml;
    opt.worker_dds_config =
        *dds::InterfaceConfig(a.interface, dds::kHubParticipants, a.peers, dds::Role::kWorker);
  } else if (!a.dds_config.empty()) {
    opt.dds.config = opt.worker_dds_config = a.dds_config;
  } else if (!a.network && !user_uri) {
    opt.dds.config = dds::LoopbackConfig(dds::kHubParticipants);
    opt.worker_dds_config = dds::LoopbackConfig(dds::kHubParticipants, dds::Role::kWorker);
  }
  opt.scheduler.max_attempts = spec.max_attempts;
  opt.scheduler.job_timeout_s = spec.job_timeout_s;
  opt.scheduler.queue_per_slot = a.prefetch;
  opt.checkpoint_every_s = a.checkpoint_every;
  opt.scheduler.refill_batch = 2;  // two assignments per packet, the queue never empty
  opt.progress_bar = isatty(STDERR_FILENO) && !db_.quiet;
  opt.quiet = db_.quiet;
  opt.db_path = db_.db;
  opt.heartbeat = a.heartbeat;
  opt.local_only = a.service.empty() && !open;  // the service is "local-PID"
  if (Status s = SetUpSecurity(user_uri, &opt); !s.ok()) return s;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  return opt;
}

// Prints the outcome of a run and returns the exit code. `local_cores` > 0: the jobs ran
// on this machine's cores alone, that many of them at a time at most (their busy share
// is shown).
int RunSession::Report(ResultsReader& store, const SweepSpec& spec, const std::string& sweep,
                       const StatusOr<SweepOutcome>& out, int local_cores) {
  const DbFlags& a = db_;
  if (!out.ok()) {
    std::fprintf(stderr,
                 "error: %s\nerror: resume with: dpw-coordinator resume --db %s --sweep %s\n",
                 out.status().message().c_str(), a.db.c_str(), sweep.c_str());
    return kExitFailedJobs;
  }
  const SweepOutcome& o = *out;
  if (o.interrupted) {
    std::fprintf(stderr,
                 "sweep %s interrupted: %lld of %lld jobs done, the DB is consistent.\n"
                 "resume with: dpw-coordinator resume --db %s --sweep %s\n",
                 sweep.c_str(), static_cast<long long>(o.done), static_cast<long long>(o.total),
                 a.db.c_str(), sweep.c_str());
    return kExitInterrupted;
  }
  {  // the outcome, even with --quiet (which silences the logs and the table)
    std::string busy;
    if (local_cores > 0 && o.wall_seconds > 0 && o.done_this_run > 0) {
      char b[64];
      std::snprintf(b, sizeof b, ", %.0f%% of %d cores",
                    100.0 * o.job_cpu_seconds / (local_cores * o.wall_seconds), local_cores);
      busy = b;
    }
    std::fprintf(stdout,
                 "sweep %s: %lld of %lld jobs done (%lld this run) in %s (%s of job CPU%s); "
                 "results in %s\n",
                 sweep.c_str(), static_cast<long long>(o.done), static_cast<long long>(o.total),
                 static_cast<long long>(o.done_this_run), FormatSeconds(o.wall_seconds).c_str(),
                 FormatSeconds(o.job_cpu_seconds).c_str(), busy.c_str(), a.db.c_str());
  }
  if (!a.quiet) {
    if (Status st = WriteResults(store, sweep, ReportFormat::kTable, 20, stdout); !st.ok())
      spdlog::warn("writing the results table: {}", st.message());
    std::fprintf(stdout,
                 "more: dpw-coordinator results --db %s --sweep %s; curves: dpw-coordinator "
                 "export --db %s --sweep %s\n",
                 a.db.c_str(), sweep.c_str(), a.db.c_str(), sweep.c_str());
  }
  if (o.failed > 0) {
    // The cell's keys in the spec's order.
    const std::vector<std::string> keys = CellKeys(spec);
    std::fputs("error: ", stderr);
    if (Status st = WriteFailures(store, sweep, keys, 20, stderr); !st.ok())
      std::fprintf(stderr, "%lld job(s) failed (%s)\n", static_cast<long long>(o.failed),
                   st.message().c_str());
    std::fprintf(stderr,
                 "rerun them with: dpw-coordinator resume --db %s --sweep %s --retry-failed\n",
                 a.db.c_str(), sweep.c_str());
    return kExitFailedJobs;
  }
  return kExitOk;
}

// Runs the sweep, then reports its outcome from the store while the workers exit and
// the DDS domain is left (both take a while and need no CPU of this process's reporting).
int RunSession::RunAndReport(SweepRunner& runner, ResultsReader& store, const SweepSpec& spec,
                             const std::string& sweep, const SweepRunOptions& options,
                             const SweepExpansion* jobs) {
  const StatusOr<SweepOutcome> out = runner.Run(g_stop, jobs);
  std::thread closer([this, &runner] {
    runner.Close();
    ephemeral_.reset();  // the workers have exited: their credentials can go
  });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int rc = Report(store, spec, sweep, out,
                        options.local_only ? std::min(options.local_workers, cores) : 0);
  closer.join();
  return rc;
}

}  // namespace dpw::cli
