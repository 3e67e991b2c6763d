// The paired t-test of coordinator/stats/paired_t.h over two samples (racing's use).
#include "coordinator/stats/paired_t.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace dpw::stats {
namespace {

// Student (1908) / Cushny & Peebles: extra hours of sleep of 10 patients under two drugs
// (R's `sleep` data). R: t.test(g2, g1, paired = TRUE) gives t = 4.0621, df = 9,
// p = 0.002833; the digits below are from integrating the t density with mpmath at 40
// digits (independent of the incomplete beta the code uses).
const std::vector<double> kDrug1 = {0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
const std::vector<double> kDrug2 = {1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};

TEST(PairedTTest, MatchesTheSleepDataTextbookExample) {
  const PairedResult r = PairedTTest(kDrug2, kDrug1);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.mean, 1.58, 1e-14);
  EXPECT_NEAR(r.sd, 1.2299954832798731, 1e-13);
  EXPECT_NEAR(r.t, 4.0621276833820365, 1e-12);
  EXPECT_EQ(r.df, 9.0);
  EXPECT_NEAR(r.p, 0.0028328901973842711, 1e-14);
  EXPECT_NEAR(r.t, 4.0621, 5e-5);  // the textbook's rounding
  EXPECT_NEAR(r.p, 0.002833, 5e-7);
}

TEST(PairedTTest, SwappingTheSamplesNegatesTAndKeepsP) {
  const PairedResult ab = PairedTTest(kDrug2, kDrug1);
  const PairedResult ba = PairedTTest(kDrug1, kDrug2);
  EXPECT_EQ(ba.t, -ab.t);
  EXPECT_EQ(ba.mean, -ab.mean);
  EXPECT_EQ(ba.p, ab.p);
}

TEST(PairedTTest, EqualDifferencesAreExact) {
  const PairedResult shifted = PairedTTest({3.0, 5.0, 8.0}, {1.0, 3.0, 6.0});
  EXPECT_EQ(shifted.mean, 2.0);
  EXPECT_EQ(shifted.sd, 0.0);
  EXPECT_TRUE(std::isinf(shifted.t) && shifted.t > 0);
  EXPECT_EQ(shifted.p, 0.0);
  const PairedResult same = PairedTTest({3.0, 5.0, 8.0}, {3.0, 5.0, 8.0});
  EXPECT_EQ(same.t, 0.0);
  EXPECT_EQ(same.p, 1.0);
}

TEST(PairedTTest, TwoPairsHaveOneDegreeOfFreedom) {
  // d = (1, 3): mean 2, sd √2, t = 2 / (√2/√2) = 2; with df = 1 (Cauchy),
  // p = 1 − 2·atan(2)/π.
  const PairedResult r = PairedTTest({1.0, 3.0}, {0.0, 0.0});
  EXPECT_EQ(r.df, 1.0);
  EXPECT_NEAR(r.t, 2.0, 1e-15);
  EXPECT_NEAR(r.p, 1.0 - 2.0 * std::atan(2.0) / M_PI, 1e-14);
}

}  // namespace
}  // namespace dpw::stats
