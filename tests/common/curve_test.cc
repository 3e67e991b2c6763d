#include "common/curve.h"

#include <gtest/gtest.h>

namespace dpw {
namespace {

std::vector<EpisodeStats> Curve() {
  std::vector<EpisodeStats> c(3);
  for (int i = 0; i < 3; ++i) {
    c[i].episode = i;
    c[i].train_return = 10.0 * i - 1;
    c[i].steps = 5 + i;
    c[i].n_states = 2;
    c[i].n_actions = 4;
  }
  c[2].test_return = 3.5;
  return c;
}

TEST(CurveDigest, SameCurveSameDigestAndIncrementalEqualsWhole) {
  const auto c = Curve();
  CurveDigest inc;
  for (const auto& e : c) inc.Add(e);
  EXPECT_EQ(inc.value(), DigestOf(c));
  EXPECT_EQ(DigestOf(c), DigestOf(Curve()));
}

TEST(CurveDigest, AnyFieldChangesIt) {
  const uint64_t base = DigestOf(Curve());
  auto c = Curve();
  c[1].train_return = std::nextafter(c[1].train_return, 1e9);
  EXPECT_NE(DigestOf(c), base);
  c = Curve();
  c[0].test_return = 0.0;
  EXPECT_NE(DigestOf(c), base);
  c = Curve();
  c[2].n_actions += 1;
  EXPECT_NE(DigestOf(c), base);
  c = Curve();
  c.pop_back();
  EXPECT_NE(DigestOf(c), base);
}

TEST(EpisodeStats, HasTestOnlyWhenSet) {
  EpisodeStats e;
  EXPECT_FALSE(e.has_test());
  e.test_return = -2.0;
  EXPECT_TRUE(e.has_test());
}

}  // namespace
}  // namespace dpw
