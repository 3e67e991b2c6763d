// A test-only task, "chain": a one-dimensional chain, position in [0, chain_length],
// each action a step in [-1, 1], goal_reward on reaching the far end (terminal), nothing
// otherwise. Defined here only, it proves that a task is one registration: its schema
// (chain.cc) and its runner (chain_runner.cc) register themselves, and nothing outside
// tests/tasks/ names it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/param.h"
#include "common/rng.h"
#include "common/status.h"
#include "envs/env.h"

namespace dpw {

// The chain's values, each a parameter. Value type.
struct ChainConfig {
  double chain_length = 6.0;  // the chain is [0, chain_length]; the start is 0
  double goal_reward = 10.0;  // reward on reaching chain_length (terminal)
  int64_t max_steps = 40;     // step cap (truncation)

  // Returns the configuration read from a complete job parameter set of task chain.
  static ChainConfig FromParamSet(const ParamSet& set);
};

// Returns the schema of task "chain".
const TaskSchema& ChainSchema();

// The environment. Satisfies the interface of envs/env.h. Value type.
class Chain {
 public:
  static constexpr int kObsDim = 1;
  static constexpr int kActDim = 1;
  using Obs = Vec<kObsDim>;
  using Action = Vec<kActDim>;

  // Builds the chain of `config`.
  explicit Chain(const ChainConfig& config) : cfg_(config) {}

  // Returns [0, chain_length].
  Box<kObsDim> observation_box() const { return {{0.0}, {cfg_.chain_length}}; }
  // Returns the step range [-1, 1).
  Box<kActDim> action_box() const { return {{-1.0}, {1.0}}; }
  // Returns the step cap.
  int64_t max_steps() const { return cfg_.max_steps; }
  // No shaping: a no-op.
  void set_training(bool) {}
  // Returns the start, 0 (the placement stream is unused).
  Obs Reset(Rng& placement);
  // Moves by a[0], clipped to the chain; goal_reward (terminal) at its end, else 0.
  StepResult Step(const Action& a, Rng& dynamics, Obs* next);
  // Appends nothing: Reset sets the whole episode state.
  void SaveBoundaryState(std::vector<uint8_t>* /*out*/) const {}
  // Restores what SaveBoundaryState wrote; an error for any byte.
  Status LoadBoundaryState(const std::vector<uint8_t>& bytes) {
    if (bytes.empty()) return Status::Ok();
    return Status::Corruption("chain state: " + std::to_string(bytes.size()) + " unexpected bytes");
  }

 private:
  ChainConfig cfg_;
  double pos_ = 0.0;
};

}  // namespace dpw
