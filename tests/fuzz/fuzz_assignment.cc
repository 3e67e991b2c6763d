// Fuzz target: the worker's decoding of a JobAssignment sample (worker/assignment_decode).
// Samples are built from the fuzz bytes: strings of any bytes up to the IDL bounds, any
// parameter names, kinds and values, any ids; often a known task, known parameter names
// and the right job id, so that decoding gets past its first checks.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/job_id.h"
#include "envs/task_registry.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_sample.h"
#include "worker/service/assignment_decode.h"

namespace {

using dpw::fuzz::Check;

// The right id of the job `a` describes when it decodes, else "".
std::string RightId(const dpw_idl_JobAssignment& a) {
  const dpw::TaskSchema* schema = dpw::FindTask(a.task);
  if (schema == nullptr || a.seed > static_cast<uint64_t>(INT64_MAX)) return "";
  std::map<std::string, dpw::ParamValue> given;
  for (uint32_t i = 0; i < a.params._length; ++i) {
    const dpw_idl_Param& p = a.params._buffer[i];
    const uint32_t kind = dpw::fuzz::RawEnumOf(p.kind);
    if (kind == dpw_idl_PARAM_INT)
      given[p.name] = static_cast<int64_t>(p.int_value);
    else if (kind == dpw_idl_PARAM_REAL)
      given[p.name] = p.real_value;
    else if (kind == dpw_idl_PARAM_STRING)
      given[p.name] = std::string(p.string_value);
    else
      return "";
  }
  auto job = dpw::MakeJob(*schema, given, static_cast<int64_t>(a.seed), a.episodes);
  return job.ok() ? dpw::JobId(*job) : "";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider p(data, size);
  const auto tasks = dpw::TaskNames();
  const std::string task = tasks[p.ConsumeIntegralInRange<size_t>(0, tasks.size() - 1)];
  const auto defs = dpw::JobParamDefs(*dpw::FindTask(task));
  dpw_idl_JobAssignment a{};
  dpw::fuzz::FillString(p, a.task, task);
  dpw::fuzz::FillString(p, a.worker_id);
  dpw::fuzz::FillString(p, a.coordinator_id);
  a.attempt = p.ConsumeIntegral<uint32_t>();
  a.seed =
      p.ConsumeBool() ? p.ConsumeIntegralInRange<uint64_t>(0, 1000) : p.ConsumeIntegral<uint64_t>();
  a.episodes =
      p.ConsumeBool() ? p.ConsumeIntegralInRange<int64_t>(1, 100) : p.ConsumeIntegral<int64_t>();
  std::vector<dpw_idl_Param> params(p.ConsumeIntegralInRange<size_t>(0, 48));
  for (auto& q : params) {
    const auto& def = defs[p.ConsumeIntegralInRange<size_t>(0, defs.size() - 1)];
    dpw::fuzz::FillString(p, q.name, def.name);
    const uint32_t kind = p.ConsumeIntegralInRange<uint32_t>(0, 3);
    dpw::fuzz::SetRawEnum(&q.kind, kind < 3 ? kind : p.ConsumeIntegral<uint32_t>());
    q.int_value = p.ConsumeIntegral<int64_t>();
    q.real_value = p.ConsumeFloatingPoint<double>();
    dpw::fuzz::FillString(p, q.string_value);
  }
  a.params._length = a.params._maximum = static_cast<uint32_t>(params.size());
  a.params._buffer = params.data();
  a.params._release = false;
  const std::string right = RightId(a);
  dpw::fuzz::FillString(p, a.job_id, right);

  auto job = dpw::DecodeJob(a);
  if (!job.ok()) {
    const std::string msg = job.status().message();
    dpw::fuzz::CheckMessage(msg);
    Check(right.empty() || msg.find(right) == std::string::npos, "error echoes the right id");
    return 0;
  }
  Check(!right.empty() && right == a.job_id, "decoded only with the right id");
  Check(dpw::JobId(*job) == a.job_id, "decoded job has the sample's id");
  Check(job->seed == a.seed && job->episodes == a.episodes, "seed and episodes kept");
  Check(job->task == task, "task kept");
  return 0;
}
