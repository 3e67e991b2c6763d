// The jobs of a sweep spec computed from their index, never held as a list: job i is
// cell i / S with seed seeds[i % S] (S seeds), cells numbered like ExpandSweep's order
// (grid cells in row-major order of the grid keys, the first key outermost, each crossed
// with the distinct sample points in draw order). Memory: the spec's grid, sample points
// and seeds; nothing per job.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/job_id.h"
#include "coordinator/spec/sweep_spec.h"

namespace dpw {

// A spec's jobs by index. Move-only; not thread-safe (it caches the last cell used).
class SweepExpansion {
 public:
  // Returns the expansion of `spec`, every cell checked like ExpandSweep does (so that
  // At never fails): the task must be known to `find_task` and every sample point must
  // satisfy the task's cross-parameter rules.
  static StatusOr<SweepExpansion> Make(const SweepSpec& spec, const TaskLookup& find_task);

  SweepExpansion(SweepExpansion&&) = default;
  SweepExpansion& operator=(SweepExpansion&&) = default;

  // Returns the number of jobs (cells × seeds).
  uint64_t size() const { return cells_ * seeds_.size(); }
  // Returns the number of cells and of seeds.
  uint64_t cells() const { return cells_; }
  uint64_t seeds() const { return seeds_.size(); }
  // Returns the grid and sampled values of cell `c` (< cells()).
  std::map<std::string, ParamValue> Cell(uint64_t c) const;
  // Returns the job of cell `c` with its first seed.
  const Job& CellJob(uint64_t c) const;
  // Returns the id computer of cell `c`'s jobs.
  const CellJobIds& CellIds(uint64_t c) const;
  // Returns the seed of job `i`.
  uint64_t SeedOf(uint64_t i) const { return seeds_[i % seeds_.size()]; }
  // Returns job `i` (< size()).
  Job JobAt(uint64_t i) const;
  // Returns the id of job `i` (JobId(JobAt(i)), faster).
  std::string IdAt(uint64_t i) const;

 private:
  SweepExpansion() = default;
  // Caches cell `c`'s job and ids.
  void Load(uint64_t c) const;

  const TaskSchema* schema_ = nullptr;
  std::map<std::string, ParamValue> params_;
  std::vector<std::pair<std::string, std::vector<ParamValue>>> grid_;
  std::vector<std::string> sample_keys_;
  std::vector<std::vector<ParamValue>> points_;  // distinct sample points (none: one empty)
  std::vector<uint64_t> seeds_;
  int64_t episodes_ = 0;
  uint64_t cells_ = 0;
  // The last cell loaded.
  struct Cached {
    uint64_t cell = UINT64_MAX;
    Job job;
    std::optional<CellJobIds> ids;
  };
  std::unique_ptr<Cached> cache_ = std::make_unique<Cached>();
};

// The jobs of an expansion by id: 24 bytes per job (the id's 128 bits and the index),
// sorted. Value type.
class SweepJobIndex {
 public:
  // Returns the index of every job of `jobs`.
  explicit SweepJobIndex(const SweepExpansion& jobs);
  // Returns the index in the expansion of the job with id `id` (32 hex digits), or
  // std::nullopt when it is not a job of the expansion.
  std::optional<uint64_t> Find(const std::string& id) const;
  // Returns the number of jobs.
  size_t size() const { return entries_.size(); }
  // Returns the index in the expansion of the job of rank `rank` (< size()) in id order.
  uint64_t IndexAt(size_t rank) const { return entries_[rank].index; }

 private:
  struct Entry {
    uint64_t hi, lo;
    uint64_t index;
  };
  std::vector<Entry> entries_;
};

}  // namespace dpw
