// Stable job ids: a canonical text of a job and its FNV-1a 128-bit hash.
//
// The canonical encoding of a job is, with every line ending in '\n':
//   task=<task>
//   seed=<seed in decimal>
//   episodes=<episodes in decimal>
//   <name>=<value>          one line per parameter, in name order (ParamSet order)
// Values are ParamValueToString: integers in decimal, reals with 17 significant digits
// (so 0.5 and 0.50 encode the same), strings as they are. In the task, the names and the
// string values, the bytes '%', '=' and every control byte (< 0x20, 0x7f) are written as
// %XX (two uppercase hex digits), so no value can forge a separator and the encoding is
// injective. The job id is the FNV-1a 128-bit hash of that text, 32 lowercase hex digits,
// most significant first. Changing the encoding changes every id: treat it as frozen.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/job.h"

namespace dpw {

// Returns the canonical encoding of `job` described above.
std::string CanonicalJobEncoding(const Job& job);

// Returns the id of `job`: Fnv1a128Hex(CanonicalJobEncoding(job)).
std::string JobId(const Job& job);

// Computes the ids of jobs that differ only in their seed (one cell of a sweep) without
// encoding the parameters again for each: the parameter lines are encoded once. Value type.
class CellJobIds {
 public:
  // Prepares the ids of `job` with any seed (its own seed is ignored).
  explicit CellJobIds(const Job& job);
  // Returns JobId of the job with seed `seed`.
  std::string Id(uint64_t seed) const;

 private:
  unsigned __int128 after_task_;  // the hash state after the line "task=…"
  std::string tail_;              // "episodes=…" and the parameter lines
};

// Returns the FNV-1a 128-bit hash of `data` (offset basis
// 0x6c62272e07bb014262b821756295c58d, prime 2^88 + 0x13b) as 32 lowercase hex digits.
std::string Fnv1a128Hex(std::string_view data);

}  // namespace dpw
