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
};

int RunPlot(PlotFlags& a) {
  auto metric = ParseMetric(a.metric);
  if (!metric.ok()) return Fail(metric.status().message());
  auto store = OpenForSweep(&a.db, ResultsStore::Mode::kReadOnly);
  if (!store.ok()) return Fail(store.status().message());
  auto rec = (*store)->GetSweep(a.db.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.db.sweep);
  PlotOptions opt;
  opt.out = a.out;
  opt.metric = *metric;
  opt.sweep = a.db.sweep;
  opt.description = Description(**rec);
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
  auto* c = app.add_subcommand(
      "plot", "Mean curves ± 95% CI, one line per λ, one panel per other grid value (gnuplot)");
  AddDbFlags(c, &f->db, SweepOption::kRequired);
  c->add_option("--out", f->out,
                "figure file, FIG.png or FIG.svg; FIG.dat (data) and FIG.gp (gnuplot "
                "script) are written beside it")
      ->required();
  c->add_option("--metric", f->metric,
                "train (train_return, every episode) | test (test_return where evaluated)")
      ->capture_default_str();
  return {c, [f] { return RunPlot(*f); }};
}

}  // namespace dpw::cli
