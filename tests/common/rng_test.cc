#include "common/rng.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace dpw {
namespace {

TEST(SplitMix64, KnownValues) {
  // SplitMix64 of the state 0 advanced once (reference implementation's first output).
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_NE(SplitMix64(1), SplitMix64(2));
}

TEST(DeriveSeed, StreamsAndSeedsDiffer) {
  std::set<uint64_t> seen;
  for (uint64_t seed = 0; seed < 100; ++seed)
    for (auto s : {RngStream::kLearner, RngStream::kDynamics, RngStream::kPlacement,
                   RngStream::kEvaluation})
      seen.insert(DeriveSeed(seed, s));
  EXPECT_EQ(seen.size(), 400u);
}

TEST(Rng, SpecifiedSequence) {
  // std::mt19937_64's sequence is fixed by the standard: the 10000th output of the
  // default-seeded engine is 9981545732273789042.
  Rng rng(5489u);
  uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = rng.NextU64();
  EXPECT_EQ(x, 9981545732273789042ULL);
}

TEST(Rng, Uniform01InRangeAndSameForSameSeed) {
  Rng a(42), b(42);
  for (int i = 0; i < 100000; ++i) {
    const double u = a.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_EQ(u, b.Uniform01());
  }
}

TEST(Rng, UniformIndexCoversRangeEvenly) {
  Rng rng(7);
  std::vector<int> count(6, 0);
  for (int i = 0; i < 60000; ++i) {
    const uint64_t k = rng.UniformIndex(6);
    ASSERT_LT(k, 6u);
    ++count[k];
  }
  for (int c : count) EXPECT_NEAR(c, 10000, 500);
  EXPECT_EQ(rng.UniformIndex(1), 0u);
}

}  // namespace
}  // namespace dpw
