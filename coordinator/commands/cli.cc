#include "coordinator/commands/cli.h"

#include <algorithm>
#include <cstdio>

#include "coordinator/spec/sweep_spec.h"
#include "envs/task_registry.h"

namespace dpw::cli {

int Fail(const std::string& msg, int code) {
  std::fprintf(stderr, "error: %s\n", msg.c_str());
  return code;
}

void AddDbFlags(CLI::App* c, DbFlags* f, SweepOption sweep) {
  c->add_option("--db", f->db, "results DB file")->capture_default_str();
  if (sweep == SweepOption::kManyOptional || sweep == SweepOption::kManyRequired) {
    const bool required = sweep == SweepOption::kManyRequired;
    auto* o = c->add_option("--sweep", f->sweeps,
                            std::string(required ? "sweep name"
                                                 : "sweep name (default: the newest "
                                                   "sweep in the DB)") +
                                "; repeat it to report on several sweeps together");
    if (required) o->required();
    o->check(CLI::Validator([](std::string& v) { return SweepNameProblem(v); }, "NAME"));
  } else if (sweep != SweepOption::kNone) {
    const bool required = sweep == SweepOption::kRequired;
    auto* o =
        c->add_option("--sweep", f->sweep,
                      required ? "sweep name" : "sweep name (default: the newest sweep in the DB)");
    if (required) o->required();
    o->check(CLI::Validator([](std::string& v) { return SweepNameProblem(v); }, "NAME"));
  }
  c->add_flag("--quiet,-q", f->quiet,
              "only warnings and errors (sweep, resume: and no results table; the one-line "
              "outcome is still printed)");
  c->add_flag("--verbose,-v", f->verbose, "debug messages");
}

void AddSweepArgument(CLI::App* c, DbFlags* f) {
  c->add_option("NAME", f->sweep, "sweep name")
      ->required()
      ->check(CLI::Validator([](std::string& v) { return SweepNameProblem(v); }, "NAME"));
  AddDbFlags(c, f, SweepOption::kNone);
}

namespace {

// Resolves `f->sweep` in `store` (the newest sweep when empty); NotFound naming the DB
// when it has no such sweep (or none at all).
Status ResolveSweep(ResultsReader& store, DbFlags* f) {
  if (f->sweep.empty()) {
    auto all = store.ListSweeps();
    if (!all.ok()) return all.status();
    if (all->empty()) return Status::NotFound(f->db + ": no sweeps in this DB");
    f->sweep = all->back().name;
  } else {
    auto s = store.GetSweep(f->sweep);
    if (!s.ok()) return s.status();
    if (!*s) return Status::NotFound(f->db + ": no sweep named '" + f->sweep + "'");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<std::unique_ptr<ResultsReader>> OpenForSweep(DbFlags* f) {
  auto store = ResultsReader::Open(f->db);
  if (!store.ok()) return store.status();
  if (Status s = ResolveSweep(**store, f); !s.ok()) return s;
  return store;
}

StatusOr<std::unique_ptr<ResultsWriter>> OpenToWrite(DbFlags* f) {
  auto store = ResultsWriter::OpenExisting(f->db);
  if (!store.ok()) return store.status();
  if (Status s = ResolveSweep(**store, f); !s.ok()) return s;
  return store;
}

StatusOr<std::unique_ptr<ResultsReader>> OpenForSweeps(DbFlags* f) {
  f->sweep = f->sweeps.empty() ? std::string() : f->sweeps[0];
  auto store = OpenForSweep(f);
  if (!store.ok()) return store.status();
  if (f->sweeps.empty()) f->sweeps.push_back(f->sweep);
  std::vector<std::string> unique;
  for (const auto& name : f->sweeps) {
    if (std::find(unique.begin(), unique.end(), name) != unique.end()) continue;
    auto s = (*store)->GetSweep(name);
    if (!s.ok()) return s.status();
    if (!*s) return Status::NotFound(f->db + ": no sweep named '" + name + "'");
    unique.push_back(name);
  }
  f->sweeps = unique;
  return store;
}

std::vector<LoadedSweep> LoadSweeps(ResultsReader& store, const std::vector<std::string>& names) {
  std::vector<LoadedSweep> out;
  for (const auto& name : names) {
    auto loaded = store.LoadSweep(name);
    if (loaded.ok() && *loaded) out.push_back(std::move(**loaded));
  }
  return out;
}

SweepKeys KeysOfLoaded(const std::vector<LoadedSweep>& sweeps) {
  SweepKeys keys;
  auto add = [](std::vector<std::string>* to, const std::string& k) {
    if (std::find(to->begin(), to->end(), k) == to->end()) to->push_back(k);
  };
  for (const auto& sweep : sweeps) {
    if (const TaskSchema* task = FindTask(sweep.record.task))
      for (const auto& d : JobParamDefs(*task)) add(&keys.params, d.name);
    if (!sweep.spec.ok()) continue;
    for (const auto& [k, values] : sweep.spec->grid) add(&keys.spec, k);
    for (const auto& p : sweep.spec->sample) {
      add(&keys.spec, p.key);
      add(&keys.sampled, p.key);
    }
  }
  return keys;
}

SweepKeys KeysOf(ResultsReader& store, const std::vector<std::string>& sweeps) {
  return KeysOfLoaded(LoadSweeps(store, sweeps));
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

std::string Description(const LoadedSweep& sweep) {
  return sweep.spec.ok() ? sweep.spec->description : std::string();
}

}  // namespace dpw::cli
