// The 3-D room task `room3d`: the room, flag and camera, and the camera's view and
// projection matrices. Pure (no GL): testable on its own.
//
// Coordinates: x, y on the floor in [0, room_size], z up. A heading θ is measured from +x
// toward +y (counter-clockwise seen from above), so at θ = 0 the robot's left is +y, and a
// point at bearing +30° (toward +y) appears in the left half of the image.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>

#include "common/box.h"
#include "common/status.h"
#include "envs/room3d/pose.h"

namespace dpw {
namespace room3d {

// An 8-bit RGB colour.
struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

// The room, flag and camera. Every shade is flat (no lighting). Floor, ceiling and walls
// are grey/blue-ish and never red; the flag is the only red thing. Value type.
struct RoomGeometry {
  double room_size = 10.0;    // the floor is [0, room_size]², metres
  double wall_height = 2.5;   // walls and ceiling height, metres
  double flag_radius = 0.25;  // the flag is a vertical cylinder standing on the floor
  double flag_height = 2.0;
  double eye_height = 1.5;  // camera height, in [1.0, 1.75]
  double fov_y_deg = 45.0;  // vertical field of view, degrees
  double z_near = 0.05;     // clip planes, metres
  double z_far = 40.0;

  Rgb8 floor_color{96, 96, 104};
  Rgb8 ceiling_color{200, 204, 214};
  // Walls in order: y = 0, x = room_size, y = room_size, x = 0.
  Rgb8 wall_colors[4] = {{120, 136, 170}, {80, 104, 150}, {150, 160, 186}, {64, 80, 120}};
  Rgb8 flag_color{220, 30, 30};

  // Returns ok iff every value is in range (sizes > 0, eye_height in [1.0, 1.75] and below
  // the walls, fov_y_deg in (0, 180), 0 < z_near < z_far), else an error naming the field.
  Status Validate() const {
    auto bad = [](const char* field, const char* rule) {
      return Status::InvalidArgument(std::string("room3d geometry: ") + field + " must be " + rule);
    };
    if (!(room_size > 0)) return bad("room_size", "> 0");
    if (!(wall_height > 0)) return bad("wall_height", "> 0");
    if (!(flag_radius > 0)) return bad("flag_radius", "> 0");
    if (!(flag_height > 0)) return bad("flag_height", "> 0");
    if (!(eye_height >= 1.0 && eye_height <= 1.75)) return bad("eye_height", "in [1.0, 1.75]");
    if (!(eye_height < wall_height)) return bad("eye_height", "below wall_height");
    if (!(fov_y_deg > 0 && fov_y_deg < 180)) return bad("fov_y_deg", "in (0, 180)");
    if (!(z_near > 0 && z_far > z_near)) return bad("z_near, z_far", "0 < z_near < z_far");
    return Status::Ok();
  }
};

// Returns the world-to-camera matrix of a camera at (pose.x, pose.y, eye_height) looking
// horizontally along pose.theta, z up (OpenGL convention: the camera looks down its −z).
inline Eigen::Matrix4d ViewMatrix(const RoomGeometry& g, const Pose& pose) {
  const Eigen::Vector3d eye(pose.x, pose.y, g.eye_height);
  const Eigen::Vector3d f(std::cos(pose.theta), std::sin(pose.theta), 0.0);  // forward
  const Eigen::Vector3d up(0.0, 0.0, 1.0);
  const Eigen::Vector3d s = f.cross(up);  // right: (sin θ, −cos θ, 0)
  const Eigen::Vector3d u = s.cross(f);   // camera up: (0, 0, 1)
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// Returns the OpenGL perspective matrix (as gluPerspective) of vertical field of view
// fov_y_deg, aspect width/height, and the geometry's clip planes.
inline Eigen::Matrix4d ProjectionMatrix(const RoomGeometry& g, double aspect) {
  constexpr double kPi = 3.14159265358979323846;
  const double f = 1.0 / std::tan(g.fov_y_deg * kPi / 360.0);
  const double n = g.z_near, fa = g.z_far;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (fa + n) / (n - fa);
  m(2, 3) = 2.0 * fa * n / (n - fa);
  m(3, 2) = -1.0;
  return m;
}

// Returns the model matrix placing the flag (modelled at the origin, base at z = 0) at
// `flag` on the floor.
inline Eigen::Matrix4d FlagModelMatrix(const Vec<2>& flag) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 3) = flag[0];
  m(1, 3) = flag[1];
  return m;
}

}  // namespace room3d
}  // namespace dpw
