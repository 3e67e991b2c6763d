#include "coordinator/analysis/compare.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "coordinator/analysis/grid_keys.h"
#include "coordinator/analysis/text_format.h"

namespace dpw {
namespace {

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

// Returns `sweep`'s job values under `rule`, or an error naming the sweep when there are
// no done jobs or no value at all under the rule.
StatusOr<std::vector<JobValue>> ReadValues(ResultsStore& store, const std::string& sweep,
                                           const ValueRule& rule) {
  auto values = store.JobValues(sweep, rule);
  if (!values.ok()) return values.status();
  if (values->empty()) return Status::NotFound("sweep '" + sweep + "' has no done jobs yet");
  const bool any = std::any_of(values->begin(), values->end(),
                               [](const JobValue& v) { return !std::isnan(v.value); });
  const bool test = rule.metric == Metric::kTest;
  if (!any) {
    if (rule.at_episode >= 0)
      return Status::NotFound(
          "sweep '" + sweep + "' has no " + (test ? "test return" : "train return") +
          " at episode " + std::to_string(rule.at_episode) +
          (test ? " (evaluations run every eval_every episodes)" : " (episodes count from 0)"));
    return Status::NotFound(
        "sweep '" + sweep + "' has " +
        (test ? "no test returns (set eval_every in the spec to record them)" : "no curve rows"));
  }
  return values;
}

// Writes a table: a header line, then `head` and each row left-aligned (numbers from
// column `numbers_from` on right-aligned), with `last` (the verdict) appended unpadded.
std::string Table(const std::vector<std::string>& head, const std::string& last_head,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::vector<std::string>& last, size_t numbers_from) {
  std::vector<size_t> width(head.size());
  for (size_t i = 0; i < head.size(); ++i) {
    width[i] = head[i].size();
    for (const auto& r : rows) width[i] = std::max(width[i], r[i].size());
  }
  auto line = [&](const std::vector<std::string>& r, const std::string& tail) {
    std::string l;
    for (size_t i = 0; i < r.size(); ++i) {
      const std::string pad(width[i] - r[i].size(), ' ');
      l += i >= numbers_from ? pad + r[i] : r[i] + pad;
      l += "  ";
    }
    return l + tail + "\n";
  };
  std::string text = line(head, last_head);
  for (size_t i = 0; i < rows.size(); ++i) text += line(rows[i], last[i]);
  return text;
}

// Values grouped by cell without λ (cells in first-appearance order), then by λ ascending.
template <class T>
using ByCellAndLambda =
    std::vector<std::pair<std::map<std::string, ParamValue>, std::map<double, std::vector<T>>>>;

// Returns the group of `v`'s cell and λ in *cells, added if new.
template <class T>
std::vector<T>& GroupOf(ByCellAndLambda<T>* cells, const JobValue& v) {
  std::map<std::string, ParamValue> key = v.cell;
  key.erase("lambda");
  auto it =
      std::find_if(cells->begin(), cells->end(), [&](const auto& c) { return c.first == key; });
  if (it == cells->end()) {
    cells->emplace_back(std::move(key), std::map<double, std::vector<T>>{});
    it = cells->end() - 1;
  }
  return it->second[v.lambda];
}

// Returns the paired test of late − early over one cell × λ's jobs.
LearningTrend TestTrend(const std::map<std::string, ParamValue>& cell, double lambda,
                        const std::vector<double>& early, const std::vector<double>& late,
                        const std::vector<double>& diff) {
  LearningTrend t;
  t.cell = cell;
  t.lambda = lambda;
  const int64_t n = static_cast<int64_t>(diff.size());
  t.early = Summarize(early.data(), n);
  t.late = Summarize(late.data(), n);
  t.diff = Summarize(diff.data(), n);
  t.valid = n >= 2;
  if (!t.valid) {
    t.verdict = "too few seeds to test (" + std::to_string(n) + " value; need at least 2)";
    return t;
  }
  const double m = t.diff.mean;
  if (t.diff.variance == 0.0) {  // every job changed by exactly the same amount
    t.ci95 = 0.0;
    t.p = m == 0.0 ? 1.0 : 0.0;
  } else {
    const double se = std::sqrt(t.diff.variance / static_cast<double>(n));
    const double df = static_cast<double>(n - 1);
    t.ci95 = StudentTQuantile(0.975, df) * se;
    t.p = 2.0 * (1.0 - StudentTCdf(std::fabs(m) / se, df));
  }
  char ci[32];
  std::snprintf(ci, sizeof ci, "%.4g", t.ci95);
  const std::string numbers = Signed(m) + " ± " + ci + ", " + PText(t.p);
  if (t.p < kCompareAlpha && m != 0.0)
    t.verdict = std::string(m > 0 ? "rises" : "falls") + " (late − early " + numbers + ")";
  else
    t.verdict = "no significant change (late − early " + numbers + ")";
  return t;
}

}  // namespace

std::string CompareVerdict(const LambdaComparison& c) {
  const std::string la = "λ=" + ShortNumber(c.lambda_a), lb = "λ=" + ShortNumber(c.lambda_b);
  const WelchResult& w = c.welch;
  if (!w.valid)
    return "too few seeds to test (" + std::to_string(c.a.n) + " and " + std::to_string(c.b.n) +
           " values; need at least 2 each)";
  char ci[32];
  std::snprintf(ci, sizeof ci, "%.4g", w.ci95);
  if (std::isnan(c.better))
    return "no significant difference (" + lb + " − " + la + ": " + Signed(w.diff) + " ± " + ci +
           ", " + PText(w.p) + ")";
  const bool b_better = c.better == c.lambda_b;
  return (b_better ? lb + " better than " + la : la + " better than " + lb) + " (diff " +
         Signed(b_better ? w.diff : -w.diff) + " ± " + ci + ", " + PText(w.p) + ")";
}

StatusOr<std::vector<LambdaComparison>> CompareLambdas(const std::vector<JobValue>& values) {
  ByCellAndLambda<double> cells;
  for (const JobValue& v : values) {
    if (std::isnan(v.value) || std::isnan(v.lambda)) continue;
    GroupOf(&cells, v).push_back(v.value);
  }
  std::vector<LambdaComparison> out;
  for (const auto& [cell, by_lambda] : cells) {
    for (auto a = by_lambda.begin(); a != by_lambda.end(); ++a) {
      for (auto b = std::next(a); b != by_lambda.end(); ++b) {
        LambdaComparison c;
        c.cell = cell;
        c.lambda_a = a->first;
        c.lambda_b = b->first;
        c.a = Summarize(a->second.data(), static_cast<int64_t>(a->second.size()));
        c.b = Summarize(b->second.data(), static_cast<int64_t>(b->second.size()));
        c.welch = WelchTest(c.a, c.b);
        c.better = std::nan("");
        if (c.welch.valid && c.welch.p < kCompareAlpha && c.welch.diff != 0.0)
          c.better = c.welch.diff > 0 ? c.lambda_b : c.lambda_a;
        c.verdict = CompareVerdict(c);
        out.push_back(std::move(c));
      }
    }
  }
  if (out.empty())
    return Status::InvalidArgument(
        "no cell has two λ values to compare (λ must be a [grid] key of the sweep)");
  return out;
}

std::string DescribeValueRule(const ValueRule& rule) {
  const bool test = rule.metric == Metric::kTest;
  const std::string what = test ? "test return" : "train return";
  if (rule.at_episode >= 0) return what + " at episode " + std::to_string(rule.at_episode);
  if (test)
    return rule.last == 1
               ? "last test return of each job"
               : "mean of each job's last " + std::to_string(rule.last) + " test returns";
  return "mean train return of each job's last " + std::to_string(rule.last) + " episodes";
}

Status WriteComparison(ResultsStore& store, const std::string& sweep, const ValueRule& rule,
                       ReportFormat format, std::FILE* out) {
  auto values = ReadValues(store, sweep, rule);
  if (!values.ok()) return values.status();
  const bool test = rule.metric == Metric::kTest;
  auto cmp = CompareLambdas(*values);
  if (!cmp.ok()) return Status::InvalidArgument("sweep '" + sweep + "': " + cmp.status().message());
  // The cell columns outermost first, as in the spec's grid.
  std::vector<const std::map<std::string, ParamValue>*> cells;
  for (const auto& v : *values) cells.push_back(&v.cell);
  const std::vector<std::string> keys = OuterToInnerKeys(cells, {"lambda"});

  std::string text;
  if (format == ReportFormat::kJson) {
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& c : *cmp) {
      const nlohmann::json cell = CellJson(c.cell);
      const WelchResult& w = c.welch;
      pairs.push_back({{"cell", cell},
                       {"lambda_a", c.lambda_a},
                       {"lambda_b", c.lambda_b},
                       {"n_a", c.a.n},
                       {"n_b", c.b.n},
                       {"mean_a", c.a.mean},
                       {"mean_b", c.b.mean},
                       {"sd_a", JsonNumber(c.a.n > 1 ? std::sqrt(c.a.variance) : NAN)},
                       {"sd_b", JsonNumber(c.b.n > 1 ? std::sqrt(c.b.variance) : NAN)},
                       {"diff", w.diff},
                       {"ci95", w.valid ? JsonNumber(w.ci95) : nlohmann::json()},
                       {"df", w.valid ? JsonNumber(w.df) : nlohmann::json()},
                       {"p", w.valid ? JsonNumber(w.p) : nlohmann::json()},
                       {"better_lambda", JsonNumber(c.better)},
                       {"verdict", c.verdict}});
    }
    nlohmann::json doc = {{"sweep", sweep},
                          {"metric", test ? "test" : "train"},
                          {"value", DescribeValueRule(rule)},
                          {"test", "Welch two-sided t-test of mean(lambda_b) - mean(lambda_a)"},
                          {"alpha", kCompareAlpha},
                          {"pairs", pairs}};
    if (rule.at_episode >= 0)
      doc["at_episode"] = rule.at_episode;
    else
      doc["last"] = rule.last;
    text = doc.dump(1) + "\n";
  } else if (format == ReportFormat::kCsv) {
    for (const auto& k : keys) text += CsvField(k) + ",";
    text +=
        "lambda_a,lambda_b,n_a,n_b,mean_a,mean_b,sd_a,sd_b,diff,ci95,ci_low,ci_high,df,p,"
        "better_lambda,verdict\n";
    for (const auto& c : *cmp) {
      const WelchResult& w = c.welch;
      for (const auto& k : keys) text += CsvField(CellValueText(c.cell, k)) + ",";
      const double nan = std::nan("");
      text += RoundTripNumber(c.lambda_a) + "," + RoundTripNumber(c.lambda_b) + "," +
              std::to_string(c.a.n) + "," + std::to_string(c.b.n) + "," +
              RoundTripNumber(c.a.mean) + "," + RoundTripNumber(c.b.mean) + "," +
              RoundTripNumber(c.a.n > 1 ? std::sqrt(c.a.variance) : nan) + "," +
              RoundTripNumber(c.b.n > 1 ? std::sqrt(c.b.variance) : nan) + "," +
              RoundTripNumber(w.diff) + "," + RoundTripNumber(w.valid ? w.ci95 : nan) + "," +
              RoundTripNumber(w.valid ? w.diff - w.ci95 : nan) + "," +
              RoundTripNumber(w.valid ? w.diff + w.ci95 : nan) + "," +
              RoundTripNumber(w.valid ? w.df : nan) + "," + RoundTripNumber(w.valid ? w.p : nan) +
              "," + RoundTripNumber(c.better) + "," + CsvField(c.verdict) + "\n";
    }
  } else {
    text = "sweep " + sweep + ": " + DescribeValueRule(rule) +
           "; Welch's t-test per pair of λ in each cell, 95% CI of the difference, α = 0.05 "
           "(no correction for multiple comparisons)\n";
    std::vector<std::string> head = keys;
    for (const char* h : {"lambda_a", "lambda_b", "n_a", "n_b", "mean_a", "mean_b"})
      head.push_back(h);
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : *cmp) {
      std::vector<std::string> r;
      for (const auto& k : keys) r.push_back(CellValueText(c.cell, k));
      char a[32], b[32];
      std::snprintf(a, sizeof a, "%.2f", c.a.mean);
      std::snprintf(b, sizeof b, "%.2f", c.b.mean);
      for (std::string s : {ShortNumber(c.lambda_a), ShortNumber(c.lambda_b), std::to_string(c.a.n),
                            std::to_string(c.b.n), std::string(a), std::string(b)})
        r.push_back(std::move(s));
      rows.push_back(std::move(r));
    }
    std::vector<std::string> verdicts;
    for (const auto& c : *cmp) verdicts.push_back(c.verdict);
    text += Table(head, "verdict", rows, verdicts, keys.size() + 2);  // numbers right-aligned
  }
  return WriteAll(out, text);
}

StatusOr<std::vector<LearningTrend>> CompareEarlyLate(const std::vector<JobValue>& early,
                                                      const std::vector<JobValue>& late) {
  if (early.size() != late.size())
    return Status::InvalidArgument("early and late values are not of the same jobs");
  ByCellAndLambda<std::pair<double, double>> cells;  // (early, late) per job
  for (size_t i = 0; i < early.size(); ++i) {
    const JobValue &a = early[i], &b = late[i];
    if (a.seed != b.seed || a.cell != b.cell)
      return Status::InvalidArgument("early and late values are not of the same jobs");
    if (std::isnan(a.value) || std::isnan(b.value) || std::isnan(a.lambda)) continue;
    GroupOf(&cells, a).emplace_back(a.value, b.value);
  }
  std::vector<LearningTrend> out;
  for (const auto& [cell, by_lambda] : cells) {
    for (const auto& [lambda, pairs] : by_lambda) {
      std::vector<double> e, l, d;
      for (const auto& [x, y] : pairs) {
        e.push_back(x);
        l.push_back(y);
        d.push_back(y - x);
      }
      out.push_back(TestTrend(cell, lambda, e, l, d));
    }
  }
  if (out.empty()) return Status::InvalidArgument("no job has both early and late values");
  return out;
}

Status WriteTrend(ResultsStore& store, const std::string& sweep, Metric metric, int64_t window,
                  ReportFormat format, std::FILE* out) {
  if (window < 1) return Status::InvalidArgument("--window: must be >= 1");
  ValueRule first, last;
  first.metric = last.metric = metric;
  first.last = last.last = window;
  first.from_start = true;
  auto early = ReadValues(store, sweep, first);
  if (!early.ok()) return early.status();
  auto late = ReadValues(store, sweep, last);
  if (!late.ok()) return late.status();
  auto trends = CompareEarlyLate(*early, *late);
  if (!trends.ok())
    return Status::InvalidArgument("sweep '" + sweep + "': " + trends.status().message());
  const bool test = metric == Metric::kTest;
  const std::string unit = test ? " test returns" : " episodes";
  const std::string what = std::string(test ? "test" : "train") +
                           " return, mean of each job's first " + std::to_string(window) + unit +
                           " (early) against its last " + std::to_string(window) + unit + " (late)";
  std::vector<const std::map<std::string, ParamValue>*> cells;
  for (const auto& v : *early) cells.push_back(&v.cell);
  const std::vector<std::string> keys = OuterToInnerKeys(cells, {"lambda"});
  std::string text;
  if (format == ReportFormat::kJson) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& t : *trends) {
      const nlohmann::json cell = CellJson(t.cell);
      rows.push_back({{"cell", cell},
                      {"lambda", JsonNumber(t.lambda)},
                      {"n", t.diff.n},
                      {"early", t.early.mean},
                      {"late", t.late.mean},
                      {"diff", t.diff.mean},
                      {"ci95", t.valid ? JsonNumber(t.ci95) : nlohmann::json()},
                      {"p", t.valid ? JsonNumber(t.p) : nlohmann::json()},
                      {"verdict", t.verdict}});
    }
    text = nlohmann::json({{"sweep", sweep},
                           {"metric", test ? "test" : "train"},
                           {"value", what},
                           {"window", window},
                           {"test", "paired two-sided t-test of mean(late - early)"},
                           {"alpha", kCompareAlpha},
                           {"trends", rows}})
               .dump(1) +
           "\n";
  } else if (format == ReportFormat::kCsv) {
    for (const auto& k : keys) text += CsvField(k) + ",";
    text += "lambda,n,early,late,diff,ci95,ci_low,ci_high,p,verdict\n";
    const double nan = std::nan("");
    for (const auto& t : *trends) {
      for (const auto& k : keys) text += CsvField(CellValueText(t.cell, k)) + ",";
      text += RoundTripNumber(t.lambda) + "," + std::to_string(t.diff.n) + "," +
              RoundTripNumber(t.early.mean) + "," + RoundTripNumber(t.late.mean) + "," +
              RoundTripNumber(t.diff.mean) + "," + RoundTripNumber(t.valid ? t.ci95 : nan) + "," +
              RoundTripNumber(t.valid ? t.diff.mean - t.ci95 : nan) + "," +
              RoundTripNumber(t.valid ? t.diff.mean + t.ci95 : nan) + "," +
              RoundTripNumber(t.valid ? t.p : nan) + "," + CsvField(t.verdict) + "\n";
    }
  } else {
    text = "sweep " + sweep + ": " + what + "; paired t-test per cell and λ, 95% CI, α = 0.05\n";
    std::vector<std::string> head = keys;
    for (const char* h : {"lambda", "n", "early", "late"}) head.push_back(h);
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> verdicts;
    for (const auto& t : *trends) {
      std::vector<std::string> r;
      for (const auto& k : keys) r.push_back(CellValueText(t.cell, k));
      char e[32], l[32];
      std::snprintf(e, sizeof e, "%.2f", t.early.mean);
      std::snprintf(l, sizeof l, "%.2f", t.late.mean);
      for (std::string v : {std::isnan(t.lambda) ? std::string() : ShortNumber(t.lambda),
                            std::to_string(t.diff.n), std::string(e), std::string(l)})
        r.push_back(std::move(v));
      rows.push_back(std::move(r));
      verdicts.push_back(t.verdict);
    }
    text += Table(head, "verdict", rows, verdicts, keys.size() + 1);
  }
  return WriteAll(out, text);
}

}  // namespace dpw
