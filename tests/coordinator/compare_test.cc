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

  StatusOr<std::vector<LambdaComparison>> Compare(const ValueRule& rule) {
    auto v = store_->JobValues("synthetic", rule);
    if (!v.ok()) return v.status();
    return CompareLambdas(*v);
  }

  TempDir dir_;
  std::unique_ptr<ResultsStore> store_;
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
    EXPECT_EQ(c.lambda_a, 0.0);
    EXPECT_EQ(c.lambda_b, 0.5);
    EXPECT_EQ(c.a.n, 10);
    EXPECT_NEAR(c.welch.diff, 100.0, 1e-9);
    EXPECT_NEAR(c.welch.df, 18.0, 1e-9);  // equal variances and sizes
    EXPECT_LT(c.welch.p, 1e-10);
    EXPECT_EQ(c.better, 0.5);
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
  const LambdaComparison& c = (*cmp)[0];
  EXPECT_NEAR(c.welch.diff, -25.0, 1e-9);
  EXPECT_EQ(c.better, 0.0);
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
    EXPECT_TRUE(std::isnan(c.better));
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
  EXPECT_TRUE(std::isnan((*cmp)[0].better));
}

TEST_F(CompareTest, EveryPairOfEveryCell) {
  SyntheticSweep sw;
  sw.lambdas = {0.0, 0.25, 0.5};
  AddSyntheticSweep(*store_, sw);
  auto cmp = Compare(ValueRule{});
  ASSERT_TRUE(cmp.ok());
  ASSERT_EQ(cmp->size(), 6u);
  EXPECT_EQ((*cmp)[0].lambda_a, 0.0);
  EXPECT_EQ((*cmp)[0].lambda_b, 0.25);
  EXPECT_EQ((*cmp)[1].lambda_b, 0.5);
  EXPECT_EQ((*cmp)[2].lambda_a, 0.25);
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
  EXPECT_NE(Run(ValueRule{}).find("no cell has two λ values"), std::string::npos);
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
  EXPECT_EQ(json["pairs"][1]["cell"]["init"], 5);
  EXPECT_EQ(json["pairs"][0]["better_lambda"], 0.5);
  EXPECT_GT(json["pairs"][0]["diff"].get<double>(), 0.0);
}

// Runs WriteTrend; returns its output, or "error: …".
std::string RunTrend(ResultsStore& store, Metric metric, int64_t window,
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
  ASSERT_EQ(trends->size(), 4u);  // (init 1: λ 0, 0.5), (init 5: λ 0, 0.5)
  EXPECT_EQ(std::get<int64_t>((*trends)[0].cell.at("init")), 1);
  EXPECT_EQ((*trends)[0].lambda, 0.0);
  EXPECT_EQ((*trends)[1].lambda, 0.5);
  EXPECT_EQ(std::get<int64_t>((*trends)[2].cell.at("init")), 5);
  for (const LearningTrend& t : *trends) {
    EXPECT_EQ(t.diff.n, 8);
    if (t.lambda == 0.5) {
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
