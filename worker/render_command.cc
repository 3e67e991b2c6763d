#include "worker/render_command.h"

#include <chrono>
#include <cstdio>
#include <string>

#include "common/learner_params.h"
#include "envs/room3d/room3d.h"
#include "envs/room3d/trajectory_media.h"
#include "worker/episode_loop.h"
#include "worker/job_options.h"

namespace dpw {
namespace {

// The parsed command line of render (one per process).
struct RenderArgs {
  JobOptions job;
  std::string out = "render";
  int64_t test_seed = -1;
  double fps = 4.0;
  int video_scale = 4;
  int strip_scale = 2;
  int strip_columns = 6;
  int strip_max = 36;
  bool quiet = false;
};

RenderArgs& Args() {
  static RenderArgs args;
  return args;
}

int Fail(int code, const std::string& msg) {
  std::fprintf(stderr, "error: %s\n", msg.c_str());
  return code;
}

}  // namespace

CLI::App* AddRenderCommand(CLI::App& app) {
  RenderArgs& a = Args();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Train one room3d job (or none with --episodes 0), then run one greedy test episode and\n"
      "write it as OUT.avi (Motion-JPEG video) and OUT.png (film strip): the robot's view at\n"
      "each step beside a top-down map of the room with the path so far and the flag");
  a.job.AddTo(cmd, 0, "learning episodes before the test episode (>= 0)", {Room3dSchema().name});
  cmd->add_option("--out", a.out, "output prefix: writes OUT.avi and OUT.png")
      ->capture_default_str();
  cmd->add_option("--test-seed", a.test_seed,
                  "seed of the test episode's placement (default: the job seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fps", a.fps, "video frames per second")
      ->check(CLI::Range(0.5, 60.0))
      ->capture_default_str();
  cmd->add_option("--video-scale", a.video_scale, "video: view magnification")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_option("--strip-scale", a.strip_scale, "film strip: view magnification")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_option("--strip-columns", a.strip_columns, "film strip: tiles per row")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--strip-max", a.strip_max,
                  "film strip: most tiles (evenly spaced steps, first and last included)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a.quiet, "no progress or summary on stderr");
  return cmd;
}

int RenderMain() {
  const RenderArgs& a = Args();
  auto job = a.job.Build();
  if (!job.ok()) return Fail(2, job.status().message());
  if (job->task != Room3dSchema().name)
    return Fail(2, "--task: render draws the room3d task only, not '" + job->task + "'");
  const Room3dConfig cfg = Room3dConfig::FromParamSet(job->params);
  auto made = room3d::Room3d::Create(cfg);
  if (!made.ok()) return Fail(2, made.status().message());
  room3d::Room3d env = std::move(made).value();

  // Train.
  const LearnerParams lp = LearnerParams::FromParamSet(job->params);
  EpisodeRunner<room3d::Room3d> runner(env, lp, job->seed);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_log = t0;
  for (int64_t e = 0; e < job->episodes; ++e) {
    runner.LearningEpisode(e);
    const auto now = std::chrono::steady_clock::now();
    if (!a.quiet && now - last_log > std::chrono::seconds(2)) {
      std::fprintf(stderr, "render: trained %lld/%lld episodes\n", static_cast<long long>(e + 1),
                   static_cast<long long>(job->episodes));
      last_log = now;
    }
  }

  // One greedy test episode, recorded.
  room3d::Trajectory traj;
  traj.config = cfg;
  double total = 0.0;
  const uint64_t test_seed = a.test_seed >= 0 ? static_cast<uint64_t>(a.test_seed) : job->seed;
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

  const std::string video = a.out + ".avi", strip = a.out + ".png";
  if (Status st = room3d::WriteVideo(traj, video, a.fps, a.video_scale); !st.ok())
    return Fail(1, st.message());
  if (Status st =
          room3d::WriteFilmStrip(traj, strip, a.strip_scale, static_cast<size_t>(a.strip_columns),
                                 static_cast<size_t>(a.strip_max));
      !st.ok())
    return Fail(1, st.message());
  if (!a.quiet) {
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(
        stderr,
        "render: room3d seed %llu after %lld episodes (|S| %zu): test episode (seed %llu) "
        "%zu steps, return %g, %s; wrote %s (%zu frames at %g fps) and %s (%zu tiles) "
        "in %.2f s\n",
        static_cast<unsigned long long>(job->seed), static_cast<long long>(job->episodes),
        runner.learner().num_states(), static_cast<unsigned long long>(test_seed),
        traj.frames.size() - 1, ret, traj.reached_flag ? "flag reached" : "flag not reached",
        video.c_str(), traj.frames.size(), a.fps, strip.c_str(),
        room3d::StripFrames(traj.frames.size(), static_cast<size_t>(a.strip_max)).size(), secs);
  }
  return 0;
}

}  // namespace dpw
