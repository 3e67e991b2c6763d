#include "common/det_math.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace dpw
