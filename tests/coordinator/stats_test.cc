// Student's t distribution and Welch's test against values computed with mpmath (30
// digits: regularized incomplete beta, findroot) and the store's t95 table.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coordinator/stats/student_t.h"
#include "coordinator/stats/welch.h"

namespace dpw::stats {
namespace {

TEST(StudentT, CdfMatchesMpmath) {
  struct Case {
    double t, df, cdf;
  };
  const Case cases[] = {
      {1.0, 1.0, 0.75},
      {2.0, 2.5, 0.92130425212101701},
      {-1.5, 7.3, 0.087781546401543063},
      {3.0, 30.0, 0.99730501796717403},
      {0.3, 4.5, 0.61123322648028435},
      {0.0, 3.0, 0.5},
  };
  for (const Case& c : cases)
    EXPECT_NEAR(StudentTCdf(c.t, c.df), c.cdf, 1e-13) << "t=" << c.t << " df=" << c.df;
}

TEST(StudentT, QuantileMatchesMpmathForNonIntegerDf) {
  struct Case {
    double df, q975;
  };
  const Case cases[] = {
      {1.0, 12.706204736174705},
      {2.5, 3.5746548420036832},
      {7.3, 2.3450667365477036},
      {30.0, 2.0422724563012383},
      {100.5, 1.9838506553357998},
      {10000.0, 1.9602012398906263},
      {5.8823529411764706, 2.4588237096991469},  // the Welch example below
  };
  for (const Case& c : cases)
    EXPECT_NEAR(StudentTQuantile(0.975, c.df), c.q975, 1e-11) << "df=" << c.df;
  EXPECT_NEAR(StudentTQuantile(0.025, 2.5), -3.5746548420036832, 1e-11);
  EXPECT_EQ(StudentTQuantile(0.5, 4.0), 0.0);
  EXPECT_TRUE(std::isnan(StudentTQuantile(0.0, 4.0)));
  EXPECT_TRUE(std::isnan(StudentTQuantile(0.5, 0.0)));
  EXPECT_TRUE(std::isnan(StudentTCdf(1.0, -1.0)));
}

TEST(StudentT, TheStoreTableIsTheQuantileAndMatchesMpmath) {
  // One source: the t95 table's values are StudentTQuantile's.
  for (int df = 1; df <= 1000; df += 7)
    EXPECT_EQ(StudentT95(df), StudentTQuantile(0.975, df)) << "df=" << df;
  EXPECT_EQ(StudentT95(0), 0.0);
  // t_{0.975, df} for df = 1..30 by mpmath (regularized incomplete beta, 30 digits).
  constexpr double kMpmath[30] = {
      12.706204736174705, 4.3026527297494639, 3.1824463052837096, 2.7764451051977944,
      2.5705818356363155, 2.4469118511449700, 2.3646242515927853, 2.3060041352041667,
      2.2621571627982055, 2.2281388519862747, 2.2009851600916399, 2.1788128296672289,
      2.1603686564627925, 2.1447866879178038, 2.1314495455597757, 2.1199052992212547,
      2.1098155778333171, 2.1009220402410385, 2.0930240544083098, 2.0859634472658648,
      2.0796138447276804, 2.0738730679040262, 2.0686576104190487, 2.0638985616280258,
      2.0595385527532977, 2.0555294386428732, 2.0518305164802856, 2.0484071417952452,
      2.0452296421327043, 2.0422724563012383,
  };
  for (int df = 1; df <= 30; ++df)
    EXPECT_NEAR(StudentT95(df), kMpmath[df - 1], 1e-12 * kMpmath[df - 1]) << "df=" << df;
}

TEST(StudentT, QuantileInvertsCdf) {
  for (double df : {0.7, 1.3, 3.9, 12.2, 57.5})
    for (double p : {0.001, 0.05, 0.3, 0.9, 0.999})
      EXPECT_NEAR(StudentTCdf(StudentTQuantile(p, df), df), p, 1e-12) << df << " " << p;
}

TEST(Summarize, MeanAndSampleVariance) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const SampleSummary s = Summarize(x.data(), 5);
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.variance, 2.5);
  const SampleSummary one = Summarize(x.data(), 1);
  EXPECT_EQ(one.variance, 0.0);
}

TEST(Welch, TextbookExample) {
  // a = 1..5, b = 2, 4, .., 10: diff 3, se √2.5, df 6.25 / 1.0625; mpmath gives
  // p = 0.10753119493062724 and the half-width t_{0.975}(df)·se = 3.8877416437369763.
  const std::vector<double> a = {1, 2, 3, 4, 5}, b = {2, 4, 6, 8, 10};
  const WelchResult w = WelchTest(Summarize(a.data(), 5), Summarize(b.data(), 5));
  ASSERT_TRUE(w.valid);
  EXPECT_DOUBLE_EQ(w.diff, 3.0);
  EXPECT_NEAR(w.se, std::sqrt(2.5), 1e-15);
  EXPECT_NEAR(w.df, 5.8823529411764706, 1e-12);
  EXPECT_NEAR(w.p, 0.10753119493062724, 1e-12);
  EXPECT_NEAR(w.ci95, 3.8877416437369763, 1e-10);
  // Swapping the samples flips the sign only.
  const WelchResult r = WelchTest(Summarize(b.data(), 5), Summarize(a.data(), 5));
  EXPECT_DOUBLE_EQ(r.diff, -3.0);
  EXPECT_DOUBLE_EQ(r.p, w.p);
}

TEST(Welch, EqualVariancesAndSizesGiveStudentDf) {
  const std::vector<double> a = {1, 2, 3, 4}, b = {11, 12, 13, 14};
  const WelchResult w = WelchTest(Summarize(a.data(), 4), Summarize(b.data(), 4));
  EXPECT_NEAR(w.df, 6.0, 1e-12);
  EXPECT_NEAR(w.ci95, StudentT95(6) * std::sqrt(2 * (5.0 / 3) / 4), 1e-10);
  EXPECT_LT(w.p, 1e-4);
}

TEST(Welch, DegenerateSamples) {
  const std::vector<double> c = {7, 7, 7}, d = {9, 9, 9};
  const WelchResult same = WelchTest(Summarize(c.data(), 3), Summarize(c.data(), 3));
  EXPECT_TRUE(same.valid);
  EXPECT_EQ(same.p, 1.0);
  const WelchResult exact = WelchTest(Summarize(c.data(), 3), Summarize(d.data(), 3));
  EXPECT_EQ(exact.p, 0.0);
  EXPECT_EQ(exact.ci95, 0.0);
  EXPECT_EQ(exact.diff, 2.0);
  EXPECT_FALSE(WelchTest(Summarize(c.data(), 1), Summarize(d.data(), 3)).valid);
}

}  // namespace
}  // namespace dpw::stats
