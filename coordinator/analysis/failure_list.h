// The list of a sweep's failed jobs, as every command prints it: each job's cell and
// seed, its error, its id and attempts.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/store/results_reader.h"

namespace dpw {

// Returns "lambda=0.5 variant=hole seed=3: <error> (job 1a2b3c4d…, 3 attempts)": the cell's
// values with the keys of `key_order` first (in that order; others after, by name), then
// the seed, the error (with control characters escaped), the id's first 8 digits and the
// attempts.
std::string FailureLine(const FailedJob& job, const std::vector<std::string>& key_order);

// Writes "N job(s) failed:" and one indented FailureLine per failed job of `sweep` (at
// most `limit`, then "  … and K more") to `out`; nothing when none failed. Sets *count
// (when given) to N.
Status WriteFailures(ResultsReader& store, const std::string& sweep,
                     const std::vector<std::string>& key_order, int64_t limit, std::FILE* out,
                     int64_t* count = nullptr);

}  // namespace dpw
