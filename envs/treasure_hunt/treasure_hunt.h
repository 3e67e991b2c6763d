// Treasure Hunt (paper §3.1, docs/design.md §4.1): a continuous 2-D room, a treasure in the far
// corner, optionally a hole in the middle and noise on the position.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/param.h"
#include "common/rng.h"
#include "common/status.h"
#include "envs/env.h"

namespace dpw {

// Every value of docs/design.md §4.1 as a parameter. Value type.
struct TreasureHuntConfig {
  bool noise = false;            // variants noise, hole_noise
  bool hole = false;             // variants hole, hole_noise
  double room_size = 15.0;       // the room is [0, room_size]²
  double start_x = 0.0, start_y = 0.0;
  double treasure_x = 15.0, treasure_y = 15.0, treasure_radius = 1.0;
  double treasure_reward = 1000.0;
  double hole_x = 7.5, hole_y = 7.5, hole_radius = 2.0;
  double hole_reward = -500.0;
  double step_length = 1.0;
  double step_reward = -1.0;
  double noise_scale = 0.5;      // noise is U[-noise_scale, noise_scale]² per move
  int64_t max_steps = 500;

  // Returns the configuration read from a complete job parameter set.
  static TreasureHuntConfig FromParamSet(const ParamSet& set);
};

// Returns the schema of task "treasure_hunt": variant and every value of the table.
const TaskSchema& TreasureHuntSchema();

// The environment. Satisfies the interface of envs/env.h. Value type; thread-compatible.
class TreasureHunt {
 public:
  static constexpr int kObsDim = 2;
  static constexpr int kActDim = 1;
  using Obs = Vec<kObsDim>;
  using Action = Vec<kActDim>;

  // Builds the environment of `config`.
  explicit TreasureHunt(const TreasureHuntConfig& config);

  // Returns [0, room_size]².
  Box<kObsDim> observation_box() const;
  // Returns the heading range [0, 2π).
  Box<kActDim> action_box() const;
  // Returns the step cap.
  int64_t max_steps() const { return cfg_.max_steps; }
  // No shaping in Treasure Hunt: a no-op.
  void set_training(bool) {}

  // Returns the start position; the placement stream is unused (the start is fixed).
  Obs Reset(Rng& placement);
  // Moves step_length along heading a[0], adds noise (noise variants, from `dynamics`),
  // clips to the room, and returns the reward: treasure_reward (terminal) inside the
  // treasure disk, else hole_reward (terminal) inside the hole, else step_reward.
  StepResult Step(const Action& a, Rng& dynamics, Obs* next);

  // Appends to *out what this env carries from one episode into the next (checkpoints at
  // episode boundaries): nothing, since Reset sets the whole episode state.
  void SaveBoundaryState(std::vector<uint8_t>* /*out*/) const {}
  // Restores what SaveBoundaryState wrote at an episode boundary; an error for any byte.
  Status LoadBoundaryState(const std::vector<uint8_t>& bytes) {
    if (bytes.empty()) return Status::Ok();
    return Status::Corruption("treasure_hunt state: " + std::to_string(bytes.size()) +
                              " unexpected bytes");
  }

  // Returns the current position.
  const Obs& position() const { return pos_; }

 private:
  TreasureHuntConfig cfg_;
  Obs pos_{};
};

}  // namespace dpw
