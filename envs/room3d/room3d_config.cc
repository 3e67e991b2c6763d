#include "envs/room3d/room3d_config.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace dpw {
namespace {

constexpr double kInf = 1e308;

TaskSchema BuildSchema() {
  TaskSchema t;
  t.name = "room3d";
  t.help = "rendered 3-D room: touch the red flag, seeing only the camera image (paper §3.2)";
  auto& p = t.params;
  const Room3dConfig d;
  auto positive = [&](const char* name, double def, const char* help) {
    p.push_back(RealParam(name, def, 0, true, kInf, false, help));
  };
  auto any = [&](const char* name, double def, const char* help) {
    p.push_back(RealParam(name, def, -kInf, false, kInf, false, help));
  };
  positive("room_size", d.room_size, "side of the square room, m");
  positive("wall_height", d.wall_height, "height of the walls, m");
  positive("flag_radius", d.flag_radius, "radius of the red flag (a cylinder), m");
  positive("flag_height", d.flag_height, "height of the flag, m");
  p.push_back(RealParam("robot_radius", d.robot_radius, 0.1, false, kInf, false,
                        "radius of the robot (a disk), m"));
  p.push_back(RealParam("wall_margin", d.wall_margin, 0, false, kInf, false,
                        "robot and flag start at least this far from every wall, m"));
  p.push_back(RealParam("flag_distance", d.flag_distance, 0, false, kInf, false,
                        "the robot starts at least this far from the flag (centres), m"));
  p.push_back(RealParam("eye_height", d.eye_height, 1.0, false, 1.75, false, "camera height, m"));
  p.push_back(
      RealParam("fov_y", d.fov_y, 0, true, 180, true, "camera vertical field of view, degrees"));
  p.push_back(IntParam("width", d.width, 1, kRoom3dMaxWidth, "image width, pixels"));
  p.push_back(IntParam("height", d.height, 1, kRoom3dMaxHeight, "image height, pixels"));
  p.push_back(RealParam("max_turn", d.max_turn, 0, true, 180, false,
                        "an action turns by [-max_turn, max_turn] degrees ..."));
  // Bounded so that an action takes at most max_forward / substep <= 1e5 sub-steps.
  p.push_back(RealParam("max_forward", d.max_forward, 0, true, 100, false,
                        "... then moves forward by [0, max_forward] m"));
  p.push_back(RealParam("substep", d.substep, 0.001, false, kInf, false,
                        "forward motion is checked for contact every <= substep m"));
  any("wall_reward", d.wall_reward, "reward of a move stopped by a wall");
  any("flag_reward", d.flag_reward, "reward on touching the flag (terminal)");
  p.push_back(ChoiceParam("shaping", "on", {"on", "off"},
                          "training-only shaping rewards (the paper's) on or off"));
  any("shaping_side", d.shaping_side,
      "training only: reward when the flag is seen in the left or right third");
  any("shaping_middle", d.shaping_middle,
      "training only: reward when the flag is seen in the middle third");
  p.push_back(
      IntParam("max_steps", d.max_steps, 1, 100000000, "step cap per episode (truncation)"));
  p.push_back(IntParam("min_area", d.min_area, 1, kRoom3dMaxWidth * kRoom3dMaxHeight,
                       "the flag is visible iff at least this many red pixels"));
  positive("size_scale", d.size_scale, "the size feature is size_scale * sqrt(red area fraction)");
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

Room3dConfig Room3dConfig::FromParamSet(const ParamSet& s) {
  Room3dConfig c;
  c.room_size = s.Real("room_size");
  c.wall_height = s.Real("wall_height");
  c.flag_radius = s.Real("flag_radius");
  c.flag_height = s.Real("flag_height");
  c.robot_radius = s.Real("robot_radius");
  c.wall_margin = s.Real("wall_margin");
  c.flag_distance = s.Real("flag_distance");
  c.eye_height = s.Real("eye_height");
  c.fov_y = s.Real("fov_y");
  c.width = s.Int("width");
  c.height = s.Int("height");
  c.max_turn = s.Real("max_turn");
  c.max_forward = s.Real("max_forward");
  c.substep = s.Real("substep");
  c.wall_reward = s.Real("wall_reward");
  c.flag_reward = s.Real("flag_reward");
  c.shaping = s.Str("shaping") == "on";
  c.shaping_side = s.Real("shaping_side");
  c.shaping_middle = s.Real("shaping_middle");
  c.max_steps = s.Int("max_steps");
  c.min_area = s.Int("min_area");
  c.size_scale = s.Real("size_scale");
  return c;
}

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
