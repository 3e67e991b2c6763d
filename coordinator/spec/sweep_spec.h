// Sweep specs: a TOML file naming a task, seeds, episodes, fixed parameters, a grid of
// swept parameters and sampled parameters; parsed and validated completely, then
// expanded into jobs.
//
// Format:
//   name     = "fig1-treasure-hunt"  # required; [A-Za-z0-9][A-Za-z0-9._-]{0,63}
//   task     = "treasure_hunt"       # required; a known task
//   seeds    = 500                   # required; a count N (seeds 0..N-1, N >= 1) or a
//                                    #   non-empty list of distinct integers >= 0
//   episodes = 300                   # required; an integer in [1, kMaxEpisodes]
//   description = "..."              # optional string
//   max_attempts = 3                 # optional integer in [1, 100], default 3
//   job_timeout = 60.0               # optional seconds in [1, 604800], default 60
//   [params]                         # optional: fixed values; others take their defaults
//   C = 1.0
//   [grid]                           # optional: cartesian product of every list here
//   lambda = [0.0, 0.25, 0.5]
//   variant = ["plain", "hole"]
//   [sample]                         # optional: `samples` points drawn over the keys here
//   samples = 16                     #   required; an integer in [1, kMaxSweepJobs]
//   sampler = "sobol"                #   "sobol" (scrambled, the default) or "random"
//   sample_seed = 0                  #   optional integer >= 0, default 0
//   alpha = { uniform = [0.05, 0.5] }     # reals: uniform or loguniform (lo > 0)
//   max_steps = { int = [100, 500] }      # integers: int (both ends included)
//   variant = { choice = ["plain", "hole"] }  # any parameter: one of the values
//   [sample.C]                       #   the same as C = { loguniform = [0.1, 10] }
//   loguniform = [0.1, 10]
// The text is at most kMaxSpecBytes (1 MiB) and nests at most kMaxSpecNesting (32) levels
// (coordinator/spec/toml_limits.h), both checked before it is parsed; a sweep has at most
// kMaxSweepJobs jobs, counted before anything is expanded.
// A parameter may be in one of [params], [grid] and [sample]. A range's ends must both be
// valid values of the parameter, lo < hi. Jobs: every grid cell × every distinct sample
// point × every seed; equal sample points (possible with int and choice) count once,
// so a sweep can have fewer than grid cells × samples × seeds jobs. Reals take TOML integers or
// floats; integers take TOML integers (or floats without a fractional part); choices take strings.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/job.h"
#include "common/param.h"
#include "common/status.h"

namespace dpw {

// Looks up a task's schema by name; nullptr if unknown. (The caller passes envs' FindTask.)
using TaskLookup = std::function<const TaskSchema*(const std::string&)>;

// Largest number of jobs one sweep may have.
inline constexpr uint64_t kMaxSweepJobs = 1000000;

// Returns true iff `name` is a valid sweep name: 1..64 characters from [A-Za-z0-9._-]
// starting with a letter or digit (so never "." or ".."; safe as a file name).
bool IsValidSweepName(const std::string& name);
// Returns "" when `name` is a valid sweep name, else why not ("must be …, got '…'").
std::string SweepNameProblem(const std::string& name);

// One key of a spec's [sample] table: how its values are drawn. Value type.
struct SampledParam {
  enum class Dist { kUniform, kLogUniform, kInt, kChoice };
  std::string key;
  Dist dist = Dist::kUniform;
  double lo = 0.0, hi = 0.0;        // kUniform, kLogUniform, kInt: the closed range
  std::vector<ParamValue> choices;  // kChoice: the values, in the order given
};

// A parsed, fully validated sweep spec. Value type.
struct SweepSpec {
  std::string name, task, description;
  std::vector<uint64_t> seeds;  // in the order given (count N → 0..N-1)
  int64_t episodes = 0;
  int64_t max_attempts = 3;
  double job_timeout_s = 60.0;
  // Fixed values, as given but converted to their parameter's kind (validated).
  std::map<std::string, ParamValue> params;
  // Swept values in file order; each list validated, non-empty and without duplicates.
  std::vector<std::pair<std::string, std::vector<ParamValue>>> grid;
  // Sampled values ([sample]): `samples` points drawn by `sampler` ("sobol" or "random")
  // with `sample_seed`; each point is a cell (crossed with the grid and the seeds).
  std::vector<SampledParam> sample;  // in file order; empty: no [sample] table
  int64_t samples = 0;
  std::string sampler = "sobol";
  uint64_t sample_seed = 0;
  std::string source;  // the spec text as given

  // Returns the number of jobs before equal sample points are merged: product of grid
  // list sizes × samples (1 without [sample]) × seeds; saturates at UINT64_MAX.
  uint64_t JobCount() const;
};

// Returns the spec parsed from `toml_text` with tasks resolved by `find_task`, or an
// InvalidArgument error whose one-line message starts with the key path and names the
// rule. `known_tasks`, when given, is listed in the unknown-task error.
StatusOr<SweepSpec> ParseSweepSpec(const std::string& toml_text, const TaskLookup& find_task,
                                   const std::vector<std::string>& known_tasks = {});

// Returns the spec read from the file at `path` and parsed as ParseSweepSpec does; an
// IoError naming the path when the file cannot be read.
StatusOr<SweepSpec> LoadSweepSpec(const std::string& path, const TaskLookup& find_task,
                                  const std::vector<std::string>& known_tasks = {});

// One job of a sweep: its id, the complete job and the grid and sampled values of its
// cell.
struct SweepJob {
  std::string id;
  Job job;
  std::map<std::string, ParamValue> cell;
};

// Returns every job of `spec`, in a deterministic order: grid cells in row-major order of
// the grid keys as given (the first key outermost), then the distinct sample points in
// draw order (SamplePoints, coordinator/spec/sweep_sample.h), seeds innermost. Fails when the task
// is unknown to `find_task`, `spec` did not come from ParseSweepSpec, or a sampled point
// breaks a rule tying parameters together ("sample point N (alpha=…): …").
StatusOr<std::vector<SweepJob>> ExpandSweep(const SweepSpec& spec, const TaskLookup& find_task);

}  // namespace dpw
