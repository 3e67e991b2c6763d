#include "envs/treasure_hunt/treasure_hunt.h"

#include <algorithm>
#include <cmath>

#include "common/det_math.h"
#include "envs/task_params.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

constexpr double kInf = 1e308;

using C = TreasureHuntConfig;

void ApplyVariant(const std::string& v, C* c) {
  c->noise = v == "noise" || v == "hole_noise";
  c->hole = v == "hole" || v == "hole_noise";
}

// Every parameter once: its rule, its help and the config field it fills.
const TaskParams<C>& Params() {
  static const TaskParams<C> p = [] {
    TaskParams<C> t;
    t.Choice("variant", "plain", {"plain", "noise", "hole", "hole_noise"}, ApplyVariant,
             "plain; noise on the position; a hole in the middle; or both");
    t.Real("room_size", &C::room_size, 0, true, kInf, false, "side of the square room");
    t.Real("start_x", &C::start_x, -kInf, false, kInf, false, "start position x");
    t.Real("start_y", &C::start_y, -kInf, false, kInf, false, "start position y");
    t.Real("treasure_x", &C::treasure_x, -kInf, false, kInf, false, "treasure centre x");
    t.Real("treasure_y", &C::treasure_y, -kInf, false, kInf, false, "treasure centre y");
    t.Real("treasure_radius", &C::treasure_radius, 0, true, kInf, false, "treasure disk radius");
    t.Real("treasure_reward", &C::treasure_reward, -kInf, false, kInf, false,
           "reward on reaching the treasure (terminal)");
    t.Real("hole_x", &C::hole_x, -kInf, false, kInf, false, "hole centre x (hole variants)");
    t.Real("hole_y", &C::hole_y, -kInf, false, kInf, false, "hole centre y (hole variants)");
    t.Real("hole_radius", &C::hole_radius, 0, true, kInf, false, "hole disk radius");
    t.Real("hole_reward", &C::hole_reward, -kInf, false, kInf, false,
           "reward on entering the hole (terminal)");
    t.Real("step_length", &C::step_length, 0, true, kInf, false, "distance moved per action");
    t.Real("step_reward", &C::step_reward, -kInf, false, kInf, false, "reward of any other step");
    t.Real("noise_scale", &C::noise_scale, 0, false, kInf, false,
           "half-width of the uniform position noise (noise variants)");
    t.Int("max_steps", &C::max_steps, 1, 100000000, "step cap per episode (truncation)");
    return t;
  }();
  return p;
}

TaskSchema BuildSchema() {
  TaskSchema t;
  t.name = "treasure_hunt";
  t.help = "2-D continuous room, treasure in the far corner (paper §3.1)";
  t.params = Params().defs();
  return t;
}

double Clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

}  // namespace

const TaskSchema& TreasureHuntSchema() {
  static const TaskSchema schema = BuildSchema();
  return schema;
}

DPW_REGISTER_TASK(treasure_hunt, &TreasureHuntSchema, TreasureHunt::kObsDim, TreasureHunt::kActDim,
                  /*view_rank=*/0);

TreasureHuntConfig TreasureHuntConfig::FromParamSet(const ParamSet& s) { return Params().Read(s); }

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
