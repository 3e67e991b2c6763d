// The stats module's view statistics (cell_stats.h, t95.h), the paired t-test and the
// sample standard deviation, against hand and mpmath values (30 digits).
#include "coordinator/stats/cell_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coordinator/stats/paired_t.h"
#include "coordinator/stats/student_t.h"
#include "coordinator/stats/t95.h"
#include "coordinator/stats/welch.h"

namespace dpw::stats {
namespace {

OnePassSums SumsOf(const std::vector<double>& xs) {
  OnePassSums s;
  for (double x : xs) s.Add(x);
  return s;
}

TEST(CellStats, OnePassMeanStddevAndHalfWidth) {
  T95Cache t95;
  const CellStats c = FinishCell(SumsOf({1, 2, 3, 4}), t95);
  EXPECT_EQ(c.n, 4);
  EXPECT_EQ(c.mean, 2.5);
  // (Σx² − (Σx)²/n)/(n − 1) = (30 − 25)/3.
  EXPECT_EQ(c.stddev, std::sqrt(5.0 / 3.0));
  EXPECT_NEAR(c.ci95, 3.1824463052837096 * std::sqrt(5.0 / 3.0) / 2.0, 1e-13);
  EXPECT_EQ(c.ci95, StudentT95(3) * c.stddev / 2.0);
}

TEST(CellStats, EqualValuesOneValueAndNone) {
  T95Cache t95;
  // 0.7 three times: (Σx² − (Σx)²/n)/(n − 1) is 1.1e-16 in doubles; the view's rule makes it 0.
  const CellStats same = FinishCell(SumsOf({0.7, 0.7, 0.7}), t95);
  EXPECT_EQ(same.stddev, 0.0);
  EXPECT_EQ(same.ci95, 0.0);
  EXPECT_EQ(same.mean, (0.7 + 0.7 + 0.7) / 3.0);
  const CellStats one = FinishCell(SumsOf({7.5}), t95);
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 7.5);
  EXPECT_EQ(one.stddev, 0.0);
  EXPECT_EQ(one.ci95, 0.0);
  const CellStats none = FinishCell(OnePassSums{}, t95);
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.stddev) && std::isnan(none.ci95));
}

TEST(CellStats, MergedHalvesAreTheSumsOfBoth) {
  OnePassSums a = SumsOf({1, 8, 2}), b = SumsOf({5, -3});
  a.Merge(b);
  const OnePassSums all = SumsOf({1, 8, 2, 5, -3});
  EXPECT_EQ(a.n, all.n);
  EXPECT_EQ(a.sum, all.sum);
  EXPECT_EQ(a.sum2, all.sum2);
  EXPECT_EQ(a.min, -3.0);
  EXPECT_EQ(a.max, 8.0);
}

TEST(T95, TheTableThenZ) {
  T95Cache t95;
  for (int64_t df : {1, 2, 7, 30, 999, 1000}) {
    EXPECT_EQ(T95Factor(df), StudentT95(static_cast<int>(df))) << df;
    EXPECT_EQ(t95(df), T95Factor(df)) << df;
  }
  EXPECT_EQ(T95Factor(kT95MaxDf + 1), kZ975);
  EXPECT_EQ(t95(5000), kZ975);
  EXPECT_NEAR(T95Factor(1), 12.706204736174705, 1e-12);
}

TEST(PairedT, AgainstMpmath) {
  // Differences 1..5: mean 3, variance 2.5, se √0.5, df 4.
  const std::vector<double> d = {1, 2, 3, 4, 5};
  const PairedResult r = PairedTTest(Summarize(d.data(), 5));
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.ci95, 1.9632431614775577, 1e-12);
  EXPECT_NEAR(r.p, 0.013235599563682690, 1e-12);
  const std::vector<double> same = {2, 2, 2};
  const PairedResult exact = PairedTTest(Summarize(same.data(), 3));
  EXPECT_EQ(exact.ci95, 0.0);
  EXPECT_EQ(exact.p, 0.0);
  EXPECT_FALSE(PairedTTest(Summarize(d.data(), 1)).valid);
}

TEST(SampleStddev, RootOfTheVarianceNanBelowTwo) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  EXPECT_EQ(SampleStddev(Summarize(x.data(), 5)), std::sqrt(2.5));
  EXPECT_TRUE(std::isnan(SampleStddev(Summarize(x.data(), 1))));
}

}  // namespace
}  // namespace dpw::stats
