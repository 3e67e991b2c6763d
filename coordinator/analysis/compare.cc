#include "coordinator/analysis/compare.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "coordinator/analysis/text_format.h"
#include "coordinator/stats/paired_t.h"
#include "coordinator/stats/welch.h"

namespace dpw {
namespace {

using stats::Summarize;
using stats::WelchResult;
using stats::WelchTest;

std::string PText(double p) {
  if (p < 0.001) return "p<0.001";
  char buf[32];
  std::snprintf(buf, sizeof buf, "p=%.2g", p);
  return buf;
}

std::string Signed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.4g", v);
  return buf;
}

// "sweep 'a'" or "sweeps 'a', 'b'", for error messages.
std::string Quoted(const std::vector<std::string>& sweeps) {
  std::string s = sweeps.size() == 1 ? "sweep " : "sweeps ";
  for (size_t i = 0; i < sweeps.size(); ++i) s += (i ? ", '" : "'") + sweeps[i] + "'";
  return s;
}

std::vector<std::string> Names(const std::vector<JobValue>& values) {
  std::vector<std::string> names;
  for (const auto& v : values)
    if (std::find(names.begin(), names.end(), v.sweep) == names.end()) names.push_back(v.sweep);
  return names;
}

// Returns the sweeps' job values under `rule`, or an error naming a sweep that has no
// done jobs, or the sweeps when there is no value at all under the rule.
StatusOr<std::vector<JobValue>> ReadValues(ResultsStore& store,
                                           const std::vector<std::string>& sweeps,
                                           const ValueRule& rule) {
  std::vector<JobValue> all;
  for (const auto& sweep : sweeps) {
    auto values = store.JobValues(sweep, rule);
    if (!values.ok()) return values.status();
    if (values->empty()) return Status::NotFound("sweep '" + sweep + "' has no done jobs yet");
    for (auto& v : *values) all.push_back(std::move(v));
  }
  const bool any =
      std::any_of(all.begin(), all.end(), [](const JobValue& v) { return !std::isnan(v.value); });
  const bool test = rule.metric == Metric::kTest;
  const std::string who = Quoted(sweeps);
  if (!any) {
    if (rule.at_episode >= 0)
      return Status::NotFound(
          who + " has no " + (test ? "test return" : "train return") + " at episode " +
          std::to_string(rule.at_episode) +
          (test ? " (evaluations run every eval_every episodes)" : " (episodes count from 0)"));
    return Status::NotFound(
        who + " has " +
        (test ? "no test returns (set eval_every in the spec to record them)" : "no curve rows"));
  }
  return all;
}

// The jobs of one or more sweeps keyed by every parameter (and `sweep` when there are
// several), the keys that vary among them, and the cell keys for a key `by`.
struct Keyed {
  std::vector<std::map<std::string, ParamValue>> maps;
  std::vector<std::string> sweeps;
  std::vector<std::string> varied;
  std::vector<std::string> cell_keys;  // varied but `by`
};

Keyed KeyJobs(const std::vector<JobValue>& values, const std::string& by, const SweepKeys& keys) {
  Keyed k;
  k.sweeps = Names(values);
  const bool several = k.sweeps.size() > 1;
  k.maps.reserve(values.size());
  for (const auto& v : values) {
    // Older rows without parameters still have their grid values.
    const auto& base = v.params.empty() ? v.cell : v.params;
    k.maps.push_back(several ? WithSweep(base, v.sweep) : base);
    if (v.params.empty() && !k.maps.back().count("lambda") && !std::isnan(v.lambda))
      k.maps.back()["lambda"] = v.lambda;
  }
  std::vector<const std::map<std::string, ParamValue>*> ptrs, cells;
  for (const auto& m : k.maps) ptrs.push_back(&m);
  for (const auto& v : values) cells.push_back(&v.cell);
  k.varied = VariedKeys(ptrs, cells, keys.spec);
  for (const auto& key : k.varied)
    if (key != by) k.cell_keys.push_back(key);
  return k;
}

// The problem with key `by`, or "" when it varies.
std::string ByProblem(const Keyed& k, const std::string& by) {
  if (std::find(k.varied.begin(), k.varied.end(), by) != k.varied.end()) return "";
  const std::string where = SweepsText(k.sweeps);
  if (k.varied.empty()) return "nothing varies in " + where + ": there is no key to compare by";
  std::string list;
  for (const auto& v : k.varied) list += (list.empty() ? "" : ", ") + v;
  const bool known = by == kSweepKey || std::any_of(k.maps.begin(), k.maps.end(),
                                                    [&](const auto& m) { return m.count(by) > 0; });
  if (by == "lambda") return "λ does not vary in " + where + "; compare by one of: " + list;
  if (known)
    return "--by " + by + ": " + by + " does not vary in " + where + "; compare by one of: " + list;
  return "--by " + by + ": no such key in " + where + "; compare by one of: " + list;
}

std::map<std::string, ParamValue> CellOf(const std::map<std::string, ParamValue>& m,
                                         const std::vector<std::string>& keys) {
  std::map<std::string, ParamValue> cell;
  for (const auto& key : keys) {
    auto it = m.find(key);
    if (it != m.end()) cell.emplace(key, it->second);
  }
  return cell;
}

// Items grouped by cell (first-appearance order), then by the key's value.
template <class T>
struct Groups {
  std::vector<std::map<std::string, ParamValue>> cells;
  std::vector<std::vector<std::pair<ParamValue, std::vector<T>>>> by_value;

  std::vector<T>& At(const std::map<std::string, ParamValue>& cell, const ParamValue& value) {
    auto it = std::find(cells.begin(), cells.end(), cell);
    size_t i = static_cast<size_t>(it - cells.begin());
    if (it == cells.end()) {
      cells.push_back(cell);
      by_value.emplace_back();
    }
    auto& values = by_value[i];
    auto v =
        std::find_if(values.begin(), values.end(), [&](const auto& p) { return p.first == value; });
    if (v == values.end()) {
      values.emplace_back(value, std::vector<T>{});
      return values.back().second;
    }
    return v->second;
  }
  // Orders each cell's values as `levels`.
  void Order(const std::vector<ParamValue>& levels) {
    auto rank = [&](const ParamValue& v) {
      return std::find(levels.begin(), levels.end(), v) - levels.begin();
    };
    for (auto& values : by_value)
      std::stable_sort(values.begin(), values.end(),
                       [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  }
};

std::vector<ParamValue> Levels(const Keyed& k, const std::string& by) {
  std::vector<const std::map<std::string, ParamValue>*> ptrs;
  for (const auto& m : k.maps) ptrs.push_back(&m);
  return KeyLevels(ptrs, by);
}

// Returns the paired test of late − early over one cell × value's jobs.
LearningTrend TestTrend(const std::map<std::string, ParamValue>& cell, const ParamValue& value,
                        const std::vector<double>& early, const std::vector<double>& late,
                        const std::vector<double>& diff) {
  LearningTrend t;
  t.cell = cell;
  t.value = value;
  const int64_t n = static_cast<int64_t>(diff.size());
  t.early = Summarize(early.data(), n);
  t.late = Summarize(late.data(), n);
  t.diff = Summarize(diff.data(), n);
  const stats::PairedResult paired = stats::PairedTTest(t.diff);
  t.valid = paired.valid;
  if (!t.valid) {
    t.verdict = "too few seeds to test (" + std::to_string(n) + " value; need at least 2)";
    return t;
  }
  const double m = t.diff.mean;
  t.ci95 = paired.ci95;
  t.p = paired.p;
  char ci[32];
  std::snprintf(ci, sizeof ci, "%.4g", t.ci95);
  const std::string numbers = Signed(m) + " ± " + ci + ", " + PText(t.p);
  if (t.p < kCompareAlpha && m != 0.0)
    t.verdict = std::string(m > 0 ? "rises" : "falls") + " (late − early " + numbers + ")";
  else
    t.verdict = "no significant change (late − early " + numbers + ")";
  return t;
}

std::vector<int64_t> EpisodesOf(const std::vector<JobValue>& values) {
  std::set<int64_t> e;
  for (const auto& v : values)
    if (v.episodes > 0) e.insert(v.episodes);
  return {e.begin(), e.end()};
}

TableValue Value(const std::map<std::string, ParamValue>& cell, const std::string& key) {
  auto it = cell.find(key);
  return it == cell.end() ? TableValue() : ToTableValue(it->second);
}

nlohmann::json SweepsJson(const std::vector<std::string>& sweeps) {
  return sweeps.size() == 1 ? nlohmann::json(sweeps[0]) : nlohmann::json(sweeps);
}

}  // namespace

std::string CompareVerdict(const Comparison& c, const std::string& by) {
  const std::string label = KeyLabel(by);
  const std::string la = label + "=" + CellValueText(c.value_a),
                    lb = label + "=" + CellValueText(c.value_b);
  const WelchResult& w = c.welch;
  if (!w.valid)
    return "too few seeds to test (" + std::to_string(c.a.n) + " and " + std::to_string(c.b.n) +
           " values; need at least 2 each)";
  char ci[32];
  std::snprintf(ci, sizeof ci, "%.4g", w.ci95);
  if (c.better == 0)
    return "no significant difference (" + lb + " − " + la + ": " + Signed(w.diff) + " ± " + ci +
           ", " + PText(w.p) + ")";
  const bool b_better = c.better > 0;
  return (b_better ? lb + " better than " + la : la + " better than " + lb) + " (diff " +
         Signed(b_better ? w.diff : -w.diff) + " ± " + ci + ", " + PText(w.p) + ")";
}

StatusOr<ComparisonSet> CompareBy(const std::vector<JobValue>& values, const std::string& by,
                                  const SweepKeys& keys) {
  const Keyed k = KeyJobs(values, by, keys);
  if (const std::string p = ByProblem(k, by); !p.empty()) return Status::InvalidArgument(p);
  Groups<double> groups;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i].value)) continue;
    auto it = k.maps[i].find(by);
    if (it == k.maps[i].end()) continue;
    groups.At(CellOf(k.maps[i], k.cell_keys), it->second).push_back(values[i].value);
  }
  groups.Order(Levels(k, by));
  ComparisonSet set;
  set.by = by;
  set.cell_keys = k.cell_keys;
  for (size_t ci = 0; ci < groups.cells.size(); ++ci) {
    const auto& levels = groups.by_value[ci];
    for (size_t a = 0; a < levels.size(); ++a) {
      for (size_t b = a + 1; b < levels.size(); ++b) {
        Comparison c;
        c.cell = groups.cells[ci];
        c.value_a = levels[a].first;
        c.value_b = levels[b].first;
        const auto &xa = levels[a].second, &xb = levels[b].second;
        c.a = Summarize(xa.data(), static_cast<int64_t>(xa.size()));
        c.b = Summarize(xb.data(), static_cast<int64_t>(xb.size()));
        c.welch = WelchTest(c.a, c.b);
        if (c.welch.valid && c.welch.p < kCompareAlpha && c.welch.diff != 0.0)
          c.better = c.welch.diff > 0 ? 1 : -1;
        c.verdict = CompareVerdict(c, by);
        set.pairs.push_back(std::move(c));
      }
    }
  }
  if (set.pairs.empty()) {
    std::string msg =
        "no cell has two " + (by == "lambda" ? std::string("λ") : by) + " values to compare";
    if (k.sweeps.size() > 1 && by != kSweepKey)
      msg +=
          " (with several sweeps, sweep is one of the cell keys: compare --by sweep pairs "
          "their cells of equal parameters)";
    else if (by == kSweepKey)
      msg += " (no cell of one sweep has the parameters of a cell of another)";
    return Status::InvalidArgument(msg);
  }
  return set;
}

std::string DescribeValueRule(const ValueRule& rule, const std::vector<int64_t>& episodes) {
  const bool test = rule.metric == Metric::kTest;
  const std::string what = test ? "test return" : "train return";
  if (rule.at_episode >= 0) return what + " at episode " + std::to_string(rule.at_episode);
  if (test)
    return rule.last == 1
               ? "last test return of each job"
               : "mean of each job's last " + std::to_string(rule.last) + " test returns";
  const bool shorter =
      std::any_of(episodes.begin(), episodes.end(), [&](int64_t e) { return e < rule.last; });
  if (shorter && episodes.size() == 1)  // every job has fewer episodes than the window
    return "mean train return of each job's last " + std::to_string(episodes[0]) +
           " episodes (all of them)";
  if (shorter)
    return "mean train return of each job's last " + std::to_string(rule.last) +
           " episodes (all of them where it has fewer)";
  return "mean train return of each job's last " + std::to_string(rule.last) + " episodes";
}

StatusOr<Table> ComparisonTable(ResultsStore& store, const CompareOptions& options,
                                const ValueRule& rule) {
  auto values = ReadValues(store, options.sweeps, rule);
  if (!values.ok()) return values.status();
  auto cmp = CompareBy(*values, options.by, options.keys);
  if (!cmp.ok()) {
    const auto& sampled = options.keys.sampled;
    const bool is_sampled = std::find(sampled.begin(), sampled.end(), options.by) != sampled.end();
    return Status::InvalidArgument(
        Quoted(options.sweeps) + ": " + cmp.status().message() +
        (is_sampled ? "; " + options.by + " is sampled (each cell has its own value): plot --by " +
                          options.by + " draws the final return against it"
                    : ""));
  }
  const std::string& by = cmp->by;
  const std::string desc = DescribeValueRule(rule, EpisodesOf(*values));
  Table t;
  t.notes.push_back(SweepsText(options.sweeps) + ": " + desc + "; Welch's t-test per pair of " +
                    (by == "lambda" ? std::string("λ") : by + " values") +
                    " in each cell, 95% CI of the difference, α = 0.05 (no correction for "
                    "multiple comparisons)");
  using F = TableColumn::Forms;
  for (const auto& key : cmp->cell_keys) t.columns.push_back({key});
  t.columns.push_back({by + "_a"});
  t.columns.push_back({by + "_b"});
  t.columns.push_back({"n_a", F::kAll, "", true});
  t.columns.push_back({"n_b", F::kAll, "", true});
  t.columns.push_back({"mean_a", F::kAll, "", true, 2});
  t.columns.push_back({"mean_b", F::kAll, "", true, 2});
  for (const char* name : {"sd_a", "sd_b", "diff", "ci95", "ci_low", "ci_high", "df", "p"})
    t.columns.push_back({name, F::kDataOnly});
  t.columns.push_back({"better_" + by, F::kDataOnly});
  t.columns.push_back({"verdict"});
  const double nan = std::nan("");
  for (const auto& c : cmp->pairs) {
    std::vector<TableValue> row;
    for (const auto& key : cmp->cell_keys) row.push_back(Value(c.cell, key));
    const WelchResult& w = c.welch;
    row.push_back(ToTableValue(c.value_a));
    row.push_back(ToTableValue(c.value_b));
    row.push_back(c.a.n);
    row.push_back(c.b.n);
    row.push_back(c.a.mean);
    row.push_back(c.b.mean);
    row.push_back(stats::SampleStddev(c.a));
    row.push_back(stats::SampleStddev(c.b));
    row.push_back(w.diff);
    row.push_back(w.valid ? w.ci95 : nan);
    row.push_back(w.valid ? w.diff - w.ci95 : nan);
    row.push_back(w.valid ? w.diff + w.ci95 : nan);
    row.push_back(w.valid ? w.df : nan);
    row.push_back(w.valid ? w.p : nan);
    row.push_back(c.better > 0   ? ToTableValue(c.value_b)
                  : c.better < 0 ? ToTableValue(c.value_a)
                                 : TableValue());
    row.push_back(c.verdict);
    t.rows.push_back(std::move(row));
  }
  t.rows_name = "pairs";
  t.meta = {{"sweep", SweepsJson(options.sweeps)},
            {"by", by},
            {"metric", rule.metric == Metric::kTest ? "test" : "train"},
            {"value", desc},
            {"test", "Welch two-sided t-test of mean(" + by + "_b) - mean(" + by + "_a)"},
            {"alpha", kCompareAlpha},
            {"cell_keys", cmp->cell_keys}};
  if (rule.at_episode >= 0)
    t.meta["at_episode"] = rule.at_episode;
  else
    t.meta["last"] = rule.last;
  return t;
}

Status WriteComparison(ResultsStore& store, const CompareOptions& options, const ValueRule& rule,
                       ReportFormat format, std::FILE* out) {
  auto t = ComparisonTable(store, options, rule);
  if (!t.ok()) return t.status();
  return WriteTable(*t, format, out);
}

Status WriteComparison(ResultsStore& store, const std::string& sweep, const ValueRule& rule,
                       ReportFormat format, std::FILE* out) {
  CompareOptions o;
  o.sweeps = {sweep};
  return WriteComparison(store, o, rule, format, out);
}

StatusOr<TrendSet> CompareEarlyLate(const std::vector<JobValue>& early,
                                    const std::vector<JobValue>& late, const std::string& by,
                                    const SweepKeys& keys) {
  if (early.size() != late.size())
    return Status::InvalidArgument("early and late values are not of the same jobs");
  for (size_t i = 0; i < early.size(); ++i)
    if (early[i].seed != late[i].seed || early[i].cell != late[i].cell ||
        early[i].sweep != late[i].sweep)
      return Status::InvalidArgument("early and late values are not of the same jobs");
  const Keyed k = KeyJobs(early, by, keys);
  const bool known = by == kSweepKey ? k.sweeps.size() > 1
                                     : std::any_of(k.maps.begin(), k.maps.end(),
                                                   [&](const auto& m) { return m.count(by) > 0; });
  if (!known && !early.empty()) {
    std::string list;
    for (const auto& v : k.varied) list += (list.empty() ? "" : ", ") + v;
    return Status::InvalidArgument("--by " + by + ": no such key in " + SweepsText(k.sweeps) +
                                   (list.empty() ? "" : "; one of: " + list));
  }
  Groups<std::pair<double, double>> groups;  // (early, late) per job
  for (size_t i = 0; i < early.size(); ++i) {
    const JobValue &a = early[i], &b = late[i];
    if (std::isnan(a.value) || std::isnan(b.value)) continue;
    auto it = k.maps[i].find(by);
    if (it == k.maps[i].end()) continue;
    groups.At(CellOf(k.maps[i], k.cell_keys), it->second).emplace_back(a.value, b.value);
  }
  groups.Order(Levels(k, by));
  TrendSet set;
  set.by = by;
  set.cell_keys = k.cell_keys;
  for (size_t ci = 0; ci < groups.cells.size(); ++ci) {
    for (const auto& [value, pairs] : groups.by_value[ci]) {
      std::vector<double> e, l, d;
      for (const auto& [x, y] : pairs) {
        e.push_back(x);
        l.push_back(y);
        d.push_back(y - x);
      }
      set.trends.push_back(TestTrend(groups.cells[ci], value, e, l, d));
    }
  }
  if (set.trends.empty()) return Status::InvalidArgument("no job has both early and late values");
  return set;
}

Status WriteTrend(ResultsStore& store, const CompareOptions& options, Metric metric, int64_t window,
                  ReportFormat format, std::FILE* out) {
  if (window < 1) return Status::InvalidArgument("--window: must be >= 1");
  ValueRule first, last;
  first.metric = last.metric = metric;
  first.last = last.last = window;
  first.from_start = true;
  auto early = ReadValues(store, options.sweeps, first);
  if (!early.ok()) return early.status();
  auto late = ReadValues(store, options.sweeps, last);
  if (!late.ok()) return late.status();
  auto trends = CompareEarlyLate(*early, *late, options.by, options.keys);
  if (!trends.ok())
    return Status::InvalidArgument(Quoted(options.sweeps) + ": " + trends.status().message());
  const bool test = metric == Metric::kTest;
  const std::string unit = test ? " test returns" : " episodes";
  const std::string what = std::string(test ? "test" : "train") +
                           " return, mean of each job's first " + std::to_string(window) + unit +
                           " (early) against its last " + std::to_string(window) + unit + " (late)";
  const std::string& by = trends->by;
  Table t;
  t.notes.push_back(SweepsText(options.sweeps) + ": " + what + "; paired t-test per cell and " +
                    KeyLabel(by) + ", 95% CI, α = 0.05");
  using F = TableColumn::Forms;
  for (const auto& key : trends->cell_keys) t.columns.push_back({key});
  t.columns.push_back({by});
  t.columns.push_back({"n", F::kAll, "", true});
  t.columns.push_back({"early", F::kAll, "", true, 2});
  t.columns.push_back({"late", F::kAll, "", true, 2});
  for (const char* name : {"diff", "ci95", "ci_low", "ci_high", "p"})
    t.columns.push_back({name, F::kDataOnly});
  t.columns.push_back({"verdict"});
  const double nan = std::nan("");
  for (const auto& tr : trends->trends) {
    std::vector<TableValue> row;
    for (const auto& key : trends->cell_keys) row.push_back(Value(tr.cell, key));
    row.push_back(ToTableValue(tr.value));
    row.push_back(tr.diff.n);
    row.push_back(tr.early.mean);
    row.push_back(tr.late.mean);
    row.push_back(tr.diff.mean);
    row.push_back(tr.valid ? tr.ci95 : nan);
    row.push_back(tr.valid ? tr.diff.mean - tr.ci95 : nan);
    row.push_back(tr.valid ? tr.diff.mean + tr.ci95 : nan);
    row.push_back(tr.valid ? tr.p : nan);
    row.push_back(tr.verdict);
    t.rows.push_back(std::move(row));
  }
  t.rows_name = "trends";
  t.meta = {{"sweep", SweepsJson(options.sweeps)},
            {"by", by},
            {"metric", test ? "test" : "train"},
            {"value", what},
            {"window", window},
            {"test", "paired two-sided t-test of mean(late - early)"},
            {"alpha", kCompareAlpha}};
  return WriteTable(t, format, out);
}

Status WriteTrend(ResultsStore& store, const std::string& sweep, Metric metric, int64_t window,
                  ReportFormat format, std::FILE* out) {
  CompareOptions o;
  o.sweeps = {sweep};
  return WriteTrend(store, o, metric, window, format, out);
}

}  // namespace dpw
