#include "coordinator/commands/cli.h"

#include <cstdio>

#include "common/sweep_spec.h"
#include "envs/task_registry.h"

namespace dpw::cli {

int Fail(const std::string& msg, int code) {
  std::fprintf(stderr, "error: %s\n", msg.c_str());
  return code;
}

void AddDbFlags(CLI::App* c, DbFlags* f, SweepOption sweep) {
  c->add_option("--db", f->db, "results DB file")->capture_default_str();
  if (sweep != SweepOption::kNone) {
    const bool required = sweep == SweepOption::kRequired;
    auto* o =
        c->add_option("--sweep", f->sweep,
                      required ? "sweep name" : "sweep name (default: the newest sweep in the DB)");
    if (required) o->required();
    o->check(CLI::Validator([](std::string& v) { return SweepNameProblem(v); }, "NAME"));
  }
  c->add_flag("--quiet,-q", f->quiet, "only warnings and errors");
  c->add_flag("--verbose,-v", f->verbose, "debug messages");
}

StatusOr<std::unique_ptr<ResultsStore>> OpenForSweep(DbFlags* f, ResultsStore::Mode mode) {
  auto store = ResultsStore::Open(f->db, mode);
  if (!store.ok()) return store.status();
  if (f->sweep.empty()) {
    auto all = (*store)->ListSweeps();
    if (!all.ok()) return all.status();
    if (all->empty()) return Status::NotFound(f->db + ": no sweeps in this DB");
    f->sweep = all->back().name;
  } else {
    auto s = (*store)->GetSweep(f->sweep);
    if (!s.ok()) return s.status();
    if (!*s) return Status::NotFound(f->db + ": no sweep named '" + f->sweep + "'");
  }
  return store;
}

StatusOr<ReportFormat> ParseFormat(const std::string& f, bool table_ok) {
  if (f == "csv") return ReportFormat::kCsv;
  if (f == "json") return ReportFormat::kJson;
  if (f == "table" && table_ok) return ReportFormat::kTable;
  return Status::InvalidArgument("--format: unknown format '" + f + "'");
}

StatusOr<Metric> ParseMetric(const std::string& m) {
  if (m == "train") return Metric::kTrain;
  if (m == "test") return Metric::kTest;
  return Status::InvalidArgument("--metric: unknown metric '" + m + "' (train or test)");
}

int ExitCodeOf(const Status& s) {
  const bool input =
      s.code() == Status::Code::kInvalidArgument || s.code() == Status::Code::kNotFound;
  return input ? kExitBadInput : kExitFailedJobs;
}

std::string Description(const SweepRecord& rec) {
  auto spec = ParseSweepSpec(rec.spec, FindTask, TaskNames());
  return spec.ok() ? spec->description : std::string();
}

}  // namespace dpw::cli
