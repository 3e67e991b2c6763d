#include "coordinator/analysis/report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "coordinator/analysis/text_format.h"

namespace dpw {
namespace {

nlohmann::json SweepsJson(const std::vector<std::string>& sweeps) {
  return sweeps.size() == 1 ? nlohmann::json(sweeps[0]) : nlohmann::json(sweeps);
}

std::string MeanCi(int64_t n, double mean, double ci) {
  if (n == 0 || std::isnan(mean)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f ± %.2f", mean, ci);
  return buf;
}

TableValue ValueOf(const std::map<std::string, ParamValue>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? TableValue() : ToTableValue(it->second);
}

// The window text of `results`: the real one when jobs are shorter than `window`.
std::string WindowText(int64_t window, const std::set<int64_t>& episodes) {
  const bool shorter =
      std::any_of(episodes.begin(), episodes.end(), [&](int64_t e) { return e < window; });
  if (shorter && episodes.size() == 1)
    return "the last " + std::to_string(*episodes.begin()) + " episodes (all of them)";
  if (shorter)
    return "the last " + std::to_string(window) + " episodes (all of them where it has fewer)";
  return "the last " + std::to_string(window) + " episodes";
}

// The keys of `all` that are not `varied` and hold the same value in every cell, as
// "k=v, ..." (empty when none or no cells).
std::string FixedText(const std::vector<CellResult>& cells, const std::vector<std::string>& all,
                      const std::vector<std::string>& varied) {
  std::string fixed;
  if (cells.empty()) return fixed;
  for (const auto& k : all) {
    if (std::find(varied.begin(), varied.end(), k) != varied.end()) continue;
    auto it = cells[0].params.find(k);
    if (it == cells[0].params.end()) continue;
    // Only values the same in every cell (not those that follow a varied key).
    const bool same = std::all_of(cells.begin(), cells.end(), [&](const CellResult& c) {
      auto o = c.params.find(k);
      return o != c.params.end() && o->second == it->second;
    });
    if (!same) continue;
    fixed += (fixed.empty() ? "" : ", ") + k + "=" + ParamValueToDisplayString(it->second);
  }
  return fixed;
}

// Appends the results table's columns to `t`: the sweep, the varied keys (text), every
// parameter (data), the seeds and the final and test returns.
void AddResultColumns(bool several, const std::vector<std::string>& varied,
                      const std::vector<std::string>& all, bool any_test, Table* t) {
  using F = TableColumn::Forms;
  t->columns.push_back({kSweepKey, several ? F::kAll : F::kDataOnly});
  for (const auto& k : varied)
    if (k != kSweepKey) t->columns.push_back({k, F::kTextOnly});
  for (const auto& k : all) t->columns.push_back({k, F::kDataOnly});
  t->columns.push_back({"seeds_done", F::kAll, "seeds", true});
  t->columns.push_back({"final_window", F::kDataOnly});
  t->columns.push_back({"final", F::kTextOnly, "final return", true});
  for (const char* n : {"final_mean", "final_stddev", "final_ci95", "test_n", "test_mean",
                        "test_stddev", "test_ci95"})
    t->columns.push_back({n, F::kDataOnly});
  if (any_test) t->columns.push_back({"test", F::kTextOnly, "test return", true});
}

// The row of cell `c` (its keys as in `keyed`) under the columns of AddResultColumns.
std::vector<TableValue> ResultRow(const CellResult& c,
                                  const std::map<std::string, ParamValue>& keyed,
                                  const std::vector<std::string>& varied,
                                  const std::vector<std::string>& all, int64_t window,
                                  bool any_test) {
  const double nan = std::nan("");
  std::vector<TableValue> row;
  row.push_back(c.sweep);
  for (const auto& k : varied)
    if (k != kSweepKey) row.push_back(ValueOf(keyed, k));
  for (const auto& k : all) row.push_back(ValueOf(c.params, k));
  row.push_back(c.seeds_done);
  row.push_back(c.episodes > 0 ? TableValue(std::min(window, c.episodes)) : TableValue());
  row.push_back(MeanCi(c.seeds_done, c.mean, c.ci95));
  row.push_back(c.mean);
  row.push_back(c.stddev);
  row.push_back(c.ci95);
  row.push_back(c.n_test);
  row.push_back(c.n_test > 0 ? c.mean_test : nan);
  row.push_back(c.n_test > 0 ? c.stddev_test : nan);
  row.push_back(c.n_test > 0 ? c.ci95_test : nan);
  if (any_test) row.push_back(MeanCi(c.n_test, c.mean_test, c.ci95_test));
  return row;
}

}  // namespace

StatusOr<Table> ResultsTable(ResultsReader& store, const ReportOptions& options) {
  std::vector<CellResult> cells;
  for (const auto& sweep : options.sweeps) {
    auto c = store.CellResults(sweep, options.window);
    if (!c.ok()) return c.status();
    for (auto& r : *c) cells.push_back(std::move(r));
  }
  const bool several = options.sweeps.size() > 1;
  std::vector<std::map<std::string, ParamValue>> keyed;
  std::vector<const std::map<std::string, ParamValue>*> params, keyed_ptrs, grid;
  std::set<int64_t> episodes;
  bool any_test = false;
  for (const auto& c : cells) {
    keyed.push_back(several ? WithSweep(c.params, c.sweep) : c.params);
    params.push_back(&c.params);
    grid.push_back(&c.cell);
    if (c.episodes > 0) episodes.insert(c.episodes);
    any_test |= c.n_test > 0;
  }
  for (const auto& k : keyed) keyed_ptrs.push_back(&k);
  const std::vector<std::string> varied = VariedKeys(keyed_ptrs, grid, options.keys.spec);
  const std::vector<std::string> all = AllKeys(params, options.keys.params);

  Table t;
  const std::string window = WindowText(options.window, episodes);
  t.notes.push_back(SweepsText(options.sweeps) +
                    ": final return = each job's mean train return over " + window +
                    "; mean ± 95% CI (Student t) over the done seeds");
  if (const std::string fixed = FixedText(cells, all, varied); !fixed.empty())
    t.notes.push_back("fixed: " + fixed);
  AddResultColumns(several, varied, all, any_test, &t);
  for (size_t i = 0; i < cells.size(); ++i)
    t.rows.push_back(ResultRow(cells[i], keyed[i], varied, all, options.window, any_test));
  t.empty_note = "(no finished jobs yet)";
  t.rows_name = "cells";
  t.meta = {{"sweep", SweepsJson(options.sweeps)},
            {"window", options.window},
            {"value", "each job's mean train return over " + window},
            {"varied", varied}};
  return t;
}

Status WriteResults(ResultsReader& store, const ReportOptions& options, ReportFormat format,
                    std::FILE* out) {
  auto t = ResultsTable(store, options);
  if (!t.ok()) return t.status();
  return WriteTable(*t, format, out);
}

Status WriteResults(ResultsReader& store, const std::string& sweep, ReportFormat format,
                    int64_t window, std::FILE* out) {
  ReportOptions o;
  o.sweeps = {sweep};
  o.window = window;
  return WriteResults(store, o, format, out);
}

Status WriteExport(ResultsReader& store, const ReportOptions& options, ReportFormat format,
                   std::FILE* out) {
  std::vector<std::string> params = options.keys.params;
  Table t;  // the columns; rows are streamed
  t.rows_name.clear();
  std::unique_ptr<TableStreamWriter> w;
  auto begin = [&]() -> Status {
    for (const char* c : {"sweep", "job_id", "seed"}) t.columns.push_back({c});
    for (const auto& k : params) t.columns.push_back({k});
    for (const char* c :
         {"episode", "train_return", "test_return", "steps", "n_states", "n_actions"})
      t.columns.push_back({c});
    w = std::make_unique<TableStreamWriter>(t, format, out);
    return w->Begin();
  };
  std::vector<TableValue> row;
  for (const auto& sweep : options.sweeps) {
    Status st = store.ExportCurves(sweep, [&](const ExportRow& r) -> Status {
      if (!w) {
        if (params.empty())
          for (const auto& [k, v] : r.params) params.push_back(k);
        if (Status s = begin(); !s.ok()) return s;
      }
      const EpisodeStats& e = r.stats;
      row.clear();
      row.push_back(r.sweep);
      row.push_back(r.job_id);
      row.push_back(static_cast<int64_t>(r.seed));
      for (const auto& k : params) row.push_back(ValueOf(r.params, k));
      row.push_back(e.episode);
      row.push_back(e.train_return);
      row.push_back(e.has_test() ? TableValue(e.test_return) : TableValue());
      row.push_back(e.steps);
      row.push_back(e.n_states);
      row.push_back(e.n_actions);
      return w->Row(row);
    });
    if (!st.ok()) return st;
  }
  if (!w) {
    if (Status s = begin(); !s.ok()) return s;
  }
  return w->End();
}

Status WriteExport(ResultsReader& store, const std::string& sweep, ReportFormat format,
                   std::FILE* out) {
  ReportOptions o;
  o.sweeps = {sweep};
  return WriteExport(store, o, format, out);
}

}  // namespace dpw
