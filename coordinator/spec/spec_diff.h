// The difference between two parsed specs of one sweep, for people, and whether a new
// spec only adds jobs to those a sweep has: the rule under which a sweep may grow.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/spec/sweep_spec.h"

namespace dpw {

// One difference between two parsed specs. Value type.
struct SpecChange {
  enum class Kind {
    kAdds,     // defines more jobs: seeds, grid values or samples added
    kRemoves,  // defines fewer: seeds, grid values or samples removed
    kAlters,   // changes what jobs are: task, episodes, params, grid keys, sample settings
    kNoJobs,   // defines no job: description, max_attempts, job_timeout
  };
  Kind kind = Kind::kAlters;
  std::string what;  // e.g. "episodes 300 → 400", "seeds 5..9 removed", "grid.lambda: 0.5 removed"
};

// Returns every difference of `after` from `before` (the parsed specs, so comments,
// formatting and key order within a table are no difference), in the order task,
// episodes, seeds, params, grid, sample, then what defines no job.
std::vector<SpecChange> DiffSweepSpecs(const SweepSpec& before, const SweepSpec& after);

// Returns the `what` of every change, joined with "; ".
std::string JoinChanges(const std::vector<SpecChange>& changes);

// How a sweep's stored jobs compare with a new spec's. Value type.
struct GrowthPlan {
  std::vector<size_t> added;  // indexes into the new jobs of those not stored, in order
  size_t missing = 0;         // stored jobs that the new spec does not have
};

// Returns which of `new_jobs` are not among `stored_ids` and how many stored ids are not
// among the new jobs' ids. A sweep may take the new spec iff missing == 0.
GrowthPlan PlanGrowth(const std::vector<std::string>& stored_ids,
                      const std::vector<SweepJob>& new_jobs);

// The same for the jobs of an expansion (`added` holds their indexes), with the stored
// ids held once in a sorted index rather than a set of strings.
GrowthPlan PlanGrowth(const std::vector<std::string>& stored_ids, const SweepExpansion& new_jobs);

// Returns the refusal of a spec for sweep `name` that would change or drop `missing` of
// its jobs: "sweep NAME already exists and this spec would change N of its jobs:
// episodes 300 → 400; use a new sweep name (done jobs with the same parameters are
// reused)" ("drop N jobs" when every job-defining change removes jobs).
std::string GrowthRefusal(const std::string& name, size_t missing,
                          const std::vector<SpecChange>& changes);

}  // namespace dpw
