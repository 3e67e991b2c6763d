#include "envs/treasure_hunt/treasure_hunt.h"

#include <algorithm>
#include <cmath>

#include "common/det_math.h"

namespace dpw {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

TaskSchema BuildSchema() {
  TaskSchema t;
  t.name = "treasure_hunt";
  t.help = "2-D continuous room, treasure in the far corner (paper §3.1)";
  constexpr double kInf = 1e308;
  auto& p = t.params;
  p.push_back(ChoiceParam("variant", "plain", {"plain", "noise", "hole", "hole_noise"},
                          "plain; noise on the position; a hole in the middle; or both"));
  p.push_back(RealParam("room_size", 15.0, 0, true, kInf, false, "side of the square room"));
  p.push_back(RealParam("start_x", 0.0, -kInf, false, kInf, false, "start position x"));
  p.push_back(RealParam("start_y", 0.0, -kInf, false, kInf, false, "start position y"));
  p.push_back(RealParam("treasure_x", 15.0, -kInf, false, kInf, false, "treasure centre x"));
  p.push_back(RealParam("treasure_y", 15.0, -kInf, false, kInf, false, "treasure centre y"));
  p.push_back(RealParam("treasure_radius", 1.0, 0, true, kInf, false, "treasure disk radius"));
  p.push_back(RealParam("treasure_reward", 1000.0, -kInf, false, kInf, false,
                        "reward on reaching the treasure (terminal)"));
  p.push_back(RealParam("hole_x", 7.5, -kInf, false, kInf, false, "hole centre x (hole variants)"));
  p.push_back(RealParam("hole_y", 7.5, -kInf, false, kInf, false, "hole centre y (hole variants)"));
  p.push_back(RealParam("hole_radius", 2.0, 0, true, kInf, false, "hole disk radius"));
  p.push_back(RealParam("hole_reward", -500.0, -kInf, false, kInf, false,
                        "reward on entering the hole (terminal)"));
  p.push_back(RealParam("step_length", 1.0, 0, true, kInf, false, "distance moved per action"));
  p.push_back(RealParam("step_reward", -1.0, -kInf, false, kInf, false, "reward of any other step"));
  p.push_back(RealParam("noise_scale", 0.5, 0, false, kInf, false,
                        "half-width of the uniform position noise (noise variants)"));
  p.push_back(IntParam("max_steps", 500, 1, 100000000, "step cap per episode (truncation)"));
  return t;
}

double Clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

}  // namespace

const TaskSchema& TreasureHuntSchema() {
  static const TaskSchema schema = BuildSchema();
  return schema;
}

TreasureHuntConfig TreasureHuntConfig::FromParamSet(const ParamSet& s) {
  TreasureHuntConfig c;
  const std::string& v = s.Str("variant");
  c.noise = v == "noise" || v == "hole_noise";
  c.hole = v == "hole" || v == "hole_noise";
  c.room_size = s.Real("room_size");
  c.start_x = s.Real("start_x");
  c.start_y = s.Real("start_y");
  c.treasure_x = s.Real("treasure_x");
  c.treasure_y = s.Real("treasure_y");
  c.treasure_radius = s.Real("treasure_radius");
  c.treasure_reward = s.Real("treasure_reward");
  c.hole_x = s.Real("hole_x");
  c.hole_y = s.Real("hole_y");
  c.hole_radius = s.Real("hole_radius");
  c.hole_reward = s.Real("hole_reward");
  c.step_length = s.Real("step_length");
  c.step_reward = s.Real("step_reward");
  c.noise_scale = s.Real("noise_scale");
  c.max_steps = s.Int("max_steps");
  return c;
}

TreasureHunt::TreasureHunt(const TreasureHuntConfig& config) : cfg_(config) {}

Box<2> TreasureHunt::observation_box() const {
  return {{0.0, 0.0}, {cfg_.room_size, cfg_.room_size}};
}

Box<1> TreasureHunt::action_box() const { return {{0.0}, {kTwoPi}}; }

TreasureHunt::Obs TreasureHunt::Reset(Rng& /*placement*/) {
  pos_ = {Clip(cfg_.start_x, 0.0, cfg_.room_size), Clip(cfg_.start_y, 0.0, cfg_.room_size)};
  return pos_;
}

StepResult TreasureHunt::Step(const Action& a, Rng& dynamics, Obs* next) {
  double sin_a, cos_a;
  SinCos(a[0], &sin_a, &cos_a);  // the same bits on every host, unlike libm
  double x = pos_[0] + cfg_.step_length * cos_a;
  double y = pos_[1] + cfg_.step_length * sin_a;
  if (cfg_.noise) {
    x += dynamics.Uniform(-cfg_.noise_scale, cfg_.noise_scale);
    y += dynamics.Uniform(-cfg_.noise_scale, cfg_.noise_scale);
  }
  pos_ = {Clip(x, 0.0, cfg_.room_size), Clip(y, 0.0, cfg_.room_size)};
  *next = pos_;
  const double tx = pos_[0] - cfg_.treasure_x, ty = pos_[1] - cfg_.treasure_y;
  if (tx * tx + ty * ty <= cfg_.treasure_radius * cfg_.treasure_radius)
    return {cfg_.treasure_reward, true};
  if (cfg_.hole) {
    const double hx = pos_[0] - cfg_.hole_x, hy = pos_[1] - cfg_.hole_y;
    if (hx * hx + hy * hy <= cfg_.hole_radius * cfg_.hole_radius) return {cfg_.hole_reward, true};
  }
  return {cfg_.step_reward, false};
}

}  // namespace dpw
