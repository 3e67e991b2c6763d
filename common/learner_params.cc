#include "common/learner_params.h"

namespace dpw {

std::vector<ParamDef> LearnerParamDefs() {
  std::vector<ParamDef> d;
  // C <= 100: a step adds at most ceil(C) + 1 actions, so no step's widening is unbounded
  // (the paper uses C = 1).
  d.push_back(RealParam("C", 1.0, 0, true, 100, false, "widening constant C"));
  d.push_back(RealParam("lambda", 0.0, 0, false, 1, true,
                        "state widening exponent λ; 0 = fixed discretisation (plain Q-learning)"));
  ParamDef la = RealParam("lambda_action", 0.0, 0, false, 1, true,
                          "action widening exponent λ' (default: the value of lambda)");
  la.default_from = "lambda";
  d.push_back(la);
  d.push_back(RealParam("alpha", 0.15, 0, true, 1, false, "learning rate α"));
  d.push_back(RealParam("gamma", 0.85, 0, false, 1, true, "discount factor γ"));
  // init <= 1000: the start copies the init actions into each of the init states (init²).
  d.push_back(IntParam("init", 1, 1, 1000, "number of pre-simulated states and actions"));
  d.push_back(RealParam("q_init", 0.0, -1e308, false, 1e308, false, "initial Q of every new (s, a)"));
  d.push_back(ChoiceParam("state_rule", "global", {"global", "per_pair"},
                          "state widening bound: |S| (global, Algorithm 2) or states added from "
                          "(s, a) (per_pair, MCTS form)"));
  return d;
}

LearnerParams LearnerParams::FromParamSet(const ParamSet& set) {
  LearnerParams p;
  p.c = set.Real("C");
  p.lambda = set.Real("lambda");
  p.lambda_action = set.Real("lambda_action");
  p.alpha = set.Real("alpha");
  p.gamma = set.Real("gamma");
  p.init = set.Int("init");
  p.q_init = set.Real("q_init");
  p.state_rule = set.Str("state_rule") == "per_pair" ? StateRule::kPerPair : StateRule::kGlobal;
  return p;
}

}  // namespace dpw
