// `dpw-coordinator plot`: mean curves ± 95% CI drawn by gnuplot.
#include <cstdio>
#include <memory>
#include <string>

#include "coordinator/analysis/plot.h"
#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

struct PlotFlags {
  DbFlags db;
  std::string out;
  std::string metric = "train";
  std::string by;
  int64_t window = 20;
};

int RunPlot(PlotFlags& a) {
  auto metric = ParseMetric(a.metric);
  if (!metric.ok()) return Fail(metric.status().message());
  auto store = OpenForSweeps(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  // Every sweep's spec parsed once: the keys of all, the description of the first.
  const std::vector<LoadedSweep> loaded = LoadSweeps(**store, a.db.sweeps);
  if (loaded.empty() || loaded[0].record.name != a.db.sweep)
    return Fail("cannot read sweep " + a.db.sweep);
  PlotOptions opt;
  opt.out = a.out;
  opt.metric = *metric;
  opt.sweep = a.db.sweep;
  opt.sweeps = a.db.sweeps;
  opt.by = a.by;
  opt.window = a.window;
  opt.keys = KeysOfLoaded(loaded);
  opt.description = Description(loaded[0]);
  opt.db = a.db.db;
  Status s = WritePlot(**store, opt);
  if (!s.ok()) return Fail(s.message(), ExitCodeOf(s));
  if (!a.db.quiet) {
    const std::string stem = a.out.substr(0, a.out.rfind('.'));
    std::fprintf(stdout, "plot: %s (data %s.dat, gnuplot script %s.gp)\n", a.out.c_str(),
                 stem.c_str(), stem.c_str());
  }
  return kExitOk;
}

}  // namespace

Command AddPlotCommand(CLI::App& app) {
  auto f = std::make_shared<PlotFlags>();
  auto* c = app.add_subcommand("plot",
                               "Mean curves ± 95% CI, one line per value of --by (λ), one panel "
                               "per other grid value (gnuplot)");
  AddDbFlags(c, &f->db, SweepOption::kManyRequired);
  c->add_option("--out", f->out,
                "figure file, FIG.png or FIG.svg; FIG.dat (data) and FIG.gp (gnuplot "
                "script) are written beside it")
      ->required();
  c->add_option("--metric", f->metric,
                "train (train_return, every episode) | test (test_return where evaluated)")
      ->capture_default_str();
  c->add_option("--by", f->by,
                "one line per value of this key (default lambda): any grid or sampled key, or "
                "sweep with several --sweep; by a sampled key, each cell's final return "
                "against the key");
  c->add_option("--last", f->window, "by a sampled key: episodes at the end of each job to average")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return {c, [f] { return RunPlot(*f); }};
}

}  // namespace dpw::cli
