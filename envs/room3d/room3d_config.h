// The 3-D room task `room3d` (paper §3.2, docs/design.md §4.2): every value as a parameter, and
// the task's schema. Pure (no GL, no OpenCV): the coordinator validates room3d specs with
// this alone and never links the renderer.
#pragma once

#include <cstdint>

#include "common/job.h"
#include "common/param.h"
#include "common/status.h"

namespace dpw {

// The env's observation (room3d::FrameFeatures) and action dimensions, for code that must
// not load the renderer (checkpoints); room3d.h checks them against the env.
inline constexpr int kRoom3dObsDim = 4;
inline constexpr int kRoom3dActDim = 2;

// Every value of docs/design.md §4.2. Lengths in metres, angles in degrees. Value type.
struct Room3dConfig {
  // Room and flag.
  double room_size = 10.0;  // the floor is [0, room_size]²
  double wall_height = 2.5;
  double flag_radius = 0.25;  // a red vertical cylinder standing on the floor
  double flag_height = 2.0;
  // Robot and placements.
  double robot_radius = 0.25;  // a disk; it touches a wall at distance robot_radius
  double wall_margin = 0.8;    // robot and flag start at least this far from every wall
  double flag_distance = 2.0;  // the robot starts at least this far from the flag (centres)
  // Camera.
  double eye_height = 1.5;  // in [1.0, 1.75]
  double fov_y = 45.0;      // vertical field of view, degrees
  int64_t width = 80;       // image size, pixels (at most 320 × 240)
  int64_t height = 60;
  // Actions: turn in [−max_turn, max_turn] degrees, then forward in [0, max_forward].
  double max_turn = 45.0;
  double max_forward = 0.5;
  double substep = 0.1;  // forward motion is checked for contact every ≤ substep
  // Rewards.
  double wall_reward = -1.0;    // a move stopped by a wall
  double flag_reward = 10.0;    // robot touches flag: terminal
  bool shaping = true;          // training-only shaping rewards on (the paper) or off
  double shaping_side = 2.5;    // training only: flag seen in the left or right third
  double shaping_middle = 5.0;  // training only: flag seen in the middle third
  int64_t max_steps = 100;      // step cap (truncation)
  // Image features (envs/room3d/features.h).
  int64_t min_area = 3;     // the flag is visible iff ≥ min_area red pixels
  double size_scale = 2.0;  // the size feature is size_scale · sqrt(red area fraction)

  // Returns the configuration read from a complete job parameter set of task room3d.
  static Room3dConfig FromParamSet(const ParamSet& set);
  // Returns ok iff the values fit together (a robot fits in the room, placements are
  // possible, the camera is below the walls), else an error naming the parameters.
  Status Validate() const;
};

// Largest image the task accepts (docs/design.md §4.2: any size up to 320 × 240).
inline constexpr int64_t kRoom3dMaxWidth = 320;
inline constexpr int64_t kRoom3dMaxHeight = 240;

// Returns the schema of task "room3d": every value of Room3dConfig, with Validate() as
// the cross-parameter check.
const TaskSchema& Room3dSchema();

}  // namespace dpw
