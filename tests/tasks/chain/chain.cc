// The chain's schema side: its parameters, written once, and its registration.
#include "tests/tasks/chain/chain.h"

#include <algorithm>

#include "envs/task_params.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

const TaskParams<ChainConfig>& Params() {
  static const TaskParams<ChainConfig> p = [] {
    TaskParams<ChainConfig> t;
    t.Real("chain_length", &ChainConfig::chain_length, 0, true, 1000, false,
           "length of the chain (the start is 0)");
    t.Real("goal_reward", &ChainConfig::goal_reward, -1e308, false, 1e308, false,
           "reward on reaching the end (terminal)");
    t.Int("max_steps", &ChainConfig::max_steps, 1, 100000000, "step cap per episode (truncation)");
    return t;
  }();
  return p;
}

TaskSchema BuildSchema() {
  TaskSchema t;
  t.name = "chain";
  t.help = "test-only 1-D chain: step along it, reward at the end";
  t.params = Params().defs();
  return t;
}

}  // namespace

const TaskSchema& ChainSchema() {
  static const TaskSchema schema = BuildSchema();
  return schema;
}

DPW_REGISTER_TASK(chain, &ChainSchema, Chain::kObsDim, Chain::kActDim);

ChainConfig ChainConfig::FromParamSet(const ParamSet& s) { return Params().Read(s); }

Chain::Obs Chain::Reset(Rng& /*placement*/) {
  pos_ = 0.0;
  return {pos_};
}

StepResult Chain::Step(const Action& a, Rng& /*dynamics*/, Obs* next) {
  pos_ = std::min(std::max(pos_ + a[0], 0.0), cfg_.chain_length);
  *next = {pos_};
  if (pos_ >= cfg_.chain_length) return {cfg_.goal_reward, true};
  return {0.0, false};
}

}  // namespace dpw
