// Treasure Hunt (docs/design.md §4.1): walls, treasure, hole, noise, step cap.
#include "envs/treasure_hunt/treasure_hunt.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/job.h"

namespace dpw {
namespace {

constexpr double kPi = 3.14159265358979323846;

TreasureHuntConfig Config(const std::string& variant) {
  auto job = MakeJob(TreasureHuntSchema(), {{"variant", variant}}, 0, 1);
  EXPECT_TRUE(job.ok());
  return TreasureHuntConfig::FromParamSet(job->params);
}

TEST(TreasureHunt, DefaultsAreThePapers) {
  const TreasureHuntConfig c = Config("plain");
  EXPECT_EQ(c.room_size, 15.0);
  EXPECT_EQ(c.treasure_x, 15.0);
  EXPECT_EQ(c.treasure_y, 15.0);
  EXPECT_EQ(c.treasure_radius, 1.0);
  EXPECT_EQ(c.treasure_reward, 1000.0);
  EXPECT_EQ(c.hole_radius, 2.0);
  EXPECT_EQ(c.hole_reward, -500.0);
  EXPECT_EQ(c.step_reward, -1.0);
  EXPECT_EQ(c.noise_scale, 0.5);
  EXPECT_EQ(c.max_steps, 500);
  EXPECT_FALSE(c.noise);
  EXPECT_FALSE(c.hole);
  EXPECT_TRUE(Config("hole_noise").noise);
  EXPECT_TRUE(Config("hole_noise").hole);
  EXPECT_TRUE(Config("noise").noise);
  EXPECT_FALSE(Config("noise").hole);
}

TEST(TreasureHunt, StartsAtOriginAndMovesOneStep) {
  TreasureHunt env(Config("plain"));
  Rng rng(1);
  const auto o = env.Reset(rng);
  EXPECT_EQ(o, (TreasureHunt::Obs{0, 0}));
  TreasureHunt::Obs next;
  const StepResult r = env.Step({kPi / 4}, rng, &next);
  EXPECT_NEAR(next[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(next[1], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminal);
}

TEST(TreasureHunt, WallsClip) {
  TreasureHunt env(Config("plain"));
  Rng rng(1);
  env.Reset(rng);
  TreasureHunt::Obs next;
  env.Step({kPi}, rng, &next);  // west from the corner: stays on x = 0
  EXPECT_EQ(next[0], 0.0);
  EXPECT_NEAR(next[1], 0.0, 1e-15);
  env.Step({1.5 * kPi}, rng, &next);  // south: stays on y = 0
  EXPECT_EQ(next[1], 0.0);
  for (int i = 0; i < 30; ++i) env.Step({0.0}, rng, &next);  // east into the wall
  EXPECT_EQ(next[0], 15.0);
  EXPECT_EQ(next[1], 0.0);
}

TEST(TreasureHunt, TreasureDiskGivesRewardAndEnds) {
  TreasureHuntConfig c = Config("plain");
  c.start_x = 15.0;
  c.start_y = 12.5;  // 2.5 below the treasure
  TreasureHunt env(c);
  Rng rng(1);
  env.Reset(rng);
  TreasureHunt::Obs next;
  StepResult r = env.Step({kPi / 2}, rng, &next);  // to y = 13.5: 1.5 away
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminal);
  r = env.Step({kPi / 2}, rng, &next);  // to y = 14.5: 0.5 away, inside radius 1
  EXPECT_EQ(r.reward, 1000.0);
  EXPECT_TRUE(r.terminal);
}

TEST(TreasureHunt, HoleOnlyInHoleVariants) {
  for (const char* v : {"plain", "noise", "hole", "hole_noise"}) {
    TreasureHuntConfig c = Config(v);
    c.start_x = 4.5;
    c.start_y = 7.5;  // 3 left of the hole's centre
    c.noise_scale = 0.0;  // keep the path exact in noise variants
    TreasureHunt env(c);
    Rng rng(1);
    env.Reset(rng);
    TreasureHunt::Obs next;
    const StepResult r = env.Step({0.0}, rng, &next);  // to x = 5.5: 2.0 from the centre
    if (c.hole) {
      EXPECT_EQ(r.reward, -500.0) << v;
      EXPECT_TRUE(r.terminal) << v;
    } else {
      EXPECT_EQ(r.reward, -1.0) << v;
      EXPECT_FALSE(r.terminal) << v;
    }
  }
}

TEST(TreasureHunt, NoiseStaysWithinHalfAndIsAbsentFromPlain) {
  for (const char* v : {"plain", "noise", "hole", "hole_noise"}) {
    TreasureHuntConfig c = Config(v);
    c.start_x = 2.0;
    c.start_y = 12.0;  // away from walls, hole and treasure
    TreasureHunt env(c);
    Rng rng(9);
    double max_dev = 0.0;
    for (int i = 0; i < 2000; ++i) {
      env.Reset(rng);
      TreasureHunt::Obs next;
      const double theta = rng.Uniform(0, 2 * kPi);
      env.Step({theta}, rng, &next);
      const double dx = next[0] - (2.0 + std::cos(theta));
      const double dy = next[1] - (12.0 + std::sin(theta));
      ASSERT_LE(std::fabs(dx), 0.5 + 1e-12) << v;
      ASSERT_LE(std::fabs(dy), 0.5 + 1e-12) << v;
      max_dev = std::max({max_dev, std::fabs(dx), std::fabs(dy)});
    }
    if (c.noise) {
      EXPECT_GT(max_dev, 0.45) << v;  // the noise is really there, and uses its range
    } else {
      EXPECT_LT(max_dev, 1e-12) << v;
    }
  }
}

TEST(TreasureHunt, BoxesAndStepCap) {
  TreasureHunt env(Config("plain"));
  EXPECT_EQ(env.observation_box().hi, (Vec<2>{15, 15}));
  EXPECT_EQ(env.action_box().lo[0], 0.0);
  EXPECT_NEAR(env.action_box().hi[0], 2 * kPi, 1e-15);
  EXPECT_EQ(env.max_steps(), 500);
}

}  // namespace
}  // namespace dpw
