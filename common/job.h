// A job: one learning run (task, complete parameter set, seed, episodes).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/param.h"
#include "common/status.h"

namespace dpw {

// A task's name and the definitions of its environment's parameters. Value type.
struct TaskSchema {
  std::string name;
  std::string help;
  std::vector<ParamDef> params;
  // When set, the check of rules that tie several parameters together, run by MakeJob on
  // the complete parameter set: ok, or an error naming the parameters and the rule.
  Status (*validate)(const ParamSet& params) = nullptr;
};

// Returns the definitions of the evaluation parameters every task takes: eval_every
// (0 = off) and eval_episodes.
std::vector<ParamDef> EvaluationParamDefs();

// Returns every parameter definition of a job of `task`: learner, evaluation, env.
std::vector<ParamDef> JobParamDefs(const TaskSchema& task);

// One job. Its identity is (task, params, seed, episodes). Value type.
struct Job {
  std::string task;
  ParamSet params;  // complete: defaults filled in
  uint64_t seed = 0;
  int64_t episodes = 0;
};

// Largest number of episodes a job may have.
inline constexpr int64_t kMaxEpisodes = 100000000;

// Returns the job of `task` with parameters `given` (others take their defaults), or an
// error naming the key and the rule: unknown parameter, bad value, parameters that do not
// fit together (the task's validate), seed < 0, episodes outside [1, kMaxEpisodes].
StatusOr<Job> MakeJob(const TaskSchema& task, const std::map<std::string, ParamValue>& given,
                      int64_t seed, int64_t episodes);

}  // namespace dpw
