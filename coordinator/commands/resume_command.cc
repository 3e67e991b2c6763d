// `dpw-coordinator resume`: continue an interrupted sweep from the DB alone.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "common/logging.h"
#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/spec/sweep_spec.h"
#include "coordinator/commands/commands.h"
#include "coordinator/commands/run_session.h"
#include "envs/task_registry.h"

namespace dpw::cli {
namespace {

struct ResumeFlags {
  DbFlags db;
  RunFlags run;
};

int RunResume(ResumeFlags& a) {
  SetUpLogging("dpw-coordinator", a.db.quiet, a.db.verbose);
  auto store = OpenToWrite(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  const std::string& sweep = a.db.sweep;
  auto loaded = (*store)->LoadSweep(sweep);
  if (!loaded.ok() || !*loaded) return Fail("cannot read sweep " + sweep);
  const StatusOr<SweepSpec>& spec = (*loaded)->spec;
  if (!spec.ok()) return Fail("stored spec of sweep " + sweep + ": " + spec.status().message());
  RunSession session(a.db, a.run);
  auto run_options = session.Options(*spec);
  if (!run_options.ok()) return Fail(run_options.status().message());
  if (Status s = (*store)->ClaimSweep(sweep); !s.ok()) return Fail(s.message());
  if (a.run.retry_failed) {
    auto n = (*store)->RetryFailedJobs(sweep);
    if (!n.ok()) return Fail(n.status().message(), kExitFailedJobs);
    spdlog::info("sweep {}: {} failed job(s) get fresh attempts", sweep, *n);
  }
  if (Status s = session.StartDashboard(); !s.ok()) return Fail(s.message(), kExitFailedJobs);
  session.WarnIfInsecure(run_options->dds.domain);
  // The jobs come from the stored spec's expansion, each computed when sent (a member
  // the stored spec lacks is rebuilt from its row).
  auto jobs = SweepExpansion::Make(*spec, FindTask);
  if (!jobs.ok()) return Fail("stored spec of sweep " + sweep + ": " + jobs.status().message());
  SweepRunOptions options = *run_options;
  options.record_jobs = true;  // a sweep interrupted while it was being recorded
  SweepRunner runner(**store, sweep, options);
  return session.RunAndReport(runner, **store, *spec, sweep, *run_options, &*jobs);
}

}  // namespace

Command AddResumeCommand(CLI::App& app) {
  auto f = std::make_shared<ResumeFlags>();
  auto* c = app.add_subcommand("resume", "Continue an interrupted sweep from the DB alone");
  AddDbFlags(c, &f->db, SweepOption::kOptional);
  AddRunFlags(c, &f->run);
  return {c, [f] { return RunResume(*f); }};
}

}  // namespace dpw::cli
