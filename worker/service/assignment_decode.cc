#include "worker/service/assignment_decode.h"

#include <cstdint>
#include <cstring>
#include <map>
#include <string>

#include "common/job_id.h"
#include "common/quote.h"
#include "envs/task_registry.h"

namespace dpw {
StatusOr<Job> DecodeJob(const dpw_idl_JobAssignment& a) {
  const std::string task(a.task);
  const TaskSchema* schema = FindTask(task);
  if (schema == nullptr) return Status::InvalidArgument("unknown task " + Quote(task));
  std::map<std::string, ParamValue> given;
  for (uint32_t i = 0; i < a.params._length; ++i) {
    const dpw_idl_Param& p = a.params._buffer[i];
    switch (dds::RawEnum(p.kind)) {
      case dpw_idl_PARAM_INT:
        given[p.name] = static_cast<int64_t>(p.int_value);
        break;
      case dpw_idl_PARAM_REAL:
        given[p.name] = p.real_value;
        break;
      case dpw_idl_PARAM_STRING:
        given[p.name] = std::string(p.string_value);
        break;
      default:
        return Status::InvalidArgument("parameter " + KeyText(p.name) + ": bad kind");
    }
  }
  if (a.seed > static_cast<uint64_t>(INT64_MAX))
    return Status::InvalidArgument("seed out of range");
  auto job = MakeJob(*schema, given, static_cast<int64_t>(a.seed), a.episodes);
  if (!job.ok()) return job.status();
  // The id names the complete job: a mismatch means the two ends disagree on defaults, or
  // a forged sample. The right id is not echoed (it would help forge one).
  if (JobId(*job) != a.job_id)
    return Status::InvalidArgument(
        "job id does not match its parameters (coordinator and worker versions differ?)");
  return job;
}

}  // namespace dpw
