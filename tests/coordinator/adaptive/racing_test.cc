#include "coordinator/adaptive/racing.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dpw::adaptive {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Five cells on six seeds: cell 0 is best; 2 is far worse; 3 and 4 are a little worse
// on every seed; 1 is noisy and close.
std::vector<RaceCell> WorkedExample() {
  return {
      {0, {10, 12, 11, 13, 12, 14}},
      {1, {9.5, 12.3, 10.2, 13.1, 11.0, 13.6}},
      {2, {5, 6, 4.5, 7, 6, 6.5}},
      {3, {9.4, 11.0, 10.6, 12.1, 11.9, 13.2}},
      {4, {9.9, 11.1, 10.8, 12.2, 11.2, 13.1}},
  };
}

// The worked example's tests against cell 0, computed independently of the code (the
// paired t by hand, p by integrating the t density, Holm by sorting), with mpmath:
//   from mpmath import mp, mpf, quad, gamma, sqrt, pi, inf; mp.dps = 40
//   c = lambda k: gamma((k+1)/mpf(2)) / (sqrt(k*pi) * gamma(k/mpf(2)))
//   pdf = lambda x, k: c(k) * (1 + x*x/k) ** (-(k+1)/mpf(2))
//   d = [mpf(a) - mpf(b) for a, b in zip(best, cell)]; n = len(d); m = sum(d)/n
//   t = m / (sqrt(sum((x-m)**2 for x in d)/(n-1)) / sqrt(n))
//   p = 2 * quad(lambda x: pdf(x, n-1), [abs(t), inf])
// then Holm: sort the 4 p ascending, p_(j)·(4 − j) (j from 0), running max, cap at 1.
// Per cell: mean_diff, t, raw p, Holm p.
struct Expected {
  double mean_diff, t, p, holm;
};
const Expected kExpected[5] = {
    {0, 0, 1, 1},
    {0.38333333333333345, 1.8643202197408466, 0.12129548847534498, 0.12129548847534498},
    {6.1666666666666667, 18.5, 8.4907232603332536e-6, 3.3962893041333015e-5},
    {0.63333333333333345, 4.5813068106189133, 0.0059404004620505048, 0.017821201386151514},
    {0.61666666666666684, 4.1315645264728638, 0.0090711570568612724, 0.018142314113722545},
};

// Returns the verdicts of `round` by ascending cell.
std::vector<Verdict> Verdicts(const RaceRoundResult& round) {
  std::vector<Verdict> v;
  for (const RaceCellResult& c : round.cells) v.push_back(c.verdict);
  return v;
}

constexpr Verdict kS = Verdict::kSurvives;
constexpr Verdict kE = Verdict::kEliminated;

TEST(RaceRoundTest, WorkedExampleMatchesIndependentValues) {
  StatusOr<RaceRoundResult> r = RaceRound(WorkedExample(), 0.05);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->best_cell, 0);
  EXPECT_EQ(r->seeds, 6);
  EXPECT_EQ(r->comparisons, 4);
  ASSERT_EQ(r->cells.size(), 5u);
  for (int c = 0; c < 5; ++c) {
    const RaceCellResult& got = r->cells[c];
    EXPECT_EQ(got.cell, c);
    EXPECT_EQ(got.df, 5.0);
    EXPECT_NEAR(got.mean_diff, kExpected[c].mean_diff, 1e-13) << c;
    EXPECT_NEAR(got.t, kExpected[c].t, 1e-11 * std::max(1.0, kExpected[c].t)) << c;
    // p = 2·(1 − CDF(|t|)) (stats::PairedTTest, compare's formula): its absolute error
    // is a few ulps of 1, so small p are held to 1e-15 absolute, the rest to 1e-12 relative.
    EXPECT_NEAR(got.p_raw, kExpected[c].p, std::max(1e-15, 1e-12 * kExpected[c].p)) << c;
    EXPECT_NEAR(got.p_holm, kExpected[c].holm, std::max(1e-15, 1e-12 * kExpected[c].holm)) << c;
  }
  EXPECT_NEAR(r->cells[0].mean, 12.0, 1e-14);
  EXPECT_THAT(Verdicts(*r), ElementsAre(kS, kS, kE, kE, kE));
  EXPECT_EQ(r->survivors, 2);
}

TEST(RaceRoundTest, HolmKeepsCellsThatRawPWouldEliminate) {
  // At alpha = 0.015 cells 3 and 4 have raw p < alpha (0.0059, 0.0091) but Holm p above
  // it (0.0178, 0.0181): only the far worse cell 2 goes.
  StatusOr<RaceRoundResult> r = RaceRound(WorkedExample(), 0.015);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r->cells[3].p_raw, 0.015);
  EXPECT_LT(r->cells[4].p_raw, 0.015);
  EXPECT_THAT(Verdicts(*r), ElementsAre(kS, kS, kE, kS, kS));
  EXPECT_EQ(r->survivors, 4);
}

TEST(RaceRoundTest, AClearLoserIsEliminatedAndATieIsKept) {
  std::vector<RaceCell> cells = {
      {7, {1.0, 2.0, 3.0, 4.0}},
      {8, {1.0, 2.0, 3.0, 4.0}},      // the same as 7: a tie
      {9, {-9.0, -8.5, -7.0, -6.5}},  // clearly worse
      {10, {1.5, 1.5, 3.5, 3.5}},     // equal mean, other values: a tie too
  };
  StatusOr<RaceRoundResult> r = RaceRound(cells, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->best_cell, 7);  // equal means: the lowest cell index
  EXPECT_THAT(Verdicts(*r), ElementsAre(kS, kS, kE, kS));
  EXPECT_EQ(r->cells[1].p_raw, 1.0);
  EXPECT_EQ(r->cells[1].t, 0.0);
  EXPECT_EQ(r->cells[3].mean_diff, 0.0);
  EXPECT_EQ(r->cells[3].p_raw, 1.0);
  EXPECT_EQ(r->survivors, 3);
}

TEST(RaceRoundTest, AConstantShiftIsExactAndEliminated) {
  StatusOr<RaceRoundResult> r = RaceRound({{0, {1, 2, 3}}, {1, {0.5, 1.5, 2.5}}}, 0.01);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->cells[1].p_raw, 0.0);
  EXPECT_EQ(r->cells[1].verdict, kE);
  EXPECT_EQ(r->survivors, 1);
}

TEST(RaceRoundTest, TheBestIsTheHighestMeanWhereverItIs) {
  StatusOr<RaceRoundResult> r =
      RaceRound({{3, {1, 1.1}}, {1, {0, 0.2}}, {2, {5, 5.3}}, {0, {2, 2.0}}}, 0.5);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->best_cell, 2);
  EXPECT_EQ(r->cells[2].cell, 2);
  EXPECT_EQ(r->cells[2].verdict, kS);
  EXPECT_EQ(r->cells[2].p_holm, 1.0);
}

TEST(RaceRoundTest, OneCellIsItsOwnBest) {
  StatusOr<RaceRoundResult> r = RaceRound({{4, {1, 2}}}, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->best_cell, 4);
  EXPECT_EQ(r->comparisons, 0);
  EXPECT_EQ(r->survivors, 1);
}

// Returns true when `a` and `b` are the same decisions, bit for bit.
bool SameRound(const RaceRoundResult& a, const RaceRoundResult& b) {
  if (a.seeds != b.seeds || a.best_cell != b.best_cell || a.comparisons != b.comparisons ||
      a.survivors != b.survivors || a.cells.size() != b.cells.size()) {
    return false;
  }
  for (size_t i = 0; i < a.cells.size(); ++i) {
    const RaceCellResult &x = a.cells[i], &y = b.cells[i];
    if (x.cell != y.cell || x.mean != y.mean || x.mean_diff != y.mean_diff || x.t != y.t ||
        x.p_raw != y.p_raw || x.p_holm != y.p_holm || x.verdict != y.verdict) {
      return false;
    }
  }
  return true;
}

TEST(RaceRoundTest, DecisionsDoNotDependOnTheOrderOfTheCells) {
  std::vector<RaceCell> cells = WorkedExample();
  cells.push_back({5, cells[0].values});  // a tie with the best, to test the tie rule too
  StatusOr<RaceRoundResult> reference = RaceRound(cells, 0.05);
  ASSERT_TRUE(reference.ok());
  EXPECT_EQ(reference->best_cell, 0);
  std::vector<int> order = {0, 1, 2, 3, 4, 5};
  int permutations = 0;
  do {
    std::vector<RaceCell> permuted;
    for (int i : order) permuted.push_back(cells[i]);
    StatusOr<RaceRoundResult> r = RaceRound(permuted, 0.05);
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE(SameRound(*r, *reference)) << "permutation " << permutations;
    ++permutations;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(permutations, 720);
}

TEST(RaceRoundTest, BadInputIsAnError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::vector<RaceCell> cells;
    double alpha;
    const char* message;
  } cases[] = {
      {{}, 0.05, "no cell"},
      {{{0, {1.0}}, {1, {2.0}}}, 0.05, "at least 2 seeds"},
      {{{0, {1, 2, 3}}, {1, {1, 2}}}, 0.05, "the matrix must be complete"},
      {{{0, {1, 2}}, {0, {1, 2}}}, 0.05, "cell 0 given twice"},
      {{{0, {1, 2}}, {1, {1, nan}}}, 0.05, "cell 1 has a value that is not finite"},
      {{{0, {1, 2}}, {1, {1, 2}}}, 0.0, "alpha must be in (0, 1)"},
      {{{0, {1, 2}}, {1, {1, 2}}}, 1.0, "alpha must be in (0, 1)"},
  };
  for (const Case& c : cases) {
    StatusOr<RaceRoundResult> r = RaceRound(c.cells, c.alpha);
    ASSERT_FALSE(r.ok()) << c.message;
    EXPECT_EQ(r.status().code(), Status::Code::kInvalidArgument);
    EXPECT_THAT(r.status().message(), HasSubstr(c.message));
  }
}

TEST(RacingRoundsTest, StepsUpToMaxSeedsWithAShortLastStep) {
  EXPECT_THAT(RacingRounds({5, 3, 12, 0.05}), ElementsAre(5, 8, 11, 12));
  EXPECT_THAT(RacingRounds({5, 5, 20, 0.05}), ElementsAre(5, 10, 15, 20));
  EXPECT_THAT(RacingRounds({2, 100, 3, 0.05}), ElementsAre(2, 3));
  EXPECT_THAT(RacingRounds({4, 1, 4, 0.05}), ElementsAre(4));
}

TEST(RaceIsOverTest, EndsAtOneSurvivorOrMaxSeeds) {
  const RacingSpec spec{2, 2, 6, 0.05};
  RaceRoundResult round;
  round.seeds = 4;
  round.survivors = 2;
  EXPECT_FALSE(RaceIsOver(spec, round));
  round.survivors = 1;
  EXPECT_TRUE(RaceIsOver(spec, round));
  round.survivors = 3;
  round.seeds = 6;
  EXPECT_TRUE(RaceIsOver(spec, round));
}

}  // namespace
}  // namespace dpw::adaptive
