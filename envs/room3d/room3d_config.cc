#include "envs/room3d/room3d_config.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "envs/task_params.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

constexpr double kInf = 1e308;

using C = Room3dConfig;

void ApplyShaping(const std::string& v, C* c) { c->shaping = v == "on"; }

// Every parameter once: its rule, its help and the config field it fills.
const TaskParams<C>& Params() {
  static const TaskParams<C> p = [] {
    TaskParams<C> t;
    auto positive = [&](const char* name, double C::*f, const char* help) {
      t.Real(name, f, 0, true, kInf, false, help);
    };
    auto any = [&](const char* name, double C::*f, const char* help) {
      t.Real(name, f, -kInf, false, kInf, false, help);
    };
    positive("room_size", &C::room_size, "side of the square room, m");
    positive("wall_height", &C::wall_height, "height of the walls, m");
    positive("flag_radius", &C::flag_radius, "radius of the red flag (a cylinder), m");
    positive("flag_height", &C::flag_height, "height of the flag, m");
    t.Real("robot_radius", &C::robot_radius, 0.1, false, kInf, false,
           "radius of the robot (a disk), m");
    t.Real("wall_margin", &C::wall_margin, 0, false, kInf, false,
           "robot and flag start at least this far from every wall, m");
    t.Real("flag_distance", &C::flag_distance, 0, false, kInf, false,
           "the robot starts at least this far from the flag (centres), m");
    t.Real("eye_height", &C::eye_height, 1.0, false, 1.75, false, "camera height, m");
    t.Real("fov_y", &C::fov_y, 0, true, 180, true, "camera vertical field of view, degrees");
    t.Int("width", &C::width, 1, kRoom3dMaxWidth, "image width, pixels");
    t.Int("height", &C::height, 1, kRoom3dMaxHeight, "image height, pixels");
    t.Real("max_turn", &C::max_turn, 0, true, 180, false,
           "an action turns by [-max_turn, max_turn] degrees ...");
    // Bounded so that an action takes at most max_forward / substep <= 1e5 sub-steps.
    t.Real("max_forward", &C::max_forward, 0, true, 100, false,
           "... then moves forward by [0, max_forward] m");
    t.Real("substep", &C::substep, 0.001, false, kInf, false,
           "forward motion is checked for contact every <= substep m");
    any("wall_reward", &C::wall_reward, "reward of a move stopped by a wall");
    any("flag_reward", &C::flag_reward, "reward on touching the flag (terminal)");
    t.Choice("shaping", "on", {"on", "off"}, ApplyShaping,
             "training-only shaping rewards (the paper's) on or off");
    any("shaping_side", &C::shaping_side,
        "training only: reward when the flag is seen in the left or right third");
    any("shaping_middle", &C::shaping_middle,
        "training only: reward when the flag is seen in the middle third");
    t.Int("max_steps", &C::max_steps, 1, 100000000, "step cap per episode (truncation)");
    t.Int("min_area", &C::min_area, 1, kRoom3dMaxWidth * kRoom3dMaxHeight,
          "the flag is visible iff at least this many red pixels");
    positive("size_scale", &C::size_scale,
             "the size feature is size_scale * sqrt(red area fraction)");
    return t;
  }();
  return p;
}

TaskSchema BuildSchema() {
  TaskSchema t;
  t.name = "room3d";
  t.help = "rendered 3-D room: touch the red flag, seeing only the camera image (paper §3.2)";
  t.params = Params().defs();
  t.validate = [](const ParamSet& set) { return Room3dConfig::FromParamSet(set).Validate(); };
  return t;
}

Status Bad(const std::string& what) { return Status::InvalidArgument(what); }

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const TaskSchema& Room3dSchema() {
  static const TaskSchema schema = BuildSchema();
  return schema;
}

DPW_REGISTER_TASK(room3d, &Room3dSchema, kRoom3dObsDim, kRoom3dActDim, /*view_rank=*/1);

Room3dConfig Room3dConfig::FromParamSet(const ParamSet& s) { return Params().Read(s); }

Status Room3dConfig::Validate() const {
  if (!(eye_height < wall_height))
    return Bad("eye_height, wall_height: the camera (" + Num(eye_height) +
               " m) must be below the walls (" + Num(wall_height) + " m)");
  if (!(wall_margin >= robot_radius))
    return Bad("wall_margin, robot_radius: wall_margin (" + Num(wall_margin) +
               ") must be >= robot_radius (" + Num(robot_radius) +
               "): the robot would start inside a wall");
  if (!(wall_margin >= flag_radius))
    return Bad("wall_margin, flag_radius: wall_margin (" + Num(wall_margin) +
               ") must be >= flag_radius (" + Num(flag_radius) + ")");
  if (!(flag_distance > robot_radius + flag_radius))
    return Bad("flag_distance: must be > robot_radius + flag_radius (" +
               Num(robot_radius + flag_radius) + "): the robot would start touching the flag");
  const double free_side = room_size - 2.0 * wall_margin;
  // Then every flag position has a corner of the placement square far enough away.
  if (!(free_side >= std::sqrt(2.0) * flag_distance))
    return Bad("room_size, wall_margin, flag_distance: room_size - 2 wall_margin (" +
               Num(free_side) + ") must be >= sqrt(2) * flag_distance (" +
               Num(std::sqrt(2.0) * flag_distance) + ") for robot and flag to be placed");
  if (!(flag_height > 0 && flag_height <= wall_height))
    return Bad("flag_height: must be <= wall_height (" + Num(wall_height) + ")");
  if (width * height < min_area)
    return Bad("min_area: must be <= width * height (" + std::to_string(width * height) + ")");
  return Status::Ok();
}

}  // namespace dpw
