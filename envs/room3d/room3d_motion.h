// The room3d task's motion and placements: the robot's disk against the walls and the
// flag, and random starts. Pure (no GL, no OpenCV); bit-reproducible across hosts
// (headings through common/det_math.h, no libm transcendental).
#pragma once

#include "common/box.h"
#include "common/rng.h"
#include "envs/room3d/pose.h"
#include "envs/room3d/room3d_config.h"

namespace dpw {
namespace room3d {

// What one action did. Value type.
struct MoveOutcome {
  bool hit_wall = false;      // the move was stopped by a wall (the robot now touches it)
  bool touched_flag = false;  // the robot touches the flag (it stopped there)
};

// Applies one action to *pose: turns by `turn` radians (the heading kept in [0, 2π)),
// then moves `forward` metres (≥ 0) along the new heading in equal sub-steps of at most
// c.substep. After each sub-step the position is clipped to
// [robot_radius, room_size − robot_radius]² (a clip = wall contact: the move stops), then
// flag contact is checked (centre distance ≤ robot_radius + flag_radius: the move stops).
// Returns what happened. forward = 0 never hits anything.
MoveOutcome Move(const Room3dConfig& c, const Vec<2>& flag, double turn, double forward,
                 Pose* pose);

// A start: the robot's pose and the flag's position. Value type.
struct Placement {
  Pose robot;
  Vec<2> flag{};
};

// Most robot positions drawn per placement before the fallback of Place.
inline constexpr int kMaxPlacementDraws = 1000;

// Returns a random start from `rng`: the flag uniform in [m, size − m]² (m = wall_margin),
// then the robot uniform in the same square until it is ≥ flag_distance from the flag
// (after kMaxPlacementDraws misses: the square's corner farthest from the flag, which
// Room3dConfig::Validate guarantees is far enough), then the heading uniform in [0, 2π).
Placement Place(const Room3dConfig& c, Rng& rng);

}  // namespace room3d
}  // namespace dpw
