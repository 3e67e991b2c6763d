// The conformance test every environment passes: random roll-outs keep observations in
// the box and rewards finite, and the same streams give the same trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/job.h"
#include "envs/room3d/room3d.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "tests/tasks/chain/chain.h"

namespace dpw {
namespace {

template <class Env>
std::vector<double> Rollouts(Env& env, uint64_t seed, int episodes) {
  Rng place(seed), dyn(seed + 1), act(seed + 2);
  std::vector<double> trace;
  const auto obox = env.observation_box();
  const auto abox = env.action_box();
  typename Env::Obs o;
  for (int e = 0; e < episodes; ++e) {
    o = env.Reset(place);
    for (int64_t t = 0; t < env.max_steps(); ++t) {
      for (int d = 0; d < Env::kObsDim; ++d) {
        EXPECT_GE(o[d], obox.lo[d]);
        EXPECT_LE(o[d], obox.hi[d]);
        trace.push_back(o[d]);
      }
      typename Env::Action a;
      for (int d = 0; d < Env::kActDim; ++d) a[d] = act.Uniform(abox.lo[d], abox.hi[d]);
      const StepResult r = env.Step(a, dyn, &o);
      EXPECT_TRUE(std::isfinite(r.reward));
      trace.push_back(r.reward);
      if (r.terminal) break;
    }
  }
  return trace;
}

template <class Env>
void Conforms(const std::function<Env()>& make) {
  Env a = make(), b = make();
  const auto ta = Rollouts(a, 5, 20);
  const auto tb = Rollouts(b, 5, 20);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) ASSERT_EQ(ta[i], tb[i]);
  Env c = make();
  EXPECT_NE(Rollouts(c, 6, 20), ta);
}

TEST(EnvConformance, TreasureHuntVariants) {
  for (const char* v : {"plain", "noise", "hole", "hole_noise"}) {
    SCOPED_TRACE(v);
    auto job = MakeJob(TreasureHuntSchema(), {{"variant", std::string(v)}, {"max_steps", int64_t{60}}}, 0, 1);
    ASSERT_TRUE(job.ok());
    const auto cfg = TreasureHuntConfig::FromParamSet(job->params);
    Conforms<TreasureHunt>([&] { return TreasureHunt(cfg); });
  }
}

TEST(EnvConformance, Room3d) {
  Room3dConfig cfg;
  cfg.max_steps = 40;
  auto make = [&] {
    auto env = room3d::Room3d::Create(cfg);
    EXPECT_TRUE(env.ok()) << env.status().message();
    return std::move(env).value();
  };
  Conforms<room3d::Room3d>(make);
}

// The test-only task of tests/tasks/chain/.
TEST(EnvConformance, Chain) {
  auto job = MakeJob(ChainSchema(), {{"chain_length", 3.0}}, 0, 1);
  ASSERT_TRUE(job.ok()) << job.status().message();
  const auto cfg = ChainConfig::FromParamSet(job->params);
  Conforms<Chain>([&] { return Chain(cfg); });
}

}  // namespace
}  // namespace dpw
