// The room3d environment (paper §3.2, docs/design.md §4.2): the robot turns and moves in a room
// rendered with OSMesa, and observes only the features of its camera image. Satisfies the
// interface of envs/env.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/box.h"
#include "common/rng.h"
#include "common/status.h"
#include "envs/env.h"
#include "envs/room3d/features.h"
#include "envs/room3d/renderer.h"
#include "envs/room3d/room3d_config.h"
#include "envs/room3d/room3d_motion.h"

namespace dpw {
namespace room3d {

// Returns the renderer geometry of `config` (room, flag, camera).
RoomGeometry GeometryOf(const Room3dConfig& config);
// Returns the feature thresholds and scales of `config`.
FeatureParams FeatureParamsOf(const Room3dConfig& config);

// Returns this thread's renderer for `config`'s geometry and image size: created on the
// first request (one OSMesa context, scene set up once) and kept for the thread's life
// (the few most recent geometries are kept), or an error from RoomRenderer::Create.
StatusOr<std::shared_ptr<RoomRenderer>> ThreadRenderer(const Room3dConfig& config);

// The environment. An action is (turn in radians ∈ [−max_turn, max_turn], forward metres
// ∈ [0, max_forward]); an observation is FrameFeatures' vector of the frame seen after
// the action. Rewards: wall_reward when a move is stopped by a wall; flag_reward, terminal,
// when the robot touches the flag; while training with shaping on, plus shaping_middle when the
// flag is seen in the middle third of the image (|centroid_x| ≤ 1/3) or shaping_side when in the
// left or right third (no shaping on the terminal step). Must be used on the thread that
// created it (it draws with that thread's renderer). Movable, not copyable.
class Room3d {
 public:
  static constexpr int kObsDim = FrameFeatures::kDim;
  static constexpr int kActDim = 2;
  static_assert(kObsDim == kRoom3dObsDim && kActDim == kRoom3dActDim, "room3d_config.h");
  using Obs = Vec<kObsDim>;
  using Action = Vec<kActDim>;

  // Returns the environment of `config`, or an error: invalid config, renderer failure.
  static StatusOr<Room3d> Create(const Room3dConfig& config);

  // Returns where observations lie: [0, 1] × [−1, 1] × [0, size_scale] × [0, 1].
  Box<kObsDim> observation_box() const;
  // Returns [−max_turn, max_turn] (radians) × [0, max_forward].
  Box<kActDim> action_box() const;
  // Returns the step cap.
  int64_t max_steps() const { return cfg_.max_steps; }
  // Shaping rewards only while training.
  void set_training(bool training) { training_ = training; }

  // Places robot and flag from `placement` (Place), renders, and returns the observation.
  Obs Reset(Rng& placement);
  // Starts an episode at the given start (for tests and tools), renders, and returns the
  // observation.
  Obs ResetTo(const Placement& start);
  // Moves (Move), renders the new view, and returns the reward (see the class comment).
  // The dynamics stream is unused (the room is deterministic).
  StepResult Step(const Action& a, Rng& dynamics, Obs* next);

  // Appends to *out what this env carries from one episode into the next (checkpoints at
  // episode boundaries): nothing: Reset sets the whole episode state (the
  // placement and dynamics streams belong to the episode loop; the renderer holds no job state).
  void SaveBoundaryState(std::vector<uint8_t>* /*out*/) const {}
  // Restores what SaveBoundaryState wrote at an episode boundary; an error for any byte.
  Status LoadBoundaryState(const std::vector<uint8_t>& bytes) {
    if (bytes.empty()) return Status::Ok();
    return Status::Corruption("room3d state: " + std::to_string(bytes.size()) +
                              " unexpected bytes");
  }

  // Returns the robot's pose.
  const Pose& pose() const { return placement_.robot; }
  // Returns the flag's position.
  const Vec<2>& flag() const { return placement_.flag; }
  // Returns the last rendered frame (RGBA, row 0 the top; valid until the next render).
  const uint8_t* frame() const { return frame_; }
  // Returns the measurements of the last frame.
  const FeatureValues& features() const { return values_; }
  // Returns what the last Step's move did.
  const MoveOutcome& last_move() const { return last_move_; }
  // Returns the configuration.
  const Room3dConfig& config() const { return cfg_; }

 private:
  Room3d(const Room3dConfig& config, std::shared_ptr<RoomRenderer> renderer);
  Obs Observe();

  Room3dConfig cfg_;
  std::shared_ptr<RoomRenderer> renderer_;
  FrameFeatures features_;
  Placement placement_;
  const uint8_t* frame_ = nullptr;
  FeatureValues values_;
  MoveOutcome last_move_;
  bool training_ = true;
};

}  // namespace room3d
}  // namespace dpw
