// A job's checkpoint at an episode boundary and its binary record (docs/checkpoints.md):
// everything a fresh process needs to continue the job bit for bit from that episode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/status.h"
#include "worker/job/episode_loop_state.h"

namespace dpw {

// The record format this build writes and reads.
inline constexpr uint32_t kCheckpointVersion = 1;
// The record's first 8 bytes.
inline constexpr char kCheckpointMagic[8] = {'D', 'P', 'W', 'C', 'K', 'P', 'T', '\0'};
// How many of the last episodes' train returns a summary averages (JobSummary::final_mean)
// and a checkpoint therefore carries.
inline constexpr int64_t kSummaryWindow = 20;

// One job's state after its episodes [0, next_episode). Value type.
struct Checkpoint {
  std::string task;
  std::string job_id;         // JobId(job): 32 lowercase hex digits
  int64_t episodes = 0;       // the job's episodes
  int64_t next_episode = 0;   // the first episode a resume runs, in [0, episodes]
  uint64_t digest_state = 0;  // CurveDigest::value() over the episodes before next_episode
  int64_t total_steps = 0;    // Σ steps of those episodes
  // train_return of the last min(kSummaryWindow, next_episode) episodes, oldest first.
  std::vector<double> recent_returns;
  EpisodeLoopState loop;  // learner, env and random streams
};

// Returns the version-1 record of `c` (little-endian, ends in its FNV-1a 64 checksum).
std::vector<uint8_t> EncodeCheckpoint(const Checkpoint& c);

// Returns the checkpoint in the record [data, data + size) after checking all of it
// against `job`: magic, version, checksum, every length against the bytes left, the task,
// the job id, the episode counts, finite values, the counts against the job's parameters
// (|A0| = init, n(s) = Σ_a n(s,a), |A(s)| = the widening rule's width at n(s), Σ n(s) =
// total steps, states added = Σ children). Returns Corruption for a truncated, damaged or
// foreign record, InvalidArgument for a sound record of another version or another job.
// Never reads outside the range. What it cannot check (A0 and the init states against the
// job's seed, actions inside the action box) EpisodeRunner::RestoreState checks.
StatusOr<Checkpoint> DecodeCheckpoint(const uint8_t* data, size_t size, const Job& job);
// As above, for a whole vector.
StatusOr<Checkpoint> DecodeCheckpoint(const std::vector<uint8_t>& bytes, const Job& job);

// The identifying fields of a record, readable without its job. Value type.
struct CheckpointHeader {
  uint32_t version = 0;
  std::string task;
  std::string job_id;
  int64_t episodes = 0;
  int64_t next_episode = 0;
};

// Returns the header of the record [data, data + size) after checking its magic,
// version, checksum and the header's own lengths (not the job; DecodeCheckpoint does).
StatusOr<CheckpointHeader> PeekCheckpoint(const uint8_t* data, size_t size);

// Returns the FNV-1a 64-bit hash of [data, data + size): a record's last 8 bytes hold
// this hash of the bytes before them.
uint64_t CheckpointChecksum(const uint8_t* data, size_t size);

}  // namespace dpw
