#include "worker/commands/run_one_command.h"

#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/job.h"
#include "worker/job/checkpoint.h"
#include "worker/job/checkpoint_file.h"
#include "worker/job/job_options.h"
#include "worker/job/job_runner.h"

namespace dpw {
namespace {

// The parsed command line of run-one (one per process).
struct RunOneArgs {
  JobOptions job;
  std::string format = "csv";
  bool quiet = false;
  std::string checkpoint;   // --checkpoint FILE ("" = none)
  std::string resume_from;  // --resume-from FILE ("" = from episode 0)
  CheckpointPolicy policy;
};

// The signal that asked run-one to stop (0 = none); set by the handler.
std::atomic<int> g_signal{0};
std::atomic<bool> g_stop{false};

extern "C" void OnStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

RunOneArgs& Args() {
  static RunOneArgs args;
  return args;
}

std::string FormatReal(double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

void PrintCsvRow(const EpisodeStats& e) {
  std::string line = std::to_string(e.episode) + ',' + FormatReal(e.train_return) + ',' +
                     (e.has_test() ? FormatReal(e.test_return) : std::string()) + ',' +
                     std::to_string(e.steps) + ',' + std::to_string(e.n_states) + ',' +
                     std::to_string(e.n_actions) + '\n';
  std::fwrite(line.data(), 1, line.size(), stdout);
}

nlohmann::json ParamsJson(const Job& job) {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& [name, v] : job.params.values()) {
    if (const auto* i = std::get_if<int64_t>(&v))
      p[name] = *i;
    else if (const auto* d = std::get_if<double>(&v))
      p[name] = *d;
    else
      p[name] = std::get<std::string>(v);
  }
  return p;
}

nlohmann::json RowJson(const EpisodeStats& e) {
  return {{"episode", e.episode},
          {"train_return", e.train_return},
          {"test_return", e.has_test() ? nlohmann::json(e.test_return) : nlohmann::json()},
          {"steps", e.steps},
          {"n_states", e.n_states},
          {"n_actions", e.n_actions}};
}

// Reads the checkpoint of `job` in file `path` into *resume. Returns false, after saying
// why on stderr, when it cannot.
bool LoadResume(const std::string& path, const Job& job, Checkpoint* resume) {
  auto bytes = ReadFileBytes(path);
  auto decoded = bytes.ok() ? DecodeCheckpoint(*bytes, job) : StatusOr<Checkpoint>(bytes.status());
  if (!decoded.ok()) {
    std::fprintf(stderr, "error: --resume-from %s: %s\n", path.c_str(),
                 decoded.status().message().c_str());
    return false;
  }
  *resume = std::move(decoded).value();
  return true;
}

// Makes the job keep its latest checkpoint in a.checkpoint per a.policy, stopping at the
// next boundary on SIGINT/SIGTERM or after a failed write (kept in *write_error, which
// must outlive the run).
void SetUpCheckpoints(const RunOneArgs& a, RunJobOptions* options, Status* write_error) {
  options->policy = a.policy;
  options->stop = &g_stop;
  options->on_checkpoint = [&a, write_error](std::vector<uint8_t> record, int64_t) {
    std::fflush(stdout);  // every row before the checkpoint's episode is out first
    Status st = WriteFileAtomically(a.checkpoint, record);
    if (!st.ok() && write_error->ok()) {
      *write_error = st;
      g_stop.store(true);
    }
  };
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

// Prints --format json's document: the job, its summary and the rows.
void PrintJson(const Job& job, const JobSummary& s, const char* digest, nlohmann::json rows) {
  nlohmann::json out = {{"task", job.task},
                        {"seed", job.seed},
                        {"episodes", job.episodes},
                        {"params", ParamsJson(job)},
                        {"summary",
                         {{"final_mean_return", s.final_mean},
                          {"n_states", s.n_states},
                          {"n_actions", s.n_actions},
                          {"total_steps", s.total_steps},
                          {"first_episode", s.first_episode},
                          {"wall_seconds", s.wall_seconds},
                          {"cpu_seconds", s.cpu_seconds},
                          {"digest", digest}}},
                        {"curve", std::move(rows)}};
  std::string text = out.dump(1) + "\n";
  std::fwrite(text.data(), 1, text.size(), stdout);
}

// Prints the summary line on stderr.
void PrintSummary(const Job& job, const JobSummary& s, const char* digest) {
  const std::string resumed =
      s.first_episode > 0 ? " (resumed at " + std::to_string(s.first_episode) + ")" : "";
  std::fprintf(stderr,
               "run-one: %s seed %llu: %lld episodes%s, final mean return %.2f (last %d), "
               "|S| %lld, sum|A| %lld, %lld steps, %.3f ms, digest %s\n",
               job.task.c_str(), static_cast<unsigned long long>(job.seed),
               static_cast<long long>(s.episodes), resumed.c_str(), s.final_mean,
               static_cast<int>(std::min<int64_t>(20, s.episodes)),
               static_cast<long long>(s.n_states), static_cast<long long>(s.n_actions),
               static_cast<long long>(s.total_steps), s.wall_seconds * 1e3, digest);
}

}  // namespace

CLI::App* AddRunOneCommand(CLI::App& app) {
  RunOneArgs& a = Args();
  CLI::App* cmd = app.add_subcommand(
      "run-one", "Run one job in this process (no DDS) and print its curve on stdout");
  a.job.AddTo(cmd, 1, "number of learning episodes (>= 1)");
  cmd->add_option("--format", a.format, "output format")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a.quiet, "no summary line on stderr");
  CLI::Option* checkpoint =
      cmd->add_option("--checkpoint", a.checkpoint,
                      "keep the job's latest checkpoint in FILE (replaced atomically at episode "
                      "boundaries per the two options below; SIGINT/SIGTERM then stop the job at "
                      "the next boundary, write a final checkpoint and exit 130/143)")
          ->type_name("FILE");
  cmd->add_option("--checkpoint-every-episodes", a.policy.every_episodes,
                  "with --checkpoint: also checkpoint every N episodes (0 = off)")
      ->check(CLI::NonNegativeNumber)
      ->needs(checkpoint)
      ->capture_default_str();
  cmd->add_option("--checkpoint-every-seconds", a.policy.every_seconds,
                  "with --checkpoint: checkpoint every T seconds of run time (0 = off)")
      ->check(CLI::NonNegativeNumber)
      ->needs(checkpoint)
      ->capture_default_str();
  cmd->add_option("--resume-from", a.resume_from,
                  "continue the job from the checkpoint in FILE (written by --checkpoint for "
                  "the same job options): the curve starts at its episode and the digest is "
                  "the whole curve's")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
  return cmd;
}

int RunOneMain() {
  const RunOneArgs& a = Args();
  auto job = a.job.Build();
  if (!job.ok()) {
    std::fprintf(stderr, "error: %s\n", job.status().message().c_str());
    return 2;
  }
  const bool csv = a.format == "csv";
  nlohmann::json rows = nlohmann::json::array();
  if (csv) std::fputs("episode,train_return,test_return,steps,n_states,n_actions\n", stdout);
  auto sink = [&](const EpisodeStats& e) {
    if (csv) {
      PrintCsvRow(e);
      return;
    }
    rows.push_back(RowJson(e));
  };
  RunJobOptions options;
  Checkpoint resume;
  if (!a.resume_from.empty()) {
    if (!LoadResume(a.resume_from, *job, &resume)) return 2;
    options.resume = &resume;
  }
  Status write_error;
  if (!a.checkpoint.empty()) SetUpCheckpoints(a, &options, &write_error);
  auto summary = RunJob(*job, sink, options);
  if (!summary.ok()) {
    std::fprintf(stderr, "error: %s\n", summary.status().message().c_str());
    return 2;
  }
  if (!write_error.ok()) {
    std::fflush(stdout);
    std::fprintf(stderr, "error: --checkpoint: %s\n", write_error.message().c_str());
    return 1;
  }
  const JobSummary& s = *summary;
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(s.digest));
  if (!csv) PrintJson(*job, s, digest, std::move(rows));
  std::fflush(stdout);
  if (!a.quiet) PrintSummary(*job, s, digest);
  if (s.episodes < job->episodes) {
    const int sig = g_signal.load();
    std::fprintf(stderr,
                 "run-one: interrupted by signal %d before episode %lld; checkpoint in %s "
                 "(continue with --resume-from %s)\n",
                 sig, static_cast<long long>(s.episodes), a.checkpoint.c_str(),
                 a.checkpoint.c_str());
    return 128 + (sig > 0 ? sig : SIGINT);
  }
  return 0;
}

}  // namespace dpw
