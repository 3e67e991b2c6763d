// dpw-bench-room3d: µs per room3d render and per feature extraction at 80×60, 160×120 and
// 320×240, and a bare OSMesa draw of the same scene (clear + the display lists + glFinish,
// matrices precomputed) for the "render within 1.5× of a bare draw" comparison.
// Medians over repeated batches; one thread. Usage: dpw-bench-room3d [--quick]
#include <GL/osmesa.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "bench/bench_util.h"
#include "common/rng.h"
#include "common/learner_params.h"
#include "envs/room3d/features.h"
#include "envs/room3d/room3d.h"
#include "envs/room3d/renderer.h"
#include "envs/room3d/room_geometry.h"
#include "worker/job/episode_loop.h"

namespace dpw {
namespace room3d {
namespace {

using Clock = std::chrono::steady_clock;

using bench::Median;

struct Scene {
  std::vector<Pose> poses;
  std::vector<Vec<2>> flags;
};

// Poses 1 m or more from the walls, flags anywhere 0.5 m or more from the walls.
Scene MakeScene(int n) {
  Rng rng(12345);
  Scene s;
  for (int i = 0; i < n; ++i) {
    s.poses.push_back({rng.Uniform(1, 9), rng.Uniform(1, 9), rng.Uniform(0, 6.283185307179586)});
    s.flags.push_back({rng.Uniform(0.5, 9.5), rng.Uniform(0.5, 9.5)});
  }
  return s;
}

// Returns the median over `batches` of the µs per call of f(i), i = 0..per_batch-1.
template <typename F>
double MedianMicros(int batches, int per_batch, F&& f) {
  std::vector<double> us;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < per_batch; ++i) f(i);
    const auto t1 = Clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / per_batch);
  }
  return Median(us);
}

// Agent steps per second on one core: learning episodes of the room3d task (render +
// features + learner, default parameters, λ = 0.5) at each image size.
int RunAgentSteps(bool quick) {
  const int batches = quick ? 3 : 7;
  std::printf("room3d agent steps (render + features + learner), learning episodes, lambda 0.5, "
              "one core (median of %d batches)\n", batches);
  std::printf("%-9s %14s %12s %10s\n", "size", "steps/s", "us/step", "|S| end");
  const int sizes[3][2] = {{80, 60}, {160, 120}, {320, 240}};
  for (const auto& wh : sizes) {
    Room3dConfig cfg;
    cfg.width = wh[0];
    cfg.height = wh[1];
    auto made = Room3d::Create(cfg);
    if (!made.ok()) {
      std::fprintf(stderr, "error: %s\n", made.status().message().c_str());
      return 1;
    }
    Room3d env = std::move(made).value();
    LearnerParams lp;
    lp.lambda = 0.5;
    lp.lambda_action = 0.5;
    EpisodeRunner<Room3d> runner(env, lp, 1);
    const int64_t steps_per_batch = (quick ? 500 : 4000) * (80 * 60) / (wh[0] * wh[1]) + 200;
    std::vector<double> rates;
    int64_t episode = 0;
    for (int b = 0; b < batches; ++b) {
      int64_t steps = 0;
      const auto t0 = Clock::now();
      while (steps < steps_per_batch) steps += runner.LearningEpisode(episode++).steps;
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      rates.push_back(static_cast<double>(steps) / s);
    }
    const double rate = Median(rates);
    char name[16];
    std::snprintf(name, sizeof name, "%dx%d", wh[0], wh[1]);
    std::printf("%-9s %14.0f %12.1f %10zu\n", name, rate, 1e6 / rate, runner.learner().num_states());
  }
  return 0;
}

int Run(bool quick) {
  setenv("LP_NUM_THREADS", "0", 0);
  const RoomGeometry g;
  const int kPoses = 64;
  const Scene scene = MakeScene(kPoses);
  const int batches = quick ? 3 : 9;
  std::printf("room3d render / features / bare OSMesa draw, µs per frame (median of %d batches)\n",
              batches);
  std::printf("%-9s %12s %12s %12s %14s %10s\n", "size", "render", "features", "bare_draw",
              "render/bare", "visible");
  const int sizes[3][2] = {{80, 60}, {160, 120}, {320, 240}};
  for (const auto& wh : sizes) {
    const int w = wh[0], h = wh[1];
    const int per_batch = (quick ? 50 : 400) * (80 * 60) / (w * h) + 20;
    auto created = RoomRenderer::Create(g, w, h);
    if (!created.ok()) {
      std::fprintf(stderr, "error: %s\n", created.status().message().c_str());
      return 1;
    }
    std::unique_ptr<RoomRenderer> r = std::move(created).value();
    FrameFeatures ff(w, h);
    volatile uint8_t sink = 0;
    const double render_us = MedianMicros(batches, per_batch, [&](int i) {
      const uint8_t* p = r->Render(scene.poses[i % kPoses], scene.flags[i % kPoses]);
      sink = sink + p[0];
    });
    // Features on pre-rendered frames (one per pose).
    std::vector<std::vector<uint8_t>> frames;
    int visible = 0;
    for (int i = 0; i < kPoses; ++i) {
      const uint8_t* p = r->Render(scene.poses[i], scene.flags[i]);
      frames.emplace_back(p, p + static_cast<size_t>(w) * h * 4);
      visible += ff.Measure(p).visible ? 1 : 0;
    }
    volatile double fsink = 0;
    const double feat_us = MedianMicros(batches, per_batch * 4, [&](int i) {
      fsink = fsink + ff.Extract(frames[i % kPoses].data())[2];
    });

    // Bare draw: our own context and buffer, the same lists, precomputed matrices.
    std::vector<uint8_t> buf(static_cast<size_t>(w) * h * 4);
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (ctx == nullptr || !OSMesaMakeCurrent(ctx, buf.data(), GL_UNSIGNED_BYTE, w, h)) {
      std::fprintf(stderr, "error: bare OSMesa context failed\n");
      return 1;
    }
    internal::SetRenderState(w, h);
    unsigned room = 0, flag = 0;
    internal::CompileSceneLists(g, &room, &flag);
    const Eigen::Matrix4d proj = ProjectionMatrix(g, static_cast<double>(w) / h);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(proj.data());
    glMatrixMode(GL_MODELVIEW);
    std::vector<Eigen::Matrix4d> views, flag_mvs;
    for (int i = 0; i < kPoses; ++i) {
      views.push_back(ViewMatrix(g, scene.poses[i]));
      flag_mvs.push_back(views.back() * FlagModelMatrix(scene.flags[i]));
    }
    const double bare_us = MedianMicros(batches, per_batch, [&](int i) {
      glClear(GL_COLOR_BUFFER_BIT);
      glLoadMatrixd(views[i % kPoses].data());
      glCallList(room);
      glLoadMatrixd(flag_mvs[i % kPoses].data());
      glCallList(flag);
      glFinish();
    });
    const bool same =
        std::memcmp(buf.data(), frames[(per_batch - 1) % kPoses].data(), buf.size()) == 0;
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);

    char name[16];
    std::snprintf(name, sizeof name, "%dx%d", w, h);
    std::printf("%-9s %12.1f %12.1f %12.1f %14.2f %7d/%d%s\n", name, render_us, feat_us, bare_us,
                render_us / bare_us, visible, kPoses, same ? "" : "  (bare frame differs!)");
  }
  return 0;
}

}  // namespace
}  // namespace room3d
}  // namespace dpw

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  if (int rc = dpw::room3d::Run(quick); rc != 0) return rc;
  std::printf("\n");
  return dpw::room3d::RunAgentSteps(quick);
}
