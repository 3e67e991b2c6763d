// A hostile DDS participant for tests: built from the project's IDL with the raw C API, it
// joins a sweep's domain with wildcard partitions and tries every attack on the protocol
// that an outsider can (forged curves, statuses, control messages, assignments and
// disposals; a worker that never answers; one that acknowledges and goes silent), counting
// what it could see and send. It is the attacker, so it uses none of the project's edges.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <set>
#include <string>
#include <thread>

namespace dpw::testing {

// What the attacker managed. Counters are totals since Start.
struct HostileCounts {
  int64_t assignments_seen = 0;    // JobAssignments it read (others' work)
  int64_t workers_seen = 0;        // distinct honest workers it read announcements of
  int64_t forged_chunks = 0;       // complete forged curves written
  int64_t forged_statuses = 0;     // forged FAILED / interrupted statuses written
  int64_t forged_controls = 0;     // SHUTDOWN / CANCEL written
  int64_t forged_assignments = 0;  // assignments of a huge job written to honest workers
  int64_t evil_chunks_seen = 0;    // chunks honest workers wrote for the forged assignments
  int64_t silent_assignments = 0;  // assignments its silent workers were given
  int64_t matched = 0;             // the most endpoints of the sweep its own ever matched
};

// Runs the attacks on a thread of its own. Not copyable.
class HostilePeer {
 public:
  // Joins `domain` with Cyclone config `config` (loopback, maybe with a Security section
  // of another CA) and starts attacking every service (partition dpwsweep.*).
  HostilePeer(int domain, const std::string& config);
  // Stops and leaves the domain.
  ~HostilePeer();
  HostilePeer(const HostilePeer&) = delete;
  HostilePeer& operator=(const HostilePeer&) = delete;

  // Returns true iff the participant and all its endpoints were created.
  bool ok() const { return ok_; }
  // Returns the counters so far (thread-safe).
  HostileCounts counts() const;
  // Returns true once the attacks have been tried at least once against some worker and
  // assignment (or `timeout` passed); for a sweep the attacker cannot see, after timeout.
  bool WaitForAttacks(std::chrono::milliseconds timeout) const;

 private:
  void Run();
  void OnAssignment(const void* sample);
  void OnWorker(const void* sample);
  void Silent();

  dds_entity_t domain_ = 0, participant_ = 0;
  dds_entity_t assign_r_ = 0, status_r_ = 0, chunk_r_ = 0;
  dds_entity_t chunk_w_ = 0, end_w_ = 0, control_w_ = 0, status_w_ = 0, assign_w_ = 0;
  dds_entity_t silent_status_w_ = 0, silent_r_ = 0, mute_r_ = 0;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  mutable std::atomic<int64_t> c_[9] = {};
  std::set<std::string> workers_;
  std::thread thread_;
};

}  // namespace dpw::testing
