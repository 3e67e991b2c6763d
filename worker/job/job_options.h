// The command-line options that define one job (--task, --seed, --episodes and one
// option per parameter of any task), shared by `run-one` and `render`.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/status.h"

namespace dpw {

// Registers and reads the job options of one subcommand. Must outlive the parse (the
// options write into it). Not copyable.
class JobOptions {
 public:
  JobOptions() = default;
  JobOptions(const JobOptions&) = delete;
  JobOptions& operator=(const JobOptions&) = delete;

  // Registers --task, --seed, --episodes (all required) and one option per parameter on
  // `cmd`. `episodes_min` is the least number of episodes accepted (1 for run-one; 0 for
  // render, which may train none). `tasks`, when not empty, are the only tasks offered
  // (listed in --task's help, their parameters alone added); else every task.
  void AddTo(CLI::App* cmd, int64_t episodes_min, const std::string& episodes_help,
             const std::vector<std::string>& tasks = {});

  // Returns the job the parsed options give, or an error naming the option and the rule.
  // With 0 episodes (only when episodes_min is 0) the job is validated as for 1 episode
  // and returned with episodes = 0.
  StatusOr<Job> Build() const;

  // Forgets every value parsed so far (for another parse by the same CLI::App, after its
  // clear(); the fuzz target of tests/fuzz does that).
  void Reset() {
    task_.clear();
    seed_.clear();
    episodes_.clear();
    params_.clear();
  }

 private:
  std::string task_, seed_, episodes_;
  int64_t episodes_min_ = 1;
  std::map<std::string, std::string> params_;  // snake_case name → text given
};

}  // namespace dpw
