#include "coordinator/commands.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <unordered_map>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/job_id.h"
#include "common/logging.h"
#include "common/security/bundle.h"
#include "common/security/ephemeral.h"
#include "common/sweep_spec.h"
#include "coordinator/analysis/compare.h"
#include "coordinator/analysis/plot.h"
#include "coordinator/analysis/report.h"
#include "coordinator/security_command.h"
#include "coordinator/store/results_store.h"
#include "coordinator/sweep_runner.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

// Exit codes.
constexpr int kExitOk = 0;
constexpr int kExitFailedJobs = 1;  // the sweep ended with failed jobs (or a runtime error)
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }

struct Args {
  // shared
  std::string db = "results.db";
  std::string sweep;
  bool quiet = false, verbose = false;
  // sweep / resume
  std::string spec_path;
  int local_workers = -1;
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
  // results / export
  std::string format;
  int64_t window = 20;
  std::string out;
  // plot / compare
  std::string metric = "train";
  int64_t at_episode = -1;
  int64_t last = -1;  // -1: the default (20 episodes for train, 1 evaluation for test)
  bool trend = false;
  int64_t trend_window = -1;  // -1: the default (20 episodes for train, 5 evaluations for test)
};

Args& A() {
  static Args a;
  return a;
}

// The throw-away security material of a local sweep; deleted when the run ends.
std::unique_ptr<security::EphemeralSecurity> g_ephemeral;

int Fail(const std::string& msg, int code = kExitBadInput) {
  std::fprintf(stderr, "error: %s\n", msg.c_str());
  return code;
}

// Adds --db, --sweep (unless `sweep` is kNone) and the logging flags.
enum class SweepOption { kNone, kOptional, kRequired };
void AddDbOption(CLI::App* c, SweepOption sweep) {
  c->add_option("--db", A().db, "results DB file")->capture_default_str();
  if (sweep != SweepOption::kNone) {
    const bool required = sweep == SweepOption::kRequired;
    auto* o =
        c->add_option("--sweep", A().sweep,
                      required ? "sweep name" : "sweep name (default: the newest sweep in the DB)");
    if (required) o->required();
    o->check(CLI::Validator([](std::string& v) { return SweepNameProblem(v); }, "NAME"));
  }
  c->add_flag("--quiet,-q", A().quiet, "only warnings and errors");
  c->add_flag("--verbose,-v", A().verbose, "debug messages");
}

void AddRunOptions(CLI::App* c) {
  c->add_option("--local-workers", A().local_workers,
                "dpw-worker processes to start on this machine, one slot each (0: wait for "
                "workers started elsewhere); default: the number of cores")
      ->check(CLI::Range(0, 1024));
  c->add_flag("--network", A().network,
              "open the sweep to workers on other hosts (Cyclone's default or $CYCLONEDDS_URI "
              "configuration, service 'default'); without it DDS stays on loopback");
  c->add_option("--service", A().service,
                "service instance (DDS partition) workers join; default: 'default' with "
                "--network or --local-workers 0, else private to this run");
  c->add_option("--domain", A().domain, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  c->add_option("--dds-config", A().dds_config,
                "Cyclone DDS configuration (XML text or file://PATH) for this process and its "
                "local workers");
  auto* iface = c->add_option(
      "--interface", A().interface,
      "bind DDS to this network interface (NAME or ADDR) for this process and its local "
      "workers, multicast discovery unless --peer is given; opens the sweep like --network");
  c->add_option("--peer", A().peers,
                "with --interface: discover by unicast to this host (ADDR or name; repeat for "
                "each host, this one included), multicast off")
      ->allow_extra_args(false)
      ->needs(iface);
  iface->excludes(c->get_option("--dds-config"));
  c->add_option("--heartbeat", A().heartbeat,
                "touch this file about once a second while the sweep runs (for health checks)")
      ->envname("DPW_HEARTBEAT");
  auto* sec = c->add_option("--security", A().security,
                            "DDS Security: the coordinator bundle made by 'dpw-coordinator "
                            "security create' (its service is the default --service); local "
                            "workers use the bundle worker-local beside it (docs/security.md)")
                  ->envname("DPW_SECURITY");
  c->add_flag("--insecure", A().insecure,
              "no DDS Security, also for a local sweep (which otherwise makes throw-away "
              "credentials for itself and its workers): anyone on the DDS domain can read "
              "assignments and results and join as a worker of its own (docs/security.md)")
      ->excludes(sec);
  c->add_option("--prefetch", A().prefetch,
                "jobs queued per worker slot beyond the running one (credit flow control)")
      ->capture_default_str()->check(CLI::Range(0, 64));
  c->add_option("--checkpoint-every", A().checkpoint_every,
                "seconds between checkpoints of a running job, kept in the DB so that an "
                "interrupted job resumes from its last one (0: no checkpoints)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e6));
}

// Opens the store and resolves the sweep name (the only or newest when not given).
StatusOr<std::unique_ptr<ResultsStore>> OpenForSweep(ResultsStore::Mode mode, std::string* sweep) {
  auto store = ResultsStore::Open(A().db, mode);
  if (!store.ok()) return store.status();
  if (sweep->empty()) {
    auto all = (*store)->ListSweeps();
    if (!all.ok()) return all.status();
    if (all->empty()) return Status::NotFound(A().db + ": no sweeps in this DB");
    *sweep = all->back().name;
  } else {
    auto s = (*store)->GetSweep(*sweep);
    if (!s.ok()) return s.status();
    if (!*s) return Status::NotFound(A().db + ": no sweep named '" + *sweep + "'");
  }
  return store;
}

// Set by SetUpSecurity for an open sweep without --security or --insecure.
bool g_warn_insecure = false;

// Warns, once the sweep is about to join the domain, that it runs without DDS Security.
void WarnIfInsecure(int domain) {
  if (!g_warn_insecure) return;
  g_warn_insecure = false;
  spdlog::warn(
      "DDS Security is off (no --security): anyone who can reach DDS domain {} can read this "
      "sweep's assignments and results and join it as a worker of its own; see "
      "docs/security.md (--insecure silences this)",
      domain);
}

// Sets the DDS Security of `opt` from --security (the coordinator's bundle; local workers
// take worker-local beside it), or, for a local sweep (loopback config, local workers),
// from fresh throw-away material unless --insecure; else warns once that it is open.
Status SetUpSecurity(const Args& a, bool user_uri, SweepRunOptions* opt) {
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
        return Status::InvalidArgument(
            "--security: the " + std::to_string(opt->local_workers) +
            " local worker(s) need the worker bundle " + local +
            " (dpw-coordinator security add-worker " + parent +
            " local), or give --local-workers 0");
      worker_bundle = w->dir;
    }
  } else if (!a.insecure && local) {
    const auto t0 = std::chrono::steady_clock::now();
    auto e = security::EphemeralSecurity::Create(opt->service);
    if (!e.ok()) return e.status();
    g_ephemeral = std::move(e).value();
    auto b = security::ReadBundle(g_ephemeral->coordinator_bundle());
    if (!b.ok()) return b.status();
    opt->dds.config = dds::ConfigWith(opt->dds.config, security::CycloneSecurityXml(*b));
    worker_bundle = g_ephemeral->worker_bundle();
    spdlog::debug(
        "DDS Security: throw-away CA and identities in {} ({:.1f} ms)", g_ephemeral->dir(),
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  } else if (!a.insecure) {
    g_warn_insecure = true;  // once the DB is known to be sound (WarnIfInsecure)
  }
  if ((!a.security.empty() || g_ephemeral) && opt->dds.domain > 230)
    return Status::InvalidArgument("--domain " + std::to_string(opt->dds.domain) +
                                   ": DDS Security works on domains 0 to 230 only (or give "
                                   "--insecure)");
  opt->worker_security = worker_bundle;
  return Status::Ok();
}

// Returns how to run a sweep with `spec` from the command line's options.
StatusOr<SweepRunOptions> RunOptions(const SweepSpec& spec) {
  const Args& a = A();
  SweepRunOptions opt;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.local_workers = a.local_workers < 0 ? cores : a.local_workers;
  const char* uri_env = std::getenv("CYCLONEDDS_URI");
  const bool user_uri = uri_env != nullptr && *uri_env != '\0';  // empty: unset
  const bool open = a.network || !a.interface.empty() || opt.local_workers == 0;
  opt.service = !a.service.empty() ? a.service : open ? "default" : "local-" + std::to_string(getpid());
  opt.dds.partition = dds::PartitionOf(opt.service);
  opt.dds.domain = a.domain;
  if (!a.interface.empty()) {
    auto xml = dds::InterfaceConfig(a.interface, std::max(64, opt.local_workers + 16), a.peers);
    if (!xml.ok()) return xml.status();
    opt.dds.config = opt.worker_dds_config = *xml;
  } else if (!a.dds_config.empty()) {
    opt.dds.config = opt.worker_dds_config = a.dds_config;
  } else if (!a.network && !user_uri) {
    // Room for the local workers, the coordinator and a few readers (status, tests).
    opt.dds.config = opt.worker_dds_config = dds::LoopbackConfig(opt.local_workers + 16);
  }
  opt.scheduler.max_attempts = spec.max_attempts;
  opt.scheduler.job_timeout_s = spec.job_timeout_s;
  opt.scheduler.queue_per_slot = a.prefetch;
  opt.checkpoint_every_s = a.checkpoint_every;
  opt.scheduler.refill_batch = 2;  // two assignments per packet, the queue never empty
  opt.progress_bar = isatty(STDERR_FILENO) && !a.quiet;
  opt.quiet = a.quiet;
  opt.db_path = a.db;
  opt.heartbeat = a.heartbeat;
  opt.local_only = a.service.empty() && !open;  // the service is "local-PID"
  if (Status s = SetUpSecurity(a, user_uri, &opt); !s.ok()) return s;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  return opt;
}

// Prints the outcome of a run and returns the exit code. `local_cores` > 0: the jobs ran
// on this machine's cores alone, that many of them at a time at most (their busy share
// is shown).
int Report(ResultsStore& store, const std::string& sweep, const StatusOr<SweepOutcome>& out,
           int local_cores) {
  const Args& a = A();
  if (!out.ok()) {
    std::fprintf(stderr, "error: %s\nerror: resume with: dpw-coordinator resume --db %s --sweep %s\n",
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
  if (!a.quiet) {
    std::string busy;
    if (local_cores > 0 && o.wall_seconds > 0 && o.done_this_run > 0) {
      char b[64];
      std::snprintf(b, sizeof b, ", %.0f%% of %d cores",
                    100.0 * o.job_cpu_seconds / (local_cores * o.wall_seconds), local_cores);
      busy = b;
    }
    std::fprintf(
        stdout,
        "sweep %s: %lld of %lld jobs done (%lld this run) in %.1f s (%.1f s of job CPU%s); "
        "results in %s\n",
        sweep.c_str(), static_cast<long long>(o.done), static_cast<long long>(o.total),
        static_cast<long long>(o.done_this_run), o.wall_seconds, o.job_cpu_seconds, busy.c_str(),
        a.db.c_str());
    if (Status st = WriteResults(store, sweep, ReportFormat::kTable, 20, stdout); !st.ok())
      spdlog::warn("writing the results table: {}", st.message());
    std::fprintf(stdout, "more: dpw-coordinator results --db %s --sweep %s; curves: dpw-coordinator "
                         "export --db %s --sweep %s\n",
                 a.db.c_str(), sweep.c_str(), a.db.c_str(), sweep.c_str());
  }
  if (o.failed > 0) {
    auto jobs = store.LoadSweepJobStates(sweep);
    std::fprintf(stderr, "error: %lld job(s) failed:\n", static_cast<long long>(o.failed));
    if (jobs.ok())
      for (const auto& j : *jobs)
        if (j.state == JobState::kFailed)
          std::fprintf(stderr, "  %s: %s\n", j.id.c_str(), j.error.c_str());
    return kExitFailedJobs;
  }
  return kExitOk;
}

// Runs the sweep, then reports its outcome from the store while the workers exit and
// the DDS domain is left (both take a while and need no CPU of this process's reporting).
int RunAndReport(SweepRunner& runner, ResultsStore& store, const std::string& sweep,
                 const SweepRunOptions& options, std::unordered_map<std::string, Job>* jobs) {
  const StatusOr<SweepOutcome> out = runner.Run(g_stop, jobs);
  std::thread closer([&runner] {
    runner.Close();
    g_ephemeral.reset();  // the workers have exited: their credentials can go
  });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int rc =
      Report(store, sweep, out, options.local_only ? std::min(options.local_workers, cores) : 0);
  closer.join();
  return rc;
}

int SweepCmd() {
  const Args& a = A();
  SetUpLogging("dpw-coordinator", a.quiet, a.verbose);
  auto spec = LoadSweepSpec(a.spec_path, FindTask, TaskNames());
  if (!spec.ok()) return Fail(a.spec_path + ": " + spec.status().message());
  auto jobs = ExpandSweep(*spec, FindTask);
  if (!jobs.ok()) return Fail(a.spec_path + ": " + jobs.status().message());
  auto run_options = RunOptions(*spec);  // checked, like the spec, before anything is written
  if (!run_options.ok()) return Fail(run_options.status().message());
  auto store = ResultsStore::Open(a.db, ResultsStore::Mode::kReadWrite);
  if (!store.ok()) return Fail(store.status().message());
  auto before = (*store)->GetSweep(spec->name);
  if (!before.ok()) return Fail(before.status().message());
  SweepRecord rec;
  rec.name = spec->name;
  rec.task = spec->task;
  rec.spec = spec->source;
  rec.n_jobs = static_cast<int64_t>(jobs->size());
  if (Status s = (*store)->PutSweep(rec); !s.ok()) return Fail(s.message());
  if (Status s = (*store)->ClaimSweep(spec->name); !s.ok()) return Fail(s.message());
  WarnIfInsecure(run_options->dds.domain);
  SweepRunner runner(**store, spec->name, *run_options);
  // Unless everything is done already, the workers start and discover each other while
  // the jobs are recorded.
  if (!(*before && (*before)->state == "done")) {
    if (Status s = runner.Start(); !s.ok()) return Fail(s.message(), kExitFailedJobs);
  }
  std::unordered_map<std::string, Job> by_id;
  std::vector<SweepJob> expanded = std::move(jobs).value();
  const size_t n_jobs = expanded.size();
  {
    // Freed before the run: freeing these maps after it, in a heap the run has
    // fragmented, costs ~0.1 s of an otherwise idle machine.
    std::vector<NewJob> nj;
    nj.reserve(n_jobs);
    for (auto& j : expanded) nj.push_back({std::move(j.id), std::move(j.job), std::move(j.cell)});
    std::vector<SweepJob>().swap(expanded);
    if (Status s = (*store)->AddSweepJobs(spec->name, nj); !s.ok())
      return Fail(s.message(), kExitFailedJobs);
    by_id.reserve(n_jobs);
    for (auto& j : nj) by_id.emplace(std::move(j.id), std::move(j.job));
  }
  spdlog::info("sweep {}: {} jobs ({} × {} seeds) in {}", spec->name, n_jobs,
               n_jobs / std::max<size_t>(1, spec->seeds.size()), spec->seeds.size(), a.db);
  return RunAndReport(runner, **store, spec->name, *run_options, &by_id);
}

int ResumeCmd() {
  Args& a = A();
  SetUpLogging("dpw-coordinator", a.quiet, a.verbose);
  auto store = OpenForSweep(ResultsStore::Mode::kReadWriteExisting, &a.sweep);
  if (!store.ok()) return Fail(store.status().message());
  auto rec = (*store)->GetSweep(a.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.sweep);
  auto spec = ParseSweepSpec((*rec)->spec, FindTask, TaskNames());
  if (!spec.ok()) return Fail("stored spec of sweep " + a.sweep + ": " + spec.status().message());
  auto run_options = RunOptions(*spec);
  if (!run_options.ok()) return Fail(run_options.status().message());
  if (Status s = (*store)->ClaimSweep(a.sweep); !s.ok()) return Fail(s.message());
  WarnIfInsecure(run_options->dds.domain);
  SweepRunner runner(**store, a.sweep, *run_options);
  return RunAndReport(runner, **store, a.sweep, *run_options, nullptr);
}

StatusOr<ReportFormat> ParseFormat(const std::string& f, bool table_ok) {
  if (f == "csv") return ReportFormat::kCsv;
  if (f == "json") return ReportFormat::kJson;
  if (f == "table" && table_ok) return ReportFormat::kTable;
  return Status::InvalidArgument("--format: unknown format '" + f + "'");
}

int StatusCmd() {
  Args& a = A();
  auto store = OpenForSweep(ResultsStore::Mode::kReadOnly, &a.sweep);
  if (!store.ok()) return Fail(store.status().message());
  auto rec = (*store)->GetSweep(a.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.sweep);
  Status s = WriteStatus(**store, **rec, stdout);
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

int ResultsCmd() {
  Args& a = A();
  auto fmt = ParseFormat(a.format.empty() ? "table" : a.format, true);
  if (!fmt.ok()) return Fail(fmt.status().message());
  auto store = OpenForSweep(ResultsStore::Mode::kReadOnly, &a.sweep);
  if (!store.ok()) return Fail(store.status().message());
  Status s = WriteResults(**store, a.sweep, *fmt, a.window, stdout);
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

int ExportCmd() {
  Args& a = A();
  auto fmt = ParseFormat(a.format.empty() ? "csv" : a.format, false);
  if (!fmt.ok()) return Fail(fmt.status().message());
  auto store = OpenForSweep(ResultsStore::Mode::kReadOnly, &a.sweep);
  if (!store.ok()) return Fail(store.status().message());
  std::FILE* out = stdout;
  std::string tmp;
  if (!a.out.empty()) {
    tmp = a.out + ".partial";  // never leave a half-written file under the final name
    out = std::fopen(tmp.c_str(), "w");
    if (!out) return Fail("--out: cannot write " + tmp);
  }
  Status s = WriteExport(**store, a.sweep, *fmt, out);
  if (out != stdout) {
    if (std::fclose(out) != 0 && s.ok()) s = Status::IoError("writing " + tmp + " failed");
    if (s.ok() && std::rename(tmp.c_str(), a.out.c_str()) != 0) s = Status::IoError("renaming " + tmp);
    if (!s.ok()) std::remove(tmp.c_str());
  }
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

// The exit code of a failed plot or compare: what the user asked cannot be done with
// this sweep (bad option, nothing to plot or compare) is bad input; the rest (gnuplot
// failing, I/O) a runtime error.
int ExitCodeOf(const Status& s) {
  const bool input =
      s.code() == Status::Code::kInvalidArgument || s.code() == Status::Code::kNotFound;
  return input ? kExitBadInput : kExitFailedJobs;
}

StatusOr<Metric> ParseMetric(const std::string& m) {
  if (m == "train") return Metric::kTrain;
  if (m == "test") return Metric::kTest;
  return Status::InvalidArgument("--metric: unknown metric '" + m + "' (train or test)");
}

// Returns the description of sweep `rec` from its stored spec ("" when it cannot be read).
std::string Description(const SweepRecord& rec) {
  auto spec = ParseSweepSpec(rec.spec, FindTask, TaskNames());
  return spec.ok() ? spec->description : std::string();
}

int PlotCmd() {
  Args& a = A();
  auto metric = ParseMetric(a.metric);
  if (!metric.ok()) return Fail(metric.status().message());
  auto store = OpenForSweep(ResultsStore::Mode::kReadOnly, &a.sweep);
  if (!store.ok()) return Fail(store.status().message());
  auto rec = (*store)->GetSweep(a.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.sweep);
  PlotOptions opt;
  opt.out = a.out;
  opt.metric = *metric;
  opt.sweep = a.sweep;
  opt.description = Description(**rec);
  opt.db = a.db;
  Status s = WritePlot(**store, opt);
  if (!s.ok()) return Fail(s.message(), ExitCodeOf(s));
  if (!a.quiet) {
    const std::string stem = a.out.substr(0, a.out.rfind('.'));
    std::fprintf(stdout, "plot: %s (data %s.dat, gnuplot script %s.gp)\n", a.out.c_str(),
                 stem.c_str(), stem.c_str());
  }
  return kExitOk;
}

int CompareCmd() {
  Args& a = A();
  auto metric = ParseMetric(a.metric);
  if (!metric.ok()) return Fail(metric.status().message());
  auto fmt = ParseFormat(a.format.empty() ? "table" : a.format, true);
  if (!fmt.ok()) return Fail(fmt.status().message());
  if (a.trend) {
    auto store = OpenForSweep(ResultsStore::Mode::kReadOnly, &a.sweep);
    if (!store.ok()) return Fail(store.status().message());
    const int64_t window =
        a.trend_window > 0 ? a.trend_window : *metric == Metric::kTest ? 5 : 20;
    Status s = WriteTrend(**store, a.sweep, *metric, window, *fmt, stdout);
    return s.ok() ? kExitOk : Fail(s.message(), ExitCodeOf(s));
  }
  ValueRule rule;
  rule.metric = *metric;
  rule.at_episode = a.at_episode;
  rule.last = a.last > 0 ? a.last : *metric == Metric::kTest ? 1 : 20;
  auto store = OpenForSweep(ResultsStore::Mode::kReadOnly, &a.sweep);
  if (!store.ok()) return Fail(store.status().message());
  Status s = WriteComparison(**store, a.sweep, rule, *fmt, stdout);
  return s.ok() ? kExitOk : Fail(s.message(), ExitCodeOf(s));
}

}  // namespace

std::function<int()> AddCoordinatorCommands(CLI::App& app) {
  Args& a = A();
  auto* sweep = app.add_subcommand("sweep", "Run a sweep spec: expand it into jobs, run them on "
                                            "workers, store every curve (idempotent)");
  sweep->add_option("SPEC", a.spec_path, "sweep spec (TOML)")->required()->check(CLI::ExistingFile);
  AddDbOption(sweep, SweepOption::kNone);
  AddRunOptions(sweep);

  auto* resume = app.add_subcommand("resume", "Continue an interrupted sweep from the DB alone");
  AddDbOption(resume, SweepOption::kOptional);
  AddRunOptions(resume);

  std::function<int()> security_run;
  auto* security = AddSecurityCommand(app, &security_run);

  auto* status = app.add_subcommand("status", "Jobs of a sweep by state");
  AddDbOption(status, SweepOption::kOptional);

  auto* results = app.add_subcommand(
      "results", "Per parameter cell: seeds done and final mean return ± 95% CI");
  AddDbOption(results, SweepOption::kOptional);
  results->add_option("--format", a.format, "table | csv | json (default table)");
  results->add_option("--last", a.window, "episodes at the end of each job to average")
      ->capture_default_str()->check(CLI::PositiveNumber);

  auto* exp = app.add_subcommand("export", "Every curve row of a sweep in long format");
  AddDbOption(exp, SweepOption::kRequired);
  exp->add_option("--format", a.format, "csv | json (default csv)");
  exp->add_option("--out", a.out, "output file (default: stdout)");

  auto* plot = app.add_subcommand(
      "plot", "Mean curves ± 95% CI, one line per λ, one panel per other grid value (gnuplot)");
  AddDbOption(plot, SweepOption::kRequired);
  plot->add_option("--out", a.out,
                   "figure file, FIG.png or FIG.svg; FIG.dat (data) and FIG.gp (gnuplot "
                   "script) are written beside it")
      ->required();
  plot->add_option("--metric", a.metric,
                   "train (train_return, every episode) | test (test_return where evaluated)")
      ->capture_default_str();

  auto* compare = app.add_subcommand(
      "compare",
      "Every pair of λ in each cell: difference of mean return, 95% CI and verdict "
      "(Welch's t-test)");
  AddDbOption(compare, SweepOption::kRequired);
  auto* at = compare
                 ->add_option("--at-episode", a.at_episode,
                              "compare each job's return at this episode (counting from 0)")
                 ->check(CLI::NonNegativeNumber);
  auto* last = compare
                   ->add_option("--last", a.last,
                                "compare the mean of each job's last N episodes (train; default "
                                "20) or last N test returns (test; default 1)")
                   ->check(CLI::PositiveNumber)
                   ->excludes(at);
  auto* trend = compare
                    ->add_flag("--trend", a.trend,
                               "instead: per cell and λ, each job's first W values against its "
                               "last W (paired t-test): does the return rise with learning?")
                    ->excludes(at)
                    ->excludes(last);
  compare
      ->add_option("--window", a.trend_window,
                   "--trend: W episodes (train; default 20) or recorded test returns (test; "
                   "default 5)")
      ->check(CLI::PositiveNumber)
      ->needs(trend);
  compare->add_option("--metric", a.metric, "train | test")->capture_default_str();
  compare->add_option("--format", a.format, "table | csv | json (default table)");

  return [=]() -> int {
    if (sweep->parsed()) return SweepCmd();
    if (resume->parsed()) return ResumeCmd();
    if (status->parsed()) return StatusCmd();
    if (results->parsed()) return ResultsCmd();
    if (exp->parsed()) return ExportCmd();
    if (plot->parsed()) return PlotCmd();
    if (compare->parsed()) return CompareCmd();
    if (security->parsed()) return security_run();
    return kExitBadInput;
  };
}

}  // namespace dpw
