// `compare`: per-job values from the store, Welch comparisons of every λ pair per cell,
// verdicts and the three output formats.
#include "coordinator/analysis/compare.h"

#include <gtest/gtest.h>
#include <stdio.h>

#include <nlohmann/json.hpp>

#include "tests/coordinator/synthetic_sweep.h"

namespace dpw {
namespace {

using store_test::AddSyntheticSweep;
using store_test::OpenOrDie;
using store_test::SyntheticSweep;
using store_test::TempDir;

// Seeds spread the values by −2 … +2 around the cell's level.
double Spread(int64_t seed) { return static_cast<double>(seed % 5) - 2.0; }

class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override { store_ = OpenOrDie(dir_.File("results.db")); }

  // Runs WriteComparison; returns its output, or "error: …".
  std::string Run(const ValueRule& rule, ReportFormat format = ReportFormat::kTable,
                  const std::string& sweep = "synthetic") {
    char* buf = nullptr;
    size_t size = 0;
    FILE* f = open_memstream(&buf, &size);
    Status s = WriteComparison(*store_, sweep, rule, format, f);
    std::fclose(f);
    std::string out(buf, size);
    free(buf);
    return s.ok() ? out : "error: " + s.message();
  }

  StatusOr<std::vector<Comparison>> Compare(const ValueRule& rule) {
    auto v = store_->JobValues("synthetic", rule);
    if (!v.ok()) return v.status();
    auto set = CompareBy(*v, "lambda");
    if (!set.ok()) return set.status();
    return set->pairs;
  }

  TempDir dir_;
  std::unique_ptr<ResultsWriter> store_;
};

TEST_F(CompareTest, FindsAKnownDifferenceAndItsSign) {
  SyntheticSweep sw;
  sw.seeds = 10;
  // λ = 0.5 is 100 better than λ = 0 at every episode; init adds nothing.
  sw.value = [](double lambda, int64_t, int64_t seed, int64_t) {
    return 100.0 + 200.0 * lambda + Spread(seed);
  };
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok()) << cmp.status().message();
  ASSERT_EQ(cmp->size(), 2u);  // one pair in each of init 1, init 5
  for (const auto& c : *cmp) {
    EXPECT_EQ(c.cell.count("lambda"), 0u);
    EXPECT_EQ(c.value_a, ParamValue(0.0));
    EXPECT_EQ(c.value_b, ParamValue(0.5));
    EXPECT_EQ(c.a.n, 10);
    EXPECT_NEAR(c.welch.diff, 100.0, 1e-9);
    EXPECT_NEAR(c.welch.df, 18.0, 1e-9);  // equal variances and sizes
    EXPECT_LT(c.welch.p, 1e-10);
    EXPECT_EQ(c.better, 1);
    EXPECT_EQ(c.verdict.rfind("λ=0.5 better than λ=0 (diff +100 ± ", 0), 0u) << c.verdict;
    EXPECT_NE(c.verdict.find("p<0.001)"), std::string::npos) << c.verdict;
  }
  EXPECT_EQ(std::get<int64_t>((*cmp)[0].cell.at("init")), 1);
  EXPECT_EQ(std::get<int64_t>((*cmp)[1].cell.at("init")), 5);
}

TEST_F(CompareTest, TheBetterLambdaMayBeTheSmaller) {
  SyntheticSweep sw;
  sw.seeds = 10;
  sw.value = [](double lambda, int64_t, int64_t seed, int64_t) {
    return -50.0 * lambda + Spread(seed);
  };
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok());
  const Comparison& c = (*cmp)[0];
  EXPECT_NEAR(c.welch.diff, -25.0, 1e-9);
  EXPECT_EQ(c.better, -1);
  EXPECT_EQ(c.verdict.rfind("λ=0 better than λ=0.5 (diff +25 ± ", 0), 0u) << c.verdict;
}

TEST_F(CompareTest, EqualDataIsNoDifference) {
  SyntheticSweep sw;
  sw.seeds = 10;
  sw.value = [](double, int64_t, int64_t seed, int64_t) { return 7.0 + Spread(seed); };
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok());
  for (const auto& c : *cmp) {
    EXPECT_EQ(c.welch.diff, 0.0);
    EXPECT_NEAR(c.welch.p, 1.0, 1e-12);
    EXPECT_EQ(c.better, 0);
    EXPECT_EQ(c.verdict.rfind("no significant difference (λ=0.5 − λ=0: +0 ± ", 0), 0u) << c.verdict;
  }
}

TEST_F(CompareTest, OverlappingSamplesAreNotSignificant) {
  SyntheticSweep sw;
  sw.seeds = 5;
  // A difference of 0.5 against a spread of ±2: p ≈ 0.6.
  sw.value = [](double lambda, int64_t, int64_t seed, int64_t) { return lambda + Spread(seed); };
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok());
  EXPECT_GT((*cmp)[0].welch.p, 0.05);
  EXPECT_LT((*cmp)[0].welch.ci95, 5.0);
  EXPECT_GT((*cmp)[0].welch.ci95, 0.5);
  EXPECT_EQ((*cmp)[0].better, 0);
}

TEST_F(CompareTest, EveryPairOfEveryCell) {
  SyntheticSweep sw;
  sw.lambdas = {0.0, 0.25, 0.5};
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok());
  ASSERT_EQ(cmp->size(), 6u);
  EXPECT_EQ((*cmp)[0].value_a, ParamValue(0.0));
  EXPECT_EQ((*cmp)[0].value_b, ParamValue(0.25));
  EXPECT_EQ((*cmp)[1].value_b, ParamValue(0.5));
  EXPECT_EQ((*cmp)[2].value_a, ParamValue(0.25));
}

TEST_F(CompareTest, ValueRules) {
  SyntheticSweep sw;
  sw.episodes = 30;
  sw.eval_every = 10;
  AddSyntheticSweep(*store_, sw);  // train = 10·e·(1 + λ) + init + seed spread
  ValueRule at;
  at.at_episode = 3;
  auto v = store_->JobValues("synthetic", at);
  ASSERT_TRUE(v.ok());
  ASSERT_EQ(v->size(), 12u);
  EXPECT_DOUBLE_EQ((*v)[0].value, 30.0 + 1.0);  // λ = 0, init 1, seed 0
  EXPECT_EQ((*v)[0].lambda, 0.0);
  ValueRule last;
  last.last = 2;  // episodes 28, 29
  v = store_->JobValues("synthetic", last);
  ASSERT_TRUE(v.ok());
  EXPECT_DOUBLE_EQ((*v)[0].value, 285.0 + 1.0);
  ValueRule test;
  test.metric = Metric::kTest;
  test.last = 2;  // evaluations after episodes 19 and 29: test = train + 1
  v = store_->JobValues("synthetic", test);
  ASSERT_TRUE(v.ok());
  EXPECT_DOUBLE_EQ((*v)[0].value, (191.0 + 291.0) / 2 + 1.0);
  test.last = 4;  // only 3 evaluations
  v = store_->JobValues("synthetic", test);
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(std::isnan((*v)[0].value));
  test.at_episode = 5;  // not an evaluation episode
  EXPECT_NE(Run(test).find("error: sweep 'synthetic' has no test return at episode 5"),
            std::string::npos);
  at.at_episode = 30;
  EXPECT_NE(Run(at).find("error: sweep 'synthetic' has no train return at episode 30"),
            std::string::npos);
}

TEST_F(CompareTest, Errors) {
  SyntheticSweep one;
  one.lambdas = {0.5};
  AddSyntheticSweep(*store_, one);
  // λ has one value: the error names the keys that vary.
  EXPECT_EQ(Run(ValueRule{}),
            "error: sweep 'synthetic': λ does not vary in sweep synthetic; compare by one of: "
            "init");
  ValueRule test;
  test.metric = Metric::kTest;
  EXPECT_NE(Run(test).find("has no test returns"), std::string::npos);
  EXPECT_NE(Run(ValueRule{}, ReportFormat::kTable, "nope").find("no sweep named 'nope'"),
            std::string::npos);
  SyntheticSweep empty;
  empty.name = "empty";
  empty.episodes = 7;  // other jobs than the done ones (the same job is shared)
  empty.done = false;
  AddSyntheticSweep(*store_, empty);
  EXPECT_EQ(Run(ValueRule{}, ReportFormat::kTable, "empty"),
            "error: sweep 'empty' has no done jobs yet");
}

TEST_F(CompareTest, TooFewSeedsIsSaid) {
  SyntheticSweep sw;
  sw.seeds = 1;
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok());
  EXPECT_FALSE((*cmp)[0].welch.valid);
  EXPECT_EQ((*cmp)[0].verdict.rfind("too few seeds", 0), 0u);
}

TEST_F(CompareTest, Formats) {
  SyntheticSweep sw;
  sw.seeds = 4;
  AddSyntheticSweep(*store_, sw);
  const std::string table = Run(ValueRule{});
  EXPECT_EQ(table.rfind("sweep synthetic: mean train return of each job's last 20 episodes", 0), 0u)
      << table;
  EXPECT_NE(table.find("init  lambda_a  lambda_b"), std::string::npos) << table;
  EXPECT_NE(table.find("λ=0.5 better than λ=0"), std::string::npos) << table;

  const std::string csv = Run(ValueRule{}, ReportFormat::kCsv);
  EXPECT_EQ(csv.rfind("init,lambda_a,lambda_b,n_a,n_b,mean_a,mean_b,sd_a,sd_b,diff,ci95,ci_low,"
                      "ci_high,df,p,better_lambda,verdict\n1,0,0.5,4,4,",
                      0),
            0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);

  const auto json = nlohmann::json::parse(Run(ValueRule{}, ReportFormat::kJson));
  EXPECT_EQ(json["sweep"], "synthetic");
  EXPECT_EQ(json["last"], 20);
  ASSERT_EQ(json["pairs"].size(), 2u);
  EXPECT_EQ(json["pairs"][1]["init"], 5);
  EXPECT_EQ(json["by"], "lambda");
  EXPECT_EQ(json["pairs"][0]["better_lambda"], 0.5);
  EXPECT_GT(json["pairs"][0]["diff"].get<double>(), 0.0);
}

// Runs WriteTrend; returns its output, or "error: …".
std::string RunTrend(ResultsReader& store, Metric metric, int64_t window,
                     ReportFormat format = ReportFormat::kTable) {
  char* buf = nullptr;
  size_t size = 0;
  FILE* f = open_memstream(&buf, &size);
  Status s = WriteTrend(store, "synthetic", metric, window, format, f);
  std::fclose(f);
  std::string out(buf, size);
  free(buf);
  return s.ok() ? out : "error: " + s.message();
}

TEST_F(CompareTest, TrendFindsAKnownRiseByCellAndLambda) {
  SyntheticSweep sw;
  sw.seeds = 8;
  sw.episodes = 40;
  // λ = 0.5 rises by 1 per episode; λ = 0 stays flat; seeds spread the level.
  sw.value = [](double lambda, int64_t, int64_t seed, int64_t e) {
    return (lambda > 0 ? static_cast<double>(e) : 0.0) + Spread(seed) + 0.01 * (seed * e % 3);
  };
  AddSyntheticSweep(*store_, sw);
  ValueRule first, last;
  first.last = last.last = 10;
  first.from_start = true;
  auto early = store_->JobValues("synthetic", first);
  auto late = store_->JobValues("synthetic", last);
  ASSERT_TRUE(early.ok() && late.ok());
  auto trends = CompareEarlyLate(*early, *late);
  ASSERT_TRUE(trends.ok()) << trends.status().message();
  ASSERT_EQ(trends->trends.size(), 4u);  // (init 1: λ 0, 0.5), (init 5: λ 0, 0.5)
  EXPECT_EQ(std::get<int64_t>(trends->trends[0].cell.at("init")), 1);
  EXPECT_EQ(trends->trends[0].value, ParamValue(0.0));
  EXPECT_EQ(trends->trends[1].value, ParamValue(0.5));
  EXPECT_EQ(std::get<int64_t>(trends->trends[2].cell.at("init")), 5);
  for (const LearningTrend& t : trends->trends) {
    EXPECT_EQ(t.diff.n, 8);
    if (t.value == ParamValue(0.5)) {
      EXPECT_NEAR(t.late.mean - t.early.mean, t.diff.mean, 1e-9);
      EXPECT_NEAR(t.diff.mean, 30.0, 0.05);  // mean of episodes 30..39 − mean of 0..9
      EXPECT_LT(t.p, 1e-6);
      EXPECT_EQ(t.verdict.rfind("rises (late − early +30", 0), 0u) << t.verdict;
    } else {
      EXPECT_NEAR(t.diff.mean, 0.0, 0.05);
      EXPECT_GT(t.p, 0.05);
      EXPECT_EQ(t.verdict.rfind("no significant change", 0), 0u) << t.verdict;
    }
  }
}

TEST_F(CompareTest, TrendOfAFallAndOfTestReturns) {
  SyntheticSweep sw;
  sw.seeds = 6;
  sw.episodes = 30;
  sw.eval_every = 5;  // test returns after episodes 4, 9, …, 29 (train + 1)
  sw.value = [](double, int64_t, int64_t seed, int64_t e) {
    return -2.0 * static_cast<double>(e) + Spread(seed) + 0.1 * static_cast<double>(seed % 2);
  };
  AddSyntheticSweep(*store_, sw);
  const std::string out = RunTrend(*store_, Metric::kTest, 2);
  // First 2 test returns: episodes 4, 9 → mean −13 + 1; last 2: 24, 29 → −53 + 1: −40.
  EXPECT_NE(out.find("first 2 test returns (early) against its last 2 test returns"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("falls (late − early -40 ± 0"), std::string::npos) << out;
  const std::string csv = RunTrend(*store_, Metric::kTrain, 5, ReportFormat::kCsv);
  EXPECT_EQ(csv.rfind("init,lambda,n,early,late,diff,ci95,ci_low,ci_high,p,verdict\n", 0), 0u)
      << csv;
  const auto doc = nlohmann::json::parse(RunTrend(*store_, Metric::kTrain, 5, ReportFormat::kJson));
  EXPECT_EQ(doc["trends"].size(), 4u);
  EXPECT_NEAR(doc["trends"][0]["diff"].get<double>(), -50.0, 1e-9);  // 25..29 vs 0..4
}

TEST_F(CompareTest, TrendErrors) {
  SyntheticSweep sw;
  AddSyntheticSweep(*store_, sw);
  EXPECT_NE(RunTrend(*store_, Metric::kTest, 2).find("no test returns"), std::string::npos);
  EXPECT_NE(RunTrend(*store_, Metric::kTrain, 0).find("--window"), std::string::npos);
  std::vector<JobValue> a(1), b(2);
  EXPECT_FALSE(CompareEarlyLate(a, b).ok());
}

}  // namespace
}  // namespace dpw

namespace dpw {
namespace {

using store_test::AddGridSweep;
using store_test::GridSweep;

double Real(const std::map<std::string, ParamValue>& p, const std::string& k) {
  return std::get<double>(p.at(k));
}

class CompareByTest : public CompareTest {
 protected:
  // α × variant, 10 seeds: α = 0.5 is 40 better than α = 0.1; the hole costs 5.
  void AddAlphaSweep() {
    GridSweep sw;
    sw.name = "alpha";
    sw.grid = {{"alpha", {0.1, 0.5}}, {"variant", {std::string("plain"), std::string("hole")}}};
    sw.seeds = 10;
    sw.value = [](const std::map<std::string, ParamValue>& p, int64_t seed, int64_t) {
      return 100.0 * Real(p, "alpha") - (std::get<std::string>(p.at("variant")) == "hole" ? 5 : 0) +
             Spread(seed);
    };
    AddGridSweep(*store_, sw);
  }
  // Sweeps a (λ 0, 0.5) and b (λ 0.5, 0.75; other seeds, 50 better), α fixed alike.
  void AddTwoSweeps() {
    GridSweep a, b;
    a.name = "a";
    a.grid = {{"lambda", {0.0, 0.5}}};
    b.name = "b";
    b.grid = {{"lambda", {0.5, 0.75}}};
    a.seeds = b.seeds = 6;
    b.first_seed = 100;
    a.value = b.value = [](const std::map<std::string, ParamValue>& p, int64_t seed, int64_t) {
      return (seed >= 100 ? 50.0 : 0.0) + 10.0 * Real(p, "lambda") + Spread(seed);
    };
    AddGridSweep(*store_, a);
    AddGridSweep(*store_, b);
  }
  std::vector<JobValue> Values(const std::vector<std::string>& sweeps) {
    std::vector<JobValue> all;
    for (const auto& s : sweeps) {
      auto v = store_->JobValues(s, ValueRule{});
      EXPECT_TRUE(v.ok()) << v.status().message();
      if (v.ok()) all.insert(all.end(), v->begin(), v->end());
    }
    return all;
  }
  std::string RunBy(const std::vector<std::string>& sweeps, const std::string& by,
                    ReportFormat format) {
    CompareOptions o;
    o.sweeps = sweeps;
    o.by = by;
    char* buf = nullptr;
    size_t size = 0;
    FILE* f = open_memstream(&buf, &size);
    Status s = WriteComparison(*store_, o, ValueRule{}, format, f);
    std::fclose(f);
    std::string out(buf, size);
    free(buf);
    return s.ok() ? out : "error: " + s.message();
  }
};

TEST_F(CompareByTest, ByANonLambdaKeyComparesItsValuesWithinEachCell) {
  AddAlphaSweep();
  auto set = CompareBy(Values({"alpha"}), "alpha");
  ASSERT_TRUE(set.ok()) << set.status().message();
  EXPECT_EQ(set->cell_keys, (std::vector<std::string>{"variant"}));
  ASSERT_EQ(set->pairs.size(), 2u);
  for (const auto& c : set->pairs) {
    EXPECT_EQ(c.value_a, ParamValue(0.1));
    EXPECT_EQ(c.value_b, ParamValue(0.5));
    EXPECT_NEAR(c.welch.diff, 40.0, 1e-9);
    EXPECT_EQ(c.better, 1);
    EXPECT_EQ(c.verdict.rfind("alpha=0.5 better than alpha=0.1 (diff +40 ± ", 0), 0u) << c.verdict;
  }
  EXPECT_EQ(set->pairs[0].cell.at("variant"), ParamValue(std::string("plain")));
  EXPECT_EQ(set->pairs[1].cell.at("variant"), ParamValue(std::string("hole")));
  // A choice key: its values in order of appearance.
  auto by_variant = CompareBy(Values({"alpha"}), "variant");
  ASSERT_TRUE(by_variant.ok());
  ASSERT_EQ(by_variant->pairs.size(), 2u);
  EXPECT_EQ(by_variant->pairs[0].value_a, ParamValue(std::string("plain")));
  EXPECT_NEAR(by_variant->pairs[0].welch.diff, -5.0, 1e-9);
  EXPECT_EQ(by_variant->pairs[0].verdict.rfind("variant=plain better than variant=hole", 0), 0u);

  const std::string csv = RunBy({"alpha"}, "alpha", ReportFormat::kCsv);
  EXPECT_EQ(csv.rfind("variant,alpha_a,alpha_b,n_a,n_b,mean_a,mean_b,sd_a,sd_b,diff,ci95,ci_low,"
                      "ci_high,df,p,better_alpha,verdict\nplain,0.1,0.5,10,10,",
                      0),
            0u)
      << csv;
  const std::string table = RunBy({"alpha"}, "alpha", ReportFormat::kTable);
  EXPECT_NE(table.find("Welch's t-test per pair of alpha values in each cell"), std::string::npos)
      << table;
  EXPECT_NE(table.find("variant  alpha_a  alpha_b  n_a  n_b  mean_a  mean_b  verdict"),
            std::string::npos)
      << table;
}

TEST_F(CompareByTest, AKeyThatDoesNotVaryOrIsUnknownListsTheKeysThatVary) {
  AddAlphaSweep();
  EXPECT_EQ(CompareBy(Values({"alpha"}), "lambda").status().message(),
            "λ does not vary in sweep alpha; compare by one of: alpha, variant");
  EXPECT_EQ(CompareBy(Values({"alpha"}), "gamma").status().message(),
            "--by gamma: gamma does not vary in sweep alpha; compare by one of: alpha, variant");
  EXPECT_EQ(CompareBy(Values({"alpha"}), "nope").status().message(),
            "--by nope: no such key in sweep alpha; compare by one of: alpha, variant");
  EXPECT_EQ(CompareBy(Values({"alpha"}), "sweep").status().code(), Status::Code::kInvalidArgument);
  // The spec's key order, when given, orders the list.
  SweepKeys keys;
  keys.spec = {"variant", "alpha"};
  EXPECT_EQ(CompareBy(Values({"alpha"}), "lambda", keys).status().message(),
            "λ does not vary in sweep alpha; compare by one of: variant, alpha");
  EXPECT_EQ(RunBy({"alpha"}, "lambda", ReportFormat::kTable),
            "error: sweep 'alpha': λ does not vary in sweep alpha; compare by one of: alpha, "
            "variant");
}

TEST_F(CompareByTest, BySweepPairsTheCellsOfEqualParameters) {
  AddTwoSweeps();
  auto set = CompareBy(Values({"a", "b"}), "sweep");
  ASSERT_TRUE(set.ok()) << set.status().message();
  EXPECT_EQ(set->cell_keys, (std::vector<std::string>{"lambda"}));
  ASSERT_EQ(set->pairs.size(), 1u);  // λ = 0.5 is in both; 0 and 0.75 in one each
  const Comparison& c = set->pairs[0];
  EXPECT_EQ(c.cell.at("lambda"), ParamValue(0.5));
  EXPECT_EQ(c.value_a, ParamValue(std::string("a")));
  EXPECT_EQ(c.value_b, ParamValue(std::string("b")));
  EXPECT_EQ(c.a.n, 6);
  EXPECT_NEAR(c.welch.diff, 50.0, 1e-9);
  EXPECT_EQ(c.verdict.rfind("sweep=b better than sweep=a (diff +50", 0), 0u) << c.verdict;
  const std::string csv = RunBy({"a", "b"}, "sweep", ReportFormat::kCsv);
  EXPECT_EQ(csv.rfind("lambda,sweep_a,sweep_b,n_a,n_b,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n0.5,a,b,6,6,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",b,\"sweep=b better than sweep=a"), std::string::npos) << csv;
  const auto json = nlohmann::json::parse(RunBy({"a", "b"}, "sweep", ReportFormat::kJson));
  EXPECT_EQ(json["sweep"], nlohmann::json({"a", "b"}));
  EXPECT_EQ(json["pairs"][0]["better_sweep"], "b");
}

TEST_F(CompareByTest, SeveralSweepsByAnotherKeyKeepTheSweepAsACellKey) {
  AddTwoSweeps();
  auto set = CompareBy(Values({"a", "b"}), "lambda");
  ASSERT_TRUE(set.ok()) << set.status().message();
  EXPECT_EQ(set->cell_keys, (std::vector<std::string>{"sweep"}));
  ASSERT_EQ(set->pairs.size(), 2u);  // within a (0 vs 0.5), within b (0.5 vs 0.75)
  EXPECT_EQ(set->pairs[0].cell.at("sweep"), ParamValue(std::string("a")));
  EXPECT_EQ(set->pairs[0].value_a, ParamValue(0.0));
  EXPECT_NEAR(set->pairs[0].welch.diff, 5.0, 1e-9);
  EXPECT_EQ(set->pairs[1].cell.at("sweep"), ParamValue(std::string("b")));
  EXPECT_EQ(set->pairs[1].value_b, ParamValue(0.75));
  EXPECT_NEAR(set->pairs[1].welch.diff, 2.5, 1e-9);
  const std::string table = RunBy({"a", "b"}, "lambda", ReportFormat::kTable);
  EXPECT_EQ(table.rfind("sweeps a, b: ", 0), 0u) << table;
  EXPECT_NE(table.find("\nsweep  lambda_a  lambda_b"), std::string::npos) << table;
}

TEST_F(CompareByTest, SweepsWhoseFixedValuesDifferHaveNoCellToPair) {
  AddTwoSweeps();
  GridSweep c;
  c.name = "c";
  c.grid = {{"lambda", {0.5}}};
  c.fixed = {{"alpha", 0.3}};
  AddGridSweep(*store_, c);
  auto set = CompareBy(Values({"a", "c"}), "sweep");
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.status().message().find("no cell has two sweep values to compare"),
            std::string::npos)
      << set.status().message();
}

TEST_F(CompareByTest, ASampledKeyHasNoPairsAndPointsToThePlot) {
  // Sampled points: every cell has its own α (and γ), so no cell has two α values.
  GridSweep sw;
  sw.name = "sampled";
  AddGridSweep(*store_, sw);  // one cell, to share the store
  std::vector<NewJob> jobs;
  for (int i = 0; i < 3; ++i)
    for (int seed = 0; seed < 2; ++seed) {
      std::map<std::string, ParamValue> cell = {{"alpha", 0.1 + 0.2 * i}, {"gamma", 0.5 + 0.1 * i}};
      jobs.push_back(store_test::MakeNewJob(cell, seed, 5));
    }
  ASSERT_TRUE(store_->PutSweep(store_test::MakeSweep("points", 6)).ok());
  ASSERT_TRUE(store_->AddSweepJobs("points", jobs).ok());
  for (const auto& j : jobs) {
    std::vector<EpisodeStats> rows;
    for (int e = 0; e < 5; ++e) rows.push_back(store_test::Ep(e, e));
    ASSERT_TRUE(store_->JobAssigned(j.id, 1, "w").ok());
    ASSERT_TRUE(store_->AppendCurve(j.id, rows.data(), rows.size()).ok());
    ASSERT_TRUE(store_->JobDone(j.id, 1, 0.1).ok());
  }
  ASSERT_TRUE(store_->Flush().ok());
  CompareOptions o;
  o.sweeps = {"points"};
  o.by = "alpha";
  o.keys.sampled = {"alpha", "gamma"};
  auto t = ComparisonTable(*store_, o, ValueRule{});
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().message(),
            "sweep 'points': no cell has two alpha values to compare; alpha is sampled (each cell "
            "has its own value): plot --by alpha draws the final return against it");
}

TEST_F(CompareByTest, TrendByAnotherKey) {
  AddAlphaSweep();
  ValueRule first, last;
  first.last = last.last = 3;
  first.from_start = true;
  auto early = store_->JobValues("alpha", first);
  auto late = store_->JobValues("alpha", last);
  ASSERT_TRUE(early.ok() && late.ok());
  auto trends = CompareEarlyLate(*early, *late, "alpha");
  ASSERT_TRUE(trends.ok()) << trends.status().message();
  EXPECT_EQ(trends->cell_keys, (std::vector<std::string>{"variant"}));
  ASSERT_EQ(trends->trends.size(), 4u);
  EXPECT_EQ(trends->trends[0].value, ParamValue(0.1));
  EXPECT_EQ(trends->trends[1].value, ParamValue(0.5));
  EXPECT_FALSE(CompareEarlyLate(*early, *late, "nope").ok());
  CompareOptions o;
  o.sweeps = {"alpha"};
  o.by = "alpha";
  char* buf = nullptr;
  size_t size = 0;
  FILE* f = open_memstream(&buf, &size);
  ASSERT_TRUE(WriteTrend(*store_, o, Metric::kTrain, 3, ReportFormat::kCsv, f).ok());
  std::fclose(f);
  const std::string csv(buf, size);
  free(buf);
  EXPECT_EQ(csv.rfind("variant,alpha,n,early,late,", 0), 0u) << csv;
}

}  // namespace
}  // namespace dpw
