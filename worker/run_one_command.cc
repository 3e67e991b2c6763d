#include "worker/run_one_command.h"

#include <charconv>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/job.h"
#include "common/learner_params.h"
#include "envs/task_registry.h"
#include "worker/job_runner.h"

namespace dpw {
namespace {

// The parsed command line of run-one (one per process).
struct RunOneArgs {
  std::string task;
  std::string seed;
  std::string episodes;
  std::string format = "csv";
  bool quiet = false;
  std::map<std::string, std::string> params;  // snake_case name → text given
  CLI::App* cmd = nullptr;
};

RunOneArgs& Args() {
  static RunOneArgs args;
  return args;
}

std::string OptionName(const std::string& param) {
  std::string s = "--" + param;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

// Rewrites "name: why" from a parameter check into "--name: why".
std::string AsOptionError(const std::string& msg) {
  const auto colon = msg.find(':');
  if (colon == std::string::npos) return msg;
  return OptionName(msg.substr(0, colon)) + msg.substr(colon);
}

// Returns the value given on the command line in the kind `def` expects.
StatusOr<ParamValue> ParseValue(const ParamDef& def, const std::string& text) {
  if (def.kind == ParamKind::kChoice) return ParamValue(text);
  if (def.kind == ParamKind::kInt) {
    int64_t v = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc() && ptr == end) return ParamValue(v);
  } else {
    double v = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc() && ptr == end) return ParamValue(v);
  }
  return Status::InvalidArgument(def.name + ": '" + text + "' is not " +
                                 (def.kind == ParamKind::kInt ? "an integer" : "a number"));
}

StatusOr<int64_t> ParseInt(const std::string& name, const std::string& text) {
  int64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end)
    return Status::InvalidArgument(name + ": '" + text + "' is not an integer");
  return v;
}

std::string FormatReal(double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

StatusOr<Job> BuildJobFromArgs(const RunOneArgs& a) {
  const TaskSchema* task = FindTask(a.task);
  if (task == nullptr) {
    std::string known;
    for (const auto& n : TaskNames()) known += (known.empty() ? "" : ", ") + n;
    return Status::InvalidArgument("--task: unknown task '" + a.task + "' (known: " + known + ")");
  }
  const std::vector<ParamDef> defs = JobParamDefs(*task);
  std::map<std::string, const ParamDef*> by_name;
  for (const auto& d : defs) by_name[d.name] = &d;
  std::map<std::string, ParamValue> given;
  for (const auto& [name, text] : a.params) {
    auto it = by_name.find(name);
    if (it == by_name.end())
      return Status::InvalidArgument(OptionName(name) + ": does not apply to task " + a.task);
    auto v = ParseValue(*it->second, text);
    if (!v.ok()) return Status::InvalidArgument(AsOptionError(v.status().message()));
    given[name] = *v;
  }
  auto seed = ParseInt("--seed", a.seed);
  if (!seed.ok()) return seed.status();
  auto episodes = ParseInt("--episodes", a.episodes);
  if (!episodes.ok()) return episodes.status();
  auto job = MakeJob(*task, given, *seed, *episodes);
  if (!job.ok()) return Status::InvalidArgument(AsOptionError(job.status().message()));
  return job;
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
  a.cmd = cmd;
  cmd->add_option("--task", a.task, "task: " + [] {
    std::string s;
    for (const auto& n : TaskNames()) s += (s.empty() ? "" : " | ") + n;
    return s;
  }())->required();
  cmd->add_option("--seed", a.seed, "job seed (integer >= 0)")->required();
  cmd->add_option("--episodes", a.episodes, "number of learning episodes (>= 1)")->required();
  cmd->add_option("--format", a.format, "output format")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a.quiet, "no summary line on stderr");

  // One option per parameter of any task; each applies only to tasks that define it.
  std::set<std::string> seen;
  auto add_param = [&](const ParamDef& d, const std::string& task) {
    if (!seen.insert(d.name).second) return;
    std::string help = d.help + " [" + ParamValueToString(d.default_value) + "; " +
                       d.RuleText() + "]" + (task.empty() ? "" : " (" + task + ")");
    if (!d.default_from.empty()) help = d.help + " [" + d.RuleText() + "]";
    cmd->add_option_function<std::string>(
        OptionName(d.name), [name = d.name](const std::string& v) { Args().params[name] = v; },
        help);
  };
  for (const auto& d : LearnerParamDefs()) add_param(d, "");
  for (const auto& d : EvaluationParamDefs()) add_param(d, "");
  for (const auto& name : TaskNames())
    for (const auto& d : FindTask(name)->params) add_param(d, name);
  return cmd;
}

int RunOneMain() {
  const RunOneArgs& a = Args();
  auto job = BuildJobFromArgs(a);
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
