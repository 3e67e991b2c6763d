#include "envs/room3d/room3d_motion.h"

#include <algorithm>
#include <cmath>

#include "common/det_math.h"

namespace dpw {
namespace room3d {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

double DistanceSquared(double x, double y, const Vec<2>& p) {
  const double dx = x - p[0], dy = y - p[1];
  return dx * dx + dy * dy;
}

}  // namespace

MoveOutcome Move(const Room3dConfig& c, const Vec<2>& flag, double turn, double forward,
                 Pose* pose) {
  double theta = pose->theta + turn;
  if (theta < 0.0) theta += kTwoPi;
  if (theta >= kTwoPi) theta -= kTwoPi;
  if (theta < 0.0 || theta >= kTwoPi) theta = 0.0;  // only for |turn| > 2π: not an action
  pose->theta = theta;

  MoveOutcome out;
  if (!(forward > 0.0)) return out;
  double sin_t, cos_t;
  SinCos(theta, &sin_t, &cos_t);
  const double n = std::max(1.0, std::ceil(forward / c.substep));
  const double step = forward / n;
  const double lo = c.robot_radius, hi = c.room_size - c.robot_radius;
  const double contact = c.robot_radius + c.flag_radius;
  double x = pose->x, y = pose->y;
  for (double i = 0; i < n; i += 1.0) {
    const double nx = x + step * cos_t, ny = y + step * sin_t;
    x = std::min(std::max(nx, lo), hi);
    y = std::min(std::max(ny, lo), hi);
    out.hit_wall = x != nx || y != ny;
    if (DistanceSquared(x, y, flag) <= contact * contact) out.touched_flag = true;
    if (out.hit_wall || out.touched_flag) break;
  }
  pose->x = x;
  pose->y = y;
  return out;
}

Placement Place(const Room3dConfig& c, Rng& rng) {
  const double lo = c.wall_margin, hi = c.room_size - c.wall_margin;
  Placement p;
  p.flag = {rng.Uniform(lo, hi), rng.Uniform(lo, hi)};
  const double d2 = c.flag_distance * c.flag_distance;
  bool placed = false;
  for (int i = 0; i < kMaxPlacementDraws && !placed; ++i) {
    p.robot.x = rng.Uniform(lo, hi);
    p.robot.y = rng.Uniform(lo, hi);
    placed = DistanceSquared(p.robot.x, p.robot.y, p.flag) >= d2;
  }
  if (!placed) {
    const double mid = 0.5 * (lo + hi);
    p.robot.x = p.flag[0] < mid ? hi : lo;
    p.robot.y = p.flag[1] < mid ? hi : lo;
  }
  p.robot.theta = rng.Uniform(0.0, kTwoPi);
  return p;
}

}  // namespace room3d
}  // namespace dpw
