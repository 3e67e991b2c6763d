#include "common/job.h"

#include "common/learner_params.h"

namespace dpw {

std::vector<ParamDef> EvaluationParamDefs() {
  return {
      IntParam("eval_every", 0, 0, kMaxEpisodes,
               "run greedy test episodes after every this many learning episodes (0 = never)"),
      IntParam("eval_episodes", 10, 1, 1000000, "greedy test episodes per evaluation point"),
  };
}

std::vector<ParamDef> JobParamDefs(const TaskSchema& task) {
  std::vector<ParamDef> defs = LearnerParamDefs();
  for (auto& d : EvaluationParamDefs()) defs.push_back(std::move(d));
  for (const auto& d : task.params) defs.push_back(d);
  return defs;
}

StatusOr<Job> MakeJob(const TaskSchema& task, const std::map<std::string, ParamValue>& given,
                      int64_t seed, int64_t episodes) {
  if (seed < 0) return Status::InvalidArgument("seed: must be an integer >= 0, got " + std::to_string(seed));
  if (episodes < 1 || episodes > kMaxEpisodes)
    return Status::InvalidArgument("episodes: must be an integer in [1, " +
                                   std::to_string(kMaxEpisodes) + "], got " +
                                   std::to_string(episodes));
  auto params = ParamSet::Build(JobParamDefs(task), given);
  if (!params.ok()) return params.status();
  if (task.validate != nullptr) {
    if (Status st = task.validate(*params); !st.ok()) return st;
  }
  Job job;
  job.task = task.name;
  job.params = std::move(params).value();
  job.seed = static_cast<uint64_t>(seed);
  job.episodes = episodes;
  return job;
}

}  // namespace dpw
