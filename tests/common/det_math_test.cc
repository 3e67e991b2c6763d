#include "common/det_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/rng.h"

namespace dpw {
namespace {

void ExpectClose(double x, double tol) {
  double s, c;
  SinCos(x, &s, &c);
  ASSERT_NEAR(s, std::sin(x), tol) << "x = " << x;
  ASSERT_NEAR(c, std::cos(x), tol) << "x = " << x;
}

TEST(SinCos, MatchesLibmOnTheHeadingRange) {
  Rng rng(1);
  for (int i = 0; i < 200000; ++i) ExpectClose(rng.Uniform(0, 2 * M_PI), 2.3e-16);
  for (int i = 0; i < 20000; ++i) ExpectClose(rng.Uniform(-20, 20), 4.5e-16);
}

TEST(SinCos, MatchesLibmFarOut) {
  Rng rng(2);
  for (int i = 0; i < 20000; ++i) ExpectClose(rng.Uniform(-1e5, 1e5), 1e-15);
}

TEST(SinCos, ExactPointsAndQuadrants) {
  double s, c;
  SinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  for (int q = -8; q <= 8; ++q) ExpectClose(q * M_PI_2, 3e-16);
  for (int q = -8; q <= 8; ++q) ExpectClose(q * M_PI_4, 3e-16);
}

TEST(SinCos, KnownBitsArePinned) {
  // The implementation is plain IEEE arithmetic: these bits are the same on every host.
  double s, c;
  SinCos(1.0, &s, &c);
  EXPECT_EQ(s, 0.8414709848078965);
  EXPECT_EQ(c, 0.5403023058681398);
  SinCos(5.5, &s, &c);
  EXPECT_NEAR(s, -0.7055403255703919, 2.3e-16);
  EXPECT_NEAR(c, 0.70866977429126, 2.3e-16);
}

// Returns |a − b| / |b|.
double RelErr(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

TEST(DetLog, MatchesLibm) {
  Rng rng(3);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // log-uniform over [1e-300, 1e300], and uniform near 1 where ln x is small.
    const double x = i % 2 ? std::exp(rng.Uniform(-690, 690)) : rng.Uniform(0.5, 2.0);
    if (x == 1.0) continue;
    worst = std::max(worst, RelErr(DetLog(x), std::log(x)));
  }
  EXPECT_LT(worst, 4e-16);
  EXPECT_EQ(DetLog(1.0), 0.0);
  EXPECT_EQ(DetLog(2.0), std::log(2.0));
  EXPECT_TRUE(std::isnan(DetLog(-1.0)));
  EXPECT_TRUE(std::isinf(DetLog(0.0)) && DetLog(0.0) < 0);
  EXPECT_NEAR(DetLog(5e-324), std::log(5e-324), 1e-12);  // subnormal
}

TEST(DetExp, MatchesLibm) {
  Rng rng(4);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? rng.Uniform(-700, 700) : rng.Uniform(-1, 1);
    worst = std::max(worst, RelErr(DetExp(x), std::exp(x)));
  }
  EXPECT_LT(worst, 4e-16);
  EXPECT_EQ(DetExp(0.0), 1.0);
  EXPECT_EQ(DetExp(1000.0), INFINITY);
  EXPECT_EQ(DetExp(-1000.0), 0.0);
  // exp(log x) comes back within a few ulps.
  for (double x : {0.05, 0.5, 1e-3, 10.0, 12345.678})
    EXPECT_LT(RelErr(DetExp(DetLog(x)), x), 1e-15) << x;
}

}  // namespace
}  // namespace dpw
