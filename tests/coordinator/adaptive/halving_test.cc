#include "coordinator/adaptive/halving.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace dpw::adaptive {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Returns the rungs, or {} on error.
std::vector<int64_t> Rungs(int64_t r, int64_t eta, int64_t episodes) {
  StatusOr<std::vector<int64_t>> rungs = HalvingRungs(r, eta, episodes);
  return rungs.ok() ? *rungs : std::vector<int64_t>{};
}

TEST(HalvingRungsTest, GeometricRungsThenTheEpisodes) {
  EXPECT_THAT(Rungs(1, 2, 16), ElementsAre(1, 2, 4, 8, 16));  // on the schedule
  EXPECT_THAT(Rungs(10, 3, 300), ElementsAre(10, 30, 90, 270, 300));
  EXPECT_THAT(Rungs(10, 3, 270), ElementsAre(10, 30, 90, 270));
  EXPECT_THAT(Rungs(10, 3, 30), ElementsAre(10, 30));  // just two rungs
  EXPECT_THAT(Rungs(10, 3, 31), ElementsAre(10, 30, 31));
  EXPECT_THAT(Rungs(5, 4, 100), ElementsAre(5, 20, 80, 100));
  EXPECT_THAT(Rungs(7, 10, 1000000), ElementsAre(7, 70, 700, 7000, 70000, 700000, 1000000));
}

TEST(HalvingRungsTest, LargeValuesDoNotOverflow) {
  const int64_t max = std::numeric_limits<int64_t>::max();
  StatusOr<std::vector<int64_t>> rungs = HalvingRungs(max / 4, 2, max);
  ASSERT_TRUE(rungs.ok());
  EXPECT_THAT(*rungs, ElementsAre(max / 4, max / 4 * 2, max / 4 * 4, max));  // max/4·4 = max − 3
  // 2r fits, 4r would overflow: the schedule stops there.
  const int64_t r = max / 3 + 1;
  rungs = HalvingRungs(r, 2, max);
  ASSERT_TRUE(rungs.ok());
  EXPECT_THAT(*rungs, ElementsAre(r, 2 * r, max));
}

TEST(HalvingRungsTest, BadScheduleIsAnError) {
  struct Case {
    int64_t r, eta, episodes;
    const char* message;
  } cases[] = {
      {10, 1, 100, "adaptive.halving.eta: must be greater than 1"},
      {10, 0, 100, "adaptive.halving.eta: must be greater than 1"},
      {0, 3, 100, "adaptive.halving.min_episodes: must be at least 1"},
      {101, 3, 100, "adaptive.halving.min_episodes: the first rung is beyond episodes"},
      {34, 3, 100, "adaptive.halving.min_episodes: halving needs two rungs"},
      {100, 3, 100, "adaptive.halving.min_episodes: halving needs two rungs"},
  };
  for (const Case& c : cases) {
    StatusOr<std::vector<int64_t>> rungs = HalvingRungs(c.r, c.eta, c.episodes);
    ASSERT_FALSE(rungs.ok()) << c.message;
    EXPECT_EQ(rungs.status().code(), Status::Code::kInvalidArgument);
    EXPECT_THAT(rungs.status().message(), HasSubstr(c.message));
  }
}

TEST(RungMetricTest, MeanOverSeedsOfTheWindowBeforeTheRung) {
  // Rung 4, window 2: episodes 2 and 3 of each seed.
  const std::vector<std::vector<double>> curves = {
      {100, 100, 1, 3, 100},  // window mean 2
      {100, 100, 5, 7},       // window mean 6
      {-1, -1, -4, -2, 9},    // window mean −3
  };
  StatusOr<double> m = RungMetric(curves, 4, 2);
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_DOUBLE_EQ(*m, (2.0 + 6.0 - 3.0) / 3.0);
  StatusOr<double> whole = RungMetric(curves, 4, 4);
  ASSERT_TRUE(whole.ok());
  EXPECT_DOUBLE_EQ(*whole, ((204.0 / 4) + (212.0 / 4) + (-8.0 / 4)) / 3.0);
}

TEST(RungMetricTest, BadInputIsAnError) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(RungMetric({}, 1, 1).status().message(), HasSubstr("no seed"));
  EXPECT_THAT(RungMetric({{1, 2}}, 2, 0).status().message(), HasSubstr("window must be"));
  EXPECT_THAT(RungMetric({{1, 2}}, 2, 3).status().message(), HasSubstr("window must be"));
  EXPECT_THAT(RungMetric({{1, 2, 3}, {1, 2}}, 3, 1).status().message(),
              HasSubstr("seed 1 has 2 episodes, the rung needs 3"));
  EXPECT_THAT(RungMetric({{1, inf}}, 2, 1).status().message(),
              HasSubstr("seed 0 episode 1 is not finite"));
  EXPECT_TRUE(RungMetric({{inf, 2}}, 2, 1).ok());  // outside the window
}

// Returns the cells of `rung` with Verdict::kSurvives.
std::vector<int64_t> Survivors(const HalvingRungResult& rung) {
  std::vector<int64_t> s;
  for (const HalvingCellResult& c : rung.cells) {
    if (c.verdict == Verdict::kSurvives) s.push_back(c.cell);
  }
  return s;
}

TEST(HalvingRungTest, TopCeilNOverEtaGoOn) {
  std::vector<HalvingCell> cells;
  for (int64_t i = 0; i < 10; ++i) cells.push_back({i, static_cast<double>((i * 7) % 10)});
  // metrics: cell 0:0 1:7 2:4 3:1 4:8 5:5 6:2 7:9 8:6 9:3 → order 7, 4, 1, 8, 5, …
  StatusOr<HalvingRungResult> r = HalvingRung(cells, 3);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->keep, 4);  // ⌈10/3⌉
  EXPECT_THAT(Survivors(*r), ElementsAre(1, 4, 7, 8));
  EXPECT_EQ(r->cells[7].rank, 1);
  EXPECT_EQ(r->cells[4].rank, 2);
  EXPECT_EQ(r->cells[1].rank, 3);
  EXPECT_EQ(r->cells[8].rank, 4);
  EXPECT_EQ(r->cells[0].rank, 10);
  StatusOr<HalvingRungResult> halves = HalvingRung(cells, 2);
  ASSERT_TRUE(halves.ok());
  EXPECT_EQ(halves->keep, 5);
  EXPECT_THAT(Survivors(*halves), ElementsAre(1, 4, 5, 7, 8));
}

TEST(HalvingRungTest, TiesGoToTheEarlierCell) {
  // Four cells tied at the boundary: ⌈6/2⌉ = 3 go on — the best, then the two earliest
  // of the tied ones.
  const std::vector<HalvingCell> cells = {{20, 1.0}, {11, 1.0}, {5, 0.5},
                                          {30, 2.0}, {12, 1.0}, {3, 1.0}};
  StatusOr<HalvingRungResult> r = HalvingRung(cells, 2);
  ASSERT_TRUE(r.ok());
  EXPECT_THAT(Survivors(*r), ElementsAre(3, 11, 30));
  std::vector<int64_t> ranks;
  for (const HalvingCellResult& c : r->cells) ranks.push_back(c.rank);
  // cells by index: 3, 5, 11, 12, 20, 30
  EXPECT_THAT(ranks, ElementsAre(2, 6, 3, 4, 5, 1));
}

TEST(HalvingRungTest, AtLeastOneGoesOn) {
  StatusOr<HalvingRungResult> one = HalvingRung({{9, -1.0}}, 5);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->keep, 1);
  EXPECT_THAT(Survivors(*one), ElementsAre(9));
  StatusOr<HalvingRungResult> few = HalvingRung({{1, 0.0}, {2, 3.0}}, 1000);
  ASSERT_TRUE(few.ok());
  EXPECT_THAT(Survivors(*few), ElementsAre(2));
  StatusOr<HalvingRungResult> huge =
      HalvingRung({{1, 0.0}, {2, 3.0}}, std::numeric_limits<int64_t>::max());
  ASSERT_TRUE(huge.ok());
  EXPECT_EQ(huge->keep, 1);
}

TEST(HalvingRungTest, DecisionsDoNotDependOnTheOrderOfTheCells) {
  std::vector<HalvingCell> cells = {{0, 1.0}, {1, 2.0}, {2, 1.0}, {3, 2.0},
                                    {4, 0.0}, {5, 1.0}, {6, 2.0}};
  StatusOr<HalvingRungResult> reference = HalvingRung(cells, 3);
  ASSERT_TRUE(reference.ok());
  EXPECT_THAT(Survivors(*reference), ElementsAre(1, 3, 6));
  std::vector<int> order = {0, 1, 2, 3, 4, 5, 6};
  int permutations = 0;
  do {
    std::vector<HalvingCell> permuted;
    for (int i : order) permuted.push_back(cells[i]);
    StatusOr<HalvingRungResult> r = HalvingRung(permuted, 3);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->keep, reference->keep);
    ASSERT_EQ(r->cells.size(), reference->cells.size());
    for (size_t i = 0; i < r->cells.size(); ++i) {
      ASSERT_EQ(r->cells[i].cell, reference->cells[i].cell);
      ASSERT_EQ(r->cells[i].metric, reference->cells[i].metric);
      ASSERT_EQ(r->cells[i].rank, reference->cells[i].rank) << "permutation " << permutations;
      ASSERT_EQ(r->cells[i].verdict, reference->cells[i].verdict);
    }
    ++permutations;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(permutations, 5040);
}

TEST(HalvingRungTest, BadInputIsAnError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(HalvingRung({}, 3).status().message(), HasSubstr("no cell"));
  EXPECT_THAT(HalvingRung({{0, 1.0}}, 1).status().message(), HasSubstr("eta must be > 1"));
  EXPECT_THAT(HalvingRung({{4, 1.0}, {4, 2.0}}, 2).status().message(),
              HasSubstr("cell 4 given twice"));
  EXPECT_THAT(HalvingRung({{0, 1.0}, {1, nan}}, 2).status().message(),
              HasSubstr("cell 1 has a metric that is not finite"));
}

}  // namespace
}  // namespace dpw::adaptive
