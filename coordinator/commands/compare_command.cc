// `dpw-coordinator compare`: every pair of values of a key (--by, λ) in each cell (Welch's
// t-test), or --trend.
#include <cstdio>
#include <memory>
#include <string>

#include "coordinator/analysis/compare.h"
#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

struct CompareFlags {
  DbFlags db;
  std::string format;
  std::string metric = "train";
  int64_t at_episode = -1;
  int64_t last = -1;  // -1: the default (20 episodes for train, 1 evaluation for test)
  bool trend = false;
  int64_t trend_window = -1;  // -1: the default (20 episodes for train, 5 evaluations for test)
  std::string by = "lambda";
};

int RunCompare(CompareFlags& a) {
  auto metric = ParseMetric(a.metric);
  if (!metric.ok()) return Fail(metric.status().message());
  auto fmt = ParseFormat(a.format.empty() ? "table" : a.format, true);
  if (!fmt.ok()) return Fail(fmt.status().message());
  auto store = OpenForSweeps(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  CompareOptions o;
  o.sweeps = a.db.sweeps;
  o.by = a.by;
  o.keys = KeysOf(**store, o.sweeps);
  if (a.trend) {
    const int64_t window = a.trend_window > 0 ? a.trend_window : *metric == Metric::kTest ? 5 : 20;
    Status s = WriteTrend(**store, o, *metric, window, *fmt, stdout);
    return s.ok() ? kExitOk : Fail(s.message(), ExitCodeOf(s));
  }
  ValueRule rule;
  rule.metric = *metric;
  rule.at_episode = a.at_episode;
  rule.last = a.last > 0 ? a.last : *metric == Metric::kTest ? 1 : 20;
  Status s = WriteComparison(**store, o, rule, *fmt, stdout);
  return s.ok() ? kExitOk : Fail(s.message(), ExitCodeOf(s));
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  auto f = std::make_shared<CompareFlags>();
  auto* c = app.add_subcommand(
      "compare",
      "Every pair of values of --by (λ) in each cell: difference of mean return, 95% CI and "
      "verdict (Welch's t-test)");
  AddDbFlags(c, &f->db, SweepOption::kManyRequired);
  auto* at = c->add_option("--at-episode", f->at_episode,
                           "compare each job's return at this episode (counting from 0)")
                 ->check(CLI::NonNegativeNumber);
  auto* last = c->add_option("--last", f->last,
                             "compare the mean of each job's last N episodes (train; default "
                             "20) or last N test returns (test; default 1)")
                   ->check(CLI::PositiveNumber)
                   ->excludes(at);
  auto* trend = c->add_flag("--trend", f->trend,
                            "instead: per cell and λ, each job's first W values against its "
                            "last W (paired t-test): does the return rise with learning?")
                    ->excludes(at)
                    ->excludes(last);
  c->add_option("--window", f->trend_window,
                "--trend: W episodes (train; default 20) or recorded test returns (test; "
                "default 5)")
      ->check(CLI::PositiveNumber)
      ->needs(trend);
  c->add_option("--by", f->by,
                "the key whose values are compared within each cell: any grid or sampled key, "
                "or sweep (with several --sweep: their cells of equal parameters)")
      ->capture_default_str();
  c->add_option("--metric", f->metric, "train | test")->capture_default_str();
  c->add_option("--format", f->format, "table | csv | json (default table)");
  return {c, [f] { return RunCompare(*f); }};
}

}  // namespace dpw::cli
