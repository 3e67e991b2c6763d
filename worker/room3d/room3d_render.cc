// The room3d module's render entry (room3d_module.h): trains, records one greedy test
// episode and writes it as a video and a film strip.
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>

#include "common/learner_params.h"
#include "envs/room3d/room3d.h"
#include "envs/room3d/trajectory_media.h"
#include "worker/job/episode_loop.h"
#include "worker/room3d/room3d_module.h"

extern "C" __attribute__((visibility("default"))) int dpw_room3d_render(
    const dpw::Job* job_in, const dpw::Room3dRenderOptions* opt, std::string* error) {
  using namespace dpw;
  const Job& job = *job_in;
  const Room3dRenderOptions& a = *opt;
  const Room3dConfig cfg = Room3dConfig::FromParamSet(job.params);
  auto made = room3d::Room3d::Create(cfg);
  if (!made.ok()) {
    *error = made.status().message();
    return 2;
  }
  room3d::Room3d env = std::move(made).value();

  // Train.
  const LearnerParams lp = LearnerParams::FromParamSet(job.params);
  EpisodeRunner<room3d::Room3d> runner(env, lp, job.seed);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_log = t0;
  for (int64_t e = 0; e < job.episodes; ++e) {
    runner.LearningEpisode(e);
    const auto now = std::chrono::steady_clock::now();
    if (!a.quiet && now - last_log > std::chrono::seconds(2)) {
      std::fprintf(stderr, "render: trained %lld/%lld episodes\n", static_cast<long long>(e + 1),
                   static_cast<long long>(job.episodes));
      last_log = now;
    }
  }

  // One greedy test episode, recorded.
  room3d::Trajectory traj;
  traj.config = cfg;
  double total = 0.0;
  const uint64_t test_seed = a.test_seed >= 0 ? static_cast<uint64_t>(a.test_seed) : job.seed;
  Rng rng = Rng::ForStream(test_seed, RngStream::kEvaluation);
  const double ret =
      runner.GreedyEpisode(rng, [&](const room3d::Room3d& env_now, const StepResult* r) {
        room3d::TrajectoryFrame f;
        const size_t bytes = static_cast<size_t>(cfg.width * cfg.height * 4);
        f.rgba.assign(env_now.frame(), env_now.frame() + bytes);
        f.pose = env_now.pose();
        f.step = static_cast<int64_t>(traj.frames.size());
        f.reward = r != nullptr ? r->reward : 0.0;
        total += f.reward;
        f.total = total;
        f.visible = env_now.features().visible;
        if (r != nullptr && r->terminal) traj.reached_flag = env_now.last_move().touched_flag;
        traj.flag = env_now.flag();
        traj.frames.push_back(std::move(f));
      });

  const std::string out = a.out;
  const std::string video = out + ".avi", strip = out + ".png";
  if (Status st = room3d::WriteVideo(traj, video, a.fps, a.video_scale); !st.ok()) {
    *error = st.message();
    return 1;
  }
  if (Status st =
          room3d::WriteFilmStrip(traj, strip, a.strip_scale, static_cast<size_t>(a.strip_columns),
                                 static_cast<size_t>(a.strip_max));
      !st.ok()) {
    *error = st.message();
    return 1;
  }
  if (!a.quiet) {
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(
        stderr,
        "render: room3d seed %llu after %lld episodes (|S| %zu): test episode (seed %llu) "
        "%zu steps, return %g, %s; wrote %s (%zu frames at %g fps) and %s (%zu tiles) "
        "in %.2f s\n",
        static_cast<unsigned long long>(job.seed), static_cast<long long>(job.episodes),
        runner.learner().num_states(), static_cast<unsigned long long>(test_seed),
        traj.frames.size() - 1, ret, traj.reached_flag ? "flag reached" : "flag not reached",
        video.c_str(), traj.frames.size(), a.fps, strip.c_str(),
        room3d::StripFrames(traj.frames.size(), static_cast<size_t>(a.strip_max)).size(), secs);
  }
  return 0;
}
