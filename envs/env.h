// The environment interface (docs/design.md §4). Environments are concrete types used as
// template arguments by the job runner (no virtual call per step). An environment type E
// provides:
//
//   static constexpr int kObsDim, kActDim;       // observation and action dimensions
//   using Obs = Vec<kObsDim>; using Action = Vec<kActDim>;
//   Box<kObsDim> observation_box() const;        // where observations lie
//   Box<kActDim> action_box() const;             // where actions are drawn from
//   int64_t max_steps() const;                   // the step cap (truncation, not terminal)
//   void set_training(bool training);            // shaping rewards only while training
//   Obs Reset(Rng& placement);                   // start an episode
//   StepResult Step(const Action& a, Rng& dynamics, Obs* next);  // one action
//
// An environment never sees the learner.
#pragma once

#include <cstdint>

#include "common/box.h"

namespace dpw {

// The outcome of one environment step.
struct StepResult {
  double reward = 0.0;
  bool terminal = false;  // the episode ended in an absorbing state (not truncation)
};

}  // namespace dpw
