#include "envs/room3d/room3d.h"

#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

namespace dpw {
namespace room3d {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kRenderersPerThread = 4;

// The values of a config that a renderer depends on.
using RendererKey = std::tuple<double, double, double, double, double, double, int64_t, int64_t>;

RendererKey KeyOf(const Room3dConfig& c) {
  return {c.room_size,  c.wall_height, c.flag_radius, c.flag_height,
          c.eye_height, c.fov_y,       c.width,       c.height};
}

}  // namespace

RoomGeometry GeometryOf(const Room3dConfig& c) {
  RoomGeometry g;
  g.room_size = c.room_size;
  g.wall_height = c.wall_height;
  g.flag_radius = c.flag_radius;
  g.flag_height = c.flag_height;
  g.eye_height = c.eye_height;
  g.fov_y_deg = c.fov_y;
  return g;
}

FeatureParams FeatureParamsOf(const Room3dConfig& c) {
  FeatureParams f;
  f.min_area = static_cast<int>(c.min_area);
  f.size_scale = c.size_scale;
  f.floor_color = RoomGeometry{}.floor_color;
  return f;
}

StatusOr<std::shared_ptr<RoomRenderer>> ThreadRenderer(const Room3dConfig& config) {
  thread_local std::vector<std::pair<RendererKey, std::shared_ptr<RoomRenderer>>> cache;
  const RendererKey key = KeyOf(config);
  for (auto it = cache.begin(); it != cache.end(); ++it) {
    if (it->first != key) continue;
    auto hit = std::move(*it);  // move to the back: the most recently used
    cache.erase(it);
    cache.push_back(std::move(hit));
    return cache.back().second;
  }
  auto made = RoomRenderer::Create(GeometryOf(config), static_cast<int>(config.width),
                                   static_cast<int>(config.height));
  if (!made.ok()) return made.status();
  if (cache.size() >= kRenderersPerThread) cache.erase(cache.begin());
  cache.emplace_back(key, std::shared_ptr<RoomRenderer>(std::move(made).value()));
  return cache.back().second;
}

StatusOr<Room3d> Room3d::Create(const Room3dConfig& config) {
  if (Status st = config.Validate(); !st.ok()) return st;
  auto renderer = ThreadRenderer(config);
  if (!renderer.ok()) return renderer.status();
  return Room3d(config, std::move(renderer).value());
}

Room3d::Room3d(const Room3dConfig& config, std::shared_ptr<RoomRenderer> renderer)
    : cfg_(config),
      renderer_(std::move(renderer)),
      features_(static_cast<int>(config.width), static_cast<int>(config.height),
                FeatureParamsOf(config)) {}

Box<Room3d::kObsDim> Room3d::observation_box() const {
  return {{0.0, -1.0, 0.0, 0.0}, {1.0, 1.0, cfg_.size_scale, 1.0}};
}

Box<Room3d::kActDim> Room3d::action_box() const {
  const double turn = cfg_.max_turn * kPi / 180.0;
  return {{-turn, 0.0}, {turn, cfg_.max_forward}};
}

Room3d::Obs Room3d::Observe() {
  frame_ = renderer_->Render(placement_.robot, placement_.flag);
  values_ = features_.Measure(frame_);
  return features_.ToVector(values_);
}

Room3d::Obs Room3d::Reset(Rng& placement) { return ResetTo(Place(cfg_, placement)); }

Room3d::Obs Room3d::ResetTo(const Placement& start) {
  placement_ = start;
  last_move_ = MoveOutcome{};
  return Observe();
}

StepResult Room3d::Step(const Action& a, Rng& /*dynamics*/, Obs* next) {
  last_move_ = Move(cfg_, placement_.flag, a[0], a[1], &placement_.robot);
  *next = Observe();
  StepResult r;
  if (last_move_.hit_wall) r.reward += cfg_.wall_reward;
  if (last_move_.touched_flag) {
    r.reward += cfg_.flag_reward;
    r.terminal = true;
  } else if (training_ && cfg_.shaping && values_.visible) {
    r.reward += std::abs(values_.centroid_x) <= 1.0 / 3.0 ? cfg_.shaping_middle : cfg_.shaping_side;
  }
  return r;
}

}  // namespace room3d
}  // namespace dpw
