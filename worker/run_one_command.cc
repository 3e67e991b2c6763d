#include "worker/run_one_command.h"

#include <charconv>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/job.h"
#include "worker/job_options.h"
#include "worker/job_runner.h"

namespace dpw {
namespace {

// The parsed command line of run-one (one per process).
struct RunOneArgs {
  JobOptions job;
  std::string format = "csv";
  bool quiet = false;
};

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
    if (const auto* i = std::get_if<int64_t>(&v)) p[name] = *i;
    else if (const auto* d = std::get_if<double>(&v)) p[name] = *d;
    else p[name] = std::get<std::string>(v);
  }
  return p;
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
    rows.push_back({{"episode", e.episode},
                    {"train_return", e.train_return},
                    {"test_return", e.has_test() ? nlohmann::json(e.test_return) : nlohmann::json()},
                    {"steps", e.steps},
                    {"n_states", e.n_states},
                    {"n_actions", e.n_actions}});
  };
  auto summary = RunJob(*job, sink);
  if (!summary.ok()) {
    std::fprintf(stderr, "error: %s\n", summary.status().message().c_str());
    return 2;
  }
  const JobSummary& s = *summary;
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(s.digest));
  if (!csv) {
    nlohmann::json out = {{"task", job->task},
                          {"seed", job->seed},
                          {"episodes", job->episodes},
                          {"params", ParamsJson(*job)},
                          {"summary",
                           {{"final_mean_return", s.final_mean},
                            {"n_states", s.n_states},
                            {"n_actions", s.n_actions},
                            {"total_steps", s.total_steps},
                            {"wall_seconds", s.wall_seconds},
                            {"cpu_seconds", s.cpu_seconds},
                            {"digest", digest}}},
                          {"curve", rows}};
    std::string text = out.dump(1) + "\n";
    std::fwrite(text.data(), 1, text.size(), stdout);
  }
  std::fflush(stdout);
  if (!a.quiet) {
    std::fprintf(stderr,
                 "run-one: %s seed %llu: %lld episodes, final mean return %.2f (last %d), "
                 "|S| %lld, sum|A| %lld, %lld steps, %.3f ms, digest %s\n",
                 job->task.c_str(), static_cast<unsigned long long>(job->seed),
                 static_cast<long long>(s.episodes), s.final_mean,
                 static_cast<int>(std::min<int64_t>(20, s.episodes)),
                 static_cast<long long>(s.n_states), static_cast<long long>(s.n_actions),
                 static_cast<long long>(s.total_steps), s.wall_seconds * 1e3, digest);
  }
  return 0;
}

}  // namespace dpw
