// `dpw-coordinator sweep SPEC`: expand a spec into jobs, record them, run them.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

#include "common/logging.h"
#include "coordinator/spec/spec_diff.h"
#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/spec/sweep_sample.h"
#include "coordinator/spec/sweep_spec.h"
#include "coordinator/commands/commands.h"
#include "coordinator/commands/run_session.h"
#include "envs/task_registry.h"

namespace dpw::cli {
namespace {

struct SweepFlags {
  DbFlags db;
  RunFlags run;
  std::string spec_path;
};

// For a sweep `before` that exists with another spec text than `spec`'s: ok when `jobs`
// keep every job the sweep has (more seeds, grid values or samples; or text that defines
// no job), logging what changed; else InvalidArgument with the exact difference.
Status CheckGrowth(ResultsReader& store, const LoadedSweep& before, const SweepSpec& spec,
                   const SweepExpansion& jobs) {
  std::vector<std::string> ids;
  Status visited = store.VisitSweepJobStates(before.record.name, [&](const StoredJob& j) {
    ids.push_back(j.id);
    return Status::Ok();
  });
  if (!visited.ok()) return visited;
  const GrowthPlan plan = PlanGrowth(ids, jobs);
  const StatusOr<SweepSpec>& old = before.spec;
  const std::vector<SpecChange> changes =
      old.ok() ? DiffSweepSpecs(*old, spec) : std::vector<SpecChange>{};
  if (plan.missing > 0)
    return Status::InvalidArgument(GrowthRefusal(spec.name, plan.missing, changes));
  const std::string what = changes.empty() ? "only comments or formatting" : JoinChanges(changes);
  if (plan.added.empty())
    spdlog::info("sweep {}: spec updated ({}); no new jobs", spec.name, what);
  else
    spdlog::info("sweep {} grows by {} job(s): {}", spec.name, plan.added.size(), what);
  return Status::Ok();
}

int RunSweep(const SweepFlags& a) {
  SetUpLogging("dpw-coordinator", a.db.quiet, a.db.verbose);
  auto spec = LoadSweepSpec(a.spec_path, FindTask, TaskNames());
  if (!spec.ok()) return Fail(a.spec_path + ": " + spec.status().message());
  // The jobs are computed from their index whenever needed: nothing per job is held.
  auto jobs = SweepExpansion::Make(*spec, FindTask);
  if (!jobs.ok()) return Fail(a.spec_path + ": " + jobs.status().message());
  RunSession session(a.db, a.run);
  auto run_options = session.Options(*spec);  // checked, like the spec, before anything is written
  if (!run_options.ok()) return Fail(run_options.status().message());
  auto store = ResultsWriter::Open(a.db.db);
  if (!store.ok()) return Fail(store.status().message());
  auto before = (*store)->LoadSweep(spec->name);
  if (!before.ok()) return Fail(before.status().message());
  SweepRecord rec;
  rec.name = spec->name;
  rec.task = spec->task;
  rec.spec = spec->source;
  rec.n_jobs = static_cast<int64_t>(jobs->size());
  // A sweep that exists with another text may grow: its spec is updated once the new
  // jobs are recorded (a crash in between leaves the old text, which the next run of
  // this spec updates again).
  const bool grows = *before && (*before)->record.spec != spec->source;
  if (grows) {
    if (Status s = CheckGrowth(**store, **before, *spec, *jobs); !s.ok()) return Fail(s.message());
    rec.spec = (*before)->record.spec;
  }
  if (Status s = (*store)->PutSweep(rec); !s.ok()) return Fail(s.message());
  if (Status s = (*store)->ClaimSweep(spec->name); !s.ok()) return Fail(s.message());
  if (Status s = session.StartDashboard(); !s.ok()) return Fail(s.message(), kExitFailedJobs);
  session.WarnIfInsecure(run_options->dds.domain);
  SweepRunOptions options = *run_options;
  // A sweep that grows gets its new jobs first, in one transaction (below); otherwise the
  // run records what is not recorded yet while it assigns: a new sweep starts at once.
  options.record_jobs = !grows;
  SweepRunner runner(**store, spec->name, options);
  // Unless everything is done already, the workers start and discover each other while
  // the new jobs of a sweep that grows are recorded.
  if (!(*before && (*before)->record.state == "done")) {
    if (Status s = runner.Start(); !s.ok()) return Fail(s.message(), kExitFailedJobs);
  }
  if (grows) {
    if (Status s = (*store)->AddSweepJobs(spec->name, *jobs); !s.ok())
      return Fail(s.message(), kExitFailedJobs);
    if (Status s = (*store)->UpdateSweepSpec(spec->name, spec->source, rec.n_jobs); !s.ok())
      return Fail(s.message(), kExitFailedJobs);
  }
  if (a.run.retry_failed) {
    auto n = (*store)->RetryFailedJobs(spec->name);
    if (!n.ok()) return Fail(n.status().message(), kExitFailedJobs);
    if (*n > 0) spdlog::info("sweep {}: {} failed job(s) get fresh attempts", spec->name, *n);
  }
  std::string points;
  if (!spec->sample.empty()) {
    const size_t distinct = SamplePoints(*spec).size();
    points = ", " + std::to_string(distinct) + " distinct sample point(s) of " +
             std::to_string(spec->samples) + " drawn (" + spec->sampler + ")";
  }
  spdlog::info("sweep {}: {} jobs ({} cells × {} seeds{}) in {}", spec->name, jobs->size(),
               jobs->cells(), jobs->seeds(), points, a.db.db);
  return session.RunAndReport(runner, **store, *spec, spec->name, *run_options, &*jobs);
}

}  // namespace

Command AddSweepCommand(CLI::App& app) {
  auto f = std::make_shared<SweepFlags>();
  auto* c = app.add_subcommand("sweep",
                               "Run a sweep spec: expand it into jobs, run them on "
                               "workers, store every curve (idempotent)");
  c->add_option("SPEC", f->spec_path, "sweep spec (TOML)")->required()->check(CLI::ExistingFile);
  AddDbFlags(c, &f->db, SweepOption::kNone);
  AddRunFlags(c, &f->run);
  return {c, [f] { return RunSweep(*f); }};
}

}  // namespace dpw::cli
