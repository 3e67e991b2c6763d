// Sweep progress for people: a live bar on a terminal, a log line every few seconds
// otherwise.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>

namespace dpw {

// A snapshot of a running sweep. Value type.
struct ProgressSnapshot {
  int64_t total = 0, done = 0, failed = 0;
  int64_t running = 0, queued = 0;  // in flight: reporting rows / assigned, not yet reporting
  int64_t workers = 0, slots = 0;
  int64_t episodes = 0;  // curve rows stored since the start of this run
};

// Renders progress to stderr. Not thread-safe.
class ProgressReporter {
 public:
  // `bar`: draw a live bar (stderr is a terminal); else a line every `log_every`.
  ProgressReporter(bool bar, bool quiet, std::chrono::seconds log_every = std::chrono::seconds(5));
  // Updates the display with `s` (rate-limited).
  void Update(const ProgressSnapshot& s);
  // Clears the bar (before a message or at the end).
  void Finish();

 private:
  std::string Line(const ProgressSnapshot& s, double jobs_per_s, double eps_per_s) const;
  bool bar_, quiet_;
  std::chrono::seconds log_every_;
  std::chrono::steady_clock::time_point start_, last_draw_, last_log_;
  // Recent (time, done, episodes) for the rates, over a sliding window.
  struct Sample {
    double t;
    int64_t done, episodes;
  };
  std::deque<Sample> window_;
  bool drawn_ = false;
};

}  // namespace dpw
