#include "worker/learner/widening_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dpw {
namespace {

TEST(WideningSchedule, WidthIsCeilCNPowE) {
  WideningSchedule s(1.0, 0.5);
  EXPECT_EQ(s.Width(1), 1u);
  EXPECT_EQ(s.Width(2), 2u);  // ceil(1.414)
  EXPECT_EQ(s.Width(4), 2u);
  EXPECT_EQ(s.Width(5), 3u);
  EXPECT_EQ(s.Width(100), 10u);
  EXPECT_EQ(s.Width(101), 11u);
  WideningSchedule c3(3.0, 0.25);
  EXPECT_EQ(c3.Width(16), 6u);  // 3 · 2
  EXPECT_EQ(c3.Width(17), 7u);
}

TEST(WideningSchedule, ExceedsEqualsDirectEvaluation) {
  for (double c : {0.5, 1.0, 2.5, 7.0}) {
    for (double e : {0.0, 0.1, 0.25, 1.0 / 3.0, 0.5, 0.75, 0.99}) {
      WideningSchedule s(c, e);
      for (uint64_t m = 0; m < 60; ++m) {
        for (uint64_t n = 0; n < 3000; n += (n < 200 ? 1 : 37)) {
          const bool direct = std::ceil(c * std::pow(static_cast<double>(n), e)) >
                              static_cast<double>(m);
          ASSERT_EQ(s.Exceeds(n, m), direct) << "c=" << c << " e=" << e << " n=" << n
                                             << " m=" << m;
        }
      }
    }
  }
}

TEST(WideningSchedule, ZeroExponentIsConstantWidth) {
  WideningSchedule s(1.0, 0.0);
  EXPECT_FALSE(s.Exceeds(1000000, 1));
  EXPECT_TRUE(s.Exceeds(5, 0));
  EXPECT_EQ(s.Threshold(1), WideningSchedule::kNever);
  WideningSchedule c(2.5, 0.0);  // ceil(2.5) = 3
  EXPECT_TRUE(c.Exceeds(1, 2));
  EXPECT_FALSE(c.Exceeds(1, 3));
}

}  // namespace
}  // namespace dpw
