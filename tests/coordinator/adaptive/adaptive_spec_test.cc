#include "coordinator/adaptive/adaptive_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace dpw::adaptive {
namespace {

using ::testing::HasSubstr;

RacingSpec GoodRacing() { return RacingSpec{/*min_seeds=*/3, /*step=*/2, /*max_seeds=*/9, 0.05}; }
HalvingSpec GoodHalving() { return HalvingSpec{/*min_episodes=*/10, /*eta=*/3, /*window=*/5}; }

// Expects `s` to be InvalidArgument with a message starting with `key` and holding `rule`.
void ExpectError(const Status& s, const std::string& key, const std::string& rule) {
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message().rfind(key + ": ", 0), 0u) << s.message();
  EXPECT_THAT(s.message(), HasSubstr(rule));
}

TEST(RacingSpecTest, GoodSpecAndItsBoundariesAreValid) {
  EXPECT_TRUE(Validate(GoodRacing(), 9).ok());
  RacingSpec equal = GoodRacing();
  equal.min_seeds = equal.max_seeds = 2;  // one round of two seeds
  EXPECT_TRUE(Validate(equal, 2).ok());
}

TEST(RacingSpecTest, OneSeedIsAnError) {
  RacingSpec s = GoodRacing();
  s.min_seeds = 1;
  ExpectError(Validate(s, 9), "adaptive.racing.min_seeds", "at least 2");
  s.min_seeds = s.max_seeds = 1;
  ExpectError(Validate(s, 9), "adaptive.racing.min_seeds", "at least 2");
}

TEST(RacingSpecTest, MinSeedsAboveMaxSeedsIsAnError) {
  RacingSpec s = GoodRacing();
  s.min_seeds = 10;
  ExpectError(Validate(s, 20), "adaptive.racing.min_seeds",
              "must not exceed max_seeds (min_seeds = 10 > max_seeds = 9)");
}

TEST(RacingSpecTest, MaxSeedsAboveTheSweepsSeedsIsAnError) {
  ExpectError(Validate(GoodRacing(), 8), "adaptive.racing.max_seeds",
              "must not exceed the sweep's seeds (max_seeds = 9 > seeds = 8)");
}

TEST(RacingSpecTest, StepBelowOneIsAnError) {
  RacingSpec s = GoodRacing();
  s.step = 0;
  ExpectError(Validate(s, 9), "adaptive.racing.step", "at least 1");
}

TEST(RacingSpecTest, AlphaOutsideTheOpenUnitIntervalIsAnError) {
  for (double alpha : {0.0, 1.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    RacingSpec s = GoodRacing();
    s.alpha = alpha;
    ExpectError(Validate(s, 9), "adaptive.racing.alpha", "must be in (0, 1)");
  }
  RacingSpec tiny = GoodRacing();
  tiny.alpha = 1e-300;
  EXPECT_TRUE(Validate(tiny, 9).ok());
}

TEST(HalvingSpecTest, GoodSpecAndItsBoundariesAreValid) {
  EXPECT_TRUE(Validate(GoodHalving(), 300).ok());
  HalvingSpec s = GoodHalving();
  s.window = s.min_episodes;
  EXPECT_TRUE(Validate(s, 30).ok());  // exactly two rungs: 10 and 30
  s.window = 1;
  EXPECT_TRUE(Validate(s, 30).ok());
}

TEST(HalvingSpecTest, EtaOfOneOrLessIsAnError) {
  for (int64_t eta : {1, 0, -3}) {
    HalvingSpec s = GoodHalving();
    s.eta = eta;
    ExpectError(Validate(s, 300), "adaptive.halving.eta", "must be greater than 1");
  }
}

TEST(HalvingSpecTest, FirstRungBeyondEpisodesIsAnError) {
  HalvingSpec s = GoodHalving();
  s.min_episodes = 301;
  s.window = 1;
  ExpectError(Validate(s, 300), "adaptive.halving.min_episodes",
              "the first rung is beyond episodes (min_episodes = 301 > episodes = 300)");
}

TEST(HalvingSpecTest, FewerThanTwoRungsIsAnError) {
  HalvingSpec s = GoodHalving();  // 10 · 3 = 30
  ExpectError(Validate(s, 29), "adaptive.halving.min_episodes", "halving needs two rungs");
  ExpectError(Validate(s, 10), "adaptive.halving.min_episodes", "10 · 3 > episodes = 10");
}

TEST(HalvingSpecTest, MinEpisodesBelowOneIsAnError) {
  HalvingSpec s = GoodHalving();
  s.min_episodes = 0;
  ExpectError(Validate(s, 300), "adaptive.halving.min_episodes", "at least 1");
}

TEST(HalvingSpecTest, WindowOutsideOneToMinEpisodesIsAnError) {
  for (int64_t window : {0, 11}) {
    HalvingSpec s = GoodHalving();
    s.window = window;
    ExpectError(Validate(s, 300), "adaptive.halving.window", "must be in [1, min_episodes]");
  }
}

TEST(HalvingSpecTest, HugeEtaDoesNotOverflow) {
  HalvingSpec s = GoodHalving();
  s.eta = std::numeric_limits<int64_t>::max();
  ExpectError(Validate(s, 300), "adaptive.halving.min_episodes", "halving needs two rungs");
}

TEST(AdaptiveSpecTest, NeitherMethodIsAPlainSweep) {
  EXPECT_TRUE(Validate(AdaptiveSpec{}, SweepShape{1, 1}).ok());
}

TEST(AdaptiveSpecTest, EachMethodIsValidatedAgainstTheSweep) {
  AdaptiveSpec racing;
  racing.racing = GoodRacing();
  EXPECT_TRUE(Validate(racing, SweepShape{9, 1}).ok());
  ExpectError(Validate(racing, SweepShape{8, 1000}), "adaptive.racing.max_seeds", "seeds = 8");
  AdaptiveSpec halving;
  halving.halving = GoodHalving();
  EXPECT_TRUE(Validate(halving, SweepShape{1, 30}).ok());
  ExpectError(Validate(halving, SweepShape{1000, 29}), "adaptive.halving.min_episodes",
              "two rungs");
}

TEST(AdaptiveSpecTest, BothMethodsTogetherAreEachChecked) {
  AdaptiveSpec both;
  both.racing = GoodRacing();
  both.halving = GoodHalving();
  EXPECT_TRUE(Validate(both, SweepShape{9, 300}).ok());
  both.racing->alpha = 1.5;
  ExpectError(Validate(both, SweepShape{9, 300}), "adaptive.racing.alpha", "(0, 1)");
  both.racing = GoodRacing();
  ExpectError(Validate(both, SweepShape{9, 29}), "adaptive.halving.min_episodes", "two rungs");
}

}  // namespace
}  // namespace dpw::adaptive
