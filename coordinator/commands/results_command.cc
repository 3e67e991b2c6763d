// `dpw-coordinator results`: per parameter cell (of one or more sweeps), seeds done and
// final mean ± 95% CI, with every parameter in CSV and JSON.
#include <cstdio>
#include <memory>
#include <string>

#include "coordinator/analysis/report.h"
#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

struct ResultsFlags {
  DbFlags db;
  std::string format;
  int64_t window = 20;
};

int RunResults(ResultsFlags& a) {
  auto fmt = ParseFormat(a.format.empty() ? "table" : a.format, true);
  if (!fmt.ok()) return Fail(fmt.status().message());
  auto store = OpenForSweeps(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  ReportOptions o;
  o.sweeps = a.db.sweeps;
  o.window = a.window;
  o.keys = KeysOf(**store, o.sweeps);
  Status s = WriteResults(**store, o, *fmt, stdout);
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

}  // namespace

Command AddResultsCommand(CLI::App& app) {
  auto f = std::make_shared<ResultsFlags>();
  auto* c = app.add_subcommand("results",
                               "Per parameter cell: seeds done and final mean return ± 95% CI");
  AddDbFlags(c, &f->db, SweepOption::kManyOptional);
  c->add_option("--format", f->format, "table | csv | json (default table)");
  c->add_option("--last", f->window, "episodes at the end of each job to average")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return {c, [f] { return RunResults(*f); }};
}

}  // namespace dpw::cli
