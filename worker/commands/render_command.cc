#include "worker/commands/render_command.h"

#include <cstdio>
#include <string>

#include "envs/room3d/room3d_config.h"
#include "worker/job/job_options.h"
#include "worker/room3d/room3d_module.h"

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
  // The drawing lives in the room3d module, loaded here (room3d_module.h).
  const Room3dModule& module = LoadRoom3dModule();
  if (module.render == nullptr) return Fail(1, module.error);
  Room3dRenderOptions o;
  o.out = a.out.c_str();
  o.test_seed = a.test_seed;
  o.fps = a.fps;
  o.video_scale = a.video_scale;
  o.strip_scale = a.strip_scale;
  o.strip_columns = a.strip_columns;
  o.strip_max = a.strip_max;
  o.quiet = a.quiet;
  std::string error;
  const int code = module.render(&*job, &o, &error);
  if (code != 0) return Fail(code, error);
  return 0;
}

}  // namespace dpw
