// Which held assignments need an explicit acknowledgement (docs/running.md: Fault tolerance): any report of an
// attempt (a chunk, its end) acknowledges it, so a worker acknowledges only an assignment
// whose attempt has reported nothing protocol::kAckDelayS after it arrived. Pure: times
// are passed in (seconds); no DDS. Not thread-safe.
#pragma once

#include <cstddef>
#include <deque>
#include <limits>
#include <utility>
#include <vector>

#include "idl/timings.h"

namespace dpw {

// Tracks assignments (handles of type T) in arrival order.
template <class T>
class AckTracker {
 public:
  // Creates a tracker that acknowledges after `delay_s`.
  explicit AckTracker(double delay_s = protocol::kAckDelayS) : delay_s_(delay_s) {}

  // Assignment `t` arrived at `now`.
  void Arrived(T t, double now) { q_.emplace_back(std::move(t), now); }

  // Returns the assignments to acknowledge at `now`, in arrival order: those that arrived
  // `delay_s` ago or more and for which `reported(t)` is false. Forgets them, and those
  // at the front that have reported (they need nothing).
  template <class Reported>
  std::vector<T> Due(double now, Reported&& reported) {
    std::vector<T> out;
    while (!q_.empty()) {
      auto& [t, arrived] = q_.front();
      if (!reported(t)) {
        if (arrived + delay_s_ > now) break;
        out.push_back(std::move(t));
      }
      q_.pop_front();
    }
    return out;
  }

  // Returns the seconds from `now` until the oldest tracked assignment is due (0 if it is
  // already, +∞ when none is tracked).
  double NextDueIn(double now) const {
    if (q_.empty()) return std::numeric_limits<double>::infinity();
    const double in = q_.front().second + delay_s_ - now;
    return in > 0 ? in : 0;
  }

  // Returns the number tracked.
  size_t size() const { return q_.size(); }

 private:
  double delay_s_;
  std::deque<std::pair<T, double>> q_;
};

}  // namespace dpw
