// One job's reward curve: per-episode statistics and their digest.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace dpw {

// The statistics of one learning episode (docs/design.md §3 outputs). Value type.
struct EpisodeStats {
  int64_t episode = 0;         // 0-based
  double train_return = 0.0;   // sum of rewards, shaping included
  double test_return = NAN;    // mean greedy evaluation return; NaN when not evaluated
  int64_t steps = 0;           // actions taken in this episode
  int64_t n_states = 0;        // |S| at the episode's end
  int64_t n_actions = 0;       // Σ_s |A(s)| at the episode's end

  // Returns true iff this episode carries an evaluation result.
  bool has_test() const { return !std::isnan(test_return); }
};

// Incremental 64-bit FNV-1a digest over the exact bit patterns of each episode's fields,
// in episode order: episode, train_return, test_return (NaN canonicalised), steps,
// n_states, n_actions, each as 8 little-endian bytes. Value type; thread-compatible.
class CurveDigest {
 public:
  // Returns the empty digest.
  CurveDigest() = default;
  // Returns the digest whose value() is `state` (a value() saved earlier): adding the
  // remaining episodes then gives the whole curve's digest.
  static CurveDigest FromState(uint64_t state) {
    CurveDigest d;
    d.h_ = state;
    return d;
  }
  // Folds `e` into the digest.
  void Add(const EpisodeStats& e);
  // Returns the digest of everything added so far.
  uint64_t value() const { return h_; }

 private:
  void AddWord(uint64_t w);
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

// Returns the digest of a whole curve.
uint64_t DigestOf(const std::vector<EpisodeStats>& curve);

}  // namespace dpw
