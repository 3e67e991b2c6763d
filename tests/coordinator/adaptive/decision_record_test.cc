#include "coordinator/adaptive/decision_record.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace dpw::adaptive {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(DecisionRecordTest, RaceRecordsOnePerCellWithTheirReasons) {
  StatusOr<RaceRoundResult> round =
      RaceRound({{2, {5, 6, 7}}, {0, {1, 2, 3}}, {1, {5.5, 5.5, 6.5}}}, 0.05);
  ASSERT_TRUE(round.ok());
  const std::vector<DecisionRecord> d = RaceDecisions(*round, 1);
  ASSERT_EQ(d.size(), 3u);
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i].method, Method::kRacing);
    EXPECT_EQ(d[i].stage, 1);
    EXPECT_EQ(d[i].budget, 3);
    EXPECT_EQ(d[i].cell, static_cast<int64_t>(i));
    EXPECT_EQ(d[i].rank, 0);
    EXPECT_EQ(d[i].statistic, round->cells[i].t);
    EXPECT_EQ(d[i].p, round->cells[i].p_holm);
    EXPECT_EQ(d[i].verdict, round->cells[i].verdict);
  }
  EXPECT_EQ(d[0].verdict, Verdict::kEliminated);  // 4 below on every seed: exact
  EXPECT_EQ(d[0].reason,
            "eliminated: mean 2 below best cell 2 by 4 over 3 seeds, paired t = inf, df = 2, "
            "p = 0, Holm p = 0 over 2 comparisons <= alpha = 0.05");
  EXPECT_EQ(d[1].verdict, Verdict::kSurvives);
  EXPECT_THAT(d[1].reason, StartsWith("survives: not significantly worse"));
  EXPECT_THAT(d[1].reason, HasSubstr("over 2 comparisons"));
  EXPECT_EQ(d[2].reason, "survives: best of 3 cells (mean 6 over 3 seeds)");
  EXPECT_STREQ(VerdictName(d[0].verdict), "eliminated");
  EXPECT_STREQ(VerdictName(d[1].verdict), "survives");
  EXPECT_STREQ(MethodName(d[0].method), "racing");
}

TEST(DecisionRecordTest, HalvingRecordsOnePerCellWithTheirRanks) {
  StatusOr<HalvingRungResult> rung = HalvingRung({{5, 1.5}, {3, 2.5}, {4, 0.5}}, 3);
  ASSERT_TRUE(rung.ok());
  const std::vector<DecisionRecord> d = HalvingDecisions(*rung, 2, 90);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].cell, 3);
  EXPECT_EQ(d[0].method, Method::kHalving);
  EXPECT_EQ(d[0].stage, 2);
  EXPECT_EQ(d[0].budget, 90);
  EXPECT_EQ(d[0].rank, 1);
  EXPECT_EQ(d[0].statistic, 2.5);
  EXPECT_EQ(d[0].p, 1.0);
  EXPECT_EQ(d[0].verdict, Verdict::kSurvives);
  EXPECT_EQ(d[0].reason, "survives: rank 1 of 3 with metric 2.5, the top 1 (1/3) go on");
  EXPECT_EQ(d[1].cell, 4);
  EXPECT_EQ(d[1].rank, 3);
  EXPECT_EQ(d[1].reason, "eliminated: rank 3 of 3 with metric 0.5, the top 1 (1/3) go on");
  EXPECT_EQ(d[2].cell, 5);
  EXPECT_EQ(d[2].rank, 2);
  EXPECT_EQ(d[2].verdict, Verdict::kEliminated);
  EXPECT_STREQ(MethodName(d[2].method), "halving");
}

}  // namespace
}  // namespace dpw::adaptive
