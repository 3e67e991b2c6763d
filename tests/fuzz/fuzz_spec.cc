// Fuzz target: a sweep spec's parsing, validation and (when small) expansion.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "coordinator/spec/sweep_spec.h"
#include "envs/task_registry.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using dpw::fuzz::Check;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto spec = dpw::ParseSweepSpec(text, dpw::FindTask, dpw::TaskNames());
  if (!spec.ok()) {
    dpw::fuzz::CheckMessage(spec.status().message());
    return 0;
  }
  Check(spec->JobCount() >= 1 && spec->JobCount() <= dpw::kMaxSweepJobs, "job count");
  Check(dpw::IsValidSweepName(spec->name), "name");
  Check(spec->job_timeout_s >= 1 && spec->job_timeout_s <= 604800, "job_timeout");
  if (spec->JobCount() > 2000) return 0;  // valid, but slow to expand per input
  auto jobs = dpw::ExpandSweep(*spec, dpw::FindTask);
  // A sampled point may break a rule tying parameters together (room3d's geometry); the
  // error names the point.
  if (!jobs.ok() && !spec->sample.empty() &&
      jobs.status().message().rfind("sample point ", 0) == 0) {
    dpw::fuzz::CheckMessage(jobs.status().message());
    return 0;
  }
  Check(jobs.ok(), "a parsed spec expands", jobs.ok() ? "" : jobs.status().message());
  // Equal sample points count once: fewer jobs than the count before expansion.
  Check(spec->sample.empty() ? jobs->size() == spec->JobCount() : jobs->size() <= spec->JobCount(),
        "expansion size");
  std::set<std::string> ids;
  for (const auto& j : *jobs) ids.insert(j.id);
  Check(ids.size() == jobs->size(), "job ids unique");
  return 0;
}
