// Decoding of a JobAssignment sample into a validated Job: part of the worker's DDS edge
// (it reads a generated DDS type), kept apart so that it can be tested and fuzzed alone.
#pragma once

#include "common/job.h"
#include "common/status.h"
#include "idl/protocol.h"

namespace dpw {

// Returns the Job assignment sample `a` describes, or why it is malformed (unknown task,
// bad parameter kind or value, seed out of range, id not matching the parameters). Reads
// only `a`'s bounded strings and its `params._length` entries; thread-safe.
StatusOr<Job> DecodeJob(const dpw_idl_JobAssignment& a);

}  // namespace dpw
