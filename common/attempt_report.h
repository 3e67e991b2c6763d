// How one attempt of a job ended, or that its worker holds it: the one value that travels
// from the worker's slot through both DDS edges and the scheduler to the store.
#pragma once

#include <cstdint>
#include <string>

namespace dpw {

// What a report says about an attempt.
enum class AttemptKind {
  kAccepted,     // the worker holds the attempt (queued or running): an acknowledgement
  kDone,         // every episode ran; `digest` and `cpu_seconds` describe the curve
  kFailed,       // it cannot run (`error` says why); counts as a failure
  kInterrupted,  // the worker stopped it (signal, cancel, superseded); not a failure
};

// Returns "accepted", "done", "failed" or "interrupted".
const char* AttemptKindName(AttemptKind k);

// One report of attempt `attempt` of job `job_id`. Value type.
struct AttemptReport {
  std::string job_id;
  int64_t attempt = 0;
  AttemptKind kind = AttemptKind::kAccepted;
  int64_t episodes = 0;    // episodes the attempt ran (kDone, kInterrupted)
  uint64_t digest = 0;     // CurveDigest of those episodes (kDone)
  double cpu_seconds = 0;  // the attempt's CPU time
  std::string error;       // why (kFailed, kInterrupted)
};

}  // namespace dpw
