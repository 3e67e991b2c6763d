// Parameters of the DPW Q-learner (docs/design.md §3), their definitions and defaults.
#pragma once

#include <cstdint>
#include <vector>

#include "common/param.h"

namespace dpw {

// Which count bounds state widening (docs/design.md §3 step 4).
enum class StateRule {
  kGlobal,   // ceil(C n(s,a)^λ) > |S|: Algorithm 2 as written
  kPerPair,  // ceil(C n(s,a)^λ) > states already added from (s,a): the MCTS form
};

// The learner's parameters, validated. Value type.
struct LearnerParams {
  double c = 1.0;              // C > 0: widening constant
  double lambda = 0.0;         // λ ∈ [0, 1): state widening exponent
  double lambda_action = 0.0;  // λ' ∈ [0, 1): action widening exponent
  double alpha = 0.15;         // α ∈ (0, 1]: learning rate
  double gamma = 0.85;         // γ ∈ [0, 1): discount
  int64_t init = 1;            // ≥ 1: pre-simulated states and actions
  double q_init = 0.0;         // Q of every new (s, a)
  StateRule state_rule = StateRule::kGlobal;

  // Returns the learner parameters read from a complete set built with LearnerParamDefs().
  static LearnerParams FromParamSet(const ParamSet& set);
};

// Returns the definitions of the learner's parameters: C, lambda, lambda_action (default
// = lambda), alpha, gamma, init, q_init, state_rule.
std::vector<ParamDef> LearnerParamDefs();

}  // namespace dpw
