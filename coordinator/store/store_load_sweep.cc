// ResultsReader::LoadSweep and ParseStoredSweep: a sweep's row with its stored spec parsed
// once, by the task registry, for every command that needs the spec (the only place that
// parses a stored spec).
#include <optional>
#include <string>
#include <utility>

#include "coordinator/spec/sweep_spec.h"
#include "coordinator/store/results_reader.h"
#include "envs/task_registry.h"

namespace dpw {

LoadedSweep ParseStoredSweep(SweepRecord rec) {
  StatusOr<SweepSpec> spec = ParseSweepSpec(rec.spec, FindTask, TaskNames());
  return LoadedSweep{std::move(rec), std::move(spec)};
}

StatusOr<std::optional<LoadedSweep>> ResultsReader::LoadSweep(const std::string& name) {
  auto rec = GetSweep(name);
  if (!rec.ok()) return rec.status();
  if (!*rec) return std::optional<LoadedSweep>();
  return std::optional<LoadedSweep>(ParseStoredSweep(std::move(**rec)));
}

}  // namespace dpw
