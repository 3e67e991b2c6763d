// The complete state of a DpwLearner as plain data, for checkpoints (docs/checkpoints.md).
#pragma once

#include <cstdint>
#include <vector>

#include "common/rng.h"

namespace dpw {

// A learner's explored states, their actions with Q and counts, A0 and its random stream.
// Flat arrays, state-major; the dimensions travel with the data. Value type.
struct LearnerState {
  // One (s, a) without its action value.
  struct Slot {
    double q = 0.0;
    uint64_t visits = 0;    // n(s, a)
    uint64_t children = 0;  // states added from (s, a)
  };

  int obs_dim = 0;
  int act_dim = 0;
  RngState rng;                        // the learner stream
  std::vector<double> a0;              // |A0| × act_dim
  std::vector<double> points;          // |S| × obs_dim, by state index
  std::vector<uint64_t> state_visits;  // n(s), |S| entries
  std::vector<uint32_t> num_actions;   // |A(s)|, |S| entries (each >= |A0|)
  std::vector<Slot> slots;             // Σ|A(s)| entries, state by state
  // The values of every action beyond the |A0| copies each state starts with:
  // Σ(|A(s)| − |A0|) × act_dim, state by state.
  std::vector<double> widened;

  // Returns |S|.
  size_t num_states() const { return state_visits.size(); }
  // Returns |A0|.
  size_t num_a0() const { return act_dim > 0 ? a0.size() / static_cast<size_t>(act_dim) : 0; }
};

}  // namespace dpw
