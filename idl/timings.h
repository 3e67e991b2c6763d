// The protocol's timings (docs/running.md: Fault tolerance), in seconds, in one place: both roles and the pure
// scheduler read them, so this header holds no DDS types.
#pragma once

#include <cstdint>

namespace dpw::protocol {

// Liveliness lease of a worker's announcement: a silent worker is lost after this.
inline constexpr double kWorkerLeaseS = 3.0;
// A worker acknowledges an assignment only if its attempt has reported nothing (a chunk,
// its end) this long after it arrived; most jobs end sooner and need no acknowledgement.
inline constexpr double kAckDelayS = 0.1;
// The coordinator resends an assignment not acknowledged this long after it was sent …
inline constexpr double kResendAfterS = 0.3;
// … at most this many sends in all; then the worker is taken not to have it.
inline constexpr int64_t kMaxSends = 30;
// A running job publishes its rows at least this often.
inline constexpr double kChunkIntervalS = 0.5;
// A worker that failed to hold or finish this many attempts in a row (timeouts, never
// acknowledged) is set aside: it gets no more work from this coordinator.
inline constexpr int64_t kStrikesToSetAside = 3;

}  // namespace dpw::protocol
