// The robot's pose in the room3d task. Pure.
#pragma once

namespace dpw {
namespace room3d {

// The robot's pose on the floor: position (metres) and heading (radians, from +x toward
// +y, counter-clockwise seen from above). Value type.
struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;
};

}  // namespace room3d
}  // namespace dpw
